#!/usr/bin/env bash
# tests/apps/add_a_layer_check.sh: the "add a layer" guide (docs/examples/add-a-layer/README.md) end to end, without
# C++: its layout and experiment files (shown on the page as they are), and its commands as shown (evolve, replay bit
# for bit, lesion, trace, render, report, task check), and a layout mistake refused before anything is written.
#   add_a_layer_check.sh APPS_DIR SCRATCH_DIR
set -euo pipefail
apps=${1:?apps folder}
scratch=${2:?scratch folder}
root=$(cd "$(dirname "$0")/../.." && pwd)
guide=$root/docs/examples/add-a-layer
page=$guide/README.md
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "add_a_layer_check: $*" >&2; exit 1; }

# The guide shows both files verbatim.
for file in unstick.json experiment.json; do
  python3 - "$page" "$guide/$file" <<'PY' || fail "$page does not show docs/examples/add-a-layer/$file as it is"
import sys
page, text = open(sys.argv[1]).read(), open(sys.argv[2]).read()
sys.exit(0 if "```json\n" + text + "```" in page else 1)
PY
done

# The guide's commands as shown (its ```sh block), each with flags appended that make it quick, run from the scratch
# folder (docs/ linked in), so results/unstick, t.csv, t.gif and unstick.html land there.
commands=$(awk '/^```sh$/ {m = 1; next} m && /^```/ {exit} m' "$page")
[ "$(grep -c '^\$B/' <<<"$commands")" = 6 ] || fail "$page does not show its six commands"
ln -s "$root/docs" "$scratch/docs"
B=$apps
step=0
while IFS= read -r line; do
  case "$line" in '$B/'*) ;; *) continue ;; esac
  command=${line%%#*}
  case "$command" in
    *evolve/evolve*) quick="--runs 2 --generations 2 --retest-trials 5 --threads 2" ;;
    *analyze/analyze*) quick="--trials 10 --random-genomes 2 --random-genome-trials 5 --evolvability-genomes 2"
                       quick+=" --evolvability-trials 5 --layouts 10 --mutants 2 --mutant-trials 5 --threads 2" ;;
    *report/report*) quick="--threads 2" ;;
    *) quick="" ;;
  esac
  step=$((step + 1))
  status=0
  (cd "$scratch" && eval "$command $quick") > "$scratch/step-$step.log" 2>&1 || status=$?
  # analyze task exits 1 when the SPEC 4.4 criteria fail, as they do on a tiny run.
  if [ "$status" != 0 ] && ! { [ "$status" = 1 ] && [[ "$command" == *analyze* ]]; }; then
    cat "$scratch/step-$step.log" >&2; fail "exit $status: $line"
  fi
done <<<"$commands"
out=$scratch/results/unstick
grep -q '"name": "unstick"' "$out/manifest.json" || fail "the manifest does not record the layout inline"
[ -f "$out/run-000/layer-unstick.json" ] || fail "no layer-unstick.json"
head -1 "$scratch/t.csv" | grep -q "unstick_out2" || fail "the trace has no unstick_out2 column"
[ -s "$scratch/t.gif" ] || fail "no render"
grep -q "unstick" "$scratch/unstick.html" || fail "the report does not name the new layer"
grep -q "hand-built L1+L2+unstick without 'unstick'" "$scratch/step-6.log" || fail "analyze task has no baseline of the stack"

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
