#include "sim/integrate/speed_bound.hpp"

#include <cmath>

namespace granular {

namespace {
// The bound on |f_n| of one contact at step k.
double normal_force_bound(const SpeedBoundInputs& in, const ContactParams& law) {
  const double rate = std::fabs(in.shear_rate), dt = in.dt, half = 1.0 + 0.5 * dt * rate;
  const double dy = in.max_diameter + 2.0 * in.skin;
  const double vn_before = 2.0 * in.speed_before + rate * dy;
  const double vn_now = 2.0 * in.speed_now + rate * dy;
  const double approach = dt * (2.0 * in.speed_now * half + rate * dy);  // the drift of step k
  const double knd_before = in.force_before + law.eta_n * vn_before;     // >= k_n delta at k - 1
  return knd_before + law.kn * approach + law.eta_n * vn_now;
}
}  // namespace

double contact_force_bound(const SpeedBoundInputs& in, const ContactParams& law) {
  return (1.0 + law.mu) * normal_force_bound(in, law) * (1.0 + 1e-6);
}

double next_speed_bound(const SpeedBoundInputs& in, const ContactParams& law) {
  const double rate = std::fabs(in.shear_rate), dt = in.dt, half = 1.0 + 0.5 * dt * rate;
  const double fn_now = normal_force_bound(in, law);
  const double force_now = static_cast<double>(in.neighbours) * (1.0 + law.mu) * fn_now;
  return (in.speed_now + dt * force_now / in.mass) * half * half * (1.0 + 1e-6);
}

}  // namespace granular
