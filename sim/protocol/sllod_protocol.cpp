#include "sim/protocol/sllod_protocol.hpp"

#include <cmath>

namespace granular {

int run_sllod(RunDriver& d) {
  const auto& p = d.config().protocol;
  Simulation& sim = d.sim();
  const double rate = p.shear_rate;
  const std::int64_t total = p.steps > 0 ? p.steps : std::llround(p.strain / (rate * d.config().integrator.dt));
  while (sim.step < total) {
    // The steps up to the next observation, snapshot, checkpoint or progress line at once.
    const std::int64_t run = d.steps_to_next_event(total);
    const bool observe = d.observe_due(sim.step + run);
    sim.sllod_steps(rate, run, observe);
    if (observe) {
      sim.check_stability();
      d.record(measure(sim));
    }
    d.set_progress(double(sim.step) / double(total), "sllod");
    if (d.end_of_step()) return kExitInterrupted;
  }
  const SummaryStats s = d.summarize(p.steps > 0 && rate == 0 ? 0.0 : p.warmup_strain);
  d.finish(s);
  d.print_summary(s);
  return 0;
}

}  // namespace granular
