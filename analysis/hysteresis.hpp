// Hysteresis area (docs/MODEL.md 6; the paper's definition of alpha):
//   alpha = int_{G_1}^{G_2} dG [log10 S_+(rate) - log10 S_-(rate)],  G = log10 rate,
// S_+ from the decreasing process (solid branch), S_- from the increasing one (liquid branch).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/estimate.hpp"
#include "analysis/flow_curves.hpp"

namespace granular::analysis {

struct HysteresisArea {
  double mu = 0, phi = 0;
  Estimate alpha;        // error propagated from the S errors (alpha is linear in log10 S)
  double G1 = 0, G2 = 0; // integration range: the rates both branches visited
  int rates = 0;
  int samples = 1;          // sweeps averaged (one file each)
  bool hysteretic = false;  // alpha > alpha_th
};

// Trapezoidal rule over the rates common to both branches (matched to a relative 1e-6).
// Returns the reason instead when fewer than two common rates or a non-positive S exist.
struct HysteresisResult {
  std::optional<HysteresisArea> area;
  std::string reason;
};
HysteresisResult hysteresis_area(const FlowCurve& solid, const FlowCurve& liquid, double alpha_threshold = 0.1);

// Several sweeps (samples) at one (mu, phi): alpha of each sweep on its own (points grouped by
// file: each file is one sweep, both branches), then their mean. Its error adds the
// propagated errors to the sample scatter, var = sum var_k / n^2 + s^2 / n, because near
// the loop whether a small sample unjams at all differs from seed to seed. One file only: as
// hysteresis_area. The reason names the first sweep refused when none is left.
HysteresisResult hysteresis_area_over_samples(const FlowCurve& solid, const FlowCurve& liquid,
                                              double alpha_threshold = 0.1);

}  // namespace granular::analysis
