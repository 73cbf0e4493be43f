// Internal helpers of the Ceres fits: standard errors from ceres::Covariance, the robust
// loss, bootstrap statistics. Not part of the public interface (it includes Ceres).
#pragma once
#include <ceres/ceres.h>

#include <optional>
#include <string>
#include <vector>

#include "analysis/estimate.hpp"
#include "analysis/fit_options.hpp"

namespace granular::analysis::detail {

// nullptr for Loss::none (Ceres then uses the squared norm).
ceres::LossFunction* make_loss(const FitOptions& o);

// Solver settings shared by all fits: dense QR, tight tolerances, quiet.
ceres::Solver::Options solver_options();

// Standard errors sqrt(diag C) of scalar parameter blocks, C = (J^T J)^-1 at the optimum
// (residuals are normalised by their standard errors, so C is the parameter covariance).
// Constant blocks get error 0. Empty when J^T J is rank deficient (the data do not
// determine every parameter).
std::optional<std::vector<double>> standard_errors(ceres::Problem& problem, const std::vector<double*>& params);

// Whether a scalar parameter ended on one of its bounds (relative 1e-7 of the bound).
bool at_bound(const ceres::Problem& problem, double* param);

// Sample standard deviation of bootstrap replicates (empty for fewer than 2).
std::optional<double> spread(const std::vector<double>& replicates);

}  // namespace granular::analysis::detail
