// Flow curves S(rate), P(rate) per (mu, phi, branch), from sweeps and constant-rate SL runs.
#pragma once
#include <optional>
#include <string>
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

// Whether a curve's state is jammed, with the test that decided (docs/ANALYSIS.md "Which
// points enter"): two or more rates: the low-rate slope is below 1 (a yield stress); one rate
// only (a plain SL run): S > S_th and the coordination number without rattlers at least the
// isostatic value Z_iso (4 for mu = 0, 3 for mu > 0: a network with fewer contacts cannot
// hold a static shear stress). Undecided (no Z for a one-rate curve) counts as not jammed.
struct JammedTest {
  bool jammed = false;
  std::string why;
};
JammedTest jammed_state(const FlowCurve& curve, double s_threshold);
double isostatic_Z(double mu);

// A point a fit left out, and why (reported in fit.json and report.md).
struct ExcludedPoint {
  double mu = 0, phi = 0, rate = 0;
  Branch branch = Branch::steady;
  std::string reason;
};

}  // namespace granular::analysis
