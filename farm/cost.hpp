// The cost of a run before it runs: MD steps from the protocol's own length rules
// (docs/MODEL.md section 4), particle-steps = N x steps, and core-hours at a measured speed.
#pragma once
#include <cstdint>
#include <string>

#include "farm/plan.hpp"

namespace granular::farm {

struct RunCost {
  std::int64_t steps = 0;     // MD steps (force evaluations) of the protocol
  double particle_steps = 0;  // N x steps
  std::string basis;          // how steps was obtained, for the printed table
};

// SL: protocol.steps, or strain / (shear_rate dt) (what run_sllod runs).
// sweep: the sum over rates gamma_k = rate_max a^-k, k = 0..N_s down then up, of
//   round(wait_strain / (gamma_k dt)) + round(measure_strain / (gamma_k dt)) (run_sweep).
// SC: protocol.steps, or strain / (initial_shear_rate dt): the rate adapts to the target
//   stress, so this is exact only if it stays at its start value.
// QS: (strain / strain_step) strain steps x R relaxation steps each, R = cost.quasistatic_relax_steps
//   (an assumption: relaxation slows down towards jamming; relax_max_steps bounds it).
// The initial FIRE removal of overlaps is not counted (it is small against the shear).
RunCost estimate_cost(const RunConfig& config, const CostInputs& inputs);

// Single-core speed in particle-steps per second of this machine for the config: a fresh
// state of min(N, 1024) disks at its phi and mu, `steps` SL steps at its shear rate, timed.
double measure_speed(const RunConfig& config, std::int64_t steps = 2000);

// Core-hours of a run at `speed` particle-steps per second per core.
inline double core_hours(const RunCost& c, double speed) { return c.particle_steps / speed / 3600.0; }

}  // namespace granular::farm
