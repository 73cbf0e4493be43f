// Plain result types shared by every fit: a number with its errors, the goodness of a fit,
// and the reason a quantity could not be determined.
#pragma once
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace granular::analysis {

// A fitted or averaged number. `error` is the standard error from ceres::Covariance (or from
// block averaging / error propagation); `bootstrap_error` the spread of the bootstrap
// replicates when one was run. (Not named `stderr`: that is a macro of <cstdio>.)
struct Estimate {
  Estimate() = default;
  Estimate(double v, double e) : value(v), error(e) {}
  // A value held fixed by choice (an exponent, a normalisation, a tie), not fitted.
  static Estimate held(double v) {
    Estimate e(v, 0.0);
    e.fixed = true;
    return e;
  }
  double value = 0;
  double error = 0;
  std::optional<double> bootstrap_error;
  bool fixed = false;      // held at a chosen value (fixed exponent, tied phi_S(0)), not fitted
  bool at_bound = false;   // the optimum sits on a bound: the error is not trustworthy
  // A critical fraction within 3 errors (or 5e-4) of the nearest data point's phi: a bound
  // set by the data's edge, not a measurement (docs/ANALYSIS.md "Bounds and edges").
  bool at_edge = false;
};

// chi^2 = sum of squared normalised residuals (without robust loss) and its degrees of freedom.
// `error_scale`: the factor sqrt(chi^2 / ndf) the covariance errors were multiplied by when
// the reduced chi^2 exceeds 1 (docs/MODEL.md 6); 1 when they were not scaled.
// `residual_scale`: the collapses' first pass measures the scatter of each observable's
// normalised residuals (S, P, Z); where it exceeds 1 the attached errors of that observable
// are multiplied by it before the final fit (so its covariance errors carry it), and
// `error_scale` is any further sqrt(chi^2 / ndf) > 1 of the final fit. chi2 is always the
// one with the attached errors, as read from the files.
struct FitQuality {
  double chi2 = 0;
  int ndf = 0;
  double error_scale = 1;
  std::array<double, 3> residual_scale{1, 1, 1};
  double reduced_chi2() const { return ndf > 0 ? chi2 / ndf : 0.0; }
  // The factor the errors of this fit get: sqrt(chi^2 / ndf) where it exceeds 1.
  // With an estimated scale a one-error interval is a Student-t one: it is widened by
  // t_ndf(0.8413) ~ 1 + 1/(2 ndf) + 1/(4 ndf^2) (Cornish-Fisher) so that it still holds 68.3%.
  double scale_needed() const {
    if (!(ndf > 0 && chi2 > ndf)) return 1.0;
    const double n = ndf;
    return std::sqrt(chi2 / n) * (1 + 1 / (2 * n) + 1 / (4 * n * n));
  }
};

// A quantity the data cannot determine: absent from the results, with the reason why.
struct NotFitted {
  std::string quantity;          // e.g. "phi_C", "A", "lambda"
  std::optional<double> mu;      // the friction coefficient it belongs to, if any
  std::string reason;
};
using NotFittedList = std::vector<NotFitted>;

}  // namespace granular::analysis
