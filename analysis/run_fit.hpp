// `granular fit`: a run set in, every fit of the toolkit out, as fit.json and report.md.
// analyze() is pure (data in, results out); run_fit() adds the file reading and writing.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/flow_curves.hpp"
#include "analysis/hysteresis.hpp"
#include "analysis/jammed_fraction.hpp"
#include "analysis/liquid_collapse.hpp"
#include "analysis/low_shear.hpp"
#include "analysis/run_set.hpp"
#include "analysis/solid_collapse.hpp"

namespace granular::analysis {

struct AnalysisOptions {
  double s_threshold = 1e-7;      // S_th of the jammed fraction (k_n / sigma_0)
  double alpha_threshold = 0.1;   // alpha_th of the hysteretic region
  bool tie_phi_S0 = false;        // hold phi_S(0) = phi_C(0), as the paper does
  double liquid_max_rate = std::numeric_limits<double>::infinity();  // finite: overrides the Bagnold test
  double bagnold_tolerance = 0.1;  // |d ln S / d ln rate - 2| allowed beyond 2 errors (liquid_collapse.hpp)
  int min_points_per_mu = 3;
  FitOptions fit;                 // loss, bootstrap replicates, seed
  ReadOptions read;
  // Figure files the report embeds when they exist in the report directory (the plotting
  // issue writes them; the report only links them).
  std::vector<std::string> figures = {"flow_curves.png", "jammed_fraction.png", "phase_diagram.png",
                                      "solid_collapse.png", "coordination.png", "liquid_collapse.png",
                                      "low_shear_limits.png", "macroscopic_friction.png"};
};

// The paper's per-mu numbers, from the free-exponent fits (absent: see not_fitted).
// A and B are in the paper's printed convention, S / A = Pi_S and S / (B rate^2) = ...; the
// paper's captions list 1/A (docs/MODEL.md 6), so the checks from the data sit beside them:
// A_from_friction = (S/P)(mu) / (S/P)(mu_0) on the jammed solid branch (P collapses with no
// factor), B_ratio = B_S / B_P against B_ratio_from_friction, the same ratio of the liquid
// branch's S / P.
struct PerMuRow {
  double mu = 0;
  std::optional<Estimate> phi_C, phi_S, phi_L, A, B, B_P, Z_c;
  std::optional<Estimate> A_from_friction, B_ratio, B_ratio_from_friction;
};

struct FitReport {
  std::vector<std::string> files;
  std::vector<std::pair<std::string, std::string>> skipped;
  AnalysisOptions options;
  std::vector<FlowCurve> flow_curves;
  std::vector<HysteresisArea> hysteresis;
  std::vector<JammedFractionFit> jammed;
  std::optional<Estimate> phi_C0;  // used for the tie, when requested and available
  SolidCollapseFit solid, solid_fixed;     // free exponents; beta = 1, zeta = 1/2
  LiquidCollapseFit liquid, liquid_fixed;  // free lambda; lambda = 4
  std::vector<LowShearLimit> low_shear;
  std::vector<MacroscopicFriction> friction;
  std::vector<FrictionLevel> friction_solid;  // S / P level over the jammed solid-branch points, per mu
  std::vector<FrictionLevel> friction_liquid; // S / P level over the liquid points the Bagnold fit used, per mu
  std::vector<ExcludedPoint> solid_excluded, liquid_excluded;  // points a collapse left out, and why
  std::vector<PerMuRow> per_mu;
  NotFittedList not_fitted;        // every absent quantity, with its reason
};

FitReport analyze(const RunSet& runs, const AnalysisOptions& options);

nlohmann::json to_json(const FitReport& report);
// `figures_present`: the figure files found beside the report, embedded in order.
std::string to_markdown(const FitReport& report, const std::vector<std::string>& figures_present);

// Reads RUNS (files or directories) and analyses them. Throws std::runtime_error when no
// file could be read.
FitReport read_and_analyze(const std::vector<std::string>& paths, const AnalysisOptions& options);
// REPORT_DIR/fit.json and REPORT_DIR/report.md (embedding options.figures found there).
void write_fit_files(const FitReport& report, const std::string& report_dir);
// Both of the above.
FitReport run_fit(const std::vector<std::string>& paths, const std::string& report_dir, const AnalysisOptions& options);

}  // namespace granular::analysis
