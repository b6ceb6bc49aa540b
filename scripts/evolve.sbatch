#!/bin/bash
# scripts/evolve.sbatch: one evolve job on a Slurm allocation, one MPI rank per node using all its cores.
#   sbatch scripts/evolve.sbatch                                   # layered, 10 runs, /shared/results/layered-JOBID
#   sbatch scripts/evolve.sbatch --experiment NAME --runs N --out DIR  # any other job: the arguments go to evolve
#   sbatch scripts/evolve.sbatch --resume DIR                      # continue a stopped job, on any number of nodes
#   sbatch scripts/evolve.sbatch --study PLAN --out DIR            # a study (study run): its jobs spread over the
#                                                                  # nodes, one-thread jobs on every core; again: resumes
# sbatch's own options override the lines below (sbatch --nodes=2 --time=1:00:00 scripts/evolve.sbatch ...).
# LE_EVOLVE: the evolve build that every node sees (sbatch passes the environment on); `study` is beside it.
#SBATCH --job-name=evolve
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
set -euo pipefail
evolve="${LE_EVOLVE:-/shared/le/build/release/apps/evolve/evolve}"
if [ $# -eq 0 ]; then set -- --experiment layered --runs 10 --out "/shared/results/layered-$SLURM_JOB_ID"; fi
# srun does not inherit sbatch's --cpus-per-task (from Slurm 22.05 on, man srun): ask for it again.
if [ "$1" = --study ]; then
  # One task per node, each running its share of the study's jobs (no MPI needed: jobs are independent).
  shift
  exec srun --kill-on-bad-exit=1 --cpus-per-task="$SLURM_CPUS_PER_TASK" "${evolve%/evolve/evolve}/study/study" \
      run "$@" --evolve "$evolve" --jobs "$SLURM_CPUS_PER_TASK" --quiet
fi
exec srun --kill-on-bad-exit=1 --mpi=pmix --cpus-per-task="$SLURM_CPUS_PER_TASK" \
    "$evolve" "$@" --threads "$SLURM_CPUS_PER_TASK"
