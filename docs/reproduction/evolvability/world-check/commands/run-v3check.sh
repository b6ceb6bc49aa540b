#!/bin/bash
# The v3 world check (docs/DECISIONS.md, pre-registered): each candidate's L1s evolved as stage 0 (100 generations, the
# layered preset, the v3 default reading), stages 1 and 2 cut to one generation only so that `analyze task --from-job`
# finds the avoidance and learning stages whose lower layers it checks (their own results are not used).

B=/work/main/build/release/apps
while ! grep -q '^done' /tmp/ctest-main.log 2>/dev/null; do sleep 10; done
mkdir -p v3check
for w in W0 W1; do
  case $w in W0) s="";; W1) s="--set world.haltSteps=1000000";; esac
  [ -f out/$w-v3/summary.json ] || $B/evolve/evolve --experiment layered $s --set stages.1.generations=1 --set stages.2.generations=1 --retest-trials 10 --out out/$w-v3 --threads 2 --quiet --no-plot --no-report
  [ -s v3check/$w.json ] || { $B/analyze/analyze task --from-job out/$w-v3 --threads 2 --write-json v3check/$w.json --write-markdown v3check/$w.md > v3check/$w.txt 2>&1; echo "$w rc=$?"; }
done
