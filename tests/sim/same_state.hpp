// The check that two simulations hold the same state bit for bit: memory order, positions,
// velocities, forces, energy books, the sums of the last step, strain, box, step and the
// displacement bound (for runs that must not differ by a single ulp; without `bound`, runs that
// reach the same state with bounds of their own, e.g. one that measured D where the other
// carried its bound).
#pragma once
#include <gtest/gtest.h>

#include "sim/core/simulation.hpp"

namespace granular::testing {

inline void expect_same_state(const Simulation& a, const Simulation& b, bool bound = true) {
  const Particles &p = a.particles(), &q = b.particles();
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.x, q.x);
  EXPECT_EQ(p.y, q.y);
  EXPECT_EQ(p.ux, q.ux);
  EXPECT_EQ(p.uy, q.uy);
  EXPECT_EQ(p.omega, q.omega);
  EXPECT_EQ(p.fx, q.fx);
  EXPECT_EQ(a.neighbors().builds(), b.neighbors().builds());
  EXPECT_EQ(a.shear_work, b.shear_work);
  EXPECT_EQ(a.dissipated_energy, b.dissipated_energy);
  EXPECT_EQ(a.last_sums().virial_xy, b.last_sums().virial_xy);
  EXPECT_EQ(a.last_sums().contacts, b.last_sums().contacts);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.box().offset, b.box().offset);
  EXPECT_EQ(a.step, b.step);
  if (bound) {
    EXPECT_EQ(a.displacement_bound(), b.displacement_bound());
  }
  EXPECT_EQ(a.neighbors().tangential_displacement(), b.neighbors().tangential_displacement());
}

// One SLLOD step at `rate`, then the SC update the protocol made between single steps before
// the stretches (rate += dt (S0 - S)/Q, S = -virial_xy/V): the reference a stretch under
// Simulation::StressFeedback must match bit for bit. Returns the next step's rate.
// track_stress: a plain step fills virial_xy only when asked (stress control's own steps ask).
inline double step_then_feedback(Simulation& sim, double rate, const Simulation::StressFeedback& law, bool observe) {
  sim.track_stress = true;
  sim.sllod_step(rate, observe);
  const double S = -sim.last_sums().virial_xy / sim.box().area();
  return rate + sim.params().dt * (law.target_stress - S) / law.Q;
}

}  // namespace granular::testing
