#!/usr/bin/env bash
# Regenerates the seed corpora in tests/fuzz/corpus/ from the presets and tiny evolve jobs.
# usage: tests/fuzz/make-seeds.sh [EVOLVE_BINARY]   (default: build/release/apps/evolve/evolve)
# The checkpoint seeds use the fuzz experiment of fuzz_checkpoint.cpp (keep the settings in step).
set -euo pipefail
cd "$(dirname "$0")/../.."
evolve="${1:-build/release/apps/evolve/evolve}"
corpus=tests/fuzz/corpus
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -rf "$corpus"
mkdir -p "$corpus"/{experiment,setting,controller,layer,checkpoint,manifest,generations,summary,world,layout,study_plan,study}

# experiment: every preset, plus a small file with every optional key.
cp assets/experiments/*.json "$corpus/experiment/"
"$evolve" --experiment merging-connections --set stages.0.stopRule='{"threshold": 0.5, "generations": 3}' \
  --set world.collisionMode=slide --dry-run > "$corpus/experiment/resolved-merging-connections.json"

# setting: first byte picks the preset (fuzz_setting.cpp), then one setting a line.
printf '\000ga.mutationRate=0.02' > "$corpus/setting/mutation-rate"
printf '\001stages.1.task.steps=33\nruns=3' > "$corpus/setting/steps-runs"
printf '\002world.collisionMode=slide\nworld.sensorNoise=0.05' > "$corpus/setting/world"
printf '\003stages.0.retests.0.trials=5\nstages.0.retests.0.lesion=["phototaxis"]' > "$corpus/setting/retest"
printf '\004seed=18446744073709551615' > "$corpus/setting/seed"
printf '\005layoutOptions.l2Hidden=true\nplasticity.activity="mapped"' > "$corpus/setting/layout"
printf '\006stages.0.stopRule={"threshold": 0.9, "generations": 2}' > "$corpus/setting/stop-rule"
printf '\007name=2\nga.aggregation=mean' > "$corpus/setting/string-values"

# controller and layer: the files of tiny jobs of three layouts (Mono-9, L1+L2+L3, connection layers).
tiny=(--runs 1 --population 4 --set ga.elites=2 --trials 1 --generations 1 --threads 1 --quiet --no-plot)
for preset in monolithic layered merging-connections; do
  sets=()
  stages=$("$evolve" --experiment "$preset" --dry-run | python3 -c 'import json,sys; print(len(json.load(sys.stdin)["stages"]))')
  for ((s = 0; s < stages; s++)); do
    sets+=(--set "stages.$s.task.steps=10")
    retests=$("$evolve" --experiment "$preset" --dry-run | python3 -c "import json,sys; print(len(json.load(sys.stdin)['stages'][$s]['retests']))")
    for ((r = 0; r < retests; r++)); do sets+=(--set "stages.$s.retests.$r.trials=1" --set "stages.$s.retests.$r.task.steps=10"); done
  done
  "$evolve" --experiment "$preset" "${tiny[@]}" "${sets[@]}" --out "$work/$preset" > /dev/null
  for f in "$work/$preset"/run-000/stage-*-best.json; do cp "$f" "$corpus/controller/$preset-$(basename "$f")"; done
  for f in "$work/$preset"/run-000/layer-*.json; do cp "$f" "$corpus/layer/$preset-$(basename "$f")"; done
  cp "$work/$preset/manifest.json" "$corpus/manifest/$preset.json"
  cp "$work/$preset/run-000/generations.csv" "$corpus/generations/$preset.csv"
  cp "$work/$preset/summary.json" "$corpus/summary/$preset.json"
done
# generations and summary: also a committed 10-run study folder's, and a stage name the CSV rules quote (evolve
# refuses such a name now; an older folder may hold one).
cp docs/reproduction/data/main/merging-connections/run-000/generations.csv "$corpus/generations/study-merging-connections.csv"
cp docs/reproduction/data/main/merging-connections/summary.json "$corpus/summary/study-merging-connections.json"
python3 - "$corpus/generations" <<'PY'
import re, sys
rows = open(sys.argv[1] + "/monolithic.csv").read().splitlines()
quoted = [rows[0]] + [re.sub(r'^(\d+,\d+,)[^,]*,', r'\1"learn, ""quoted""\n",', row) for row in rows[1:]]
open(sys.argv[1] + "/quoted-stage-name.csv", "w").write("\n".join(quoted) + "\n")
PY
# world, layout and study_plan: the committed files.
cp assets/worlds/*.json "$corpus/world/"
cp assets/layouts/*.json "$corpus/layout/"
cp assets/studies/*.json "$corpus/study_plan/"
# study: plans of conditions (the README's, a grid with every optional key, a fork) and a study.json.
awk '/^## / {s = ($0 == "## Run a study")} s && $0 == "```json" {m = 1; next} m && /^```/ {exit} m {print}' README.md \
  > "$corpus/study/readme-plan.json"
cat > "$corpus/study/grid.json" <<'JSON'
{"format": "layered-evolution-study", "version": 1, "name": "evolvability", "description": "d", "world": "calibrated",
 "runs": 10, "seed": 1, "control": "E1",
 "conditions": [{"label": "E5", "experiment": "layered", "set": ["ga.trials=5"]}, {"label": "E1", "experiment": "monolithic"},
                {"label": "F", "experiment": "x/file.json", "folder": "files/f", "runs": 2},
                {"label": "G", "experiment": "monolithic", "forkFrom": "E1"}],
 "grid": {"layoutOptions.conditionalReading": ["\"raw\"", "\"binary\""]}}
JSON
cat > "$corpus/study/fork.json" <<'JSON'
{"format": "layered-evolution-study", "version": 1, "name": "f",
 "conditions": [{"label": "a", "experiment": "merging"}, {"label": "b", "experiment": "merging-connections", "forkFrom": "a", "folder": "x/b"}]}
JSON
# manifest: also one with base layers and a resume record.
"$evolve" --experiment layered "${tiny[@]}" --base-layers "$work/layered/run-000/layer-phototaxis.json" \
  --set stages.0.task.steps=10 --set stages.0.retests.0.trials=1 --out "$work/based" --stop-after-generations 1 \
  > /dev/null 2>&1 || [ $? -eq 3 ]
"$evolve" --resume "$work/based" --threads 1 --quiet --no-plot --stop-after-generations 1 > /dev/null 2>&1 || [ $? -eq 3 ]
cp "$work/based/manifest.json" "$corpus/manifest/base-layers-resumed.json"

# checkpoint: the fuzz experiment stopped after 1..8 generations (2 a stage, 4 stages) and finished.
fuzzsets=(--runs 1 --population 4 --set ga.elites=2 --trials 1 --generations 2 --threads 1 --quiet --no-plot)
for s in 0 1 2 3; do fuzzsets+=(--set "stages.$s.task.steps=8"); done
for r in 0.0 1.0 1.1 2.0 3.0; do
  fuzzsets+=(--set "stages.${r%.*}.retests.${r#*.}.trials=1" --set "stages.${r%.*}.retests.${r#*.}.task.steps=8")
done
for g in 1 2 3 5 7; do
  "$evolve" --experiment merging-connections "${fuzzsets[@]}" --out "$work/ck-$g" --stop-after-generations "$g" > /dev/null 2>&1 || [ $? -eq 3 ]
  cp "$work/ck-$g/run-000/checkpoint.json" "$corpus/checkpoint/after-$g-generations.json"
done
"$evolve" --experiment merging-connections "${fuzzsets[@]}" --out "$work/ck-all" > /dev/null
cp "$work/ck-all/run-000/checkpoint.json" "$corpus/checkpoint/finished.json"

du -sh "$corpus"/* | sed 's/^/make-seeds: /'
