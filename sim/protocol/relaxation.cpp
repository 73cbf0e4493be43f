#include "sim/protocol/relaxation.hpp"

#include <algorithm>
#include <cmath>

#include "sim/integrate/fire.hpp"

namespace granular {
namespace {
// Standard FIRE parameters (Bitzek et al. 2006); dt_max = 10 dt within the dashpots' limit
// (fire_dt_max, sim/integrate/fire.hpp).
constexpr std::int64_t kNmin = 5;
constexpr double kFinc = 1.1, kFdec = 0.5, kAlpha0 = 0.1, kFalpha = 0.99, kDtMaxFactor = 10.0;

ContactSums fire_step(Simulation& sim, RelaxState& s, bool observe) {
  Particles& p = sim.particles();
  const std::size_t n = p.size();
  const double dt0 = sim.params().dt;
  if (s.fire_dt <= 0) s.fire_dt = dt0;
  const double dt_max = std::max(dt0, fire_dt_max(sim, kDtMaxFactor));
  // Power of the forces (torques included) decides whether the motion is still downhill.
  double power = 0, v2 = 0, f2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    power += p.fx[i] * p.ux[i] + p.fy[i] * p.uy[i] + p.torque[i] * p.omega[i];
    v2 += p.ux[i] * p.ux[i] + p.uy[i] * p.uy[i];
    f2 += p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
  }
  if (power > 0) {
    const double scale = f2 > 0 ? s.fire_alpha * std::sqrt(v2 / f2) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      p.ux[i] = (1 - s.fire_alpha) * p.ux[i] + scale * p.fx[i];
      p.uy[i] = (1 - s.fire_alpha) * p.uy[i] + scale * p.fy[i];
    }
    if (++s.fire_downhill > kNmin) {
      s.fire_dt = std::min(s.fire_dt * kFinc, dt_max);
      s.fire_alpha *= kFalpha;
    }
  } else {
    s.fire_downhill = 0;
    s.fire_dt *= kFdec;
    s.fire_alpha = kAlpha0;
    std::fill(p.ux.begin(), p.ux.end(), 0.0);
    std::fill(p.uy.begin(), p.uy.end(), 0.0);
    std::fill(p.omega.begin(), p.omega.end(), 0.0);
  }
  // Semi-implicit Euler step of dr/dt = v, m dv/dt = F, I domega/dt = tau (no streaming).
  const double dt = s.fire_dt, inv_m = 1.0 / p.mass;
  for (std::size_t i = 0; i < n; ++i) {
    p.ux[i] += dt * p.fx[i] * inv_m;
    p.uy[i] += dt * p.fy[i] * inv_m;
    p.omega[i] += dt * p.torque[i] * p.inv_inertia[i];
    const double dx = dt * p.ux[i], dy = dt * p.uy[i];
    p.x[i] += dx;
    p.y[i] += dy;
    sim.box().wrap(p.x[i], p.y[i]);
  }
  sim.maybe_rebuild();
  // The tangential springs keep integrating over the FIRE step (friction acts while relaxing).
  ForceRequest req{0.0, dt, true, observe};
  const ContactSums sums =
      sim.pair_forces().compute(p, sim.neighbors(), sim.box(), sim.params().contact, req, sim.params().threads);
  ++sim.step;
  sim.time += dt;
  sim.shear_rate = 0.0;
  return sums;
}
}  // namespace

void RelaxState::start(double dt) {
  steps = 0;
  fire_dt = dt;
  fire_alpha = kAlpha0;
  fire_downhill = 0;
}

void RelaxState::save(std::map<std::string, double>& out) const {
  out["relax_steps"] = double(steps);
  out["fire_dt"] = fire_dt;
  out["fire_alpha"] = fire_alpha;
  out["fire_downhill"] = double(fire_downhill);
}

void RelaxState::load(const std::map<std::string, double>& in) {
  auto get = [&](const char* k, double def) {
    const auto it = in.find(k);
    return it == in.end() ? def : it->second;
  };
  steps = static_cast<std::int64_t>(get("relax_steps", 0));
  fire_dt = get("fire_dt", 0);
  fire_alpha = get("fire_alpha", kAlpha0);
  fire_downhill = static_cast<std::int64_t>(get("fire_downhill", 0));
}

ContactSums relax_step(Simulation& sim, RelaxMethod method, RelaxState& state, bool observe) {
  ++state.steps;
  if (method == RelaxMethod::fire) return fire_step(sim, state, observe);
  sim.sllod_step(0.0, observe);
  return sim.last_sums();
}

double kinetic_energy_per_particle(const Particles& p) {
  const std::size_t n = p.size();
  double e = 0;
  for (std::size_t i = 0; i < n; ++i)
    e += 0.5 * p.mass * (p.ux[i] * p.ux[i] + p.uy[i] * p.uy[i]) + 0.5 * p.omega[i] * p.omega[i] / p.inv_inertia[i];
  return n ? e / double(n) : 0.0;
}

double max_unbalanced_force(const Particles& p) {
  double m2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double tq = p.torque[i] / p.radius[i];  // 2 |tau| / sigma: the force that makes that torque
    m2 = std::max({m2, p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i], tq * tq});
  }
  return std::sqrt(m2);
}

bool relaxed(const Particles& p, RelaxMethod method, const RelaxState& state, double energy_threshold,
             double force_tolerance) {
  if (state.steps < 1) return false;
  if (method == RelaxMethod::fire && state.fire_downhill <= kNmin) return false;
  if (kinetic_energy_per_particle(p) >= energy_threshold) return false;
  return !(force_tolerance > 0) || max_unbalanced_force(p) < force_tolerance;
}

}  // namespace granular
