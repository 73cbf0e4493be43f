// The hysteresis sweep (docs/MODEL.md section 4.4, paper Sec. III A): SLLOD at the rates
// gamma_dot_k = gamma_dot_0 a^-k, k = 0..N_s (decreasing process), then k = N_s..0
// (increasing process), N_s = ln(rate_max/rate_min) / ln a (2 ln 10 / ln a for the paper's
// 5e-4 .. 5e-6). At each rate the run waits wait_strain (tau_w = 0.4 / gamma_dot), then
// measures over measure_strain (tau = 2.0 / gamma_dot); the state carries over.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/protocol/run_driver.hpp"

namespace granular {

struct SweepPoint {
  int branch;  // 0 decreasing, 1 increasing
  int index;   // k
  double shear_rate;
};

// The visiting order: 2 (N_s + 1) points. Throws if rate_max/rate_min is not a whole
// power of a (within 1e-6 in the exponent).
std::vector<SweepPoint> sweep_points(double rate_max, double rate_min, double step_factor);

// Writes the `sweep` table (docs/FORMAT.md) with one row per visited point and a snapshot
// at the end of each window; resumes after a kill without redoing finished rates.
int run_sweep(RunDriver& driver);

}  // namespace granular
