// Liquid-branch collapse (MODEL.md 6; the paper's Bagnold scaling of the liquid branch):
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
  double max_rate = std::numeric_limits<double>::infinity();  // Bagnold regime: rates up to this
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
  std::optional<CollapseQuality> collapse_S, collapse_P;
  std::vector<LiquidPoint> points;
  NotFittedList not_fitted;
};

// Liquid-branch points in flow: every point up to max_rate of each liquid-branch curve that
// is not jammed at its smallest rate (flow_curves.hpp).
std::vector<LiquidPoint> liquid_points(const std::vector<FlowCurve>& curves, double s_threshold, double max_rate);

// ln-space residuals (ln y - ln model) / (dy / y); errors from ceres::Covariance and a
// parametric bootstrap over points.
LiquidCollapseFit fit_liquid_collapse(std::vector<LiquidPoint> points, const LiquidCollapseOptions& options);

}  // namespace granular::analysis
