#include "analysis/liquid_collapse.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <random>

#include "analysis/fit_support.hpp"

namespace granular::analysis {
namespace {

// ln y = ln B(mu) + ln C + 2 ln rate - lambda ln(phi_L(mu) - phi)    (y = S or P);
// one point's two normalised residuals, whitened: r = W e (S and P of one window correlate).
struct BagnoldResidual {
  double phi, ln_rate, ln_S, s_S, ln_P, s_P;
  detail::Mat3 W;
  template <typename T>
  bool operator()(const T* phi_L, const T* B_S, const T* C_S, const T* B_P, const T* C_P, const T* lambda, T* r) const {
    const T x = phi_L[0] - T(phi);
    if (!(x > T(0))) return false;
    const T scale = T(2.0 * ln_rate) - lambda[0] * log(x);
    const T e0 = (T(ln_S) - (log(B_S[0]) + log(C_S[0]) + scale)) / T(s_S);
    const T e1 = (T(ln_P) - (log(B_P[0]) + log(C_P[0]) + scale)) / T(s_P);
    r[0] = T(W[0]) * e0;
    r[1] = T(W[3]) * e0 + T(W[4]) * e1;
    return true;
  }
};

struct Params {
  std::vector<double> phi_L, B_S, B_P;
  double C_S = 1, C_P = 1, lambda = 4;
};

struct Data {
  std::vector<double> mus, max_phi;
  std::vector<LiquidPoint> pts;
  std::vector<int> group;
  detail::Mat3 R = detail::identity3(), W = detail::identity3();  // S-P residual correlation, its whitening
  std::array<double, 3> scale{1, 1, 1};  // the first pass's residual scatter of S, P where > 1
};

BagnoldResidual residual_of(const Data& D, std::size_t i, const detail::Mat3& W) {
  const auto& p = D.pts[i];
  return {p.phi, std::log(p.rate), std::log(p.S.value), p.S.error / p.S.value, std::log(p.P.value), p.P.error / p.P.value, W};
}

std::vector<double*> blocks_of(Params& q) {
  std::vector<double*> b;
  for (auto& v : q.phi_L) b.push_back(&v);
  for (auto& v : q.B_S) b.push_back(&v);
  for (auto& v : q.B_P) b.push_back(&v);
  for (double* v : {&q.C_S, &q.C_P, &q.lambda}) b.push_back(v);
  return b;
}

// Starting values: lambda = 4 (or fixed), phi_L(mu) from the straight line
// (S / rate^2)^(-1/lambda) = (phi_L - phi) (C B)^(-1/lambda), then B, C from the mean ratios.
Params initial(const Data& D, const LiquidCollapseOptions& o) {
  const std::size_t M = D.mus.size();
  Params q;
  q.lambda = o.fixed_lambda.value_or(4.0);
  q.phi_L.assign(M, 0), q.B_S.assign(M, 1), q.B_P.assign(M, 1);
  std::vector<double> lnS(M), lnP(M);
  for (std::size_t m = 0; m < M; ++m) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      if (D.group[i] != int(m)) continue;
      const auto& p = D.pts[i];
      const double y = std::pow(p.S.value / (p.rate * p.rate), -1.0 / q.lambda);
      n += 1, sx += p.phi, sy += y, sxx += p.phi * p.phi, sxy += p.phi * y;
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // negative: y falls to 0 at phi_L
    const double a = (sy - b * sx) / n;
    double phi_L = b < 0 ? -a / b : D.max_phi[m] + 0.01;
    q.phi_L[m] = std::clamp(phi_L, D.max_phi[m] + 1e-3, D.max_phi[m] + 0.2);
    double s = 0, t = 0;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      if (D.group[i] != int(m)) continue;
      const auto& p = D.pts[i];
      const double scale = 2 * std::log(p.rate) - q.lambda * std::log(q.phi_L[m] - p.phi);
      s += std::log(p.S.value) - scale;
      t += std::log(p.P.value) - scale;
    }
    lnS[m] = s / n, lnP[m] = t / n;
  }
  q.C_S = std::exp(lnS[0]), q.C_P = std::exp(lnP[0]);
  for (std::size_t m = 0; m < M; ++m) q.B_S[m] = std::exp(lnS[m] - lnS[0]), q.B_P[m] = std::exp(lnP[m] - lnP[0]);
  return q;
}

struct Solved {
  Params q;
  std::optional<std::vector<double>> errors;
  std::vector<bool> at_bound;
  std::vector<double> hat;  // leverage of each residual row (with_errors only)
  bool converged = false;
};

