// Internal helpers of the Ceres fits: standard errors from ceres::Covariance, the robust
// loss, bootstrap statistics. Not part of the public interface (it includes Ceres).
#pragma once
#include <ceres/ceres.h>

#include <array>
#include <cmath>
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

// Marks `e` as at the data's edge when |e - edge| < max(3 e.error, 5e-4).
void mark_edge(Estimate& e, double edge);

// Reduced chi^2 > 1 (docs/MODEL.md 6): multiplies the covariance errors of `es` by
// q.scale_needed() and records the total factor in q. `prior`: the factor the residuals were
// already divided by (the first pass's sqrt(chi^2 / ndf), so the robust loss acts in units
// of the actual scatter); q.chi2 comes in those units and leaves in the data's own.
void scale_errors(FitQuality& q, const std::vector<Estimate*>& es, double prior = 1.0);

// The robust loss of a block of k residuals (its threshold on the block's norm grows as sqrt k).
ceres::LossFunction* make_loss(const FitOptions& o, int k);

// Correlated residuals of one point (S and P of one window; Z too): R is the correlation
// matrix of a point's normalised residuals (row-major 3x3, the first k rows used), W the
// whitening matrix L^-1 of R = L L^T, so W e has unit covariance. Identity where R is not
// positive definite.
using Mat3 = std::array<double, 9>;
Mat3 identity3();
Mat3 whitening(const Mat3& R, int k);
// The correlations of the normalised residual vectors e (each with `dims` of 2 or 3 valid
// entries), |rho| capped at 0.95; zero where fewer than `min_pairs` pairs exist.
Mat3 residual_correlation(const std::vector<std::array<double, 3>>& e, const std::vector<int>& dims, int min_pairs = 6);
// Diagonal of the hat matrix J (J^T J)^+ J^T at the current parameters (without the loss), one
// entry per residual row in the order the blocks were added: the leverage of each residual.
std::vector<double> hat_diagonal(ceres::Problem& problem);
// Per observable a, max(1, sqrt(sum e_a^2 / (n_a - sum of a's leverages))): the residual scatter
// where it exceeds the attached errors, each observable with its own degrees of freedom.
// `hat`: leverages in the order of the rows of e (dims[i] rows for point i).
std::array<double, 3> residual_scale(const std::vector<std::array<double, 3>>& e, const std::vector<int>& dims,
                                     const std::vector<double>& hat);
// Covariance diag(s) R diag(s).
Mat3 scaled(const Mat3& R, const std::array<double, 3>& s);

// One point of a residual bootstrap (docs/ANALYSIS.md): S and P, fitted on a log scale,
// become the model (data less residual e_i times the relative error) plus the residual e_j
// of a point drawn with replacement; the relative errors are kept.
template <class Point>
void resample_stresses(Point& p, const double* e_i, const double* e_j) {
  const double relS = p.S.error / p.S.value, relP = p.P.error / p.P.value;
  p.S.value *= std::exp((e_j[0] - e_i[0]) * relS), p.S.error = relS * p.S.value;
  p.P.value *= std::exp((e_j[1] - e_i[1]) * relP), p.P.error = relP * p.P.value;
}

// Sample standard deviation of bootstrap replicates (empty for fewer than 2).
std::optional<double> spread(const std::vector<double>& replicates);

}  // namespace granular::analysis::detail
