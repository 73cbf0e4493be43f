// report.md: the per-mu table in the paper's quantities, the exponents free and fixed, the
// quality of each fit, hysteresis areas, low-shear limits, and what could not be fitted.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "analysis/run_fit.hpp"

namespace granular::analysis {
namespace {

std::string fmt_scaled(const FitQuality& q) {
  std::string s;
  const char* names[] = {"S", "P", "Z"};
  for (int a = 0; a < 3; ++a)
    if (q.residual_scale[a] > 1.0) s += fmt::format("{}{} errors × {:.3g}", s.empty() ? "" : ", ", names[a], q.residual_scale[a]);
  if (q.error_scale > 1.0) s += fmt::format("{}all errors × {:.3g}", s.empty() ? "" : ", then ", q.error_scale);
  return s.empty() ? "" : " (" + s + ")";
}

std::string fmt_est(const std::optional<Estimate>& e) {
  if (!e) return "—";
  if (e->fixed && e->error > 0) return fmt::format("{:.5g} ± {:.2g} (held)", e->value, e->error);  // tied phi_S(0)
  if (e->fixed) return fmt::format("{:.4g} (fixed)", e->value);
  std::string s = fmt::format("{:.5g} ± {:.2g}", e->value, e->error);
  if (e->bootstrap_error) s += fmt::format(" [bs {:.2g}]", *e->bootstrap_error);
  if (e->at_bound) s += " (at bound)";
  if (e->at_edge) s += " (at data edge: a bound, not a measurement)";
  return s;
}

std::string fmt_inverse(const std::optional<Estimate>& e) {
  if (!e || e->fixed) return "—";
  return fmt::format("{:.3g} ± {:.2g}", 1.0 / e->value, e->error / (e->value * e->value));
}

void excluded_list(std::ostringstream& md, const char* title, const std::vector<ExcludedPoint>& v) {
  if (v.empty()) return;
  md << fmt::format("\n### {}\n\n| mu | phi | branch | rate | why left out |\n|---|---|---|---|---|\n", title);
  for (const auto& x : v) md << fmt::format("| {:g} | {:g} | {} | {:.3g} | {} |\n", x.mu, x.phi, name_of(x.branch), x.rate, x.reason);
}

std::string fmt_quality(const FitQuality& q) {
  return fmt::format("{:.3g} / {} = {:.3g}{}", q.chi2, q.ndf, q.reduced_chi2(), fmt_scaled(q));
}

std::string fmt_hh(const std::optional<CollapseQuality>& c) {
  return c ? fmt::format("{:.3g} ({} pts)", c->value, c->overlapping_points) : "—";
}

}  // namespace

std::string to_markdown(const FitReport& r, const std::vector<std::string>& figures) {
  std::ostringstream md;
  md << "# Fit report\n\n";
  md << fmt::format("{} run file(s) read, {} skipped. S_th = {:g}, alpha_th = {:g}, phi_S(0) tied to phi_C(0): {}.\n\n",
                    r.files.size(), r.skipped.size(), r.options.s_threshold, r.options.alpha_threshold,
                    r.options.tie_phi_S0 ? "yes" : "no");
  md << "Errors: value ± standard error from ceres::Covariance, multiplied by sqrt(chi2 / ndf) where the reduced chi2 "
        "exceeds 1 (marked \"errors × k\" in the fit-quality table); [bs ...] the bootstrap standard error "
        "(jammed fraction: over QS samples; collapses: residual bootstrap around the fitted model, whole points). "
        "Definitions: docs/ANALYSIS.md.\n\n";

  md << "## Critical fractions and prefactors per mu\n\n";
  md << "| mu | phi_C | phi_S | phi_L | A | B (S) | B (P) | Z_c |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : r.per_mu)
    md << fmt::format("| {:g} | {} | {} | {} | {} | {} | {} | {} |\n", m.mu, fmt_est(m.phi_C), fmt_est(m.phi_S),
                      fmt_est(m.phi_L), fmt_est(m.A), fmt_est(m.B), fmt_est(m.B_P), fmt_est(m.Z_c));

  md << "\n## A and B in the paper's convention\n\n"
        "A, B above are as the paper prints them (S / A = Pi_S, S / (B rate^2) = C_S (phi_L - phi)^-lambda), so friction gives "
        "A > 1; the captions list 1/A (and probably 1/B). Checks from the data: A against (S/P)(mu) / (S/P)(mu_0) on the "
        "jammed solid branch, B_S / B_P against the same ratio of the liquid branch's S / P (docs/MODEL.md 6).\n\n"
        "| mu | 1/A (caption: 0.4, 0.3, 0.3, 0.3 at mu = 0.2, 0.4, 0.8, 2) | A | A from S/P | 1/B (S) | 1/B (P) | B_S / B_P | same from S/P |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : r.per_mu)
    if ((m.A && !m.A->fixed) || (m.B && !m.B->fixed))
      md << fmt::format("| {:g} | {} | {} | {} | {} | {} | {} | {} |\n", m.mu, fmt_inverse(m.A), fmt_est(m.A),
                        fmt_est(m.A_from_friction), fmt_inverse(m.B), fmt_inverse(m.B_P), fmt_est(m.B_ratio),
                        fmt_est(m.B_ratio_from_friction));

  md << "\n## Exponents\n\n| exponent | free fit | paper's fixed value |\n|---|---|---|\n";
  md << fmt::format("| beta (S, P ~ (phi - phi_S)^beta) | {} | 1 |\n", r.solid.failure ? "—" : fmt_est(r.solid.beta));
  md << fmt::format("| zeta (Z - Z_c ~ (phi - phi_S)^zeta) | {} | 1/2 |\n", fmt_est(r.solid.zeta));
  md << fmt::format("| lambda (S, P ~ rate^2 (phi_L - phi)^-lambda) | {} | 4 |\n", r.liquid.failure ? "—" : fmt_est(r.liquid.lambda));

  md << "\n## Fit quality\n\n| fit | chi2 / ndf | collapse quality (Houdayer-Hartmann, ~1 is good) |\n|---|---|---|\n";
  for (const auto& j : r.jammed)
    if (j.phi_C) md << fmt::format("| jammed fraction, mu = {:g} ({}) | {} | — |\n", j.mu, j.method, fmt_quality(j.quality));
  auto solid_row = [&](const char* name, const SolidCollapseFit& f) {
    if (f.failure) return md << fmt::format("| {} | not fitted: {} | — |\n", name, *f.failure), void();
    md << fmt::format("| {} | {} | S: {}, P: {}, Z: {} |\n", name, fmt_quality(f.quality), fmt_hh(f.collapse_S),
                      fmt_hh(f.collapse_P), fmt_hh(f.collapse_Z));
  };
  auto liquid_row = [&](const char* name, const LiquidCollapseFit& f) {
    if (f.failure) return md << fmt::format("| {} | not fitted: {} | — |\n", name, *f.failure), void();
    md << fmt::format("| {} | {} | S: {}, P: {} |\n", name, fmt_quality(f.quality), fmt_hh(f.collapse_S), fmt_hh(f.collapse_P));
  };
  solid_row("solid branch, free beta, zeta", r.solid);
  solid_row("solid branch, beta = 1, zeta = 1/2", r.solid_fixed);
  liquid_row("liquid branch, free lambda", r.liquid);
  liquid_row("liquid branch, lambda = 4", r.liquid_fixed);

  md << fmt::format("\nLiquid collapse points: {}.\n",
                    std::isfinite(r.options.liquid_max_rate)
                        ? fmt::format("every flowing liquid-branch point up to --liquid-max-rate {:g}", r.options.liquid_max_rate)
                        : fmt::format("the Bagnold regime, |d ln S / d ln rate - 2| <= {:g} + 2 errors", r.options.bagnold_tolerance));
  excluded_list(md, "Points the solid collapse left out", r.solid_excluded);
  excluded_list(md, "Points the liquid collapse left out", r.liquid_excluded);

  if (!r.hysteresis.empty()) {
    md << "\n## Hysteresis area\n\n| mu | phi | alpha | sweeps | G range | hysteretic (alpha > alpha_th) |\n|---|---|---|---|---|---|\n";
    for (const auto& h : r.hysteresis)
      md << fmt::format("| {:g} | {:g} | {} | {} | [{:.3g}, {:.3g}] | {} |\n", h.mu, h.phi, fmt_est(h.alpha), h.samples,
                        h.G1, h.G2, h.hysteretic ? "yes" : "no");
  }
  if (!r.low_shear.empty()) {
    md << "\n## Low-shear limits\n\n| mu | phi | S (SL) | S (QS) | S (SC) | P (SL) | P (QS) | P (SC) |\n|---|---|---|---|---|---|---|---|\n";
    auto S = [](const std::optional<MethodLimit>& m) { return m ? fmt_est(m->S) : std::string("—"); };
    auto P = [](const std::optional<MethodLimit>& m) { return m ? fmt_est(m->P) : std::string("—"); };
    for (const auto& l : r.low_shear)
      md << fmt::format("| {:g} | {:g} | {} | {} | {} | {} | {} | {} |\n", l.mu, l.phi, S(l.SL), S(l.QS), S(l.SC), P(l.SL),
                        P(l.QS), P(l.SC));
  }
  if (!r.friction.empty()) {
    md << "\n## Macroscopic friction S / P (smallest rate of each flow curve)\n\n| mu | phi | branch | rate | S / P |\n|---|---|---|---|---|\n";
    for (const auto& f : r.friction)
      md << fmt::format("| {:g} | {:g} | {} | {:.3g} | {} |\n", f.mu, f.phi, name_of(f.branch), f.rate, fmt_est(f.ratio));
  }
  if (!r.friction_solid.empty()) {
    md << "\n## S / P on the jammed solid branch, per mu\n\n| mu | mean S / P | points | chi2 / ndf of a phi-independent S / P |\n|---|---|---|---|\n";
    for (const auto& l : r.friction_solid)
      md << fmt::format("| {:g} | {} | {} | {} |\n", l.mu, fmt_est(l.mean), l.points, fmt_quality(l.constancy));
  }
  if (!r.not_fitted.empty()) {
    md << "\n## Not fitted\n\n";
    for (const auto& n : r.not_fitted)
      md << fmt::format("- {}{}: {}\n", n.quantity, n.mu ? fmt::format(" (mu = {:g})", *n.mu) : "", n.reason);
  }
  if (!r.skipped.empty()) {
    md << "\n## Skipped files\n\n";
    for (const auto& [f, why] : r.skipped) md << fmt::format("- `{}`: {}\n", f, why);
  }
  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : figures) md << fmt::format("![{}]({})\n\n", f, f);
  }
  return md.str();
}

}  // namespace granular::analysis
