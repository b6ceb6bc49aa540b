#!/usr/bin/env bash
# scripts/measure_world.sh: the hand-built measurements of SPEC section 4.4 for one world, with `replay`'s
# reference controllers (500 trials per seed, seeds 1 2 3 unless given), printed as one table. Used for
# docs/WORLDS.md; `analyze task` (the task check) is the fuller tool.
#
#   scripts/measure_world.sh [--bin DIR] [--trials N] [--seeds "1 2 3"] [--random-genomes N] WORLD [--set world.K=V]...
#
# WORLD is a world profile name or file (replay --world). Rows: per seed, mean and worst-of-5 of each controller.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/apps
trials=500
seeds="1 2 3"
genomes=10
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="${2:?}"; shift ;;
    --trials) trials="${2:?}"; shift ;;
    --seeds) seeds="${2:?}"; shift ;;
    --random-genomes) genomes="${2:?}"; shift ;;
    *) break ;;
  esac
  shift
done
world="${1:?usage: measure_world.sh [flags] WORLD [--set world.K=V]...}"; shift
replay="$bin/replay/replay"
[ -x "$replay" ] || { echo "measure_world.sh: $replay not found (build replay first)" >&2; exit 2; }

settings=("$@")
run() {  # TASK OBSTACLES NAME SEED TRIALS
  "$replay" --reference "$3" --task "$1" --obstacles "$2" --trials "$5" --seed "$4" --world "$world" \
    "${settings[@]}" --json | python3 -c 'import json,sys; d=json.load(sys.stdin); print("%.4f %.4f" % (d["mean"], d["worstOf5Mean"]))'
}
printf "world %s %s; %s trials per seed\n" "$world" "${settings[*]}" "$trials"
printf "%-5s %-28s %8s %8s\n" seed measurement mean worst5
for s in $seeds; do
  for spec in "phototaxis 0 follower" "phototaxis 0 stationary" "phototaxis 10 follower" "phototaxis 10 follower-avoid" \
              "phototaxis 10 stationary" "learning 10 learner" "learning 10 ideal-learner" "learning 10 stationary" \
              "learning 10 follower"; do
    read -r task obstacles name <<< "$spec"
    read -r mean worst <<< "$(run "$task" "$obstacles" "$name" "$s" "$trials")"
    printf "%-5s %-28s %8s %8s\n" "$s" "${task:0:5}-$obstacles $name" "$mean" "$worst"
  done
  # Random genomes: genome k of seed s is replay --reference random --seed s*1000+k (also its trials' seed).
  for obstacles in 0 10; do
    total=0
    for k in $(seq 1 "$genomes"); do
      read -r mean worst <<< "$(run phototaxis "$obstacles" random $((s * 1000 + k)) $((trials / genomes)))"
      total=$(python3 -c "print($total + $mean)")
    done
    printf "%-5s %-28s %8s %8s\n" "$s" "photo-$obstacles random x$genomes" "$(python3 -c "print('%.4f' % ($total / $genomes))")" "-"
  done
done
