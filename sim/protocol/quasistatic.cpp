#include "sim/protocol/quasistatic.hpp"

#include <cmath>
#include <fmt/format.h>

#include "sim/protocol/relaxation.hpp"

namespace granular {
namespace {
// Observables of the relaxed state from the contact sums of the last relaxation step (FIRE
// computes its forces outside the simulator's own step, so its sums come from relax_step).
Observables measure_relaxed(const Simulation& sim, const ContactSums& s) {
  Observables o = measure(sim);
  const double V = sim.box().area();
  o.shear_stress = -s.virial_xy / V;                         // paper Eq. (1)
  o.pressure = (s.virial_xx + s.virial_yy) / (2.0 * V);      // paper Eq. (2)
  o.elastic_energy = s.elastic_energy;
  o.tangential_energy = s.tangential_energy;
  o.contacts = s.contacts;
  const auto n = sim.particles().size();
  o.coordination_number = n ? 2.0 * double(s.contacts) / double(n) : 0.0;
  return o;
}
}  // namespace

int run_quasistatic(RunDriver& d) {
  const auto& p = d.config().protocol;
  Simulation& sim = d.sim();
  const RelaxMethod method = p.relax == "fire" ? RelaxMethod::fire : RelaxMethod::damped;
  const double d_gamma = p.strain_step;
  // "paper": the kinetic-energy test alone (docs/PROTOCOLS.md shows what it does to S).
  const double force_tolerance = p.qs_variant == "paper" ? 0.0 : p.force_tolerance;
  const auto total = static_cast<std::int64_t>(std::llround(p.strain / d_gamma));
  const std::int64_t every = d.config().output.series_interval;
  auto& st = d.protocol_state;
  // Progress: strain steps done, whether a relaxation is under way, and relaxation totals.
  auto k = static_cast<std::int64_t>(st["qs_steps_done"]);
  bool relaxing = st["qs_relaxing"] != 0.0;
  auto relax_total = static_cast<std::int64_t>(st["qs_relax_steps_total"]);
  auto relax_max = static_cast<std::int64_t>(st["qs_relax_steps_max"]);
  auto unconverged = static_cast<std::int64_t>(st["qs_unconverged"]);
  RelaxState rs;
  rs.load(st);
  // The energy balance of SLLOD (shear work = dissipation + stored change) does not apply:
  // the affine steps do work outside the equations of motion.
  sim.track_energy = false;
  while (k < total) {
    if (!relaxing) {
      sim.affine_strain(d_gamma);
      // The springs take the jump as a step of SL would (docs/MODEL.md section 4.2), then the
      // forces at the strained positions with those springs.
      sim.load_affine_springs(d_gamma);
      sim.refresh_forces(0.0, false);
      rs.start(sim.params().dt);
      relaxing = true;
    }
    // Only the relaxation of a strain step that is recorded gathers the observables.
    const bool recorded = (k + 1) % every == 0 || k + 1 == total;
    const ContactSums sums = relax_step(sim, method, rs, recorded);
    const bool done = relaxed(sim.particles(), method, rs, p.energy_threshold, force_tolerance);
    if (done || rs.steps >= p.relax_max_steps) {
      if (!done) ++unconverged;
      relax_total += rs.steps;
      relax_max = std::max(relax_max, rs.steps);
      relaxing = false;
      ++k;
      if (recorded) {
        sim.check_stability();
        d.record(measure_relaxed(sim, sums));
      }
    }
    st["qs_steps_done"] = double(k);
    st["qs_relaxing"] = relaxing ? 1.0 : 0.0;
    st["qs_relax_steps_total"] = double(relax_total);
    st["qs_relax_steps_max"] = double(relax_max);
    st["qs_unconverged"] = double(unconverged);
    rs.save(st);
    d.set_progress(double(k) / double(total), fmt::format("quasistatic ({})", p.relax));
    if (d.end_of_step()) return kExitInterrupted;
  }
  const SummaryStats s = d.summarize(p.warmup_strain);
  const double mean_relax = k > 0 ? double(relax_total) / double(k) : 0.0;
  d.finish(s, {{"strain_steps", double(k)},
               {"relax_steps_mean", mean_relax},
               {"relax_steps_max", double(relax_max)},
               {"relax_unconverged", double(unconverged)}});
  d.print_summary(s);
  if (!d.options().quiet)
    fmt::print("  relaxation ({}): {:.4g} steps per strain step (max {}), {} not below E_th within {} steps\n",
               p.relax, mean_relax, relax_max, unconverged, p.relax_max_steps);
  return 0;
}

}  // namespace granular
