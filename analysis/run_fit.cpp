#include "analysis/run_fit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace granular::analysis {
namespace {

bool has_reason(const NotFittedList& list, const std::string& q, double mu) {
  return std::any_of(list.begin(), list.end(), [&](const NotFitted& n) { return n.quantity == q && n.mu && *n.mu == mu; });
}

void append(NotFittedList& to, const NotFittedList& from, const std::string& prefix = "") {
  for (auto n : from) {
    if (!prefix.empty()) n.reason = prefix + n.reason;
    to.push_back(n);
  }
}

// What data would let a quantity be fitted (appended to every "not fitted").
std::string advice(const std::string& q) {
  if (q == "phi_C" || q == "phi_C_width")
    return "QS runs (protocol.kind = \"quasistatic\") at 3 or more phi across the transition, several samples each";
  if (q == "phi_S" || q == "Z_c" || q == "solid_collapse" || q == "beta" || q == "zeta" || q == "phi_S(0) = phi_C(0)")
    return "3 or more jammed solid-branch states at 2 or more phi above phi_C at this mu (sweeps, or SL runs with "
           "protocol.branch = \"solid\", or plain SL runs whose Z without rattlers reaches the isostatic value)";
  if (q == "A" || q == "B" || q == "collapse_quality" || q == "liquid_collapse_quality")
    return "the same runs at a second friction coefficient mu (A and B are relative to the smallest mu)";
  if (q == "phi_L" || q == "lambda" || q == "liquid_collapse")
    return "liquid-branch states below phi_L at 2 or more rates in the Bagnold regime (S ~ rate^2), at 2 or more phi "
           "(sweeps' increasing branch, or SL runs with protocol.branch = \"liquid\")";
  if (q.rfind("alpha", 0) == 0) return "a sweep (protocol.kind = \"sweep\") at this (mu, phi): both branches at common rates";
  return "";
}

// Weighted mean of S / P over (S, P) pairs, per mu (the liquid branch's level for the B check).
std::vector<FrictionLevel> liquid_levels(const std::vector<LiquidPoint>& pts) {
  std::vector<MacroscopicFriction> v;
  for (const auto& p : pts) {
    const double r = p.S.value / p.P.value;
    const double e = r * std::hypot(p.S.error / p.S.value, p.P.error / p.P.value);
    v.push_back({p.mu, p.phi, p.rate, Branch::liquid, Estimate{r, e}});
  }
  return friction_levels(v);
}

// a / b with errors propagated as independent.
Estimate ratio(const Estimate& a, const Estimate& b) {
  const double r = a.value / b.value;
  return {r, std::abs(r) * std::hypot(a.error / a.value, b.error / b.value)};
}

}  // namespace

