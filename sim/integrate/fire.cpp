#include "sim/integrate/fire.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

double fire_dt_max(const Simulation& sim, double dt_max_factor) {
  const Particles& p = sim.particles();
  const ContactParams& law = sim.params().contact;
  double turn = 0;  // max r^2 / I
  for (std::size_t i = 0; i < p.size(); ++i) turn = std::max(turn, p.radius[i] * p.radius[i] * p.inv_inertia[i]);
  const double m_normal = 0.5 * p.mass, m_tangential = 1.0 / (2.0 / p.mass + 2.0 * turn);
  double dt = dt_max_factor * sim.params().dt;
  if (law.eta_n > 0) dt = std::min(dt, 0.5 * 2.0 * m_normal / law.eta_n);
  if (law.eta_t > 0) dt = std::min(dt, 0.5 * 2.0 * m_tangential / law.eta_t);
  return dt;
}

FireResult fire_minimize(Simulation& sim, const FireOptions& o) {
  // Standard FIRE parameters of Bitzek et al.
  constexpr int kNmin = 5;
  constexpr double kFinc = 1.1, kFdec = 0.5, kAlpha0 = 0.1, kFalpha = 0.99;
  Particles& p = sim.particles();
  const std::size_t n = p.size();
  const double dt0 = sim.params().dt;
  double dt = dt0, alpha = kAlpha0;
  const double dt_max = std::max(dt0, fire_dt_max(sim, o.dt_max_factor));
  int since_negative = 0;
  FireResult r;
  auto& list = sim.neighbors();
  auto measure = [&] {
    double fmax2 = 0, ke = 0;
    for (std::size_t i = 0; i < n; ++i) {
      fmax2 = std::max(fmax2, p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i]);
      ke += 0.5 * p.mass * (p.ux[i] * p.ux[i] + p.uy[i] * p.uy[i]);
    }
    r.max_force = std::sqrt(fmax2);
    r.kinetic_energy_per_particle = n ? ke / double(n) : 0.0;
  };
  sim.refresh_forces(0.0, false);
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    measure();
    const bool force_ok = r.max_force < o.force_tolerance;
    const bool ke_ok = o.kinetic_tolerance >= 0 && r.iterations > 0 && r.kinetic_energy_per_particle < o.kinetic_tolerance;
    if (force_ok || ke_ok) {
      r.converged = true;
      break;
    }
    // Power P = F . v decides whether to keep going downhill.
    double power = 0, vnorm2 = 0, fnorm2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power += p.fx[i] * p.ux[i] + p.fy[i] * p.uy[i];
      vnorm2 += p.ux[i] * p.ux[i] + p.uy[i] * p.uy[i];
      fnorm2 += p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
    }
    if (power > 0) {
      const double scale = fnorm2 > 0 ? alpha * std::sqrt(vnorm2 / fnorm2) : 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        p.ux[i] = (1 - alpha) * p.ux[i] + scale * p.fx[i];
        p.uy[i] = (1 - alpha) * p.uy[i] + scale * p.fy[i];
      }
      if (++since_negative > kNmin) {
        dt = std::min(dt * kFinc, dt_max);
        alpha *= kFalpha;
      }
    } else {
      since_negative = 0;
      dt *= kFdec;
      alpha = kAlpha0;
      std::fill(p.ux.begin(), p.ux.end(), 0.0);
      std::fill(p.uy.begin(), p.uy.end(), 0.0);
      std::fill(p.omega.begin(), p.omega.end(), 0.0);
    }
    // Semi-implicit Euler step of dr/dt = v, m dv/dt = F (no streaming term).
    const double inv_m = 1.0 / p.mass;
    for (std::size_t i = 0; i < n; ++i) {
      p.ux[i] += dt * p.fx[i] * inv_m;
      p.uy[i] += dt * p.fy[i] * inv_m;
      p.omega[i] += dt * p.torque[i] * p.inv_inertia[i];
      p.x[i] += dt * p.ux[i];
      p.y[i] += dt * p.uy[i];
      sim.box().wrap(p.x[i], p.y[i]);
    }
    sim.maybe_rebuild();
    ForceRequest req{0.0, dt, o.update_history, false};
    sim.pair_forces().compute(p, list, sim.box(), sim.params().contact, req, sim.params().threads);
  }
  measure();
  return r;
}

}  // namespace granular
