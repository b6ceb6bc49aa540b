#!/bin/bash
# Stage-0-only jobs of the pre-registered world check (docs/DECISIONS.md), at main's build.
set -e
E=/work/main/build/release/apps/evolve/evolve
C=/work/study-v3/layered-stage0.json
run() { name=$1; shift; [ -f out/$name/summary.json ] && return 0; nice -n 10 $E --config $C --out out/$name --threads 2 --quiet --no-plot --no-report "$@"; }
run W0
run W1 --set world.haltSteps=1000000
run W2 --set world.obstacleMinSide=4 --set world.obstacleMaxSide=7
run W3 --set world.haltSteps=1000000 --set world.obstacleMinSide=4 --set world.obstacleMaxSide=7