FitReport analyze(const RunSet& runs, const AnalysisOptions& o) {
  FitReport r;
  r.files = runs.files;
  r.skipped = runs.skipped;
  r.options = o;
  r.flow_curves = flow_curves(runs.points);

  // Hysteresis: both branches of a sweep at the same (mu, phi).
  for (const auto& s : r.flow_curves) {
    if (s.branch != Branch::solid) continue;
    for (const auto& l : r.flow_curves) {
      if (l.branch != Branch::liquid || l.mu != s.mu || l.phi != s.phi) continue;
      auto h = hysteresis_area_over_samples(s, l, o.alpha_threshold);
      if (h.area) r.hysteresis.push_back(*h.area);
      else r.not_fitted.push_back({fmt::format("alpha(phi={:g})", s.phi), s.mu, h.reason});
    }
  }

  JammedFractionOptions jo;
  jo.s_threshold = o.s_threshold;
  jo.bootstrap = o.fit.bootstrap;
  jo.seed = o.fit.seed;
  r.jammed = fit_jammed_fractions(runs.qs, jo);
  for (const auto& j : r.jammed) {
    append(r.not_fitted, j.not_fitted);
    if (j.mu == 0 && j.phi_C) r.phi_C0 = j.phi_C;
  }

  SolidCollapseOptions so;
  static_cast<FitOptions&>(so) = o.fit;
  so.min_points_per_mu = o.min_points_per_mu;
  if (o.tie_phi_S0) {
    if (r.phi_C0) so.phi_S0 = r.phi_C0;
    else r.not_fitted.push_back({"phi_S(0) = phi_C(0)", 0.0, "tie requested but phi_C(0) was not fitted: phi_S(0) fitted freely"});
  }
  const auto sel = select_solid_points(r.flow_curves, o.s_threshold);
  const auto& sp = sel.points;
  r.solid_excluded = sel.excluded;
  r.solid = fit_solid_collapse(sp, so);
  so.fixed_beta = 1.0, so.fixed_zeta = 0.5;
  r.solid_fixed = fit_solid_collapse(sp, so);
  append(r.not_fitted, r.solid.not_fitted);
  if (r.solid.failure) r.not_fitted.push_back({"solid_collapse", std::nullopt, *r.solid.failure});

  LiquidCollapseOptions lo;
  static_cast<FitOptions&>(lo) = o.fit;
  lo.min_points_per_mu = o.min_points_per_mu;
  lo.max_rate = o.liquid_max_rate;
  const auto lsel = select_liquid_points(r.flow_curves, {o.s_threshold, o.bagnold_tolerance, o.liquid_max_rate});
  const auto& lp = lsel.points;
  r.liquid_excluded = lsel.excluded;
  r.liquid = fit_liquid_collapse(lp, lo);
  lo.fixed_lambda = 4.0;
  r.liquid_fixed = fit_liquid_collapse(lp, lo);
  append(r.not_fitted, r.liquid.not_fitted);
  if (r.liquid.failure) r.not_fitted.push_back({"liquid_collapse", std::nullopt, *r.liquid.failure});

  r.low_shear = low_shear_limits(runs.points, runs.qs);
  r.friction = macroscopic_friction(r.flow_curves);
  std::vector<MacroscopicFriction> jammed_solid;
  for (const auto& f : r.friction)
    if (f.branch == Branch::solid &&
        std::any_of(sp.begin(), sp.end(), [&](const SolidPoint& p) { return p.mu == f.mu && p.phi == f.phi; }))
      jammed_solid.push_back(f);
  r.friction_solid = friction_levels(jammed_solid);
  r.friction_liquid = liquid_levels(r.liquid.points);

  // The per-mu table, and a reason for every quantity it lacks.
  std::set<double> mus;
  for (const auto& p : runs.points) mus.insert(p.mu);
  for (const auto& q : runs.qs) mus.insert(q.mu);
  for (double mu : mus) {
    PerMuRow row;
    row.mu = mu;
    for (const auto& j : r.jammed)
      if (j.mu == mu) row.phi_C = j.phi_C;
    for (const auto& s : r.solid.per_mu)
      if (s.mu == mu) {
        row.phi_S = s.phi_S, row.Z_c = s.Z_c;
        row.A = s.A ? s.A : std::optional<Estimate>(Estimate::held(1.0));
      }
    for (const auto& l : r.liquid.per_mu)
      if (l.mu == mu) {
        row.phi_L = l.phi_L;
        row.B = l.B_S ? l.B_S : std::optional<Estimate>(Estimate::held(1.0));
        row.B_P = l.B_P ? l.B_P : std::optional<Estimate>(Estimate::held(1.0));
      }
    // The convention checks (docs/MODEL.md 6), relative to the smallest mu of each level list.
    auto level_ratio = [&](const std::vector<FrictionLevel>& lv) -> std::optional<Estimate> {
      if (lv.empty() || lv.front().mu == mu) return std::nullopt;
      for (const auto& l : lv)
        if (l.mu == mu) return ratio(l.mean, lv.front().mean);
      return std::nullopt;
    };
    if (row.A && !row.A->fixed) row.A_from_friction = level_ratio(r.friction_solid);
    if (row.B && row.B_P && !row.B->fixed) {
      row.B_ratio = ratio(*row.B, *row.B_P);
      row.B_ratio_from_friction = level_ratio(r.friction_liquid);
    }
    auto need = [&](const std::optional<Estimate>& e, const char* q, const std::string& why) {
      if (!e && !has_reason(r.not_fitted, q, mu)) r.not_fitted.push_back({q, mu, why});
    };
    need(row.phi_C, "phi_C", "no quasi-static samples at this mu");
    const std::string solid_why = r.solid.failure ? *r.solid.failure : "no jammed solid-branch points at this mu";
    need(row.phi_S, "phi_S", solid_why);
    need(row.A, "A", solid_why);
    need(row.Z_c, "Z_c", solid_why);
    const std::string liquid_why = r.liquid.failure ? *r.liquid.failure : "no flowing liquid-branch points at this mu";
    need(row.phi_L, "phi_L", liquid_why);
    need(row.B, "B", liquid_why);
    r.per_mu.push_back(row);
  }
  auto need_global = [&](const char* q, const std::string& why) {
    if (!std::any_of(r.not_fitted.begin(), r.not_fitted.end(), [&](const auto& n) { return n.quantity == q; }))
      r.not_fitted.push_back({q, std::nullopt, why});
  };
  if (r.solid.failure) need_global("beta", *r.solid.failure), need_global("zeta", *r.solid.failure);
  if (r.liquid.failure) need_global("lambda", *r.liquid.failure);
  if (!r.solid.failure && !r.solid.zeta && !std::any_of(r.not_fitted.begin(), r.not_fitted.end(), [](const auto& n) { return n.quantity == "zeta"; }))
    r.not_fitted.push_back({"zeta", std::nullopt, "no coordination numbers on the solid branch"});
  for (auto& n : r.not_fitted)
    if (auto a = advice(n.quantity); !a.empty()) n.reason += "; would fit with: " + a;
  return r;
}

FitReport read_and_analyze(const std::vector<std::string>& paths, const AnalysisOptions& o) {
  RunSet runs = read_run_set(paths, o.read);
  if (runs.files.empty()) {
    std::string why = "no readable run file among the given paths";
    for (const auto& [f, e] : runs.skipped) why += "\n  " + e;
    throw std::runtime_error(why);
  }
  return analyze(runs, o);
}

void write_fit_files(const FitReport& report, const std::string& report_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(report_dir);
  std::vector<std::string> figures;
  for (const auto& f : report.options.figures)
    if (fs::exists(fs::path(report_dir) / f)) figures.push_back(f);
  {
    std::ofstream js(fs::path(report_dir) / "fit.json");
    js << to_json(report).dump(2) << "\n";
    if (!js) throw std::runtime_error(report_dir + "/fit.json: write failed");
  }
  std::ofstream md(fs::path(report_dir) / "report.md");
  md << to_markdown(report, figures);
  if (!md) throw std::runtime_error(report_dir + "/report.md: write failed");
}

FitReport run_fit(const std::vector<std::string>& paths, const std::string& report_dir, const AnalysisOptions& o) {
  FitReport report = read_and_analyze(paths, o);
  write_fit_files(report, report_dir);
  return report;
}

}  // namespace granular::analysis
