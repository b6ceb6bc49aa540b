#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) and runs each for SECONDS.
# usage: scripts/fuzz.sh [SECONDS [TARGET...]]    (default: 60 seconds, every target)
# Fails on any crash, hang (an input taking over 10 s), leak, out-of-memory (2 GB) or sanitizer report;
# the input that did it is saved as build/fuzz/runs/<target>/crash-* (replay: build/fuzz/tests/fuzz/<target> FILE).
# The seed corpora in tests/fuzz/corpus/<target>/ are read, never written: new inputs go to build/fuzz/runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(experiment setting controller layer checkpoint manifest generations summary world layout study_plan study); fi

cmake --preset fuzz -DLE_WARNINGS_AS_ERRORS="${LE_WERROR:-OFF}" >/dev/null
cmake --build --preset fuzz -j"${LE_JOBS:-2}"

failed=()
summary=()
for target in "${targets[@]}"; do
  binary=build/fuzz/tests/fuzz/fuzz_$target
  run=build/fuzz/runs/$target
  rm -rf "$run"
  mkdir -p "$run/corpus"
  echo "fuzz: $target for ${seconds} s"
  status=0
  "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$run/" "$run/corpus" "tests/fuzz/corpus/$target" >"$run/log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$run/log" | tail -1)
  found=$(find "$run" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'leak-*' \
          -o -maxdepth 1 -name 'oom-*' | head -1)
  if [ "$status" -ne 0 ] || [ -n "$found" ] || grep -q "ERROR: \(AddressSanitizer\|LeakSanitizer\|libFuzzer\)\|runtime error:" "$run/log"; then
    failed+=("$target")
    echo "fuzz: $target FAILED (exit $status) ${found:+input: $found}; last lines of $run/log:"
    tail -40 "$run/log"
  fi
  summary+=("$(printf '%-11s %5s s  %10s execs  %5s corpus inputs' "$target" "$seconds" "${execs:-?}" \
    "$(find "$run/corpus" -type f | wc -l)")")
done
printf 'fuzz: %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: no crash, hang, leak or sanitizer report"
