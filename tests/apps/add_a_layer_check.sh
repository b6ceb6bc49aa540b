#!/usr/bin/env bash
# tests/apps/add_a_layer_check.sh: the README's "add a layer" guide, end to end, without C++: its layout and
# experiment files (shown in the README as they are) evolved, replayed bit for bit, lesioned, traced, rendered,
# reported and task-checked, and a layout mistake refused before anything is written.
#   add_a_layer_check.sh APPS_DIR SCRATCH_DIR
set -euo pipefail
apps=${1:?apps folder}
scratch=${2:?scratch folder}
root=$(cd "$(dirname "$0")/../.." && pwd)
guide=$root/docs/examples/add-a-layer
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "add_a_layer_check: $*" >&2; exit 1; }

# The README shows both files verbatim.
for file in unstick.json experiment.json; do
  python3 - "$root/README.md" "$guide/$file" <<'PY' || fail "README.md does not show docs/examples/add-a-layer/$file as it is"
import sys
readme, text = open(sys.argv[1]).read(), open(sys.argv[2]).read()
sys.exit(0 if "```json\n" + text + "```" in readme else 1)
PY
done

out=$scratch/unstick
"$apps/evolve/evolve" --config "$guide/experiment.json" --out "$out" --runs 2 --generations 2 --retest-trials 5 \
  --threads 2 > "$scratch/evolve.log" 2>&1 || { cat "$scratch/evolve.log" >&2; fail "evolve failed"; }
grep -q '"name": "unstick"' "$out/manifest.json" || fail "the manifest does not record the layout inline"
[ -f "$out/run-000/layer-unstick.json" ] || fail "no layer-unstick.json"
"$apps/replay/replay" "$out/run-000/best.json" > "$scratch/replay.log" || fail "replay did not reproduce best.json"
"$apps/replay/replay" "$out/run-000/best.json" --trials 5 --lesion unstick > "$scratch/lesion.log" || fail "--lesion unstick"
"$apps/replay/replay" "$out/run-000/best.json" --trace "$scratch/t.csv" --render "$scratch/t.svg" > "$scratch/trace.log" ||
  fail "--trace/--render"
head -1 "$scratch/t.csv" | grep -q "unstick_out2" || fail "the trace has no unstick_out2 column"
[ -s "$scratch/t.svg" ] || fail "no render"
"$apps/report/report" "$out" -o "$scratch/unstick.html" > "$scratch/report.log" || fail "report"
grep -q "unstick" "$scratch/unstick.html" || fail "the report does not name the new layer"
"$apps/analyze/analyze" task --config "$guide/experiment.json" --evolved "$out/run-000/stage-2-best.json" --trials 10 \
  --random-genomes 2 --random-genome-trials 5 --evolvability-genomes 2 --evolvability-trials 5 --layouts 10 \
  --mutants 2 --mutant-trials 5 --threads 2 > "$scratch/task.txt" || [ $? = 1 ] || fail "analyze task"  # 1: criteria fail
grep -q "hand-built L1+L2+unstick without 'unstick'" "$scratch/task.txt" || fail "analyze task has no baseline of the stack"

# A mistake in the layout: refused naming the layer and field, nothing written.
sed 's/"ir.left", "ir.right", "stable"/"ir.left", "avoidance.x", "stable"/' "$guide/unstick.json" > "$scratch/bad.json"
sed 's/"unstick.json"/"bad.json"/' "$guide/experiment.json" > "$scratch/bad-experiment.json"
set +e
"$apps/evolve/evolve" --config "$scratch/bad-experiment.json" --out "$scratch/bad" > "$scratch/bad.log" 2>&1
status=$?
set -e
[ "$status" = 2 ] || fail "a bad layout exited $status, expected 2"
grep -q "stages\[2\].layout: .*bad.json: layer 'unstick' input 1: 'avoidance.x': reads lower layer 'avoidance'" \
  "$scratch/bad.log" || { cat "$scratch/bad.log" >&2; fail "the message does not name the file, layer and input"; }
[ ! -e "$scratch/bad" ] || fail "a refused job wrote its folder"
echo "add a layer: the guide runs end to end"
