// `granular sweep PLAN -o DIR`: runs every run of a plan that is not complete in DIR, either
// with a local pool of worker processes or, when started by mpirun/srun, over MPI ranks:
// rank 0 hands out the runs longest first and keeps the manifest, every other rank runs
// one run at a time as a child process (worker.hpp) and reports how it ended.
#pragma once
#include <string>

#include "farm/plan.hpp"

namespace granular::farm {

enum class FarmMode { automatic, local, mpi };

struct FarmOptions {
  std::string dir;          // sweep directory: one file per run, sweep.json, logs/
  int jobs = 1;             // local pool: runs at a time
  int threads = 1;          // OpenMP threads of each run
  FarmMode mode = FarmMode::automatic;
  std::string executable;   // the `granular` binary the runs execute (default: this one)
  std::string command_line;
};

// True if this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI/PMIx).
bool launched_by_mpi();
int launcher_rank();  // this process's rank as the launcher's environment gives it (0 if none)
bool mpi_available();  // built with MPI

// Returns the exit status: 0 all runs done, 1 a run failed, 3 interrupted by a signal.
int run_plan(const Plan& plan, const FarmOptions& options);

// The two engines (local_pool.cpp, mpi_farm.cpp).
int run_local_pool(const Plan& plan, const FarmOptions& options);
int run_mpi_farm(const Plan& plan, const FarmOptions& options);

}  // namespace granular::farm
