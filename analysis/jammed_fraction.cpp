#include "analysis/jammed_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <random>

#include "analysis/fit_support.hpp"

namespace granular::analysis {
namespace {

// Residual of the smooth step at one area fraction (MODEL.md 6, f = 1/2 at phi_C):
//   r_k = sqrt(w_k) [f_k - Phi((phi_k - phi_C) / w)],  w_k = n_k / (F_k (1 - F_k)) frozen.
struct JammedFractionResidual {
  double phi, f, weight;
  template <typename T>
  bool operator()(const T* phi_C, const T* width, T* r) const {
    const T F = T(0.5) * (T(1.0) + erf((T(phi) - phi_C[0]) / (width[0] * T(M_SQRT2))));
    r[0] = T(std::sqrt(weight)) * (T(f) - F);
    return true;
  }
};

double step(double phi, double phi_C, double w) { return 0.5 * (1.0 + std::erf((phi - phi_C) / (w * M_SQRT2))); }

double binomial_weight(int n, double F) {
  F = std::clamp(F, 1e-9, 1.0 - 1e-9);
  return double(n) / (F * (1.0 - F));
}

struct StepFit {
  double phi_C, width;
  std::optional<std::vector<double>> errors;  // of (phi_C, width)
  bool width_at_bound = false;
};

// Brackets the f = 1/2 crossing: (largest phi with f < 1/2 below the first phi with f > 1/2).
std::optional<std::pair<double, double>> bracket(const std::vector<JammedFractionPoint>& pts) {
  auto hi = std::find_if(pts.begin(), pts.end(), [](const auto& p) { return p.f() > 0.5; });
  if (hi == pts.end()) return std::nullopt;
  for (auto lo = hi; lo != pts.begin();) {
    --lo;
    if (lo->f() < 0.5) return std::make_pair(lo->phi, hi->phi);
  }
  return std::nullopt;
}

bool has_intermediate(const std::vector<JammedFractionPoint>& pts) {
  return std::any_of(pts.begin(), pts.end(), [](const auto& p) { return p.jammed > 0 && p.jammed < p.samples; });
}

StepFit fit_step(const std::vector<JammedFractionPoint>& pts, double phi_C0, double w0, bool with_errors) {
  const double range = pts.back().phi - pts.front().phi;
  double phi_C = phi_C0, width = w0;
  ceres::Solver::Options so = detail::solver_options();
  StepFit out{};
  for (int iter = 0; iter < 30; ++iter) {
    ceres::Problem problem;
    for (const auto& p : pts) {
      auto* cost = new ceres::AutoDiffCostFunction<JammedFractionResidual, 1, 1, 1>(
          new JammedFractionResidual{p.phi, p.f(), binomial_weight(p.samples, step(p.phi, phi_C, width))});
      problem.AddResidualBlock(cost, nullptr, &phi_C, &width);
    }
    problem.SetParameterLowerBound(&width, 0, 1e-6 * std::max(range, 1e-3));
    problem.SetParameterUpperBound(&width, 0, 10 * range);
    problem.SetParameterLowerBound(&phi_C, 0, pts.front().phi - range);
    problem.SetParameterUpperBound(&phi_C, 0, pts.back().phi + range);
    const double before_c = phi_C, before_w = width;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    const bool settled = std::abs(phi_C - before_c) < 1e-12 && std::abs(width - before_w) < 1e-12 * (1 + width);
    if (settled || iter == 29) {
      out.width_at_bound = detail::at_bound(problem, &width);
      if (with_errors) out.errors = detail::standard_errors(problem, {&phi_C, &width});
      break;
    }
  }
  out.phi_C = phi_C, out.width = width;
  return out;
}

}  // namespace

std::vector<JammedFractionPoint> jammed_fraction(const std::vector<QsSample>& samples, double s_threshold) {
  std::map<double, JammedFractionPoint> byPhi;
  for (const auto& s : samples) {
    auto& p = byPhi[s.phi];
    p.phi = s.phi;
    ++p.samples;
    if (s.S.value > s_threshold) ++p.jammed;
  }
  std::vector<JammedFractionPoint> out;
  for (const auto& [phi, p] : byPhi) out.push_back(p);
  return out;
}

JammedFractionFit fit_jammed_fraction(double mu, const std::vector<JammedFractionPoint>& points,
                                      const JammedFractionOptions& o) {
  JammedFractionFit fit;
  fit.mu = mu;
  fit.points = points;
  std::sort(fit.points.begin(), fit.points.end(), [](const auto& a, const auto& b) { return a.phi < b.phi; });
  const auto& pts = fit.points;
  auto refuse = [&](const std::string& why) {
    fit.not_fitted.push_back({"phi_C", mu, why});
    return fit;
  };
  if (int(pts.size()) < o.min_phis)
    return refuse(fmt::format("QS samples at only {} area fraction(s); the step fit needs at least {}", pts.size(), o.min_phis));
  if (std::all_of(pts.begin(), pts.end(), [](const auto& p) { return p.jammed == 0; }))
    return refuse(fmt::format("no QS sample has S > S_th = {:g} (all below threshold): phi_C lies above phi = {:g}",
                              o.s_threshold, pts.back().phi));
  if (std::all_of(pts.begin(), pts.end(), [](const auto& p) { return p.jammed == p.samples; }))
    return refuse(fmt::format("every QS sample has S > S_th = {:g}: phi_C lies below phi = {:g}", o.s_threshold,
                              pts.front().phi));
  auto br = bracket(pts);
  if (!br) return refuse("f never crosses 1/2 from below: no jamming transition in the data");

  if (!has_intermediate(pts)) {
    // A step sharper than the phi spacing: only the bracket is known (uniform within the gap).
    fit.method = "bracket";
    fit.phi_C = Estimate{0.5 * (br->first + br->second), (br->second - br->first) / std::sqrt(12.0)};
    fit.not_fitted.push_back({"phi_C_width", mu, "no area fraction has 0 < f < 1: the step is sharper than the phi spacing"});
    fit.quality = {0.0, int(pts.size()) - 2};
    return fit;
  }

  const double w0 = std::max(0.5 * (br->second - br->first), 1e-4);
  StepFit best = fit_step(pts, 0.5 * (br->first + br->second), w0, true);
  fit.method = "erf fit";
  if (!best.errors) return refuse("the jammed-fraction covariance is rank deficient");
  fit.phi_C = Estimate{best.phi_C, (*best.errors)[0]};
  fit.width = Estimate{best.width, (*best.errors)[1]};
  fit.width->at_bound = best.width_at_bound;
  double chi2 = 0;
  for (const auto& p : pts) {
    const double F = step(p.phi, best.phi_C, best.width);
    chi2 += binomial_weight(p.samples, F) * (p.f() - F) * (p.f() - F);
  }
  fit.quality = {chi2, int(pts.size()) - 2};

  if (o.bootstrap > 1) {
    std::mt19937_64 rng(o.seed);
    std::vector<double> reps_c, reps_w;
    for (int b = 0; b < o.bootstrap; ++b) {
      std::vector<JammedFractionPoint> re = pts;
      for (auto& p : re) p.jammed = std::binomial_distribution<int>(p.samples, p.f())(rng);
      auto rb = bracket(re);
      if (!rb) continue;  // the replicate lost the crossing altogether (rare): no phi_C
      if (!has_intermediate(re)) {
        reps_c.push_back(0.5 * (rb->first + rb->second));
        continue;
      }
      StepFit r = fit_step(re, best.phi_C, best.width, false);
      reps_c.push_back(r.phi_C);
      reps_w.push_back(r.width);
    }
    fit.phi_C->bootstrap_error = detail::spread(reps_c);
    fit.width->bootstrap_error = detail::spread(reps_w);
  }
  return fit;
}

std::vector<JammedFractionFit> fit_jammed_fractions(const std::vector<QsSample>& samples,
                                                    const JammedFractionOptions& o) {
  std::map<double, std::vector<QsSample>> byMu;
  for (const auto& s : samples) byMu[s.mu].push_back(s);
  std::vector<JammedFractionFit> out;
  for (const auto& [mu, list] : byMu) out.push_back(fit_jammed_fraction(mu, jammed_fraction(list, o.s_threshold), o));
  return out;
}

}  // namespace granular::analysis
