#include "analysis/solid_collapse.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numeric>
#include <random>

#include "analysis/fit_support.hpp"

namespace granular::analysis {
namespace {

using ceres::AutoDiffCostFunction;

// One point's normalised residuals e = ((ln S - model) / s_S, (ln P - model) / s_P, (Z - model) / s_Z):
//   ln S = ln A(mu) + ln c_S + beta ln x,   ln P = ln c_P + beta ln x,   Z = Z_c(mu) + d x^zeta,
// x = phi - phi_S(mu) (S / A = Pi_S(x) = c_S x^beta). The residuals are r = W e, W the
// whitening of the correlation of S, P, Z of one window (estimated from a first fit's residuals).
struct SolidPointModel {
  double phi, ln_S, s_S, ln_P, s_P, Z, s_Z;
  detail::Mat3 W;
  template <typename T>
  bool residuals(const T* phi_S, const T* A, const T* c_S, const T* beta, const T* c_P, const T* Z_c, const T* d,
                 const T* zeta, int k, T* r) const {
    const T x = T(phi) - phi_S[0];
    if (!(x > T(0))) return false;
    T e[3];
    e[0] = (T(ln_S) - (log(A[0]) + log(c_S[0]) + beta[0] * log(x))) / T(s_S);
    e[1] = (T(ln_P) - (log(c_P[0]) + beta[0] * log(x))) / T(s_P);
    if (k == 3) e[2] = (T(Z) - (Z_c[0] + d[0] * pow(x, zeta[0]))) / T(s_Z);
    for (int i = 0; i < k; ++i) {
      r[i] = T(0);
      for (int j = 0; j <= i; ++j) r[i] += T(W[3 * i + j]) * e[j];
    }
    return true;
  }
};

struct SolidResidualSPZ : SolidPointModel {
  template <typename T>
  bool operator()(const T* phi_S, const T* A, const T* c_S, const T* beta, const T* c_P, const T* Z_c, const T* d,
                  const T* zeta, T* r) const {
    return residuals(phi_S, A, c_S, beta, c_P, Z_c, d, zeta, 3, r);
  }
};

struct SolidResidualSP : SolidPointModel {
  template <typename T>
  bool operator()(const T* phi_S, const T* A, const T* c_S, const T* beta, const T* c_P, T* r) const {
    return residuals(phi_S, A, c_S, beta, c_P, (const T*)nullptr, (const T*)nullptr, (const T*)nullptr, 2, r);
  }
};

struct Params {
  std::vector<double> phi_S, A, Z_c;
  double c_S = 1, c_P = 1, beta = 1, d = 1, zeta = 0.5;
};

struct Data {
  std::vector<double> mus;
  std::vector<SolidPoint> pts;
  std::vector<int> group;       // index into mus for every point
  std::vector<double> min_phi;  // per mu
  std::vector<bool> has_Z;      // per mu: at least two Z values
  bool any_Z = false;
  bool tied = false;            // phi_S of group 0 held at options.phi_S0
  detail::Mat3 R = detail::identity3();  // correlation of a point's (S, P, Z) residuals
  detail::Mat3 W3 = detail::identity3(), W2 = detail::identity3();  // its whitening, with / without Z
  std::array<double, 3> scale{1, 1, 1};  // the first pass's residual scatter of S, P, Z where > 1
};

bool z_used(const Data& D, std::size_t i);
SolidPointModel model_of(const Data& D, std::size_t i) {
  const auto& p = D.pts[i];
  const bool z = z_used(D, i);
  return {p.phi, std::log(p.S.value), p.S.error / p.S.value, std::log(p.P.value), p.P.error / p.P.value,
          z ? p.Z.value : 0.0, z ? p.Z.error : 1.0, z ? D.W3 : D.W2};
}

bool z_usable(const SolidPoint& p) { return p.Z.error > 0; }
bool z_used(const Data& D, std::size_t i) { return D.has_Z[D.group[i]] && z_usable(D.pts[i]); }

// Starting values from per-mu straight lines (beta = 1, zeta = 1/2).
Params initial(const Data& D, const SolidCollapseOptions& o) {
  const std::size_t M = D.mus.size();
  Params q;
  q.phi_S.assign(M, 0), q.A.assign(M, 1), q.Z_c.assign(M, 0);
  std::vector<double> slope_P(M), ratio(M);
  for (std::size_t m = 0; m < M; ++m) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, sr = 0;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      if (D.group[i] != int(m)) continue;
      const auto& p = D.pts[i];
      n += 1, sx += p.phi, sy += p.P.value, sxx += p.phi * p.phi, sxy += p.phi * p.P.value;
      sr += std::log(p.S.value / p.P.value);
    }
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double a = (sy - b * sx) / n;
    double phi_S = b > 0 ? -a / b : D.min_phi[m] - 0.01;
    const double gap = 1e-3;
    phi_S = std::clamp(phi_S, D.min_phi[m] - 0.2, D.min_phi[m] - gap);
    q.phi_S[m] = phi_S;
    slope_P[m] = std::max(b, 1e-6);
    ratio[m] = std::exp(sr / n);
  }
  if (D.tied) q.phi_S[0] = o.phi_S0->value;
  q.c_P = 0;
  for (double s : slope_P) q.c_P += s / double(M);
  for (std::size_t m = 0; m < M; ++m) q.A[m] = ratio[m] / ratio[0];
  q.c_S = ratio[0] * q.c_P;
  q.beta = o.fixed_beta.value_or(1.0);
  q.zeta = o.fixed_zeta.value_or(0.5);
  // Z_c and d from Z against sqrt(x), per mu, with the starting phi_S.
  double dsum = 0;
  int dn = 0;
  for (std::size_t m = 0; m < M; ++m) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, zmin = 1e300;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      if (D.group[i] != int(m) || !z_usable(D.pts[i])) continue;
      const double x = std::pow(D.pts[i].phi - q.phi_S[m], q.zeta), y = D.pts[i].Z.value;
      n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y, zmin = std::min(zmin, y);
    }
    if (n < 2) continue;
    double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    if (!(b > 0)) b = 1.0;
    q.Z_c[m] = std::min((sy - b * sx) / n, zmin - 1e-3);
    dsum += b, ++dn;
  }
  if (dn > 0) q.d = dsum / dn;
  return q;
}

