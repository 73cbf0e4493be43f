#include "analysis/fit_support.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace granular::analysis::detail {

ceres::LossFunction* make_loss(const FitOptions& o) {
  switch (o.loss) {
    case Loss::none: return nullptr;
    case Loss::huber: return new ceres::HuberLoss(o.loss_scale);
    case Loss::cauchy: return new ceres::CauchyLoss(o.loss_scale);
  }
  return nullptr;
}

ceres::Solver::Options solver_options() {
  ceres::Solver::Options s;
  s.linear_solver_type = ceres::DENSE_QR;
  s.max_num_iterations = 500;
  s.function_tolerance = 1e-14;
  s.gradient_tolerance = 1e-14;
  s.parameter_tolerance = 1e-12;
  s.logging_type = ceres::SILENT;
  s.minimizer_progress_to_stdout = false;
  s.num_threads = 1;
  return s;
}

std::optional<std::vector<double>> standard_errors(ceres::Problem& problem, const std::vector<double*>& params) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;  // small problems; reports rank deficiency cleanly
  co.null_space_rank = 0;
  co.min_reciprocal_condition_number = 1e-14;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (double* p : params)
    if (!problem.IsParameterBlockConstant(p)) blocks.emplace_back(p, p);
  if (!blocks.empty() && !cov.Compute(blocks, &problem)) return std::nullopt;
  std::vector<double> err;
  for (double* p : params) {
    if (problem.IsParameterBlockConstant(p)) {
      err.push_back(0.0);
      continue;
    }
    double var = 0;
    if (!cov.GetCovarianceBlock(p, p, &var) || !(var >= 0)) return std::nullopt;
    err.push_back(std::sqrt(var));
  }
  return err;
}

bool at_bound(const ceres::Problem& problem, double* p) {
  const double lo = problem.GetParameterLowerBound(p, 0);
  const double hi = problem.GetParameterUpperBound(p, 0);
  auto near = [&](double b) {
    return std::isfinite(b) && std::abs(*p - b) <= 1e-7 * std::max(1.0, std::abs(b));
  };
  return near(lo) || near(hi);
}

void mark_edge(Estimate& e, double edge) {
  if (std::abs(e.value - edge) < std::max(3.0 * e.error, 5e-4)) e.at_edge = true;
}

void scale_errors(FitQuality& q, const std::vector<Estimate*>& es, double prior) {
  const double k = q.scale_needed();
  for (Estimate* e : es)
    if (!e->fixed) e->error *= k;
  q.chi2 *= prior * prior;
  q.error_scale = prior * k;
}

ceres::LossFunction* make_loss(const FitOptions& o, int k) {
  FitOptions v = o;
  v.loss_scale *= std::sqrt(double(k));
  return make_loss(v);
}

Mat3 identity3() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

Mat3 whitening(const Mat3& R, int k) {
  double L[3][3] = {};
  for (int i = 0; i < k; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = R[3 * i + j];
      for (int m = 0; m < j; ++m) s -= L[i][m] * L[j][m];
      if (i == j) {
        if (!(s > 1e-6)) return identity3();
        L[i][i] = std::sqrt(s);
      } else {
        L[i][j] = s / L[j][j];
      }
    }
  Mat3 W = identity3();  // forward substitution: W = L^-1 (lower triangular)
  for (int i = 0; i < k; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = i == j ? 1.0 : 0.0;
      for (int m = j; m < i; ++m) s -= L[i][m] * W[3 * m + j];
      W[3 * i + j] = s / L[i][i];
    }
  return W;
}

Mat3 residual_correlation(const std::vector<std::array<double, 3>>& e, const std::vector<int>& dims, int min_pairs) {
  Mat3 R = identity3();
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      double sab = 0, saa = 0, sbb = 0;
      int n = 0;
      for (std::size_t i = 0; i < e.size(); ++i) {
        if (dims[i] <= b) continue;
        sab += e[i][a] * e[i][b], saa += e[i][a] * e[i][a], sbb += e[i][b] * e[i][b], ++n;
      }
      const double rho = n >= min_pairs && saa > 0 && sbb > 0 ? std::clamp(sab / std::sqrt(saa * sbb), -0.95, 0.95) : 0.0;
      R[3 * a + b] = R[3 * b + a] = rho;
    }
  return R;
}

std::vector<double> hat_diagonal(ceres::Problem& problem) {
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  std::vector<double*> blocks;
  problem.GetParameterBlocks(&blocks);
  std::erase_if(blocks, [&](double* b) { return problem.IsParameterBlockConstant(b); });
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix J;
  double cost = 0;
  if (!problem.Evaluate(eo, &cost, nullptr, nullptr, &J)) return {};
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) A(r, J.cols[k]) = J.values[k];
  const Eigen::MatrixXd P = (A.transpose() * A).completeOrthogonalDecomposition().pseudoInverse();
  std::vector<double> h(std::size_t(J.num_rows));
  for (int r = 0; r < J.num_rows; ++r) h[std::size_t(r)] = A.row(r) * P * A.row(r).transpose();
  return h;
}

std::array<double, 3> residual_scale(const std::vector<std::array<double, 3>>& e, const std::vector<int>& dims,
                                     const std::vector<double>& hat) {
  std::array<double, 3> ss{0, 0, 0}, n{0, 0, 0};
  std::size_t row = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    for (int a = 0; a < dims[i]; ++a, ++row) ss[a] += e[i][a] * e[i][a], n[a] += 1 - (row < hat.size() ? hat[row] : 0.0);
  std::array<double, 3> s{1, 1, 1};
  for (int a = 0; a < 3; ++a)  // estimated scatter: widened to a Student-t interval (estimate.hpp)
    if (n[a] > 0.5 && ss[a] > n[a]) s[a] = std::sqrt(ss[a] / n[a]) * (1 + 1 / (2 * n[a]) + 1 / (4 * n[a] * n[a]));
  return s;
}

Mat3 scaled(const Mat3& R, const std::array<double, 3>& s) {
  Mat3 C = R;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) C[3 * a + b] *= s[a] * s[b];
  return C;
}

std::optional<double> spread(const std::vector<double>& r) {
  if (r.size() < 2) return std::nullopt;
  const double mean = std::accumulate(r.begin(), r.end(), 0.0) / double(r.size());
  double ss = 0;
  for (double x : r) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / double(r.size() - 1));
}

}  // namespace granular::analysis::detail
