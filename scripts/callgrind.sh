#!/usr/bin/env bash
# scripts/callgrind.sh: instructions per control step from valgrind's callgrind (repeatable on a noisy machine).
# Runs `bench --profile W` for W in control, floor, network, collecting only inside the function that runs the
# workload (set-up excluded), and prints instructions per step plus the top functions of the control step.
# Usage: scripts/callgrind.sh [BENCH_BINARY] [REPEATS]   (default build/release/apps/bench/bench, 1 repeat
# = 16000 control steps: 40 LEARN trials of 400 steps).
set -euo pipefail
bench=${1:-build/release/apps/bench/bench}
repeats=${2:-1}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

declare -A toggle=(
  [control]='bench::(anonymous namespace)::runControl*'
  [floor]='bench::runFloor*'
  [network]='bench::(anonymous namespace)::runNetwork*'
)
declare -A perStep
for w in control floor network; do
  steps=$(valgrind --tool=callgrind --callgrind-out-file="$out/$w.out" --collect-atstart=no \
            --toggle-collect="${toggle[$w]}" "$bench" --profile "$w" --repeats "$repeats" 2>"$out/$w.log" \
          | awk '/^steps/ {print $2}')
  total=$(callgrind_annotate "$out/$w.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !done {gsub(",", "", $1); print $1; done = 1}')
  perStep[$w]=$(awk -v t="$total" -v s="$steps" 'BEGIN {printf "%.0f", t / s}')
  printf '%-8s %12s instructions over %6s steps = %6s per step\n' "$w" "$total" "$steps" "${perStep[$w]}"
done
awk -v c="${perStep[control]}" -v f="${perStep[floor]}" -v n="${perStep[network]}" \
  'BEGIN {printf "control / (floor + network) = %.3f (instructions)\n", c / (f + n)}'
echo
echo "top functions of the control step (inclusive of nothing: self cost, share of the total):"
callgrind_annotate "$out/control.out" 2>/dev/null | sed -n '/^Ir/,$p' | sed -n '3,27p'