struct Solved {
  Params q;
  std::optional<std::vector<double>> errors;  // in the order of `blocks`
  std::vector<bool> at_bound;
  std::vector<double> hat;  // leverage of each residual row (with_errors only)
  bool converged = false;
};

// All parameter blocks, in a fixed order: phi_S[m], A[m], Z_c[m] (m = 0..M-1), c_S, c_P, beta, d, zeta.
std::vector<double*> blocks_of(Params& q) {
  std::vector<double*> b;
  for (auto& v : q.phi_S) b.push_back(&v);
  for (auto& v : q.A) b.push_back(&v);
  for (auto& v : q.Z_c) b.push_back(&v);
  for (double* v : {&q.c_S, &q.c_P, &q.beta, &q.d, &q.zeta}) b.push_back(v);
  return b;
}

Solved solve(const Data& D, Params start, const SolidCollapseOptions& o, bool with_errors) {
  Solved s;
  s.q = std::move(start);
  Params& q = s.q;
  const std::size_t M = D.mus.size();
  ceres::Problem problem;
  for (std::size_t i = 0; i < D.pts.size(); ++i) {
    const int m = D.group[i];
    const SolidPointModel pm = model_of(D, i);
    if (z_used(D, i))
      problem.AddResidualBlock(new AutoDiffCostFunction<SolidResidualSPZ, 3, 1, 1, 1, 1, 1, 1, 1, 1>(new SolidResidualSPZ{pm}),
                               detail::make_loss(o, 3), &q.phi_S[m], &q.A[m], &q.c_S, &q.beta, &q.c_P, &q.Z_c[m], &q.d, &q.zeta);
    else
      problem.AddResidualBlock(new AutoDiffCostFunction<SolidResidualSP, 2, 1, 1, 1, 1, 1>(new SolidResidualSP{pm}),
                               detail::make_loss(o, 2), &q.phi_S[m], &q.A[m], &q.c_S, &q.beta, &q.c_P);
  }
  for (std::size_t m = 0; m < M; ++m) {
    problem.SetParameterUpperBound(&q.phi_S[m], 0, D.min_phi[m] - 1e-9);
    problem.SetParameterLowerBound(&q.phi_S[m], 0, D.min_phi[m] - 0.5);
    problem.SetParameterLowerBound(&q.A[m], 0, 1e-9);
  }
  if (D.tied) problem.SetParameterBlockConstant(&q.phi_S[0]);
  problem.SetParameterBlockConstant(&q.A[0]);  // A(smallest mu) = 1 fixes the scale of c_S
  for (double* v : {&q.c_S, &q.c_P}) problem.SetParameterLowerBound(v, 0, 1e-12);
  problem.SetParameterLowerBound(&q.beta, 0, 0.05);
  problem.SetParameterUpperBound(&q.beta, 0, 5.0);
  if (o.fixed_beta) problem.SetParameterBlockConstant(&q.beta);
  for (std::size_t m = 0; m < M; ++m) {
    if (!D.has_Z[m]) continue;
    double zmin = 1e300;
    for (std::size_t i = 0; i < D.pts.size(); ++i)
      if (D.group[i] == int(m) && z_usable(D.pts[i])) zmin = std::min(zmin, D.pts[i].Z.value);
    problem.SetParameterUpperBound(&q.Z_c[m], 0, zmin);
  }
  if (D.any_Z) {
    problem.SetParameterLowerBound(&q.d, 0, 1e-9);
    problem.SetParameterLowerBound(&q.zeta, 0, 0.05);
    problem.SetParameterUpperBound(&q.zeta, 0, 3.0);
    if (o.fixed_zeta) problem.SetParameterBlockConstant(&q.zeta);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(detail::solver_options(), &problem, &summary);
  s.converged = summary.IsSolutionUsable();
  if (with_errors) {
    s.hat = detail::hat_diagonal(problem);
    std::vector<double*> used;
    for (double* b : blocks_of(q))
      if (problem.HasParameterBlock(b)) used.push_back(b);
    auto e = detail::standard_errors(problem, used);
    if (e) {
      std::map<double*, double> err;
      for (std::size_t k = 0; k < used.size(); ++k) err[used[k]] = (*e)[k];
      std::vector<double> all;
      for (double* b : blocks_of(q)) all.push_back(err.count(b) ? err[b] : 0.0);
      s.errors = all;
    }
    for (double* b : blocks_of(q)) s.at_bound.push_back(problem.HasParameterBlock(b) && !problem.IsParameterBlockConstant(b) && detail::at_bound(problem, b));
  }
  return s;
}

// Raw (not whitened) normalised residuals of point i, and how many are valid (2 or 3).
std::array<double, 3> raw_residuals(const Data& D, const Params& q, std::size_t i, int& k) {
  SolidPointModel pm = model_of(D, i);
  pm.W = detail::identity3();
  k = z_used(D, i) ? 3 : 2;
  const int m = D.group[i];
  std::array<double, 3> e{0, 0, 0};
  pm.residuals(&q.phi_S[m], &q.A[m], &q.c_S, &q.beta, &q.c_P, &q.Z_c[m], &q.d, &q.zeta, k, e.data());
  return e;
}

// chi^2 with the attached errors, as read from the files (no whitening, no loss).
double raw_chi2(const Data& D, const Params& q) {
  double c = 0;
  for (std::size_t i = 0; i < D.pts.size(); ++i) {
    int k = 2;
    const auto e = raw_residuals(D, q, i, k);
    for (int j = 0; j < k; ++j) c += e[j] * e[j];
  }
  return c;
}

// chi^2 of the whitened residuals (without the robust loss).
FitQuality chi2_of(const Data& D, const Params& q, int free_params) {
  FitQuality f;
  int n = 0;
  for (std::size_t i = 0; i < D.pts.size(); ++i) {
    const int m = D.group[i];
    const SolidPointModel pm = model_of(D, i);
    const int k = z_used(D, i) ? 3 : 2;
    double r[3] = {0, 0, 0};
    pm.residuals(&q.phi_S[m], &q.A[m], &q.c_S, &q.beta, &q.c_P, &q.Z_c[m], &q.d, &q.zeta, k, r);
    for (int j = 0; j < k; ++j) f.chi2 += r[j] * r[j];
    n += k;
  }
  f.ndf = n - free_params;
  return f;
}

// Residual bootstrap around the fitted model, whole points: point i gets the model plus the
// raw normalised residuals (S, P and Z together) of a point j drawn with replacement.
std::vector<std::vector<double>> residual_bootstrap(const Data& D, const Params& best, const SolidCollapseOptions& o) {
  const std::size_t n = D.pts.size();
  std::vector<std::array<double, 3>> e(n);
  std::vector<int> dims(n);
  std::vector<std::size_t> with_Z;
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = raw_residuals(D, best, i, dims[i]);
    if (dims[i] == 3) with_Z.push_back(i);
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::uniform_int_distribution<std::size_t> pickZ(0, with_Z.empty() ? 0 : with_Z.size() - 1);
  std::vector<std::vector<double>> reps;
  for (int b = 0; b < o.bootstrap; ++b) {
    Data R = D;
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = R.pts[i];
      const std::size_t j = pick(rng);
      detail::resample_stresses(p, e[i].data(), e[j].data());
      if (dims[i] == 3) p.Z.value += ((dims[j] == 3 ? e[j][2] : e[with_Z[pickZ(rng)]][2]) - e[i][2]) * p.Z.error;
    }
    Solved r = solve(R, best, o, false);
    if (!r.converged) continue;
    std::vector<double> v;
    for (double* x : blocks_of(r.q)) v.push_back(*x);
    reps.push_back(v);
  }
  return reps;
}

}  // namespace

