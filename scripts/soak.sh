#!/usr/bin/env bash
# Soak run: one long evolve job of a small configuration with its memory sampled along the way.
# usage: scripts/soak.sh [GENERATIONS [EVOLVE_BINARY]]   (default: 2000, build/release/apps/evolve/evolve)
# Samples resident memory (VmRSS), the generation reached and the checkpoint's size every 0.5 s into
# build/soak/memory.tsv and prints a table per 10% of the run. Writes to build/soak/ (replaced each time).
set -euo pipefail
cd "$(dirname "$0")/.."
generations="${1:-2000}"
evolve="${2:-build/release/apps/evolve/evolve}"
out=build/soak
rm -rf "$out"
mkdir -p "$out"
"$evolve" --experiment monolithic-phototaxis --runs 1 --population 10 --set ga.elites=3 --trials 2 \
  --generations "$generations" --set stages.0.task.steps=50 --threads 2 --quiet --no-plot --out "$out/job" \
  > "$out/stdout" 2> "$out/stderr" &
pid=$!
csv="$out/job/run-000/generations.csv"
samples="$out/memory.tsv"
printf 'seconds\tgeneration\trss_kb\tcheckpoint_bytes\n' > "$samples"
start=$(date +%s.%N)
while kill -0 "$pid" 2>/dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
  rows=$( { wc -l < "$csv"; } 2>/dev/null || echo 1)
  size=$(stat -c %s "$out/job/run-000/checkpoint.json" 2>/dev/null || echo 0)
  now=$(date +%s.%N)
  elapsed=$(awk -v a="$now" -v b="$start" 'BEGIN { printf "%.1f", a - b }')
  [ -n "$rss" ] && printf '%s\t%d\t%s\t%s\n' "$elapsed" "$((rows - 1))" "$rss" "$size" >> "$samples"
  sleep 0.5
done
wait "$pid" || { echo "soak: evolve failed:"; cat "$out/stderr"; exit 1; }
# Per 10% of the run: the lowest and highest sample (the highest catch the checkpoint being built and
# written, which grows with the run's history), then the lows of the first and last tenth compared.
awk -v total="$generations" 'NR == 1 { next }
  { w = int($2 * 10 / total); if (w > 9) w = 9
    if (!(w in lo) || $3 < lo[w]) lo[w] = $3; if ($3 > hi[w]) hi[w] = $3
    ck[w] = $4; n[w]++; last = w }
  END {
    printf "%-13s %8s %12s %12s %16s\n", "generations", "samples", "rss_min_MB", "rss_max_MB", "checkpoint_MB"
    for (w = 0; w <= last; w++) if (n[w])
      printf "%5d-%-7d %8d %12.1f %12.1f %16.2f\n", w * total / 10, (w + 1) * total / 10, n[w], lo[w] / 1024, hi[w] / 1024, ck[w] / 1048576
    printf "soak: lowest rss %.1f MB in the first tenth, %.1f MB in the last (%+.1f MB); highest %.1f and %.1f MB\n",
      lo[0] / 1024, lo[last] / 1024, (lo[last] - lo[0]) / 1024, hi[0] / 1024, hi[last] / 1024
  }' "$samples"
echo "soak: samples in $samples; the job in $out/job"
