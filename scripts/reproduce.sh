#!/usr/bin/env bash
# scripts/reproduce.sh: the whole reproduction (issue 6) in one command: every experiment of SPEC section 2,
# the sensitivity studies, the re-tests, reference controllers, statistics, figures and generated tables.
#
#   scripts/reproduce.sh [--tiny] [--fresh] [--out DIR] [--docs DIR] [--threads N] [--sensitivity-runs N]
#                        [--no-sensitivity] [--analysis-only] [--bin DIR] [--no-build]
#
# The shell only orchestrates: evolution is `evolve`, figures are `plot`, traces are `replay --trace`, and every
# number of the tables comes from `analyze` (apps/analyze over evolution/reproduction.h).
# An output folder that is already complete is kept (so an interrupted regeneration continues where it stopped);
# one that exists but is unfinished is resumed from its checkpoints. --fresh deletes --out first (from scratch).
# --analysis-only starts no evolve job: figures, traces and tables from the complete folders in --out (sensitivity
# variants whose folders are missing or unfinished are left out of the tables).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)

tiny=0
fresh=0
out=""
docs=""
threads=2
sens_runs=10
sensitivity=1
evolve_jobs=1
bin=""
build=1
usage() { sed -n '4,6p' "$0" | sed 's/^# \{0,3\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --tiny) tiny=1 ;;
    --fresh) fresh=1 ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    --docs) docs="${2:?--docs needs a folder}"; shift ;;
    --threads) threads="${2:?--threads needs a number}"; shift ;;
    --sensitivity-runs) sens_runs="${2:?--sensitivity-runs needs a number}"; shift ;;
    --no-sensitivity) sensitivity=0 ;;
    --analysis-only) evolve_jobs=0 ;;
    --bin) bin="${2:?--bin needs a folder}"; shift ;;
    --no-build) build=0 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "reproduce.sh: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done
case "$threads" in ''|*[!0-9]*) echo "reproduce.sh: --threads $threads: expected a positive integer" >&2; exit 2 ;; esac
case "$sens_runs" in ''|*[!0-9]*) echo "reproduce.sh: --sensitivity-runs $sens_runs: expected a positive integer" >&2; exit 2 ;; esac
[ "$threads" -ge 1 ] || { echo "reproduce.sh: --threads $threads: expected >= 1" >&2; exit 2; }
[ "$sens_runs" -ge 1 ] || { echo "reproduce.sh: --sensitivity-runs $sens_runs: expected >= 1" >&2; exit 2; }

if [ "$tiny" = 1 ]; then
  out="${out:-results/reproduction-tiny}"
  docs="${docs:-$out/docs}"
  # Few generations, 2 runs, a small population and short re-tests: the same pipeline in seconds.
  scale=(--runs 2 --generations 2 --population 10 --retest-trials 10)
  sens_scale=(--runs 2 --generations 2 --population 10 --retest-trials 10)
  analyze_scale=(--trials 10 --random-genomes 2 --diagnostic-trials 10)
else
  out="${out:-results/reproduction}"
  docs="${docs:-docs/reproduction}"
  scale=()
  sens_scale=(--runs "$sens_runs")
  analyze_scale=(--trials 500 --random-genomes 20 --diagnostic-trials 500)
fi

if [ -z "$bin" ]; then
  bin=build/release/apps
  if [ "$build" = 1 ]; then
    cmake --preset release >/dev/null
    cmake --build --preset release -j"${LE_JOBS:-2}" --target evolve replay plot analyze
  fi
fi
evolve="$bin/evolve/evolve"
replay="$bin/replay/replay"
plot="$bin/plot/plot"
analyze="$bin/analyze/analyze"
for tool in "$evolve" "$replay" "$plot" "$analyze"; do
  [ -x "$tool" ] || { echo "reproduce.sh: $tool: not found or not executable (build first, or give --bin)" >&2; exit 2; }
done
if [ "$fresh" = 1 ]; then rm -rf "$out"; fi
mkdir -p "$out"

