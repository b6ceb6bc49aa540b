#!/bin/bash
# The three conditions of the pre-registered primary hypotheses (docs/DECISIONS.md), run first, with the exact
# evolve commands `study run assets/studies/evolvability.json --dry-run` prints, into that study's job folders, so
# that `study run assets/studies/evolvability.json --out /work/evo/evolvability` keeps them (complete) and runs the rest.
E=/work/main/build/release/apps/evolve/evolve
S=/work/evo/evolvability
j() { f=$1; shift; [ -f $S/$f/summary.json ] || $E "$@" --out $S/$f --threads 2 --quiet; echo "$f rc=$?"; }
j E5_binary_min_t5 --world calibrated --experiment layered --runs 10 --seed 1 --set 'layoutOptions.conditionalReading="binary"' --set 'ga.aggregation="min"' --set ga.trials=5 --set 'retestAt=[0,5,10,30]'
j E1_min_t5 --world calibrated --experiment monolithic --runs 10 --seed 1 --set 'ga.aggregation="min"' --set ga.trials=5 --set 'retestAt=[0,5,10,30]'
j E4_binary_min_t5 --world calibrated --experiment modularised-learning --runs 10 --seed 1 --set 'layoutOptions.conditionalReading="binary"' --set 'ga.aggregation="min"' --set ga.trials=5 --set 'retestAt=[0,5,10,30]'
j E5_raw_min_t5 --world calibrated --experiment layered --runs 10 --seed 1 --set 'layoutOptions.conditionalReading="raw"' --set 'ga.aggregation="min"' --set ga.trials=5 --set 'retestAt=[0,5,10,30]'
