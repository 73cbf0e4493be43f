// Velocity-Verlet integration of the SLLOD equations (paper Eqs. 3-4, MODEL.md section 3):
//   dr_i/dt = p_i/m + shear_rate y_i e_x,   dp_i/dt = F_i - shear_rate p_iy e_x,
//   d omega_i/dt = tau_i / I_i,
// in peculiar velocities u = p/m. A step is kick(dt/2), drift(dt), forces, kick(dt/2);
// forces see the half-step velocities (as in LAMMPS's granular pair styles).
#pragma once
#include "sim/core/box.hpp"
#include "sim/core/particles.hpp"

namespace granular {

// Half kick. The SLLOD term couples u_x to u_y: in the first half kick the y velocity is
// the one at the start of the step, in the second the updated one (time-symmetric splitting).
inline void sllod_kick(Particles& p, double half_dt, double shear_rate, bool second_half) {
  const std::size_t n = p.size();
  const double inv_m = 1.0 / p.mass;
  for (std::size_t i = 0; i < n; ++i) {
    if (second_half) {
      p.uy[i] += half_dt * p.fy[i] * inv_m;
      p.ux[i] += half_dt * (p.fx[i] * inv_m - shear_rate * p.uy[i]);
    } else {
      p.ux[i] += half_dt * (p.fx[i] * inv_m - shear_rate * p.uy[i]);
      p.uy[i] += half_dt * p.fy[i] * inv_m;
    }
    p.omega[i] += half_dt * p.torque[i] * p.inv_inertia[i];
  }
}

// Drift with the streaming velocity evaluated at the mid-point height; accumulates the
// peculiar displacement for the neighbour-list criterion and advances the images.
// Returns sum u_x u_y of the (half-step) velocities, for the kinetic shear stress.
inline double sllod_drift(Particles& p, LeesEdwardsBox& box, double dt, double shear_rate) {
  const std::size_t n = p.size();
  double sum_uxuy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_uxuy += p.ux[i] * p.uy[i];
    const double dxp = dt * p.ux[i], dyp = dt * p.uy[i];
    p.x[i] += dxp + dt * shear_rate * (p.y[i] + 0.5 * dyp);
    p.y[i] += dyp;
    p.disp_x[i] += dxp;
    p.disp_y[i] += dyp;
  }
  box.shear_by(shear_rate * dt);
  for (std::size_t i = 0; i < n; ++i) box.wrap(p.x[i], p.y[i]);
  return sum_uxuy;
}

}  // namespace granular
