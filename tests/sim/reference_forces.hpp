// The plain reference of the contact forces: every pair of particles, every one of the nine
// periodic images, the formulas of docs/MODEL.md section 2 written out again from the text (not
// through contact_law.hpp or LeesEdwardsBox), lab-frame velocities. O(N^2) and obviously
// correct; the fast kernel (PairForces over the NeighborList) must reproduce it.
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/contact/contact_law.hpp"
#include "sim/core/particles.hpp"

namespace granular::testing {

struct ReferencePair {
  std::int32_t id_a = 0, id_b = 0;  // id_a < id_b; geometry below is for a relative to b
  double dx = 0, dy = 0;            // r_a - r_b of the nearest image
  double delta = 0, vn = 0, vt = 0;
  double fn = 0, ft = 0;            // force on a: fn n + ft t
  double ut_next = 0;
  bool sliding = false;
};

struct ReferenceForces {
  std::vector<double> fx, fy, torque;  // indexed by particle id
  double virial_xx = 0, virial_xy = 0, virial_yx = 0, virial_yy = 0;  // sum over pairs r_a f_b
  std::vector<ReferencePair> pairs;     // contacts, sorted by (id_a, id_b)
};

// Nearest image of b seen from a in a square box of side L whose upper image is displaced by
// `offset` along x (docs/MODEL.md section 3): search images (kx, ky) in {-1, 0, 1}^2 (plus the x
// wrap of the offset) by brute force. Returns dx, dy and the image index ky.
inline void reference_nearest_image(double xa, double ya, double xb, double yb, double L, double offset,
                                    double& dx, double& dy, int& ky_best) {
  double best = INFINITY;
  for (int ky = -1; ky <= 1; ++ky)
    for (int kx = -2; kx <= 2; ++kx) {
      const double xi = xb + ky * offset + kx * L, yi = yb + ky * L;
      const double ddx = xa - xi, ddy = ya - yi;
      const double d2 = ddx * ddx + ddy * ddy;
      if (d2 < best) {
        best = d2;
        dx = ddx;
        dy = ddy;
        ky_best = ky;
      }
    }
}

// ut_of(id_a, id_b) gives the tangential displacement of a current contact (id_a < id_b).
inline ReferenceForces reference_forces(const Particles& p, double L, double offset, const ContactParams& law,
                                        double shear_rate, double dt,
                                        const std::function<double(std::int32_t, std::int32_t)>& ut_of) {
  const std::size_t n = p.size();
  std::vector<std::size_t> row(n);
  for (std::size_t k = 0; k < n; ++k) row[static_cast<std::size_t>(p.id[k])] = k;
  ReferenceForces out;
  out.fx.assign(n, 0.0);
  out.fy.assign(n, 0.0);
  out.torque.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const std::size_t i = row[a], j = row[b];
      double dx = 0, dy = 0;
      int ky = 0;
      reference_nearest_image(p.x[i], p.y[i], p.x[j], p.y[j], L, offset, dx, dy, ky);
      const double Ri = p.radius[i], Rj = p.radius[j];
      const double sigma_ij = Ri + Rj;
      const double r = std::sqrt(dx * dx + dy * dy);
      const double delta = sigma_ij - r;
      if (!(delta > 0.0)) continue;
      const double nx = dx / r, ny = dy / r, tx = -ny, ty = nx;
      // Lab velocities: v = u + shear_rate y e_x; the image ky of b sits at y_b + ky L.
      const double vix = p.ux[i] + shear_rate * p.y[i], viy = p.uy[i];
      const double vjx = p.ux[j] + shear_rate * (p.y[j] + ky * L), vjy = p.uy[j];
      const double vn = (vix - vjx) * nx + (viy - vjy) * ny;
      const double vt = (vix - vjx) * tx + (viy - vjy) * ty - (2 * Ri * p.omega[i] + 2 * Rj * p.omega[j]) / 2;
      const double hn = law.kn * delta - law.eta_n * vn;
      double fn = hn;
      if (law.normal_force == NormalForce::clipped) fn = hn > 0 ? hn : 0.0;
      // docs/MODEL.md section 2, passive order: first the step's motion, u = u_t + v_t dt, then the
      // spring force from that u; the stick rule decides whether u is kept. dt = 0: the
      // stored u_t as it is (a force refresh).
      const double ut = ut_of(static_cast<std::int32_t>(a), static_cast<std::int32_t>(b));
      const double u_moved = ut + vt * dt;
      const double ht = -law.kt * u_moved - law.eta_t * vt;
      const double cap = law.mu * std::abs(fn);
      double ft = ht;
      bool sliding = false;
      if (std::abs(ht) >= cap) {
        ft = ht >= 0 ? cap : -cap;
        sliding = true;
      }
      const bool unloading = ut * vt < 0;
      double ut_next = ut;
      if (!sliding || unloading) ut_next = u_moved;
      const double Fx = fn * nx + ft * tx, Fy = fn * ny + ft * ty;
      out.fx[a] += Fx;
      out.fy[a] += Fy;
      out.fx[b] -= Fx;
      out.fy[b] -= Fy;
      out.torque[a] += -Ri * ft;
      out.torque[b] += -Rj * ft;
      out.virial_xx += dx * Fx;
      out.virial_xy += dx * Fy;
      out.virial_yx += dy * Fx;
      out.virial_yy += dy * Fy;
      out.pairs.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), dx, dy, delta, vn, vt, fn, ft,
                           ut_next, sliding});
    }
  return out;
}

}  // namespace granular::testing
