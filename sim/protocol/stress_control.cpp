#include "sim/protocol/stress_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "sim/observe/block_average.hpp"

namespace granular {

int run_stress_control(RunDriver& d) {
  const auto& p = d.config().protocol;
  Simulation& sim = d.sim();
  auto& st = d.protocol_state;
  // The rate for the next step is part of the protocol state (exact on resume).
  if (!st.count("sc_rate")) st["sc_rate"] = p.initial_shear_rate;
  double rate = st["sc_rate"];
  const std::int64_t first_step = st.count("sc_first_step") ? std::int64_t(st["sc_first_step"]) : sim.step;
  st["sc_first_step"] = double(first_step);
  const double first_strain = st.count("sc_first_strain") ? st["sc_first_strain"] : sim.strain;
  st["sc_first_strain"] = first_strain;
  auto finished = [&] {
    return p.steps > 0 ? sim.step - first_step >= p.steps : sim.strain - first_strain >= p.strain;
  };
  // The rate equation is applied inside the stretch, after every step (Simulation::StressFeedback:
  // explicit Euler of d(rate)/dt = (S0 - S)/Q, S from that step's contact forces); a run to a
  // strain stops at the step that reaches it, as single steps would.
  Simulation::StressFeedback law{p.target_stress, p.Q};
  if (p.steps <= 0) {
    law.strain_from = first_strain;
    law.strain_span = p.strain;
  }
  const std::int64_t until = p.steps > 0 ? first_step + p.steps : std::numeric_limits<std::int64_t>::max();
  while (!finished()) {
    // The steps up to the next observation, snapshot, checkpoint or progress line at once.
    const std::int64_t run = d.steps_to_next_event(until);
    const bool observe = d.observe_due(sim.step + run);
    const std::int64_t done = sim.sllod_steps(rate, run, observe, law);
    rate = sim.next_shear_rate();
    if (observe && done == run) {
      sim.check_stability();
      d.record(measure(sim));
    }
    st["sc_rate"] = rate;
    const double f = p.steps > 0 ? double(sim.step - first_step) / double(p.steps)
                                 : (sim.strain - first_strain) / p.strain;
    d.set_progress(std::clamp(f, 0.0, 1.0), fmt::format("stress control (rate {:.3g})", rate));
    if (d.end_of_step()) return kExitInterrupted;
  }
  const SummaryStats s = d.summarize(p.steps > 0 ? -1e300 : first_strain + p.warmup_strain,
                                     first_step + p.warmup_steps);
  // Mean shear rate over the same window.
  std::vector<double> rates;
  const std::size_t cr = d.column("shear_rate"), cg = d.column("strain");
  for (const auto& r : d.rows())
    if (r.step >= first_step + p.warmup_steps && (p.steps > 0 || r.values[cg] >= first_strain + p.warmup_strain))
      rates.push_back(r.values[cr]);
  const BlockAverage br = block_average(rates);
  d.finish(s, {{"shear_rate_mean", br.mean}, {"shear_rate_err", br.stderr_}, {"target_stress", p.target_stress}});
  d.print_summary(s);
  if (!d.options().quiet)
    fmt::print("  shear rate = {:.6g} +- {:.2g} (target stress {:g}, Q = {:g})\n", br.mean, br.stderr_,
               p.target_stress, p.Q);
  return 0;
}

}  // namespace granular
