// An upper bound of the largest peculiar speed after the next SLLOD drift, known before the
// step's forces are computed: what lets Simulation's one-thread sweeps compute the forces of
// a step before the largest speed of its drift (and so the skin criterion,
// neighbor_list.cpp) is known. Step k's drift has been done; the bound is for step k + 1's.
// A sweep of several steps chains the bounds: step k + 2's from step k's bounds on its force
// (contact_force_bound) and on the speed of step k + 1 (next_speed_bound), and so on.
//
// With v the largest |u| of a drift and F the largest force on one grain:
//   * two half kicks (with the SLLOD term -rate u_y, each over dt/2) give
//     |u'| <= (|u| + dt F/m) (1 + rate dt/2)^2;
//   * a drift moves a pair apart by at most dt (2 v (1 + rate dt/2) + rate |dy|), with
//     |dy| < sigma_max + 2 skin for any pair that may touch (a valid list);
//   * the normal force of a contact (docs/MODEL.md section 2, clipped or not) is at most
//     k_n delta + eta_n |v_n|, with |v_n| <= 2 v + rate |dy|, and the tangential one at most
//     mu |f_n|, so |f| <= (1 + mu) |f_n|; a contact's k_n delta at step k - 1 is at most its
//     |F| plus eta_n |v_n|;
//   * a grain has at most `neighbours` contacts (all of them are list partners).
// The result is inflated by 1e-6 for the rounding of the steps it bounds.
#pragma once
#include <cstddef>

#include "sim/contact/contact_law.hpp"

namespace granular {

struct SpeedBoundInputs {
  double speed_before = 0;   // largest |u| of step k - 1's drift
  double force_before = 0;   // largest |F| of one contact at step k - 1
  double speed_now = 0;      // largest |u| of step k's drift
  std::size_t neighbours = 0;  // most list partners of one grain
  double mass = 1, shear_rate = 0, dt = 0, max_diameter = 1, skin = 0.2;
};

double next_speed_bound(const SpeedBoundInputs& in, const ContactParams& law);

// The bound on the largest |F| of one contact at step k (|F| <= (1 + mu) |f_n|, with the
// bound on |f_n| above), from the same inputs: the force_before of the bound for step k + 2,
// whose speed_now is next_speed_bound's for step k + 1 (a sweep of several steps chains them).
double contact_force_bound(const SpeedBoundInputs& in, const ContactParams& law);

}  // namespace granular
