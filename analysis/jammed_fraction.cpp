#include "analysis/jammed_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <random>

#include "analysis/fit_support.hpp"

namespace granular::analysis {
namespace {

double step(double phi, double phi_C, double w) { return 0.5 * (1.0 + std::erf((phi - phi_C) / (w * M_SQRT2))); }

// The smooth step (docs/MODEL.md 6, f = 1/2 at phi_C): F(phi) = Phi((phi - phi_C) / w).
template <typename T>
T step_of(double phi, const T& phi_C, const T& w) {
  T F = T(0.5) * (T(1.0) + erf((T(phi) - phi_C) / (w * T(M_SQRT2))));
  if (F < T(1e-12)) F = T(1e-12);
  if (F > T(1.0 - 1e-12)) F = T(1.0 - 1e-12);
  return F;
}

// Binomial deviance residual of one area fraction with n_k samples, f_k of them jammed:
//   r_k = sign(f_k - F_k) sqrt(2 n_k [f_k ln(f_k / F_k) + (1 - f_k) ln((1 - f_k) / (1 - F_k))]),
// so sum r_k^2 = -2 ln L + const and least squares is the binomial maximum likelihood.
struct JammedFractionDeviance {
  double phi, f;
  int n;
  template <typename T>
  bool operator()(const T* phi_C, const T* width, T* r) const {
    const T F = step_of(phi, phi_C[0], width[0]);
    T d = T(0.0);
    if (f > 0) d += T(f) * log(T(f) / F);
    if (f < 1) d += T(1.0 - f) * log(T(1.0 - f) / (T(1.0) - F));
    d *= T(2.0 * n);
    // Near f = F the square root loses its derivative; there r equals the Pearson residual.
    if (d < T(1e-20)) r[0] = (T(f) - F) * sqrt(T(n) / (F * (T(1.0) - F)));
    else r[0] = (T(f) > F ? T(1.0) : T(-1.0)) * sqrt(d);
    return true;
  }
};

// Pearson residual with the binomial variance frozen at the estimate,
//   r_k = sqrt(n_k / (F^_k (1 - F^_k))) [f_k - F(phi_k)],
// whose J^T J at the estimate is the binomial Fisher information: ceres::Covariance of this
// problem is the asymptotic covariance of the maximum-likelihood estimate.
struct JammedFractionPearson {
  double phi, f, weight;
  template <typename T>
  bool operator()(const T* phi_C, const T* width, T* r) const {
    r[0] = T(std::sqrt(weight)) * (T(f) - step_of(phi, phi_C[0], width[0]));
    return true;
  }
};

double binomial_weight(int n, double F) {
  F = std::clamp(F, 1e-12, 1.0 - 1e-12);
  return double(n) / (F * (1.0 - F));
}

struct StepFit {
  double phi_C, width;
  std::optional<std::vector<double>> errors;  // of (phi_C, width)
  bool width_at_bound = false;
};

// The gap that holds the step: from the largest phi with f = 0 to the smallest phi above it
// with f = 1 (empty when the data never go from 0 to 1).
std::optional<std::pair<double, double>> bracket(const std::vector<JammedFractionPoint>& pts) {
  for (std::size_t hi = 0; hi < pts.size(); ++hi) {
    if (pts[hi].jammed != pts[hi].samples) continue;
    for (std::size_t lo = hi; lo-- > 0;)
      if (pts[lo].jammed == 0) return std::make_pair(pts[lo].phi, pts[hi].phi);
  }
  return std::nullopt;
}

// f crosses 1/2 somewhere: some phi has f < 1/2 below some phi with f > 1/2.
bool crosses_half(const std::vector<JammedFractionPoint>& pts) {
  bool below = false;
  for (const auto& p : pts) {
    if (p.f() < 0.5) below = true;
    if (p.f() > 0.5 && below) return true;
  }
  return false;
}

bool has_intermediate(const std::vector<JammedFractionPoint>& pts) {
  return std::any_of(pts.begin(), pts.end(), [](const auto& p) { return p.jammed > 0 && p.jammed < p.samples; });
}

void bound(ceres::Problem& problem, double& phi_C, double& width, const std::vector<JammedFractionPoint>& pts) {
  const double range = pts.back().phi - pts.front().phi;
  problem.SetParameterLowerBound(&width, 0, 1e-4 * range);
  problem.SetParameterUpperBound(&width, 0, 10 * range);
  problem.SetParameterLowerBound(&phi_C, 0, pts.front().phi - range);
  problem.SetParameterUpperBound(&phi_C, 0, pts.back().phi + range);
}

StepFit fit_step(const std::vector<JammedFractionPoint>& pts, double phi_C0, double w0, bool with_errors) {
  StepFit out{phi_C0, w0, std::nullopt, false};
  {
    ceres::Problem problem;
    for (const auto& p : pts)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<JammedFractionDeviance, 1, 1, 1>(
                                   new JammedFractionDeviance{p.phi, p.f(), p.samples}),
                               nullptr, &out.phi_C, &out.width);
    bound(problem, out.phi_C, out.width, pts);
    ceres::Solver::Summary summary;
    ceres::Solve(detail::solver_options(), &problem, &summary);
    out.width_at_bound = detail::at_bound(problem, &out.width);
  }
  if (with_errors) {
    ceres::Problem problem;
    for (const auto& p : pts)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<JammedFractionPearson, 1, 1, 1>(new JammedFractionPearson{
                                   p.phi, p.f(), binomial_weight(p.samples, step(p.phi, out.phi_C, out.width))}),
                               nullptr, &out.phi_C, &out.width);
    out.errors = detail::standard_errors(problem, {&out.phi_C, &out.width});
  }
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
  if (!crosses_half(pts)) return refuse("f never crosses 1/2 from below: no jamming transition in the data");
  auto br = bracket(pts);
  auto bracketed = [&](const std::string& why) {
    // Only the gap is known: phi_C uniform within it.
    if (!br) return refuse(why + ", and no phi with f = 0 lies below one with f = 1 to bracket phi_C");
    fit.method = "bracket";
    fit.phi_C = Estimate{0.5 * (br->first + br->second), (br->second - br->first) / std::sqrt(12.0)};
    fit.not_fitted.push_back({"phi_C_width", mu, why});
    fit.quality = {0.0, int(pts.size()) - 2};
    return fit;
  };
  if (!has_intermediate(pts)) return bracketed("no area fraction has 0 < f < 1: the step is sharper than the phi spacing");

