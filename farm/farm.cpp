#include "farm/farm.hpp"

#include <cstdlib>
#include <stdexcept>

namespace granular::farm {

bool launched_by_mpi() {
  // Open MPI's mpirun, MPICH/Hydra and Slurm's srun --mpi=pmi2/pmix set these.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

int launcher_rank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"})
    if (const char* r = std::getenv(v)) return std::atoi(r);
  return 0;
}

bool mpi_available() {
#ifdef GRANULAR_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int run_plan(const Plan& plan, const FarmOptions& options) {
  bool mpi = options.mode == FarmMode::mpi || (options.mode == FarmMode::automatic && launched_by_mpi());
  if (mpi && !mpi_available())
    throw std::runtime_error(options.mode == FarmMode::mpi
                                 ? "this granular was built without MPI (see README: the MPI build)"
                                 : "started by an MPI launcher, but this granular was built without MPI "
                                   "(see README: the MPI build); use `granular sweep` without mpirun");
  return mpi ? run_mpi_farm(plan, options) : run_local_pool(plan, options);
}

}  // namespace granular::farm