# evolve_one DIR ARGS...: run one job into DIR, keep it if complete, resume it if unfinished.
evolve_one() {
  local dir="$1"; shift
  if [ -f "$dir/summary.json" ] && "$analyze" complete "$dir" >/dev/null 2>&1; then
    echo "== $dir: complete, kept"
    return
  fi
  if [ "$evolve_jobs" = 0 ]; then
    echo "== $dir: not complete, skipped (--analysis-only)"
    return
  fi
  local t0; t0=$(date +%s)
  local log="$out/logs/$(echo "${dir#"$out"/}" | tr / _).log"
  mkdir -p "$out/logs"
  if [ -f "$dir/manifest.json" ]; then
    echo "== $dir: resuming (log $log)"
    "$evolve" --resume "$dir" --threads "$threads" --quiet --no-plot >> "$log"
  else
    echo "== $dir: evolve $* (log $log)"
    "$evolve" "$@" --out "$dir" --threads "$threads" --quiet --no-plot --force > "$log"
  fi
  echo "   $dir: $(( $(date +%s) - t0 )) s"
}

# 1. The main study: every experiment of SPEC section 2 with its preset (SPEC defaults, seed 1, 10 runs).
#    E5 (preset layered) is not run on its own: the merging presets run the same three stages from the same seeds
#    before their merging stage, so E5 is read from main/merging's stages 0-2, and E6b's job takes those three
#    stages over from E6a's (evolve --fork-from: bit for bit what running them again gives, tested). That saves
#    240 million robot steps.
experiments=(monolithic monolithic-biased monolithic-phototaxis-obstacles monolithic-phototaxis incremental
             modularised modularised-learning merging)
for name in "${experiments[@]}"; do
  evolve_one "$out/main/$name" --experiment "$name" "${scale[@]}"
done
evolve_one "$out/main/merging-connections" --experiment merging-connections --fork-from "$out/main/merging" "${scale[@]}"

# 2. Sensitivity studies on E1 and E5, one choice at a time (labelled; SPEC section 3 and 7).
variants=(  # most informative first: with too little time, the last ones are the ones missing
  "collision-halt|--set world.haltSteps=1000000"
  "aggregation-mean|--set ga.aggregation=\"mean\""
  "occlusion-off|--set world.lightOcclusion=false"
  "activity-mapped|--set plasticity.activity=\"mapped\""
  "mutation-0.01|--mutation-rate 0.01"
  "mutation-0.1|--mutation-rate 0.1"
  "mutation-0.02|--mutation-rate 0.02"
)
# The tiny configuration runs two variants: enough to exercise the path, quick enough for ctest.
if [ "$tiny" = 1 ]; then variants=("${variants[@]:0:2}"); fi
if [ "$sensitivity" = 1 ]; then
  for variant in "${variants[@]}"; do
    label="${variant%%|*}"
    read -r -a flags <<< "${variant#*|}"
    for name in monolithic layered; do
      evolve_one "$out/sensitivity/$name-$label" --experiment "$name" "${sens_scale[@]}" "${flags[@]}"
    done
  done
fi

# 3. Figures, drawn by the project's own plot command from each folder's generations.csv.
for dir in "$out"/main/* "$out"/sensitivity/*; do
  [ -d "$dir" ] || continue
  "$analyze" complete "$dir" || continue
  "$plot" "$dir" >/dev/null
done

# 4. The learning-layer analysis (paper 3.2.4): traces of one evolved layer 3, chosen by analyze.
learner="$("$analyze" best-learner "$out/main/merging")"
rm -rf "$out/traces"; mkdir -p "$out/traces"
for k in 0 1 2 3 4 5 6 7 8 9; do
  "$replay" "$learner" --task learning --trials 10 --seed 2026 --trace "$out/traces/trial-$k.csv" --trace-trial "$k" \
    --json > "$out/traces/replay.json"
done

# 5. Re-tests are in each folder's summary.json; analyze adds the reference controllers, the ideal-learner
#    diagnostic, the neutral-drift control and the statistics, and writes the tables and data into --docs.
"$analyze" report --study "$out" --docs "$docs" --threads "$threads" --traces "$out/traces" \
  --learner "$learner" "${analyze_scale[@]}" --wall-seconds "$(( $(date +%s) - start ))"

echo "reproduce.sh: done in $(( $(date +%s) - start )) s (output $out, tables $docs)"
