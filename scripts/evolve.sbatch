#!/bin/bash
# scripts/evolve.sbatch: one evolve job on a Slurm allocation, one MPI rank per node using all its cores.
#   sbatch scripts/evolve.sbatch                                   # layered, 10 runs, /shared/results/layered-JOBID
#   sbatch scripts/evolve.sbatch --experiment NAME --runs N --out DIR  # any other job: the arguments go to evolve
#   sbatch scripts/evolve.sbatch --resume DIR                      # continue a stopped job, on any number of nodes
# sbatch's own options override the lines below (sbatch --nodes=2 --time=1:00:00 scripts/evolve.sbatch ...).
# LE_EVOLVE: the evolve build that every node sees (sbatch passes the environment on).
#SBATCH --job-name=evolve
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
set -euo pipefail
evolve="${LE_EVOLVE:-/shared/le/build/release/apps/evolve/evolve}"
if [ $# -eq 0 ]; then set -- --experiment layered --runs 10 --out "/shared/results/layered-$SLURM_JOB_ID"; fi
# srun does not inherit sbatch's --cpus-per-task (from Slurm 22.05 on, man srun): ask for it again.
exec srun --kill-on-bad-exit=1 --mpi=pmix --cpus-per-task="$SLURM_CPUS_PER_TASK" \
    "$evolve" "$@" --threads "$SLURM_CPUS_PER_TASK"
