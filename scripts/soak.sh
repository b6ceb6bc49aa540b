#!/usr/bin/env bash
# Soak run: one long evolve job of a small configuration with its memory sampled along the way.
# usage: scripts/soak.sh [GENERATIONS [EVOLVE_BINARY]]   (default: 2000, build/release/apps/evolve/evolve)
# Prints generation, resident memory (VmRSS) and the checkpoint's size every ~5% of the run, then the
# growth from the first sample after generation 100 to the end. Writes to build/soak/ (replaced each time).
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
awk -v total="$generations" 'NR == 1 { next }
  { g[NR] = $2; line[NR] = $0; rss[NR] = $3; n = NR }
  END {
    step = total / 20; next_g = 0
    printf "%8s %10s %10s %16s\n", "seconds", "generation", "rss_MB", "checkpoint_MB"
    for (i = 2; i <= n; i++) if (g[i] >= next_g || i == n) {
      split(line[i], f, "\t"); printf "%8s %10d %10.1f %16.2f\n", f[1], f[2], f[3] / 1024, f[4] / 1048576
      next_g = g[i] + step
    }
    for (i = 2; i <= n; i++) if (g[i] >= 100) { first = i; break }
    if (first) printf "soak: rss %.1f MB at generation %d, %.1f MB at generation %d (%+.1f MB)\n",
      rss[first] / 1024, g[first], rss[n] / 1024, g[n], (rss[n] - rss[first]) / 1024
  }' "$samples"
echo "soak: samples in $samples; the job in $out/job"