Solved solve(const Data& D, Params start, const LiquidCollapseOptions& o, bool with_errors) {
  Solved s;
  s.q = std::move(start);
  Params& q = s.q;
  ceres::Problem problem;
  for (std::size_t i = 0; i < D.pts.size(); ++i) {
    const int m = D.group[i];
    using Cost = ceres::AutoDiffCostFunction<BagnoldResidual, 2, 1, 1, 1, 1, 1, 1>;
    problem.AddResidualBlock(new Cost(new BagnoldResidual(residual_of(D, i, D.W))), detail::make_loss(o, 2), &q.phi_L[m],
                             &q.B_S[m], &q.C_S, &q.B_P[m], &q.C_P, &q.lambda);
  }
  for (std::size_t m = 0; m < D.mus.size(); ++m) {
    problem.SetParameterLowerBound(&q.phi_L[m], 0, D.max_phi[m] + 1e-9);
    problem.SetParameterUpperBound(&q.phi_L[m], 0, D.max_phi[m] + 0.5);
    problem.SetParameterLowerBound(&q.B_S[m], 0, 1e-12);
    problem.SetParameterLowerBound(&q.B_P[m], 0, 1e-12);
  }
  problem.SetParameterBlockConstant(&q.B_S[0]);
  problem.SetParameterBlockConstant(&q.B_P[0]);
  problem.SetParameterLowerBound(&q.C_S, 0, 1e-300);
  problem.SetParameterLowerBound(&q.C_P, 0, 1e-300);
  problem.SetParameterLowerBound(&q.lambda, 0, 0.1);
  problem.SetParameterUpperBound(&q.lambda, 0, 20.0);
  if (o.fixed_lambda) problem.SetParameterBlockConstant(&q.lambda);
  ceres::Solver::Summary summary;
  ceres::Solve(detail::solver_options(), &problem, &summary);
  s.converged = summary.IsSolutionUsable();
  if (with_errors) {
    s.hat = detail::hat_diagonal(problem);
    s.errors = detail::standard_errors(problem, blocks_of(q));
    for (double* b : blocks_of(q)) s.at_bound.push_back(!problem.IsParameterBlockConstant(b) && detail::at_bound(problem, b));
  }
  return s;
}

// The residuals of point i, whitened with W.
std::array<double, 2> residuals(const Data& D, const Params& q, std::size_t i, const detail::Mat3& W) {
  const int m = D.group[i];
  std::array<double, 2> r{0, 0};
  residual_of(D, i, W)(&q.phi_L[m], &q.B_S[m], &q.C_S, &q.B_P[m], &q.C_P, &q.lambda, r.data());
  return r;
}

// Residual bootstrap around the fitted model: point i gets the model plus the raw
// normalised (S, P) residual pair of a point drawn with replacement.
std::vector<std::vector<double>> residual_bootstrap(const Data& D, const Params& best, const LiquidCollapseOptions& o) {
  const std::size_t n = D.pts.size();
  std::vector<std::array<double, 2>> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = residuals(D, best, i, detail::identity3());
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::vector<double>> reps;
  for (int b = 0; b < o.bootstrap; ++b) {
    Data R = D;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = pick(rng);
      detail::resample_stresses(R.pts[i], e[i].data(), e[j].data());
    }
    Solved s = solve(R, best, o, false);
    if (!s.converged) continue;
    std::vector<double> v;
    for (double* x : blocks_of(s.q)) v.push_back(*x);
    reps.push_back(v);
  }
  return reps;
}

FitQuality chi2_of(const Data& D, const Params& q, int free_params) {
  FitQuality f;
  for (std::size_t i = 0; i < D.pts.size(); ++i) {
    const auto r = residuals(D, q, i, D.W);
    f.chi2 += r[0] * r[0] + r[1] * r[1];
  }
  f.ndf = 2 * int(D.pts.size()) - free_params;
  return f;
}

}  // namespace

