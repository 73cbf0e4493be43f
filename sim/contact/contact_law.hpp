// The frictional contact law of docs/MODEL.md section 2 (paper Sec. II A), force on i from j.
//
//   normal:     h_n = k_n delta - eta_n v_n,   f_n = max(h_n, 0) (clipped) or h_n (unclipped)
//   tangential: h_t = -k_t u_t' - eta_t v_t,   f_t = sign(h_t) min(|h_t|, mu |f_n|)
//               with u_t' = u_t + v_t dt, the displacement including this step's motion
//               (passive order, docs/MODEL.md section 2)
//   stick rule: u_t becomes u_t' only if |h_t| < mu |f_n| or u_t v_t < 0, else stays
//   v_t = (v_i - v_j) . t - (sigma_i omega_i + sigma_j omega_j) / 2,  t = (-n_y, n_x)
// The force on i is f_n n + f_t t, on j the opposite; torques -(sigma/2) f_t on both.
// The paper prints k_t u_t and "+" for the rotation term with clockwise omega and the other
// orientation of u_t; docs/MODEL.md fixes the signs so both spring and dashpot oppose the motion.
#pragma once
#include <cmath>

namespace granular {

enum class NormalForce { clipped, unclipped };

struct ContactParams {
  double kn = 1.0, kt = 0.2, eta_n = 1.0, eta_t = 1.0, mu = 1.0;
  NormalForce normal_force = NormalForce::clipped;
};

struct ContactForce {
  double fn = 0;       // normal force magnitude (along n)
  double ft = 0;       // tangential force (along t)
  double ut_next = 0;  // tangential displacement after this step
  bool sliding = false;
};

// One contact, given overlap delta > 0 side already checked by the caller.
//   vn, vt: normal and tangential relative velocities; ut: tangential displacement at the start
//   of the step; dt = 0 evaluates the stored displacement (a force refresh).
inline ContactForce evaluate_contact(const ContactParams& p, double delta, double vn, double vt,
                                     double ut, double dt) {
  ContactForce c;
  const double hn = p.kn * delta - p.eta_n * vn;
  c.fn = (p.normal_force == NormalForce::clipped && hn < 0.0) ? 0.0 : hn;
  const double ut_trial = ut + vt * dt;
  const double ht = -p.kt * ut_trial - p.eta_t * vt;
  const double cap = p.mu * std::fabs(c.fn);
  const bool sticks = std::fabs(ht) < cap;
  c.ft = sticks ? ht : std::copysign(cap, ht);
  c.sliding = !sticks;
  // Stick rule (Hatano 2009): integrate u_t while sticking, or while the spring unloads.
  c.ut_next = (sticks || ut * vt < 0.0) ? ut_trial : ut;
  return c;
}

}  // namespace granular
