// granular sweep PLAN.toml -o DIR [--jobs J] [--threads T] [--local | --mpi]
// Runs every run of the plan not yet complete in DIR: on this machine with J worker
// processes, or, started by `mpirun -n K` / `srun`, over K - 1 MPI worker ranks with rank 0
// handing out the runs (farm/farm.hpp). Re-running the command skips finished runs and
// resumes interrupted ones from their checkpoints.
#include "commands.hpp"
#include "farm/farm.hpp"
#include "farm/plan.hpp"

namespace {
struct SweepArgs {
  std::string plan, dir;
  int jobs = 1, threads = 1;
  bool local = false, mpi = false;
};
}  // namespace

void register_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "run a plan: local worker pool, or an MPI task farm under mpirun/srun");
  cmd->add_option("plan", args->plan, "plan file (see `granular plan` and docs/SWEEPS.md)")->required();
  cmd->add_option("-o,--output", args->dir, "sweep directory: one file per run, sweep.json, logs/")->required();
  cmd->add_option("-j,--jobs", args->jobs, "local pool: runs at a time (default 1)")->check(CLI::Range(1, 4096));
  cmd->add_option("--threads", args->threads, "OpenMP threads of each run (default 1)")->check(CLI::Range(1, 4096));
  auto* local = cmd->add_flag("--local", args->local, "never use MPI, even under a launcher");
  cmd->add_flag("--mpi", args->mpi, "use MPI even if no launcher is detected")->excludes(local);
  cmd->callback([args] {
    granular::cli::g_action = [args]() -> int {
      using namespace granular::farm;
      // The whole plan is expanded and every run validated before anything starts; under
      // MPI every rank does it, and only rank 0 reports a bad plan.
      Plan plan;
      try {
        plan = load_plan(args->plan);
      } catch (const std::exception&) {
        if (launched_by_mpi() && launcher_rank() > 0) return 1;
        throw;
      }
      FarmOptions o;
      o.dir = args->dir;
      o.jobs = args->jobs;
      o.threads = args->threads;
      o.mode = args->local ? FarmMode::local : args->mpi ? FarmMode::mpi : FarmMode::automatic;
      o.command_line = granular::cli::g_command_line;
      return run_plan(plan, o);
    };
  });
}
