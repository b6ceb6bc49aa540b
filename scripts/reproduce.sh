#!/usr/bin/env bash
# scripts/reproduce.sh: the whole reproduction (issue 6) in one command: every experiment of SPEC section 2,
# the sensitivity studies, the re-tests, reference controllers, statistics, figures and generated tables.
#
#   scripts/reproduce.sh [--tiny] [--fresh] [--out DIR] [--docs DIR] [--threads N] [--sensitivity-runs N]
#                        [--no-sensitivity] [--analysis-only] [--bin DIR] [--no-build] [--plan FILE]
#                        [--world NAME|FILE]
#
# The shell only orchestrates: evolution is `study run` (each job an `evolve` folder), figures are `plot`, traces are `replay --trace`, and every
# number of the tables comes from `analyze` (apps/analyze over study/). The jobs, the sensitivity variants and the
# seeds are the study plan's (--plan, default assets/studies/reproduction.json), listed by `analyze study-plan`
# and read by `analyze report`: the shell has no list of its own.
# An output folder that is already complete is kept (so an interrupted regeneration continues where it stopped);
# one that exists but is unfinished is resumed from its checkpoints. --fresh deletes --out first (from scratch).
# Every job runs in the plan's world profile (its "world" key, passed as evolve --world); --world overrides it (the
# manifests record which). The committed reproduction in docs/reproduction is the plan assets/studies/reproduction.json
# (world spec-v2); the study in the calibrated world is assets/studies/calibrated.json.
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
plan=assets/studies/reproduction.json
world=()
usage() { sed -n '4,7p' "$0" | sed 's/^# \{0,3\}//'; }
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
    --plan) plan="${2:?--plan needs a file}"; shift ;;
    --world) world=(--world "${2:?--world needs a profile name or file}"); shift ;;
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
  analyze_scale=(--trials 10 --random-genomes 2 --diagnostic-trials 10)
else
  out="${out:-results/reproduction}"
  docs="${docs:-docs/reproduction}"
  scale=()
  analyze_scale=(--trials 500 --random-genomes 20 --diagnostic-trials 500)
fi

if [ -z "$bin" ]; then
  bin=build/release/apps
  if [ "$build" = 1 ]; then
    cmake --preset release >/dev/null
    cmake --build --preset release -j"${LE_JOBS:-2}" --target evolve replay plot analyze study_app
  fi
fi
evolve="$bin/evolve/evolve"
replay="$bin/replay/replay"
plot="$bin/plot/plot"
analyze="$bin/analyze/analyze"
study="$bin/study/study"
for tool in "$evolve" "$replay" "$plot" "$analyze" "$study"; do
  [ -x "$tool" ] || { echo "reproduce.sh: $tool: not found or not executable (build first, or give --bin)" >&2; exit 2; }
done
[ -f "$plan" ] || { echo "reproduce.sh: --plan $plan: no such file" >&2; exit 2; }
if [ "$fresh" = 1 ]; then rm -rf "$out"; fi
mkdir -p "$out"

# The plan's lines (study/study_plan.h): main / sensitivity jobs in run order, then the traces.
plan_flags=(--out "$out")
if [ "$tiny" = 1 ]; then plan_flags+=(--tiny); fi  # the tiny configuration runs the plan's first two variants
if [ "$sensitivity" = 0 ]; then plan_flags+=(--no-sensitivity); fi
plan_text="$("$analyze" study-plan "$plan" "${plan_flags[@]}")"
mapfile -t plan_lines <<< "$plan_text"

# 1. The main study: every experiment of SPEC section 2 with its preset (SPEC defaults, seed 1, 10 runs).
#    E5 (preset layered) is not run on its own: the merging presets run the same three stages from the same seeds
#    before their merging stage, so E5 is read from main/merging's stages 0-2, and E6b's job takes those three
#    stages over from E6a's (evolve --fork-from: bit for bit what running them again gives, tested). That saves
#    240 million robot steps.
# 2. Sensitivity studies on E1 and E5, one choice at a time (labelled; SPEC section 3 and 7), most informative
#    first: with too little time, the last ones are the ones missing.
# Both are one `study run` of the plan (apps/study): every job an evolve job folder, --threads one-thread jobs side
# by side, a complete folder kept, an unfinished one resumed (so an interrupted regeneration continues).
if [ "$evolve_jobs" = 1 ]; then
  study_flags=(--out "$out" --jobs "$threads" --threads-per-job 1 --no-plot --quiet)
  if [ "$tiny" = 1 ]; then study_flags+=(--tiny-variants "${scale[@]}"); else study_flags+=(--sensitivity-runs "$sens_runs"); fi
  if [ "$sensitivity" = 0 ]; then study_flags+=(--no-sensitivity); fi
  if [ "${#world[@]}" -gt 0 ]; then study_flags+=("${world[@]}"); fi
  "$study" run "$plan" "${study_flags[@]}" --evolve "$evolve"
fi
trace_seed=""
trace_trials=""
for line in "${plan_lines[@]}"; do
  IFS=$'\t' read -r -a fields <<< "$line"
  case "${fields[0]}" in
    main|sensitivity)
      if [ "$evolve_jobs" = 0 ] && ! "$analyze" complete --no-plot "${fields[1]}" >/dev/null 2>&1; then
        echo "== ${fields[1]}: not complete, skipped (--analysis-only)"
      fi ;;
    world) [ "${#world[@]}" -gt 0 ] || world=(--world "${fields[1]}"); echo "== world: ${world[1]}" ;;
    trace) trace_seed="${fields[1]}"; trace_trials="${fields[2]}" ;;
    *) echo "reproduce.sh: analyze study-plan: unexpected line '$line'" >&2; exit 2 ;;
  esac
done
[ -n "$trace_seed" ] || { echo "reproduce.sh: analyze study-plan gave no trace line" >&2; exit 2; }

# 3. Figures, drawn by the project's own plot command from each folder's generations.csv.
for dir in "$out"/main/* "$out"/sensitivity/*; do
  [ -d "$dir" ] || continue
  "$analyze" complete --no-plot "$dir" || continue
  "$plot" "$dir" >/dev/null
done

# 4. The learning-layer analysis (paper 3.2.4): traces of one evolved layer 3, chosen by analyze.
learner="$("$analyze" best-learner "$out/main/merging")"
rm -rf "$out/traces"; mkdir -p "$out/traces"
for (( k = 0; k < trace_trials; ++k )); do
  "$replay" "$learner" --task learning --trials "$trace_trials" --seed "$trace_seed" --trace "$out/traces/trial-$k.csv" --trace-trial "$k" \
    --json > "$out/traces/replay.json"
done

# 5. Re-tests are in each folder's summary.json; analyze adds the reference controllers, the ideal-learner
#    diagnostic, the neutral-drift control and the statistics, and writes the tables and data into --docs.
"$analyze" report --study "$out" --docs "$docs" --plan "$plan" --threads "$threads" --traces "$out/traces" \
  --learner "$learner" "${analyze_scale[@]}" --wall-seconds "$(( $(date +%s) - start ))"

echo "reproduce.sh: done in $(( $(date +%s) - start )) s (output $out, tables $docs)"
