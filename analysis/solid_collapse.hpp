// Solid-branch collapse (docs/MODEL.md 6; paper Eqs. for phi > phi_S):
//   P = Pi_P(phi - phi_S(mu)),   S / A(mu) = Pi_S(phi - phi_S(mu)),   Pi(x) = c x^beta (x > 0),
//   Z - Z_c(mu) = d (phi - phi_S(mu))^zeta,
// fitted for all mu at once in one Ceres problem: phi_S(mu), A(mu), Z_c(mu) per mu, and
// c_S, c_P, d and the exponents beta (shared by S and P), zeta for all mu.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/collapse_quality.hpp"
#include "analysis/estimate.hpp"
#include "analysis/fit_options.hpp"
#include "analysis/flow_curves.hpp"

namespace granular::analysis {

// One solid-branch steady state near the yield stress (smallest rate of the branch).
struct SolidPoint {
  double mu = 0, phi = 0;
  Estimate S, P, Z;  // Z.error <= 0: no coordination number for this point
};

struct SolidCollapseOptions : FitOptions {
  std::optional<double> fixed_beta;  // e.g. 1, the paper's linear Pi
  std::optional<double> fixed_zeta;  // e.g. 1/2
  std::optional<Estimate> phi_S0;    // tie phi_S(mu = 0) to this value (phi_C(0) in the paper)
  int min_points_per_mu = 3;
};

struct SolidPerMu {
  double mu = 0;
  int points = 0;
  Estimate phi_S;
  std::optional<Estimate> A;    // A of the smallest mu is 1 by definition (normalisation)
  std::optional<Estimate> Z_c;  // when this mu has coordination numbers
};

struct SolidCollapseFit {
  std::optional<std::string> failure;  // set when no fit was possible: the reason
  std::vector<SolidPerMu> per_mu;
  Estimate c_S, c_P, beta;
  std::optional<Estimate> d, zeta;  // when coordination numbers were fitted
  FitQuality quality;
  // Correlations of a point's (S, P), (S, Z), (P, Z) residuals, estimated from a first fit and
  // whitened in the final one (S and P of one window share their fluctuations).
  std::array<double, 3> residual_correlation{0, 0, 0};
  std::optional<CollapseQuality> collapse_S, collapse_P, collapse_Z;  // Houdayer-Hartmann
  std::vector<SolidPoint> points;   // the data used
  NotFittedList not_fitted;
};

// The solid-branch points to fit, the smallest-rate point of each curve that is
//  - solid (a sweep's decreasing process, or protocol.branch = "solid") and jammed at its
//    smallest rate (jammed_at_lowest_rate), or
//  - steady (a plain run of unknown history) and jammed by jammed_state(): a jammed steady
//    state above phi_C is a solid-branch state;
// with every other solid or steady curve in `excluded`, with the reason.
struct SolidSelection {
  std::vector<SolidPoint> points;
  std::vector<ExcludedPoint> excluded;
};
SolidSelection select_solid_points(const std::vector<FlowCurve>& curves, double s_threshold);
std::vector<SolidPoint> solid_points(const std::vector<FlowCurve>& curves, double s_threshold);

// Residuals of S and P are in ln space, (ln y - ln model) / (dy / y); Z in linear space.
// Standard errors: ceres::Covariance, multiplied by sqrt(chi^2 / ndf) where that exceeds 1
// (quality.error_scale). Bootstrap: residual bootstrap around the fitted model over points:
// each point gets the model value plus the normalised residuals (S, P and Z together: one
// window's S and P are not independent) of a point drawn with replacement, then refitted.
// phi_S is marked at_edge when it lies within max(3 errors, 5e-4) of the smallest phi used.
SolidCollapseFit fit_solid_collapse(std::vector<SolidPoint> points, const SolidCollapseOptions& options);

}  // namespace granular::analysis
