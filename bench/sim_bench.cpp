// granular_bench CONFIG.toml [--set section.key=value ...] [--steps S] [--threads T] [--repeats R]
// Times S SLLOD steps of the config's state (system.initial: random or a file), observing
// at output.series_interval as `granular run` does but writing nothing, and prints one JSON
// object: the median particle-steps per second of R repeats (each from the same state) and
// the memory of the state, neighbour list and contact history as bytes per particle,
// counted from the capacity of their vectors (not the process RSS).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "sim/config/config.hpp"
#include "sim/observe/observables.hpp"
#include "sim/output/state_io.hpp"

int main(int argc, char** argv) {
  CLI::App app{"time the simulator loop and count its memory"};
  std::string config_path;
  std::vector<std::string> sets;
  long long steps = 1000;
  int threads = 1, repeats = 3;
  bool no_sweeps = false;
  int sweep_steps = static_cast<int>(granular::PairForces::kMaxSweepSteps);
  app.add_option("config", config_path, "config file")->required();
  app.add_option("--set", sets, "override a key: section.key=value (repeatable)");
  app.add_option("--steps", steps, "SLLOD steps per repeat");
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--repeats", repeats, "repeats (the median is reported)");
  app.add_flag("--no-sweeps", no_sweeps, "one step per pass over the particles (SimulationParams::band_sweeps off)");
  app.add_option("--sweep-steps", sweep_steps, "most steps per sweep (SimulationParams::sweep_steps)")
      ->check(CLI::Range(2, static_cast<int>(granular::PairForces::kMaxSweepSteps)));
  CLI11_PARSE(app, argc, argv);

  const granular::RunConfig config = granular::load_config(config_path, sets);
  const granular::Simulation initial = config.system.initial == "random"
                                           ? granular::simulation_from_seed(config)
                                           : granular::simulation_from_file(config.system.initial, config);
  const double rate = config.protocol.shear_rate;
  const std::int64_t series = config.output.series_interval;
  std::vector<double> speeds;
  std::size_t state_bytes = 0, list_bytes = 0, scratch_bytes = 0, pairs = 0;
  std::int64_t builds = 0, measurements = 0, sweeps = 0, swept = 0;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    granular::Simulation sim = initial;
    sim.params().threads = threads;
    sim.params().band_sweeps = !no_sweeps;
    sim.params().sweep_steps = sweep_steps;
    sim.refresh_forces(rate, true);
    const std::int64_t builds0 = sim.neighbors().builds(), measurements0 = sim.displacement_measurements();
    const auto t0 = std::chrono::steady_clock::now();
    // As the SLLOD protocol: runs of steps up to the next observation (sllod_steps).
    for (long long s = 0; s < steps;) {
      const long long run = std::min<long long>(steps - s, series - sim.step % series);
      const bool observe = (sim.step + run) % series == 0;
      sim.sllod_steps(rate, run, observe);
      if (observe) (void)granular::measure(sim);
      s += run;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    speeds.push_back(double(steps) * double(sim.particles().size()) / seconds);
    state_bytes = sim.particles().memory_bytes();
    list_bytes = sim.neighbors().memory_bytes();
    scratch_bytes = sim.pair_forces().memory_bytes();
    pairs = sim.neighbors().pair_count();
    builds = sim.neighbors().builds() - builds0;
    measurements = sim.displacement_measurements() - measurements0;
    sweeps = sim.sweeps();
    swept = sim.swept_steps();
  }
  std::vector<double> sorted = speeds;
  std::sort(sorted.begin(), sorted.end());
  const double n = double(initial.particles().size());
  std::printf("{\"N\": %.0f, \"steps\": %lld, \"threads\": %d, \"particle_steps_per_second\": %.6e, \"all\": [",
              n, steps, threads, sorted[sorted.size() / 2]);
  for (std::size_t k = 0; k < speeds.size(); ++k) std::printf("%s%.6e", k ? ", " : "", speeds[k]);
  std::printf("], \"bytes_per_particle\": {\"state\": %.1f, \"neighbour_and_history\": %.1f, \"force_scratch\": %.1f, "
              "\"total\": %.1f}, \"pairs_per_particle\": %.3f, \"list_builds\": %lld, \"displacement_measurements\": %lld, \"sweeps\": %lld, \"swept_steps\": %lld}\n",
              double(state_bytes) / n, double(list_bytes) / n, double(scratch_bytes) / n,
              double(state_bytes + list_bytes + scratch_bytes) / n, double(pairs) / n, static_cast<long long>(builds),
              static_cast<long long>(measurements), static_cast<long long>(sweeps), static_cast<long long>(swept));
  return 0;
}
