#!/usr/bin/env bash
# scripts/callgrind.sh: instructions per control step from valgrind's callgrind (repeatable on a noisy machine).
# Runs `bench --profile W` for W in control, floor, network, collecting only inside the function that runs the
# workload (set-up excluded), and prints instructions per step, the top functions of the control step (self
# cost) and the inclusive cost per step of its main parts.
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
declare -A stepsOf
for w in control floor network; do
  steps=$(valgrind --tool=callgrind --callgrind-out-file="$out/$w.out" --collect-atstart=no \
            --toggle-collect="${toggle[$w]}" "$bench" --profile "$w" --repeats "$repeats" 2>"$out/$w.log" \
          | awk '/^steps/ {print $2}')
  total=$(callgrind_annotate "$out/$w.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !done {gsub(",", "", $1); print $1; done = 1}')
  stepsOf[$w]=$steps
  perStep[$w]=$(awk -v t="$total" -v s="$steps" 'BEGIN {printf "%.0f", t / s}')
  printf '%-8s %12s instructions over %6s steps = %6s per step\n' "$w" "$total" "$steps" "${perStep[$w]}"
done
awk -v c="${perStep[control]}" -v f="${perStep[floor]}" -v n="${perStep[network]}" \
  'BEGIN {printf "control / (floor + network) = %.3f (instructions)\n", c / (f + n)}'
echo
echo "top functions of the control step (inclusive of nothing: self cost, share of the total):"
callgrind_annotate "$out/control.out" 2>/dev/null | sed -n '/^Ir/,$p' | sed -n '3,27p'
parts() {  # parts() WORKLOAD KEY...: inclusive instructions per step of the first function matching each key
  local w=$1; shift
  local keys; keys=$(IFS='|'; echo "$*")
  callgrind_annotate --inclusive=yes "$out/$w.out" 2>/dev/null |
    awk -v steps="${stepsOf[$w]}" -v list="$keys" '
      BEGIN { n = split(list, keys, "|") }
      {
        for (i = 1; i <= n; ++i) {
          if (!seen[i] && index($0, keys[i]) > 0) {
            v = $1; gsub(",", "", v); seen[i] = 1; name = keys[i]; sub(/\($/, "", name)
            printf "  %-44s %7.0f\n", name, v / steps
          }
        }
      }'
}
echo
echo "parts of the control step (inclusive instructions per step):"
parts control 'b2World::Step(' 'b2World::RayCast(' 'b2Body::SetTransform(' 'controller::step(controller::Controller' \
  'sim::World::Impl::computeReadings(' 'sim::World::Impl::viewContacts(' 'sim::World::Impl::rayMayHit(' 'sim::World::World('
echo "parts of the floor step:"
parts floor 'b2World::Step(' 'b2World::RayCast('
