// The relaxation of quasi-static shear (docs/MODEL.md section 4.2, paper Sec. II B "QS"): after
// each affine strain step the grains move under the contact forces alone, dr/dt = v,
// m dv/dt = F (no streaming term, shear rate 0), until the kinetic energy per particle is
// below E_th and, by default, the forces balance (relaxed()). Two ways to get there:
//   damped: the paper's plain dynamics; the contact dashpots remove the energy
//           (velocity-Verlet steps of the simulator at shear rate 0);
//   fire:   FIRE (Bitzek et al., PRL 97, 170201 (2006)): the same dynamics with the velocity
//           mixed towards the force, an adaptive time step (within the dashpots' explicit
//           limit, fire_dt_max), and a stop on uphill motion.
// One call is one step, so a checkpoint may fall inside a relaxation and resume exactly;
// the FIRE variables live in RelaxState, which the protocol saves with its progress.
#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "sim/contact/pair_forces.hpp"
#include "sim/core/simulation.hpp"

namespace granular {

enum class RelaxMethod { damped, fire };

struct RelaxState {
  std::int64_t steps = 0;           // steps of the current relaxation
  double fire_dt = 0;               // FIRE: current time step (0: start a new relaxation)
  double fire_alpha = 0.1;          // FIRE: mixing parameter
  std::int64_t fire_downhill = 0;   // FIRE: steps since the last uphill reset
  void start(double dt);            // a new relaxation after an affine step
  void save(std::map<std::string, double>& out) const;
  void load(const std::map<std::string, double>& in);
};

// One relaxation step. With observe, the contact sums (returned) hold the observables, so
// those of the final, relaxed state need no extra force evaluation; without, only the forces
// are computed (the steps of relaxations that are not recorded).
ContactSums relax_step(Simulation& sim, RelaxMethod method, RelaxState& state, bool observe = true);

// (sum m u^2/2 + I omega^2/2) / N: the paper's kinetic energy per particle, rotations included.
double kinetic_energy_per_particle(const Particles& p);

// The stop rule: KE per particle below the threshold after at least one step. For FIRE the
// kinetic energy right after an uphill reset (velocities zeroed) says nothing about force
// balance, so FIRE must also have run downhill for FIRE's N_min steps since its last reset.
// With force_tolerance > 0 (QS "equilibrium", docs/MODEL.md section 4.2) the state must also
// be in force balance: max_unbalanced_force below it. A KE test alone is met after one step
// of a relaxation that starts from rest, whatever the forces.
bool relaxed(const Particles& p, RelaxMethod method, const RelaxState& state, double energy_threshold,
             double force_tolerance = 0);

// max_i of |F_i| and 2 |tau_i| / sigma_i (the forces and torques of the last evaluation).
double max_unbalanced_force(const Particles& p);

}  // namespace granular
