// FIRE energy minimisation (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch, PRL 97, 170201
// (2006)) of the contact forces at zero shear rate: dr/dt = v, m dv/dt = F, with the
// velocity mixed towards the force and reset on uphill motion. Used to remove the overlaps of
// a random initial state and offered as the QS relaxation `relax = "fire"`.
#pragma once
#include <cstdint>

#include "sim/core/simulation.hpp"

namespace granular {

struct FireOptions {
  double force_tolerance = 1e-8;   // stop when max_i |F_i| falls below this
  double kinetic_tolerance = -1.0; // or (if >= 0) when kinetic energy per particle falls below this
  std::int64_t max_iterations = 100000;
  double dt_max_factor = 10.0;     // dt_max = factor * integrator dt
  bool update_history = true;      // integrate the tangential displacement while relaxing
};

struct FireResult {
  std::int64_t iterations = 0;
  double max_force = 0;
  double kinetic_energy_per_particle = 0;
  bool converged = false;
};

FireResult fire_minimize(Simulation& sim, const FireOptions& options);

// The largest FIRE time step: dt_max_factor * dt, but at most half the explicit stability
// limit 2 m_e / eta of the dashpots (docs/MODEL.md section 2; config.cpp max_time_step):
// normal m_e = m/2, tangential 1/m_t = 2/m + 2 max_i r_i^2 / I_i (the contact points also
// turn the disks). With the defaults 2 m_t / eta_t = 1/3, below 10 dt = 0.5.
double fire_dt_max(const Simulation& sim, double dt_max_factor);

}  // namespace granular