namespace {
// Local exponent d ln S / d ln rate at point i of a curve (sorted by rate): least squares over
// i and its neighbours, with the error from the S errors. Empty for a single point.
std::optional<std::pair<double, double>> local_exponent(const FlowCurve& c, std::size_t i) {
  const std::size_t lo = i > 0 ? i - 1 : 0, hi = std::min(i + 1, c.points.size() - 1);
  if (hi == lo) return std::nullopt;
  double mx = 0, n = 0;
  for (std::size_t k = lo; k <= hi; ++k) {
    if (!(c.points[k].S.value > 0) || !(c.points[k].rate > 0)) return std::nullopt;
    mx += std::log(c.points[k].rate), n += 1;
  }
  mx /= n;
  double sxx = 0, sxy = 0, var = 0;
  for (std::size_t k = lo; k <= hi; ++k) {
    const double dx = std::log(c.points[k].rate) - mx, e = c.points[k].S.error / c.points[k].S.value;
    sxx += dx * dx, sxy += dx * std::log(c.points[k].S.value), var += dx * dx * e * e;
  }
  if (!(sxx > 0)) return std::nullopt;
  return std::make_pair(sxy / sxx, std::sqrt(var) / sxx);
}
}  // namespace

LiquidSelection select_liquid_points(const std::vector<FlowCurve>& curves, const BagnoldSelectionOptions& o) {
  LiquidSelection out;
  const bool override_rate = std::isfinite(o.max_rate);
  for (const auto& c : curves) {
    if (c.branch == Branch::solid) continue;
    const bool jammed = c.branch == Branch::liquid ? jammed_at_lowest_rate(c, o.s_threshold) : jammed_state(c, o.s_threshold).jammed;
    if (c.branch == Branch::steady && c.points.size() < 2) continue;  // a one-rate plain run: see the solid selection
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const auto& p = c.points[i];
      auto exclude = [&](const std::string& why) { out.excluded.push_back({c.mu, c.phi, p.rate, c.branch, why}); };
      if (jammed) {
        exclude("the curve is jammed at its smallest rate (a yield stress, not Bagnold flow)");
        continue;
      }
      if (override_rate) {
        if (p.rate <= o.max_rate) out.points.push_back({c.mu, c.phi, p.rate, p.S, p.P});
        else exclude(fmt::format("rate above --liquid-max-rate {:g}", o.max_rate));
        continue;
      }
      const auto s = local_exponent(c, i);
      if (!s) {
        exclude("one rate only: the rate^2 law cannot be checked (give two or more rates, or --liquid-max-rate)");
        continue;
      }
      if (std::abs(s->first - 2.0) <= o.tolerance + 2.0 * s->second) out.points.push_back({c.mu, c.phi, p.rate, p.S, p.P});
      else
        exclude(fmt::format("local d ln S / d ln rate = {:.3g} +- {:.2g}, not 2 within {:g} + 2 errors: outside the Bagnold regime",
                            s->first, s->second, o.tolerance));
    }
  }
  return out;
}

std::vector<LiquidPoint> liquid_points(const std::vector<FlowCurve>& curves, double s_threshold, double max_rate) {
  return select_liquid_points(curves, {s_threshold, 0.1, max_rate}).points;
}

