// Options every Ceres fit of the toolkit shares.
#pragma once
#include <cstdint>

namespace granular::analysis {

// Robust loss attached to each residual block (Ceres examples/robust_curve_fitting.cc):
// `none` is plain least squares; Huber is quadratic within `scale` standard errors and
// linear beyond, so a mislabelled point cannot drag the fit.
enum class Loss { none, huber, cauchy };

struct FitOptions {
  Loss loss = Loss::huber;
  double loss_scale = 3.0;
  int bootstrap = 200;          // replicates; 0 switches the bootstrap off
  std::uint64_t seed = 12345;   // of the bootstrap's random draws
};

}  // namespace granular::analysis
