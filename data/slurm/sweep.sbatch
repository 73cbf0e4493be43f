#!/bin/bash
# A plan on a Slurm cluster: `sbatch data/slurm/sweep.sbatch PLAN.toml DIR`.
# Rank 0 hands out the runs (longest first) and writes DIR/sweep.json; every other rank runs
# one run at a time with --threads = cpus-per-task. Submit the same script again after a
# time-out, a node failure or a scancel: finished runs are skipped, the others resume from
# their checkpoints. DIR must be on a file system all nodes share.
#SBATCH --job-name=granular-sweep
#SBATCH --nodes=2
#SBATCH --ntasks=33                 # 32 workers + rank 0 (which only hands out runs)
#SBATCH --cpus-per-task=1           # OpenMP threads of each run (N >= 4000: try 4)
#SBATCH --time=48:00:00
#SBATCH --signal=TERM@600           # 10 min before the limit: every run writes its checkpoint
#SBATCH --output=granular-sweep-%j.out
set -euo pipefail

PLAN=${1:?usage: sbatch sweep.sbatch PLAN.toml DIR}
DIR=${2:?usage: sbatch sweep.sbatch PLAN.toml DIR}
GRANULAR=${GRANULAR:-$PWD/build/granular}
export OMP_NUM_THREADS=$SLURM_CPUS_PER_TASK

# The cost of what is left, at this node's speed.
"$GRANULAR" plan "$PLAN" -o "$DIR" | tail -n 1

# srun starts the ranks (Debian's Open MPI talks PMIx; use --mpi=pmi2 if your Slurm lacks
# pmix). Inside the allocation `mpirun -n $SLURM_NTASKS --bind-to none` works as well.
srun --mpi=pmix --kill-on-bad-exit=0 "$GRANULAR" sweep "$PLAN" -o "$DIR" --threads "$SLURM_CPUS_PER_TASK"
