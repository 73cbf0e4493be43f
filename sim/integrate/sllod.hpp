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
  double* __restrict ux = p.ux.data();
  double* __restrict uy = p.uy.data();
  double* __restrict om = p.omega.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict tq = p.torque.data();
  const double* __restrict inv_i = p.inv_inertia.data();
  if (second_half) {
    for (std::size_t i = 0; i < n; ++i) {
      uy[i] += half_dt * fy[i] * inv_m;
      ux[i] += half_dt * (fx[i] * inv_m - shear_rate * uy[i]);
      om[i] += half_dt * tq[i] * inv_i[i];
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      ux[i] += half_dt * (fx[i] * inv_m - shear_rate * uy[i]);
      uy[i] += half_dt * fy[i] * inv_m;
      om[i] += half_dt * tq[i] * inv_i[i];
    }
  }
}

// Drift with the streaming velocity evaluated at the mid-point height; accumulates the
// peculiar displacement for the neighbour-list criterion and advances the images.
// Returns sum u_x u_y of the (half-step) velocities, for the kinetic shear stress.
inline double sllod_drift(Particles& p, LeesEdwardsBox& box, double dt, double shear_rate) {
  const std::size_t n = p.size();
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict dxs = p.disp_x.data();
  double* __restrict dys = p.disp_y.data();
  const double* __restrict ux = p.ux.data();
  const double* __restrict uy = p.uy.data();
  double sum_uxuy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_uxuy += ux[i] * uy[i];
    const double dxp = dt * ux[i], dyp = dt * uy[i];
    x[i] += dxp + dt * shear_rate * (y[i] + 0.5 * dyp);
    y[i] += dyp;
    dxs[i] += dxp;
    dys[i] += dyp;
  }
  box.shear_by(shear_rate * dt);
  for (std::size_t i = 0; i < n; ++i) box.wrap_small(x[i], y[i]);
  return sum_uxuy;
}

}  // namespace granular
