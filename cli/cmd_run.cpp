// granular run CONFIG.toml [--set section.key=value ...] [-o OUT.h5] [--threads N] [--quiet]
//               [--sample K]
// With [system] samples = K > 1 it runs the ensemble: one file per sample (ensemble.hpp).
#include <omp.h>

#include <fmt/format.h>

#include "commands.hpp"
#include "sim/config/config.hpp"
#include "sim/protocol/ensemble.hpp"
#include "sim/protocol/protocols.hpp"
#include "sim/protocol/sweep.hpp"
#include "sim/protocol/run_driver.hpp"

namespace {
struct RunArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string output;
  int threads = 0;
  long long sample = -1;
  bool quiet = false, overwrite = false;
};
}  // namespace

void register_run(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "run one simulation from a TOML config");
  run->add_option("config", args->config, "config file (see `granular config --defaults`)")->required();
  run->add_option("--set", args->sets, "override a key: section.key=value (repeatable)");
  run->add_option("-o,--output", args->output, "output H5MD file (default: output.file of the config)");
  run->add_option("--threads", args->threads,
                  "OpenMP threads of the force loop and the SLLOD step (default 1; results are the same bits for the same thread count, and agree with one thread to round-off; see README, Performance)");
  run->add_flag("--quiet", args->quiet, "no progress output");
  run->add_option("--sample", args->sample,
                  "with system.samples = K: run only sample k (0..K-1), e.g. one per cluster job");
  run->add_flag("--overwrite", args->overwrite, "replace an existing output instead of resuming it");
  run->callback([args] {
    granular::cli::g_action = [args]() -> int {
      granular::RunConfig config = granular::load_config(args->config, args->sets);
      granular::RunOptions o;
      o.output = args->output;
      o.threads = args->threads > 0 ? args->threads : 1;
      o.quiet = args->quiet;
      o.overwrite = args->overwrite;
      o.command_line = granular::cli::g_command_line;
      // Refuse a sweep whose rates do not fit before any file is written.
      if (config.protocol.kind == "sweep")
        (void)granular::sweep_points(config.protocol.rate_max, config.protocol.rate_min, config.protocol.step_factor);
      granular::install_stop_handlers();
      const std::int64_t samples = config.system.samples;
      if (args->sample >= samples)
        throw granular::ConfigError(fmt::format("--sample {} is out of range: system.samples = {}", args->sample, samples));
      if (samples > 1 || args->sample >= 0) {
        const std::int64_t first = args->sample >= 0 ? args->sample : 0;
        const std::int64_t last = args->sample >= 0 ? args->sample + 1 : samples;
        return granular::run_ensemble(config, o, first, last);
      }
      granular::RunDriver driver(std::move(config), o);
      if (!driver.prepare()) {
        fmt::print("granular: {} already holds the completed run; nothing to do\n",
                   o.output.empty() ? driver.config().output.file : o.output);
        return 0;
      }
      return granular::run_protocol(driver);
    };
  });
}
