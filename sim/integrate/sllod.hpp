// Velocity-Verlet integration of the SLLOD equations (paper Eqs. 3-4, docs/MODEL.md section 3):
//   dr_i/dt = p_i/m + shear_rate y_i e_x,   dp_i/dt = F_i - shear_rate p_iy e_x,
//   d omega_i/dt = tau_i / I_i,
// in peculiar velocities u = p/m. A step is kick(dt/2), drift(dt), forces, kick(dt/2);
// forces see the half-step velocities (as in LAMMPS's granular pair styles).
// The first kick, the drift, the wrap and the largest speed (for the bound on the displacement
// since the last neighbour build, Simulation::sllod_steps) are one pass over the particles.
#pragma once
#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"

namespace granular {

struct DriftSums {
  double sum_uxuy = 0;   // sum u_x u_y of the half-step velocities (kinetic shear stress)
  double max_speed2 = 0;  // largest squared half-step peculiar speed |u|^2 (the drift's dt u)
};

// First half kick, then the drift with the streaming velocity at the mid-point height, for
// the rows [begin, end), and wraps. It takes the box after its shear_by(shear_rate dt). A pass over all
// rows is this over [0, N); Simulation::sllod_steps gives each thread of its team its rows
// and adds the partial sums in thread order (deterministic for a given thread count).
// With `before`, the second half kick of the last step comes first in the same pass, with
// the same operations as sllod_kick_second_rows (the same bits, one pass over the state fewer).
struct SecondKick {
  double half_dt, shear_rate;
};
// The sums of the rows are added to `sums` in row order (one pass over [0, N) or consecutive
// pieces of it give the same bits).
void sllod_kick_drift_rows(Particles& p, const LeesEdwardsBox& sheared_box, double dt, double shear_rate,
                           std::size_t begin, std::size_t end, DriftSums& sums, const SecondKick* before = nullptr);

// Second half kick of the rows [begin, end). The SLLOD term couples u_x to u_y: here with the
// updated y velocity (time-symmetric splitting; the first half kick uses the one at the start
// of the step).
void sllod_kick_second_rows(Particles& p, double half_dt, double shear_rate, std::size_t begin, std::size_t end);

}  // namespace granular
