#!/bin/bash
# The v2 (hand-built) criteria on the candidate worlds W1-W3, decision seeds 2026-2028 (docs/DECISIONS.md, pre-registered).
A=/work/main/build/release/apps/analyze/analyze
mkdir -p v2check
for w in W1 W2 W3; do
  case $w in
    W1) s="--set world.haltSteps=1000000";;
    W2) s="--set world.obstacleMinSide=4 --set world.obstacleMaxSide=7";;
    W3) s="--set world.haltSteps=1000000 --set world.obstacleMinSide=4 --set world.obstacleMaxSide=7";;
  esac
  for seed in 2026 2027 2028; do
    [ -s v2check/$w-$seed.txt ] && continue
    nice -n 10 $A task --experiment layered --world calibrated $s --seed $seed --threads 2 > v2check/$w-$seed.txt 2> v2check/$w-$seed.err
    echo "$w $seed rc=$?"
  done
done
