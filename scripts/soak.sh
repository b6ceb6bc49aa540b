#!/usr/bin/env bash
# Soak run: one long evolve job of a tiny configuration, with the wall time of a generation (evaluation, breeding
# and every file it writes) and the resident memory taken along the way.
# usage: scripts/soak.sh [GENERATIONS [EVOLVE_BINARY [OUT]]]
#   (defaults: 100000, build/release/apps/evolve/evolve, build/soak; OUT is replaced each time)
# monolithic-phototaxis, 1 run, 4 genomes, 1 trial of 10 steps, 1 thread: a generation is mostly its writes.
# evolve prints one progress line per generation, after the generation's files are written; each line is
# timed as it arrives. At g = 10, 100, 1000, ... and GENERATIONS it prints the mean and median wall time of
# the generations just before g (the last half, at most 100: the median shrugs off a stall of the machine),
# VmRSS, and the sizes of checkpoint.json and generations.csv. Not in CI: 10^5 generations take about 10 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
generations="${1:-100000}"
evolve="${2:-build/release/apps/evolve/evolve}"
out="${3:-build/soak}"
rm -rf "$out"
mkdir -p "$out"
fifo="$out/progress"
mkfifo "$fifo"
"$evolve" --experiment monolithic-phototaxis --runs 1 --population 4 --set ga.elites=1 --trials 1 \
  --generations "$((generations + 100))" --set stages.0.task.steps=10 --threads 1 --no-plot --no-report --out "$out/job" \
  > "$out/stdout" 2> "$fifo" &
pid=$!
run="$out/job/run-000"
targets=()
for ((g = 10; g < generations; g *= 10)); do targets+=("$g"); done
targets+=("$generations")  # the job runs 100 more, so none of these is the stage's last (its re-tests and files)
# The time of each generation's line is kept only inside the windows.
declare -A inWindow
for g in "${targets[@]}"; do
  w=$((g / 2)); ((w > 100)) && w=100
  for ((k = g - w; k <= g; ++k)); do inWindow[$k]=1; done
done
printf '%10s %8s %13s %15s %10s %16s %18s\n' generation window ms_gen_mean ms_gen_median rss_MB checkpoint_bytes \
  generations_csv_MB
declare -A at
n=0
start=$EPOCHREALTIME
at[0]=$start
next=0
while IFS= read -r line; do
  case "$line" in
    run\ *\ gen\ *) ;;
    *) printf '%s\n' "$line" >> "$out/stderr"; continue ;;
  esac
  n=$((n + 1))
  now=$EPOCHREALTIME
  [[ -n "${inWindow[$n]:-}" ]] && at[$n]=$now
  if ((next < ${#targets[@]})) && ((n == targets[next])); then
    g=${targets[next]}
    w=$((g / 2)); ((w > 100)) && w=100
    times=""
    for ((k = g - w; k <= g; ++k)); do times+="${at[$k]} "; done
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)
    ck=$(stat -c %s "$run/checkpoint.json" 2>/dev/null || echo 0)
    csv=$(stat -c %s "$run/generations.csv" 2>/dev/null || echo 0)
    awk -v g="$g" -v times="$times" -v w="$w" -v rss="$rss" -v ck="$ck" -v csv="$csv" 'BEGIN {
      n = split(times, t, " ")
      for (i = 2; i <= n; ++i) d[i - 1] = (t[i] - t[i - 1]) * 1000
      m = n - 1
      for (i = 2; i <= m; ++i) { v = d[i]; for (j = i - 1; j >= 1 && d[j] > v; --j) d[j + 1] = d[j]; d[j + 1] = v }
      median = m % 2 ? d[(m + 1) / 2] : (d[m / 2] + d[m / 2 + 1]) / 2
      printf "%10d %8d %13.3f %15.3f %10.1f %16d %18.2f\n", g, w, (t[n] - t[1]) * 1000 / w, median, rss / 1024, ck, csv / 1048576
    }'
    next=$((next + 1))
  fi
done < "$fifo"
wait "$pid" || { echo "soak: evolve failed:"; cat "$out/stderr"; exit 1; }
awk -v a="$start" -v b="$EPOCHREALTIME" -v n="$n" 'BEGIN { printf "soak: %d generations in %.0f s\n", n, b - a }'
echo "soak: the job in $out/job"
