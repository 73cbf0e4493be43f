// fit.json: every parameter with its errors, the goodness of each fit, and the data used.
#include <cmath>

#include "analysis/run_fit.hpp"

namespace granular::analysis {
namespace {

using nlohmann::json;

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json est(const Estimate& e) {
  json j = {{"value", number(e.value)}, {"stderr", number(e.error)}};
  if (e.bootstrap_error) j["bootstrap_stderr"] = number(*e.bootstrap_error);
  if (e.fixed) j["fixed"] = true;
  if (e.at_bound) j["at_bound"] = true;
  if (e.at_edge) j["at_data_edge"] = true;
  return j;
}

// 1 / x, the caption's convention (docs/MODEL.md 6).
json inverse(const Estimate& e) {
  return {{"value", number(1.0 / e.value)}, {"stderr", number(e.error / (e.value * e.value))}};
}

json excluded(const std::vector<ExcludedPoint>& v) {
  json a = json::array();
  for (const auto& x : v)
    a.push_back({{"mu", x.mu}, {"phi", x.phi}, {"rate", x.rate}, {"branch", name_of(x.branch)}, {"reason", x.reason}});
  return a;
}

void put(json& j, const char* key, const std::optional<Estimate>& e) {
  if (e) j[key] = est(*e);
}

json quality(const FitQuality& q) {
  return {{"chi2", number(q.chi2)}, {"ndf", q.ndf}, {"reduced_chi2", number(q.reduced_chi2())},
          {"errors_scaled_by", number(q.error_scale)},
          {"residual_scale", {{"S", q.residual_scale[0]}, {"P", q.residual_scale[1]}, {"Z", q.residual_scale[2]}}}};
}

json collapse(const std::optional<CollapseQuality>& c) {
  if (!c) return nullptr;
  return {{"measure", "Houdayer-Hartmann"}, {"value", number(c->value)}, {"overlapping_points", c->overlapping_points}};
}

json point(const StatePoint& p) {
  return {{"mu", p.mu},       {"phi", p.phi},     {"N", p.N},           {"branch", name_of(p.branch)},
          {"method", name_of(p.method)}, {"rate", p.rate}, {"S", est(p.S)}, {"P", est(p.P)},
          {"Z", est(p.Z)},    {"block_size", p.block_size}, {"file", p.file}};
}

json solid(const SolidCollapseFit& f) {
  json j;
  if (f.failure) return {{"failure", *f.failure}};
  j["per_mu"] = json::array();
  for (const auto& m : f.per_mu) {
    json e = {{"mu", m.mu}, {"points", m.points}, {"phi_S", est(m.phi_S)}};
    put(e, "A", m.A);
    put(e, "Z_c", m.Z_c);
    j["per_mu"].push_back(e);
  }
  j["c_S"] = est(f.c_S), j["c_P"] = est(f.c_P), j["beta"] = est(f.beta);
  if (f.d) j["d"] = est(*f.d);
  if (f.zeta) j["zeta"] = est(*f.zeta);
  j["quality"] = quality(f.quality);
  j["quality"]["residual_correlation"] = {{"S_P", f.residual_correlation[0]}, {"S_Z", f.residual_correlation[1]},
                                          {"P_Z", f.residual_correlation[2]}};
  j["collapse_quality"] = {{"S", collapse(f.collapse_S)}, {"P", collapse(f.collapse_P)}, {"Z", collapse(f.collapse_Z)}};
  j["points"] = json::array();
  for (const auto& p : f.points)
    j["points"].push_back({{"mu", p.mu}, {"phi", p.phi}, {"S", est(p.S)}, {"P", est(p.P)}, {"Z", est(p.Z)}});
  return j;
}

json liquid(const LiquidCollapseFit& f) {
  json j;
  if (f.failure) return {{"failure", *f.failure}};
  j["per_mu"] = json::array();
  for (const auto& m : f.per_mu) {
    json e = {{"mu", m.mu}, {"points", m.points}, {"phi_L", est(m.phi_L)}};
    put(e, "B", m.B_S);
    put(e, "B_P", m.B_P);
    j["per_mu"].push_back(e);
  }
  j["C_S"] = est(f.C_S), j["C_P"] = est(f.C_P), j["lambda"] = est(f.lambda);
  j["quality"] = quality(f.quality);
  j["quality"]["residual_correlation"] = {{"S_P", f.residual_correlation}};
  j["collapse_quality"] = {{"S", collapse(f.collapse_S)}, {"P", collapse(f.collapse_P)}};
  j["points"] = json::array();
  for (const auto& p : f.points)
    j["points"].push_back({{"mu", p.mu}, {"phi", p.phi}, {"rate", p.rate}, {"S", est(p.S)}, {"P", est(p.P)}});
  return j;
}

}  // namespace

json to_json(const FitReport& r) {
  json j;
  const auto& o = r.options;
  j["inputs"] = {{"files", r.files}, {"skipped", json::array()}};
  for (const auto& [f, why] : r.skipped) j["inputs"]["skipped"].push_back({{"file", f}, {"reason", why}});
  j["options"] = {{"s_threshold", o.s_threshold}, {"alpha_threshold", o.alpha_threshold}, {"tie_phi_S0", o.tie_phi_S0},
                  {"liquid_max_rate", number(o.liquid_max_rate)}, {"min_points_per_mu", o.min_points_per_mu}, {"bagnold_tolerance", o.bagnold_tolerance},
                  {"loss", o.fit.loss == Loss::none ? "none" : o.fit.loss == Loss::huber ? "huber" : "cauchy"},
                  {"loss_scale", o.fit.loss_scale}, {"bootstrap", o.fit.bootstrap}, {"seed", o.fit.seed}};
  j["errors"] = {{"stderr", "ceres::Covariance of the normalised residuals (jammed fraction: inverse binomial Fisher information), "
                            "multiplied by sqrt(chi2 / ndf) where the reduced chi2 exceeds 1 (each fit's quality.errors_scaled_by)"},
                 {"bootstrap_stderr", "jammed fraction: bootstrap over QS samples; collapses: residual bootstrap around the fitted model, "
                                      "whole points (S, P, Z of one window together) drawn with replacement"},
                 {"at_data_edge", "a critical fraction within max(3 stderr, 5e-4) of the nearest data phi: a bound, not a measurement"},
                 {"block_size", "per point, rows per block of the block average behind its error"}};

  j["per_mu"] = json::array();
  for (const auto& m : r.per_mu) {
    json e = {{"mu", m.mu}};
    put(e, "phi_C", m.phi_C);
    put(e, "phi_S", m.phi_S);
    put(e, "phi_L", m.phi_L);
    put(e, "A", m.A);
    put(e, "B", m.B);
    put(e, "B_P", m.B_P);
    put(e, "Z_c", m.Z_c);
    // The paper's captions list 1/A and (probably) 1/B: docs/MODEL.md 6.
    if (m.A && !m.A->fixed) e["inverse_A"] = inverse(*m.A);
    if (m.B && !m.B->fixed) e["inverse_B"] = inverse(*m.B);
    if (m.B_P && !m.B_P->fixed) e["inverse_B_P"] = inverse(*m.B_P);
    put(e, "A_from_S_over_P", m.A_from_friction);
    put(e, "B_over_B_P", m.B_ratio);
    put(e, "B_over_B_P_from_S_over_P", m.B_ratio_from_friction);
    j["per_mu"].push_back(e);
  }
  j["convention"] = "A, B as printed (S / A = Pi_S, S / (B rate^2) = C (phi_L - phi)^-lambda); inverse_A, inverse_B are what the "
                    "paper's captions list; A_from_S_over_P = (S/P)(mu) / (S/P)(mu_0) on the jammed solid branch checks A";
  if (!r.solid.failure) {
    j["beta"] = est(r.solid.beta);
    if (r.solid.zeta) j["zeta"] = est(*r.solid.zeta);
  }
  if (!r.liquid.failure) j["lambda"] = est(r.liquid.lambda);

  j["fits"]["jammed_fraction"] = json::array();
  for (const auto& f : r.jammed) {
    json e = {{"mu", f.mu}, {"points", json::array()}};
    if (f.phi_C) e["method"] = f.method, e["quality"] = quality(f.quality);
    put(e, "phi_C", f.phi_C);
    put(e, "width", f.width);
    for (const auto& p : f.points)
      e["points"].push_back({{"phi", p.phi}, {"samples", p.samples}, {"jammed", p.jammed}, {"f", p.f()}});
    j["fits"]["jammed_fraction"].push_back(e);
  }
  j["fits"]["solid_collapse"] = solid(r.solid);
  j["fits"]["solid_collapse_fixed_exponents"] = solid(r.solid_fixed);
  j["fits"]["liquid_collapse"] = liquid(r.liquid);
  j["fits"]["liquid_collapse_fixed_exponent"] = liquid(r.liquid_fixed);
  j["fits"]["solid_collapse"]["excluded"] = excluded(r.solid_excluded);
  j["fits"]["liquid_collapse"]["excluded"] = excluded(r.liquid_excluded);
  j["fits"]["liquid_collapse"]["selection"] =
      std::isfinite(o.liquid_max_rate)
          ? "every flowing liquid-branch point up to --liquid-max-rate (the Bagnold test overridden)"
          : "Bagnold regime: |d ln S / d ln rate - 2| <= bagnold_tolerance + 2 errors at the point";

  j["hysteresis"] = json::array();
  for (const auto& h : r.hysteresis)
    j["hysteresis"].push_back({{"mu", h.mu}, {"phi", h.phi}, {"alpha", est(h.alpha)}, {"G1", h.G1}, {"G2", h.G2},
                               {"rates", h.rates}, {"samples", h.samples}, {"hysteretic", h.hysteretic}});
  j["flow_curves"] = json::array();
  for (const auto& c : r.flow_curves) {
    json e = {{"mu", c.mu}, {"phi", c.phi}, {"branch", name_of(c.branch)}, {"points", json::array()}};
    for (const auto& p : c.points) e["points"].push_back(point(p));
    j["flow_curves"].push_back(e);
  }
  j["low_shear_limits"] = json::array();
  for (const auto& l : r.low_shear) {
    json e = {{"mu", l.mu}, {"phi", l.phi}};
    auto m = [&](const char* k, const std::optional<MethodLimit>& x) {
      if (x) e[k] = {{"S", est(x->S)}, {"P", est(x->P)}, {"rate", x->rate}, {"runs", x->runs}};
    };
    m("SL", l.SL), m("QS", l.QS), m("SC", l.SC);
    j["low_shear_limits"].push_back(e);
  }
  j["macroscopic_friction"] = json::array();
  for (const auto& f : r.friction)
    j["macroscopic_friction"].push_back({{"mu", f.mu}, {"phi", f.phi}, {"branch", name_of(f.branch)}, {"rate", f.rate}, {"S_over_P", est(f.ratio)}});
  j["macroscopic_friction_solid_level"] = json::array();
  for (const auto& l : r.friction_solid)
    j["macroscopic_friction_solid_level"].push_back(
        {{"mu", l.mu}, {"S_over_P", est(l.mean)}, {"points", l.points}, {"constancy", quality(l.constancy)}});
  j["not_fitted"] = json::array();
  for (const auto& n : r.not_fitted) {
    json e = {{"quantity", n.quantity}, {"reason", n.reason}};
    if (n.mu) e["mu"] = *n.mu;
    j["not_fitted"].push_back(e);
  }
  return j;
}

}  // namespace granular::analysis
