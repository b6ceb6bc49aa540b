#!/usr/bin/env bash
# tests/apps/run_a_study_check.sh SOURCE BIN SCRATCH: the README's "Run a study" section run verbatim: its plan
# written from the section's ```json block, each line of its ```sh block run as it is in SCRATCH (build/release/apps
# there links to BIN), and the study's page checked.
set -euo pipefail
source="$1"; bin="$2"; scratch="$3"
text="$source/README.md"
rm -rf "$scratch"; mkdir -p "$scratch/build/release"; ln -s "$bin" "$scratch/build/release/apps"
cd "$scratch"
block() { awk -v fence="\`\`\`$1" '/^## / {s = ($0 == "## Run a study")} s && $0 == fence {m = 1; next} m && /^```/ {exit} m {print}' "$text"; }
block json > plan.json
[ -s plan.json ] || { echo "run_a_study_check: no plan in the README's 'Run a study' section" >&2; exit 1; }
[ "$(wc -l < plan.json)" -le 5 ] || { echo "run_a_study_check: the plan has more than five lines" >&2; exit 1; }
while IFS= read -r line; do
  [ -n "$line" ] || continue
  echo "run_a_study_check: \$ $line"
  bash -c "$line" > out.log 2>&1 || { echo "run_a_study_check: failed: $line"; cat out.log; exit 1; }
  cat out.log
done < <(block sh)
[ -f my-study/study.json ] && [ -f my-study/worst_of_5/summary.json ] && [ -f my-study/mean_of_5/summary.json ] &&
  grep -q "worst of 5" my-study/report.html && grep -q "mean of 5" my-study/report.html ||
  { echo "run_a_study_check: the study did not complete" >&2; exit 1; }
grep -q "2 done, 0 started, 0 not started, of 2" out.log 2>/dev/null || build/release/apps/study/study status my-study | grep -q "2 done"
echo "run_a_study_check: the README's study runs verbatim"
