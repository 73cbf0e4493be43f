#include "analysis/fit_support.hpp"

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

std::optional<double> spread(const std::vector<double>& r) {
  if (r.size() < 2) return std::nullopt;
  const double mean = std::accumulate(r.begin(), r.end(), 0.0) / double(r.size());
  double ss = 0;
  for (double x : r) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / double(r.size() - 1));
}

}  // namespace granular::analysis::detail