SolidSelection select_solid_points(const std::vector<FlowCurve>& curves, double s_threshold) {
  SolidSelection out;
  for (const auto& c : curves) {
    if (c.branch == Branch::liquid || c.points.empty()) continue;
    const auto& p = c.points.front();
    JammedTest t;
    if (c.branch == Branch::solid) t = {jammed_at_lowest_rate(c, s_threshold), "solid branch not jammed at its smallest rate"};
    else t = jammed_state(c, s_threshold);
    if (t.jammed) out.points.push_back({c.mu, c.phi, p.S, p.P, p.Z});
    else out.excluded.push_back({c.mu, c.phi, p.rate, c.branch, "not jammed: " + t.why});
  }
  return out;
}

std::vector<SolidPoint> solid_points(const std::vector<FlowCurve>& curves, double s_threshold) {
  return select_solid_points(curves, s_threshold).points;
}

SolidCollapseFit fit_solid_collapse(std::vector<SolidPoint> points, const SolidCollapseOptions& o) {
  SolidCollapseFit fit;
  // Usable points: positive S and P with positive errors.
  std::erase_if(points, [](const SolidPoint& p) {
    return !(p.S.value > 0 && p.P.value > 0 && p.S.error > 0 && p.P.error > 0);
  });
  std::map<double, std::vector<SolidPoint>> byMu;
  for (const auto& p : points) byMu[p.mu].push_back(p);
  Data D;
  for (auto& [mu, list] : byMu) {
    std::vector<double> phis;
    for (const auto& p : list)
      if (std::find(phis.begin(), phis.end(), p.phi) == phis.end()) phis.push_back(p.phi);
    if (int(list.size()) < o.min_points_per_mu || phis.size() < 2) {
      const std::string why = fmt::format(
          "{} jammed solid-branch point(s) at {} area fraction(s) at mu = {:g}; the collapse needs at least {} at 2 or more phi",
          list.size(), phis.size(), mu, o.min_points_per_mu);
      for (const char* q : {"phi_S", "A", "Z_c"}) fit.not_fitted.push_back({q, mu, why});
      continue;
    }
    D.mus.push_back(mu);
    double mn = 1e300;
    int nz = 0;
    for (const auto& p : list) {
      D.pts.push_back(p);
      D.group.push_back(int(D.mus.size()) - 1);
      mn = std::min(mn, p.phi);
      nz += z_usable(p) ? 1 : 0;
    }
    D.min_phi.push_back(mn);
    D.has_Z.push_back(nz >= 2);
    if (nz < 2) fit.not_fitted.push_back({"Z_c", mu, fmt::format("{} coordination number(s) at mu = {:g}; Z_c needs at least 2", nz, mu)});
  }
  if (D.mus.empty()) {
    fit.failure = fmt::format("no mu has at least {} jammed solid-branch points ({} point(s) in all)",
                              o.min_points_per_mu, points.size());
    for (const char* q : {"beta", "zeta"}) fit.not_fitted.push_back({q, std::nullopt, *fit.failure});
    return fit;
  }
  D.any_Z = std::any_of(D.has_Z.begin(), D.has_Z.end(), [](bool b) { return b; });
  if (!D.any_Z) fit.not_fitted.push_back({"zeta", std::nullopt, "no mu has at least 2 coordination numbers"});
  if (o.phi_S0 && std::abs(D.mus[0]) < 1e-12) {
    if (o.phi_S0->value < D.min_phi[0]) D.tied = true;
    else fit.not_fitted.push_back({"phi_S(0) = phi_C(0)", 0.0, fmt::format("phi_C(0) = {:g} is not below the smallest jammed phi {:g}: phi_S(0) fitted instead", o.phi_S0->value, D.min_phi[0])});
  }
  const std::size_t M = D.mus.size();
  if (M == 1) {
    fit.not_fitted.push_back({"A", D.mus[0], "only one mu: A(mu) is relative to the smallest mu, so it is 1 by definition"});
    fit.not_fitted.push_back({"collapse_quality", std::nullopt, "only one mu: there are no curves to collapse"});
  }

  Solved best = solve(D, initial(D, o), o, true);
  if (!best.converged) {
    fit.failure = "the solid-branch fit did not converge";
    return fit;
  }
  {  // S, P, Z of one window are correlated: estimate it from the residuals, refit whitened.
    std::vector<std::array<double, 3>> e;
    std::vector<int> dims;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      int k = 2;
      e.push_back(raw_residuals(D, best.q, i, k));
      dims.push_back(k);
    }
    D.R = detail::residual_correlation(e, dims);
    D.scale = detail::residual_scale(e, dims, best.hat);
    const detail::Mat3 C = detail::scaled(D.R, D.scale);
    D.W3 = detail::whitening(C, 3), D.W2 = detail::whitening(C, 2);
    best = solve(D, best.q, o, true);
    if (!best.converged) {
      fit.failure = "the solid-branch fit did not converge";
      return fit;
    }
  }
  if (!best.errors) {
    fit.failure = "the solid-branch covariance is rank deficient: the data do not determine every parameter";
    return fit;
  }
  // Residual bootstrap around the fitted model, whole points at a time.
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
  int free_params = 0;
  for (std::size_t m = 0; m < M; ++m) {
    SolidPerMu pm;
    pm.mu = D.mus[m];
    pm.points = int(std::count(D.group.begin(), D.group.end(), int(m)));
    pm.phi_S = est(m);
    if (m == 0 && D.tied) {
      pm.phi_S = *o.phi_S0;
      pm.phi_S.fixed = true;
    } else {
      ++free_params;
    }
    if (m > 0) {
      pm.A = est(M + m);
      ++free_params;
    }
    if (D.has_Z[m]) {
      pm.Z_c = est(2 * M + m);
      ++free_params;
    }
    fit.per_mu.push_back(pm);
  }
  fit.c_S = est(3 * M), fit.c_P = est(3 * M + 1), fit.beta = est(3 * M + 2);
  free_params += 2;
  if (o.fixed_beta) fit.beta = Estimate::held(*o.fixed_beta);
  else ++free_params;
  if (D.any_Z) {
    fit.d = est(3 * M + 3);
    fit.zeta = est(3 * M + 4);
    ++free_params;
    if (o.fixed_zeta) fit.zeta = Estimate::held(*o.fixed_zeta);
    else ++free_params;
  }
  fit.quality = chi2_of(D, q, free_params);
  fit.residual_correlation = {D.R[1], D.R[2], D.R[5]};
  {  // reduced chi^2 > 1: every covariance error scaled by sqrt(chi^2 / ndf) (docs/MODEL.md 6)
    std::vector<Estimate*> all = {&fit.c_S, &fit.c_P, &fit.beta};
    if (fit.d) all.push_back(&*fit.d);
    if (fit.zeta) all.push_back(&*fit.zeta);
    for (auto& pm : fit.per_mu) {
      all.push_back(&pm.phi_S);
      if (pm.A) all.push_back(&*pm.A);
      if (pm.Z_c) all.push_back(&*pm.Z_c);
    }
    detail::scale_errors(fit.quality, all);
  }
  fit.quality.chi2 = raw_chi2(D, q);
  fit.quality.residual_scale = D.scale;
  for (std::size_t m = 0; m < M; ++m)
    if (!fit.per_mu[m].phi_S.fixed) detail::mark_edge(fit.per_mu[m].phi_S, D.min_phi[m]);
  fit.points = D.pts;

  if (M > 1) {  // collapse quality of each scaling form, one curve per mu
    std::vector<CollapsePoint> cs, cp, cz;
    for (std::size_t i = 0; i < D.pts.size(); ++i) {
      const auto& p = D.pts[i];
      const int m = D.group[i];
      const double x = p.phi - q.phi_S[m];
      cs.push_back({x, p.S.value / q.A[m], p.S.error / q.A[m], m});
      cp.push_back({x, p.P.value, p.P.error, m});
      if (D.has_Z[m] && z_usable(p)) cz.push_back({x, p.Z.value - q.Z_c[m], p.Z.error, m});
    }
    fit.collapse_S = houdayer_hartmann(cs);
    fit.collapse_P = houdayer_hartmann(cp);
    fit.collapse_Z = houdayer_hartmann(cz);
    if (!fit.collapse_S) fit.not_fitted.push_back({"collapse_quality", std::nullopt, "the mu curves do not overlap in phi - phi_S"});
  }
  return fit;
}

}  // namespace granular::analysis
