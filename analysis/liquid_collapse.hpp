// Liquid-branch collapse (docs/MODEL.md 6; the paper's Bagnold scaling of the liquid branch):
//   S / (B_S(mu) rate^2) = C_S (phi_L(mu) - phi)^(-lambda),
//   P / (B_P(mu) rate^2) = C_P (phi_L(mu) - phi)^(-lambda),
// all mu at once: phi_L(mu), B_S(mu), B_P(mu) per mu, C_S, C_P, lambda shared. B of the
// smallest mu is 1 (it fixes the scale of C).
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "analysis/collapse_quality.hpp"
#include "analysis/estimate.hpp"
#include "analysis/fit_options.hpp"
#include "analysis/flow_curves.hpp"

namespace granular::analysis {

struct LiquidPoint {
  double mu = 0, phi = 0, rate = 0;
  Estimate S, P;
};

struct LiquidCollapseOptions : FitOptions {
  std::optional<double> fixed_lambda;  // e.g. 4, the paper's exponent
  int min_points_per_mu = 3;
  double max_rate = std::numeric_limits<double>::infinity();  // drops points above this rate
};

// Which liquid-branch points are in the Bagnold regime (docs/MODEL.md 6; docs/ANALYSIS.md):
// the local exponent s = d ln S / d ln rate at a point (least-squares slope over the point
// and its neighbours in rate, with its error sigma_s from the S errors) must satisfy
// |s - 2| <= tolerance + 2 sigma_s. A finite `max_rate` (--liquid-max-rate) overrides the
// test: then every point up to that rate is used, as the user asked.
struct BagnoldSelectionOptions {
  double s_threshold = 1e-7;
  double tolerance = 0.1;
  double max_rate = std::numeric_limits<double>::infinity();
};

struct LiquidPerMu {
  double mu = 0;
  int points = 0;
  Estimate phi_L;
  std::optional<Estimate> B_S, B_P;  // absent for the smallest mu (1 by definition)
};

struct LiquidCollapseFit {
  std::optional<std::string> failure;
  std::vector<LiquidPerMu> per_mu;
  Estimate C_S, C_P, lambda;
  FitQuality quality;
  double residual_correlation = 0;  // of a point's S and P residuals, whitened in the final fit
  std::optional<CollapseQuality> collapse_S, collapse_P;
  std::vector<LiquidPoint> points;
  NotFittedList not_fitted;
};

// Points of liquid-branch (and steady, not jammed: a plain run of unknown history) curves
// that are not jammed at their smallest rate and pass the Bagnold test; the rest of those
// curves' points in `excluded`, with the reason (single-rate curves cannot show rate^2).
struct LiquidSelection {
  std::vector<LiquidPoint> points;
  std::vector<ExcludedPoint> excluded;
};
LiquidSelection select_liquid_points(const std::vector<FlowCurve>& curves, const BagnoldSelectionOptions& options);
std::vector<LiquidPoint> liquid_points(const std::vector<FlowCurve>& curves, double s_threshold, double max_rate);

// ln-space residuals (ln y - ln model) / (dy / y); errors from ceres::Covariance, scaled by
// sqrt(chi^2 / ndf) where that exceeds 1; bootstrap: residual bootstrap around the fitted
// model, S and P of a point resampled together. phi_L is marked at_edge within max(3 errors,
// 5e-4) of the largest phi used.
LiquidCollapseFit fit_liquid_collapse(std::vector<LiquidPoint> points, const LiquidCollapseOptions& options);

}  // namespace granular::analysis