LiquidCollapseFit fit_liquid_collapse(std::vector<LiquidPoint> points, const LiquidCollapseOptions& o) {
  LiquidCollapseFit fit;
  std::erase_if(points, [&](const LiquidPoint& p) {
    return !(p.S.value > 0 && p.P.value > 0 && p.S.error > 0 && p.P.error > 0 && p.rate > 0 && p.rate <= o.max_rate);
  });
  std::map<double, std::vector<LiquidPoint>> byMu;
  for (const auto& p : points) byMu[p.mu].push_back(p);
  Data D;
  for (auto& [mu, list] : byMu) {
    int phis = 0;
    std::vector<double> seen;
    for (const auto& p : list)
      if (std::find(seen.begin(), seen.end(), p.phi) == seen.end()) seen.push_back(p.phi), ++phis;
    if (int(list.size()) < o.min_points_per_mu || phis < 2) {
      const std::string why = fmt::format(
          "{} flowing liquid-branch point(s) at {} area fraction(s) at mu = {:g}; the collapse needs at least {} points at 2 or more phi",
          list.size(), phis, mu, o.min_points_per_mu);
      for (const char* q : {"phi_L", "B"}) fit.not_fitted.push_back({q, mu, why});
      continue;
    }
    D.mus.push_back(mu);
    double mx = -1e300;
    for (const auto& p : list) {
      D.pts.push_back(p);
      D.group.push_back(int(D.mus.size()) - 1);
      mx = std::max(mx, p.phi);
    }
    D.max_phi.push_back(mx);
  }
  if (D.mus.empty()) {
    fit.failure = fmt::format("no mu has enough flowing liquid-branch points ({} point(s) in all)", points.size());
    fit.not_fitted.push_back({"lambda", std::nullopt, *fit.failure});
    return fit;
  }
  const std::size_t M = D.mus.size();
  if (M == 1) {
    fit.not_fitted.push_back({"B", D.mus[0], "only one mu: B(mu) is relative to the smallest mu, so it is 1 by definition"});
    fit.not_fitted.push_back({"liquid_collapse_quality", std::nullopt, "only one mu: there are no curves to collapse"});
  }
  Solved best = solve(D, initial(D, o), o, true);
  if (!best.converged) {
    fit.failure = "the liquid-branch fit did not converge";
    return fit;
  }
  {  // S and P of one window are correlated: estimate it from the residuals, refit whitened.
    std::vector<std::array<double, 3>> e;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      const auto r = residuals(D, best.q, i, detail::identity3());
      e.push_back({r[0], r[1], 0.0});
    }
    D.R = detail::residual_correlation(e, std::vector<int>(e.size(), 2));
    D.scale = detail::residual_scale(e, std::vector<int>(e.size(), 2), best.hat);
    D.W = detail::whitening(detail::scaled(D.R, D.scale), 2);
    best = solve(D, best.q, o, true);
    if (!best.converged) {
      fit.failure = "the liquid-branch fit did not converge";
      return fit;
    }
  }
  if (!best.errors) {
    fit.failure = "the liquid-branch covariance is rank deficient: the data do not determine every parameter";
    return fit;
  }
  std::vector<std::vector<double>> reps;
  if (o.bootstrap > 1) reps = residual_bootstrap(D, best.q, o);
  Params& q = best.q;
  auto blocks = blocks_of(q);
  auto est = [&](std::size_t k) {
    Estimate e{*blocks[k], (*best.errors)[k]};
    e.at_bound = best.at_bound[k];
    std::vector<double> col;
    for (const auto& r : reps) col.push_back(r[k]);
    e.bootstrap_error = detail::spread(col);
    return e;
  };
  int free_params = 2;
  for (std::size_t m = 0; m < M; ++m) {
    LiquidPerMu pm;
    pm.mu = D.mus[m];
    pm.points = int(std::count(D.group.begin(), D.group.end(), int(m)));
    pm.phi_L = est(m);
    ++free_params;
    if (m > 0) {
      pm.B_S = est(M + m), pm.B_P = est(2 * M + m);
      free_params += 2;
    }
    fit.per_mu.push_back(pm);
  }
  fit.C_S = est(3 * M), fit.C_P = est(3 * M + 1), fit.lambda = est(3 * M + 2);
  if (o.fixed_lambda) fit.lambda = Estimate::held(*o.fixed_lambda);
  else ++free_params;
  fit.quality = chi2_of(D, q, free_params);
  fit.residual_correlation = D.R[1];
  {  // reduced chi^2 > 1: covariance errors scaled by sqrt(chi^2 / ndf) (docs/MODEL.md 6)
    std::vector<Estimate*> all = {&fit.C_S, &fit.C_P, &fit.lambda};
    for (auto& pm : fit.per_mu) {
      all.push_back(&pm.phi_L);
      if (pm.B_S) all.push_back(&*pm.B_S);
      if (pm.B_P) all.push_back(&*pm.B_P);
    }
    detail::scale_errors(fit.quality, all);
  }
  {  // chi^2 with the attached errors, as read from the files
    double c = 0;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      const auto r = residuals(D, q, i, detail::identity3());
      c += r[0] * r[0] + r[1] * r[1];
    }
    fit.quality.chi2 = c;
    fit.quality.residual_scale = D.scale;
  }
  for (std::size_t m = 0; m < M; ++m) detail::mark_edge(fit.per_mu[m].phi_L, D.max_phi[m]);
  fit.points = D.pts;
  if (M > 1) {
    std::vector<CollapsePoint> cs, cp;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      const auto& p = D.pts[i];
      const int m = D.group[i];
      const double x = q.phi_L[m] - p.phi, r2 = p.rate * p.rate;
      cs.push_back({x, p.S.value / (q.B_S[m] * r2), p.S.error / (q.B_S[m] * r2), m});
      cp.push_back({x, p.P.value / (q.B_P[m] * r2), p.P.error / (q.B_P[m] * r2), m});
    }
    fit.collapse_S = houdayer_hartmann(cs);
    fit.collapse_P = houdayer_hartmann(cp);
  }
  return fit;
}

}  // namespace granular::analysis
