#include "farm/cost.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "sim/output/state_io.hpp"
#include "sim/protocol/sweep.hpp"

namespace granular::farm {
namespace {
std::int64_t steps_for(double strain, double rate, double dt) {
  return static_cast<std::int64_t>(std::llround(strain / (rate * dt)));
}
// The rate a protocol shears at (the first one for a sweep), for the speed measurement.
double typical_rate(const RunConfig& c) {
  const auto& p = c.protocol;
  if (p.kind == "sweep") return p.rate_max;
  if (p.kind == "stress") return p.initial_shear_rate;
  return p.shear_rate;
}
}  // namespace

RunCost estimate_cost(const RunConfig& c, const CostInputs& in) {
  const auto& p = c.protocol;
  const double dt = c.integrator.dt;
  RunCost r;
  if (p.kind == "sllod") {
    r.steps = p.steps > 0 ? p.steps : steps_for(p.strain, p.shear_rate, dt);
    r.basis = p.steps > 0 ? "protocol.steps" : "strain/(rate dt)";
  } else if (p.kind == "sweep") {
    const auto pts = sweep_points(p.rate_max, p.rate_min, p.step_factor);
    for (const auto& pt : pts)
      r.steps += steps_for(p.wait_strain, pt.shear_rate, dt) + steps_for(p.measure_strain, pt.shear_rate, dt);
    r.basis = fmt::format("{} rates", pts.size());
  } else if (p.kind == "stress") {
    r.steps = p.steps > 0 ? p.steps : steps_for(p.strain, p.initial_shear_rate, dt);
    r.basis = p.steps > 0 ? "protocol.steps" : "strain/(initial rate dt)";
  } else if (p.kind == "quasistatic") {
    const double strain_steps = std::round(p.strain / p.strain_step);
    const double relax = std::min(in.quasistatic_relax_steps, double(p.relax_max_steps));
    r.steps = static_cast<std::int64_t>(strain_steps * relax);
    r.basis = fmt::format("{:g} strain steps x {:g} relax", strain_steps, relax);
  } else {
    throw PlanError("no cost rule for protocol.kind = " + p.kind);
  }
  r.particle_steps = double(r.steps) * double(c.system.N);
  return r;
}

double measure_speed(const RunConfig& config, std::int64_t steps) {
  const std::int64_t n = std::min<std::int64_t>(config.system.N, 1024) / 4 * 4;
  RunConfig small = parse_config(config.resolved_toml, "speed measurement",
                                 {fmt::format("system.N={}", n), "system.initial=\"random\""});
  Simulation sim = simulation_from_seed(small);
  sim.params().threads = 1;
  const double rate = typical_rate(config);
  const std::int64_t every = config.output.series_interval;
  sim.refresh_forces(rate, false);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t s = 1; s <= steps; ++s) sim.sllod_step(rate, s % every == 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return double(steps) * double(n) / std::max(seconds, 1e-9);
}

}  // namespace granular::farm
