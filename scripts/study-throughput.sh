#!/usr/bin/env bash
# scripts/study-throughput.sh: what running a study's jobs side by side buys (issue 26): a study of 8 one-thread jobs
# (monolithic, 1 run each, 8 seeds) run by `study run` as 2 jobs side by side and as 1 after another, in one call,
# and the ratio of the two wall times (target <= 0.55 on 2 cores). A measurement, not a test: run it on a quiet
# machine.
#
#   scripts/study-throughput.sh [--bin DIR] [--generations N] [--jobs N] [--out DIR]
#
# --bin: the build's apps folder (default build/release/apps); --generations: per job (default 40); --jobs: side by
# side (default 2, the cores it is meant for); --out: scratch folder (default results/study-throughput, replaced).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/apps
generations=40
jobs=2
out=results/study-throughput
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="${2:?--bin needs a folder}"; shift ;;
    --generations) generations="${2:?--generations needs a number}"; shift ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    -h|--help) sed -n '7p' "$0" | sed 's/^# \{0,3\}//'; exit 0 ;;
    *) echo "study-throughput.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
study="$bin/study/study"
[ -x "$study" ] || { echo "study-throughput.sh: $study: not found (build the study_app target, or give --bin)" >&2; exit 2; }
rm -rf "$out"; mkdir -p "$out"
{
  echo '{"format": "layered-evolution-study", "version": 1, "name": "throughput", "runs": 1, "conditions": ['
  for k in 1 2 3 4 5 6 7; do echo "  {\"label\": \"seed-$k\", \"experiment\": \"monolithic\", \"set\": [\"seed=$k\"]},"; done
  echo '  {"label": "seed-8", "experiment": "monolithic", "set": ["seed=8"]}]}'
} > "$out/plan.json"
flags=(--generations "$generations" --retest-trials 50 --threads-per-job 1 --no-plot --no-report --quiet)
seconds() { local t0=$1; echo "$(( $(date +%s%N) - t0 ))" | awk '{printf "%.2f", $1 / 1e9}'; }

load() { cut -d' ' -f1 /proc/loadavg; }
load_before=$(load)
t0=$(date +%s%N)
"$study" run "$out/plan.json" --out "$out/side-by-side" --jobs "$jobs" "${flags[@]}" 2> "$out/side-by-side.log"
parallel=$(seconds "$t0")
t0=$(date +%s%N)
"$study" run "$out/plan.json" --out "$out/one-after-another" --jobs 1 "${flags[@]}" 2> "$out/one-after-another.log"
serial=$(seconds "$t0")
# Both ways, the same results (only the order of the work differs).
for job in "$out"/one-after-another/seed-*; do
  cmp -s "$job/summary.json" "$out/side-by-side/${job##*/}/summary.json" ||
    { echo "study-throughput.sh: ${job##*/}: the two ways differ" >&2; exit 1; }
done
# The load average says whether the cores were the study's: other work on them hides what side by side buys.
awk -v p="$parallel" -v s="$serial" -v j="$jobs" -v c="$(nproc)" -v l0="$load_before" -v l1="$(load)" 'BEGIN {
  printf "study-throughput: 8 one-thread jobs: %d side by side %.2f s, one after another %.2f s: ratio %.3f (target <= 0.55; %d cores, load average %s before, %s after)\n", j, p, s, p / s, c, l0, l1 }'
