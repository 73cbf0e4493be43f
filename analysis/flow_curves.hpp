// Flow curves S(rate), P(rate) per (mu, phi, branch), from sweeps and constant-rate SL runs.
#pragma once
#include <optional>
#include <vector>

#include "analysis/data_points.hpp"

namespace granular::analysis {

struct FlowCurve {
  double mu = 0, phi = 0;
  Branch branch = Branch::steady;
  std::vector<StatePoint> points;  // increasing rate
};

// Groups the SL and sweep points (SC points are low-shear limits, not flow-curve points).
// Curves come sorted by (mu, phi, branch).
std::vector<FlowCurve> flow_curves(const std::vector<StatePoint>& points);

// Local exponent d ln S / d ln rate between the two smallest rates of a curve: ~0 where a
// yield stress exists (jammed), ~2 in Bagnold flow (paper Eq. for the liquid branch). Empty
// for fewer than two rates or non-positive S.
std::optional<double> low_rate_slope(const FlowCurve& curve);

// A state counts as jammed (has a yield stress) at the curve's smallest rate when that slope
// is below 1, the midpoint between the two regimes; with one rate only, when S > s_threshold.
bool jammed_at_lowest_rate(const FlowCurve& curve, double s_threshold);

}  // namespace granular::analysis
