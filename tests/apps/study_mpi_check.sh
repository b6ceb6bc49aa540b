#!/usr/bin/env bash
# tests/apps/study_mpi_check.sh MPIEXEC STUDY SCRATCH: `mpirun -np 2 study run` spreads a tiny study's jobs over the 2
# ranks (each rank runs its share, each job one evolve process) and writes the files of the one-process study run.
set -euo pipefail
mpiexec="$1"; study="$2"; scratch="$3"
rm -rf "$scratch"; mkdir -p "$scratch"; cd "$scratch"
cat > plan.json <<'JSON'
{"format": "layered-evolution-study", "version": 1, "name": "mpi", "runs": 2,
 "conditions": [{"label": "E1", "experiment": "monolithic", "set": ["ga.population=6", "ga.trials=2"]},
                {"label": "E5", "experiment": "layered", "set": ["ga.population=6", "ga.trials=2"]},
                {"label": "E5 mean", "experiment": "layered", "set": ["ga.population=6", "ga.aggregation=\"mean\""]}]}
JSON
scale=(--generations 2 --retest-trials 5 --no-plot --no-report --quiet)
"$study" run plan.json --out ref --jobs 1 "${scale[@]}" > ref.log 2>&1 || { cat ref.log; exit 1; }
export OMPI_MCA_btl_vader_single_copy_mechanism=none
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$study" run plan.json --out mpi --jobs 1 "${scale[@]}" \
  > mpi.log 2>&1 || { cat mpi.log; exit 1; }
grep -q "study (rank 0): starting" mpi.log && grep -q "study (rank 1): starting" mpi.log ||
  { echo "study_mpi_check: not both ranks ran jobs:"; cat mpi.log; exit 1; }
cmp ref/study.json mpi/study.json
for job in E1 E5 E5_mean; do
  for file in ref/"$job"/summary.json ref/"$job"/run-*/checkpoint.json ref/"$job"/run-*/*best.json; do
    cmp "$file" "mpi/${file#ref/}"
  done
  for file in ref/"$job"/run-*/generations.csv; do
    diff <(sed 's/,[^,]*$//' "$file") <(sed 's/,[^,]*$//' "mpi/${file#ref/}") > /dev/null
  done
done
echo "study_mpi_check: mpirun -np 2 study run gives the one-process study's files"
