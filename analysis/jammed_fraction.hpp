// Jammed fraction f(phi) (docs/MODEL.md 6): the fraction of quasi-static samples whose window-
// averaged shear stress exceeds S_th, and phi_C(mu) where f = 1/2, from a fit of the smooth
// step  f(phi) = Phi((phi - phi_C) / w),  Phi(x) = [1 + erf(x / sqrt 2)] / 2.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/data_points.hpp"
#include "analysis/estimate.hpp"
#include "analysis/fit_options.hpp"

namespace granular::analysis {

struct JammedFractionPoint {
  double phi = 0;
  int samples = 0;
  int jammed = 0;
  double f() const { return samples > 0 ? double(jammed) / samples : 0.0; }
};

struct JammedFractionOptions {
  double s_threshold = 1e-7;  // S_th in k_n / sigma_0 (the paper's value)
  int min_phis = 3;           // area fractions needed for a two-parameter step
  int bootstrap = 200;        // replicates of the bootstrap over samples
  std::uint64_t seed = 12345;
};

struct JammedFractionFit {
  double mu = 0;
  std::vector<JammedFractionPoint> points;  // increasing phi
  std::optional<Estimate> phi_C;
  std::optional<Estimate> width;            // w of the step
  std::string method;                        // "erf fit", or "bracket" when no f is between 0 and 1
  FitQuality quality;                        // Pearson chi^2 of the binomial counts
  NotFittedList not_fitted;
};

// Counts per phi of the samples of one mu (all samples are assumed to share mu).
std::vector<JammedFractionPoint> jammed_fraction(const std::vector<QsSample>& samples, double s_threshold);

// Maximum-likelihood fit of the binomial counts: least squares of the binomial deviance
// residuals (sum r^2 = -2 ln L + const); the standard errors are ceres::Covariance of the
// Pearson residuals with the variance frozen at the estimate, i.e. the inverse Fisher
// information. Bootstrap: over samples (each phi's samples redrawn with replacement).
// When no f lies strictly between 0 and 1, or the width runs to zero (separated samples), the
// step is unresolved: phi_C is the middle of the gap between the last f = 0 and the first
// f = 1, its error the gap / sqrt(12) (uniform), and the width is not fitted.
JammedFractionFit fit_jammed_fraction(double mu, const std::vector<JammedFractionPoint>& points,
                                      const JammedFractionOptions& options = {});

// One fit per mu, increasing mu.
std::vector<JammedFractionFit> fit_jammed_fractions(const std::vector<QsSample>& samples,
                                                    const JammedFractionOptions& options = {});

}  // namespace granular::analysis