  const double gap = br ? br->second - br->first : pts.back().phi - pts.front().phi;
  const double start = br ? 0.5 * (br->first + br->second) : 0.5 * (pts.front().phi + pts.back().phi);
  StepFit best = fit_step(pts, start, std::max(0.25 * gap, 1e-4), true);
  if (best.width_at_bound) return bracketed("the step width runs to zero (the samples are separated): the width is unresolved");
  fit.method = "erf fit";
  if (!best.errors) return refuse("the jammed-fraction covariance is rank deficient");
  fit.phi_C = Estimate{best.phi_C, (*best.errors)[0]};
  fit.width = Estimate{best.width, (*best.errors)[1]};
  double chi2 = 0;
  for (const auto& p : pts) {
    const double F = step(p.phi, best.phi_C, best.width);
    chi2 += binomial_weight(p.samples, F) * (p.f() - F) * (p.f() - F);
  }
  fit.quality = {chi2, int(pts.size()) - 2};
  // Over-dispersed counts (Pearson chi^2 / ndf > 1): errors scaled (docs/MODEL.md 6).
  detail::scale_errors(fit.quality, {&*fit.phi_C, &*fit.width});

  if (o.bootstrap > 1) {
    std::mt19937_64 rng(o.seed);
    std::vector<double> reps_c, reps_w;
    for (int b = 0; b < o.bootstrap; ++b) {
      std::vector<JammedFractionPoint> re = pts;
      for (auto& p : re) p.jammed = std::binomial_distribution<int>(p.samples, p.f())(rng);
      if (!crosses_half(re)) continue;  // the replicate lost the transition (rare): no phi_C
      StepFit r = fit_step(re, best.phi_C, best.width, false);
      if (!has_intermediate(re) || r.width_at_bound) {
        auto rb = bracket(re);  // treated like the data: only the gap is known
        if (rb) reps_c.push_back(0.5 * (rb->first + rb->second));
        continue;
      }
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
