#!/usr/bin/env bash
# tests/cluster/slurm_test.sh EVOLVE SCRATCH: the Slurm commands of docs/MPI.md on a one-node Slurm started here.
# Starts munged, slurmctld and slurmd of its own (a private slurm.conf, munge key and ports; no cgroups),
# then checks that (a) scripts/evolve.sbatch, the script docs/MPI.md shows, under sbatch, (b) srun -n 2 --mpi=pmix
# evolve, and (c) a job scancel-led after its first checkpoints and resumed with the same script give the files
# of `evolve --threads 1`, bit for bit (generations.csv without its seconds column), and (d) that the script's --study
# runs a tiny study's jobs over the tasks with the files of a one-process `study run`. Stops every daemon on exit.
# Exit 77 (ctest: skipped) with "SKIPPED: slurm cannot start here: REASON" where Slurm cannot start, unless
# LE_REQUIRE_SLURM=1 (CI), which makes that a failure.
#   tests/cluster/slurm_test.sh --check-docs   only checks that docs/MPI.md shows scripts/evolve.sbatch verbatim
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
sbatch_script="$source_dir/scripts/evolve.sbatch"
started=$SECONDS

say() { echo "slurm_test: [$((SECONDS - started)) s] $*"; }
fail() { echo "slurm_test: FAILED: $*" >&2; exit 1; }

# The docs/MPI.md block after the marker line, between its ```sh fence and the closing fence.
check_docs() {
  local shown
  shown="$(awk '/^<!-- scripts\/evolve.sbatch, verbatim/ {m = 1; next}
                m == 1 && /^```/ {m = 2; next}
                m == 2 && /^```/ {exit}
                m == 2 {print}' "$source_dir/docs/MPI.md")"
  [ -n "$shown" ] || fail "docs/MPI.md has no '<!-- scripts/evolve.sbatch, verbatim' block"
  if [ "$shown" != "$(cat "$sbatch_script")" ]; then
    diff <(echo "$shown") "$sbatch_script" | head -20 >&2 || true
    fail "docs/MPI.md's sbatch script differs from scripts/evolve.sbatch (above: < docs/MPI.md, > file)"
  fi
  echo "slurm_test: docs/MPI.md shows scripts/evolve.sbatch verbatim"
}
if [ "${1:-}" = "--check-docs" ]; then check_docs; exit 0; fi

evolve="$(realpath "$1")"; scratch="$2"
check_docs

skip() {
  if [ "${LE_REQUIRE_SLURM:-0}" = 1 ]; then fail "slurm cannot start here (LE_REQUIRE_SLURM=1): $*"; fi
  echo "SKIPPED: slurm cannot start here: $*"
  exit 77
}
for tool in munged mungekey munge unmunge slurmctld slurmd sbatch srun scancel scontrol sinfo; do
  command -v "$tool" >/dev/null || skip "$tool not found (scripts/install-deps.sh installs slurm-wlm and munge)"
done

# Not inside someone else's allocation: the outer job's SLURM_* variables would reach our sbatch and srun.
while read -r name; do unset "$name"; done < <(env | sed -n 's/^\(SLURM_[A-Z_]*\)=.*/\1/p')
# Containers without ptrace rights refuse Open MPI's cross-memory attach (as in mpi_cli_test; a precaution:
# this machine passes without it).
export OMPI_MCA_btl_vader_single_copy_mechanism=none

# The daemons' files under /tmp (socket paths must stay short); munged checks that its socket's folders are
# not writable by others and its key folder private.
daemons="$(mktemp -d /tmp/le-slurm.XXXXXX)"
readonly daemons
chmod 755 "$daemons"
pids=()       # munged, slurmctld, slurmd
ref_long=""   # the background reference job
cleanup() {
  local status=$?
  set +e  # every step of the clean-up runs, whatever fails
  # A failure mid-job: end this cluster's jobs (SLURM_CONF: ours only) and the reference before the daemons.
  if [ "$status" -ne 0 ] && [ -n "${SLURM_CONF:-}" ]; then
    scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  if [ -n "$ref_long" ]; then kill "$ref_long" 2>/dev/null || true; fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$daemons"/*.log; do [ -s "$log" ] && { echo "--- $log (last lines)"; tail -15 "$log"; }; done >&2
  fi
  if [[ "$daemons" == /tmp/le-slurm.* ]]; then rm -rf "$daemons"; fi
  exit "$status"
}
trap cleanup EXIT

# Two free TCP ports from a start that differs between concurrent runs (a refused connection: nobody listens).
free_port() {
  local port=$1
  while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
  echo "$port"
}
ctld_port="$(free_port $((20000 + ($$ % 4000) * 2)))"
slurmd_port="$(free_port $((ctld_port + 1)))"

mkdir -m 700 "$daemons/munge-key"
mkdir -m 755 "$daemons/munge" "$daemons/spool" "$daemons/ctld"
mungekey --create --keyfile="$daemons/munge-key/munge.key" 2>"$daemons/mungekey.log" || skip "mungekey failed: $(cat "$daemons/mungekey.log")"
munged --foreground --key-file="$daemons/munge-key/munge.key" --socket="$daemons/munge/socket" \
  --pid-file="$daemons/munge/munged.pid" --log-file="$daemons/munged.log" --seed-file="$daemons/munge/seed" \
  >>"$daemons/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$daemons/munge/socket" ] && break; sleep 0.1; done
munge --socket="$daemons/munge/socket" --no-input 2>/dev/null | unmunge --socket="$daemons/munge/socket" >/dev/null 2>&1 ||
  skip "munged does not start or does not answer: $(tail -1 "$daemons/munged.log" 2>/dev/null)"

user="$(id -un)"
export SLURM_CONF="$daemons/slurm.conf"
# One node of 4 CPUs (config_overrides: whatever the machine has), tracked by /proc, no cgroups, no accounting.
cat >"$SLURM_CONF" <<EOF
ClusterName=le-test
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$daemons/munge/socket
StateSaveLocation=$daemons/ctld
SlurmdSpoolDir=$daemons/spool
SlurmctldPidFile=$daemons/slurmctld.pid
SlurmdPidFile=$daemons/slurmd.pid
SlurmctldLogFile=$daemons/slurmctld.log
SlurmdLogFile=$daemons/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
KillWait=5
# Job ids of their own: the PMIx plugin names folders in /tmp after them, as a concurrent run of this test would.
FirstJobId=$(((ctld_port - 19999) * 1000))
NodeName=le-node NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=le Nodes=le-node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" >"$daemons/slurmctld.out" 2>&1 &  # -D: logs to stderr too
pids+=($!)
slurmd -D -N le-node -f "$SLURM_CONF" >"$daemons/slurmd.out" 2>&1 &
pids+=($!)
node=""
for _ in $(seq 150); do
  node="$(sinfo -h -n le-node -o %T 2>/dev/null || true)"
  [ "$node" = idle ] && break
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || skip "a daemon exited: $(tail -q -n 3 "$daemons"/slurm*.out | tr '\n' ' ')"; done
  sleep 0.2
done
[ "$node" = idle ] || skip "the node is not idle after 30 s (state '${node:-none}'): $(tail -2 "$daemons/slurmd.log" | tr '\n' ' ')"
say "slurm up: slurmctld port $ctld_port, slurmd port $slurmd_port, node le-node idle"
[[ "$(srun --mpi=list 2>&1)" == *pmix* ]] || fail "srun --mpi=list shows no pmix plugin (Debian: slurm-wlm-basic-plugins)"

rm -rf "$scratch"; mkdir -p "$scratch"; cd "$scratch"

# The tiny layered job of mpi_cli_test (3 stages x 2 generations, 6 genomes, 2 short trials, small retests);
# the long one has 30 generations a stage, so that scancel lands mid-job.
small=(--experiment layered --population 6 --trials 2 --set stages.0.task.steps=40
       --set stages.1.task.steps=40 --set stages.2.task.steps=40 --set stages.0.retests.0.trials=5
       --set stages.1.retests.0.trials=5 --set stages.1.retests.1.trials=5 --set stages.2.retests.0.trials=5
       --no-plot --no-report --quiet)
tiny=("${small[@]}" --generations 2)
long=("${small[@]}" --generations 30)

# Every file of each run folder of $2 equals $1's (generations.csv without seconds), and the summaries.
same_results() {
  local a=$1 b=$2 file rel
  [ -f "$b/summary.json" ] || fail "$b has no summary.json"
  cmp -s "$a/summary.json" "$b/summary.json" || fail "$b/summary.json differs from $a's"
  cmp -s "$a/summary.csv" "$b/summary.csv" || fail "$b/summary.csv differs from $a's"
  for file in "$a"/run-*/*; do
    rel="${file#"$a"/}"
    case "$rel" in
      */generations.csv)
        diff <(sed 's/,[^,]*$//' "$file") <(sed 's/,[^,]*$//' "$b/$rel") >/dev/null ||
          fail "$b/$rel differs from $a's (seconds column aside)";;
      *) cmp -s "$file" "$b/$rel" || fail "$b/$rel differs from $a's";;
    esac
  done
  say "$b: the same files as $a ($(ls -d "$b"/run-* | wc -l) runs)"
}

# The references: one process, one thread. The long one runs while Slurm runs the short jobs.
"$evolve" "${long[@]}" --runs 2 --threads 1 --out ref-long >ref-long.log 2>&1 &
ref_long=$!
"$evolve" "${tiny[@]}" --runs 2 --threads 1 --out ref >ref.log 2>&1 || fail "evolve --threads 1: $(cat ref.log)"
say "reference job done (evolve --threads 1)"

# The state of job $1 once it has left the queue, polled every 0.2 s (sbatch --wait polls at 2, 6, 12, ... s):
# COMPLETED, FAILED, CANCELLED, TIMEOUT... Fails after $2 seconds.
job_end() {
  local job=$1 end=$((SECONDS + $2)) state
  while :; do
    state="$(scontrol show job -o "$job" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')"
    case "$state" in
      PENDING | CONFIGURING | RUNNING | COMPLETING | SUSPENDED | "") ;;
      *) echo "$state"; return;;
    esac
    [ "$SECONDS" -lt "$end" ] || fail "job $job is still ${state:-unknown} after $2 s"
    sleep 0.2
  done
}
# Submits the documented script with these arguments, on this node's 2 tasks of 1 CPU, and waits: its output in $1.out.
sbatch_run() {
  local name=$1 job state
  shift
  job="$(sbatch --parsable --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --time=3 --output="$name.out" \
    "$sbatch_script" "$@")" || fail "sbatch scripts/evolve.sbatch $*: refused"
  state="$(job_end "$job" 170)"
  [ "$state" = COMPLETED ] || fail "sbatch scripts/evolve.sbatch $*: job $job $state: $(cat "$name.out")"
}

# (a) The documented sbatch script on this one node: 2 tasks of 1 CPU, 2 runs, so whole runs per rank.
export LE_EVOLVE="$evolve"
sbatch_run sbatch "${tiny[@]}" --runs 2 --out sbatch
same_results ref sbatch
grep -q '"ranks": 2' sbatch/manifest.json || fail "sbatch/manifest.json does not record 2 ranks"

# (b) srun -n 2 from the command line: every generation over both ranks. Without an MPI plugin (this
# slurm.conf's MpiDefault=none) the two tasks could not talk, and evolve refuses to start.
if timeout 60 srun -n 2 --kill-on-bad-exit=1 "$evolve" "${tiny[@]}" --runs 2 --out srun-none >srun-none.log 2>&1; then
  fail "srun -n 2 without --mpi=pmix started a job: $(cat srun-none.log)"
fi
grep -q "SLURM_STEP_NUM_TASKS" srun-none.log || fail "srun -n 2 without an MPI plugin: $(cat srun-none.log)"
timeout 120 srun -n 2 --mpi=pmix --kill-on-bad-exit=1 "$evolve" "${tiny[@]}" --runs 2 --threads 1 --distribute genomes \
  --out srun >srun.log 2>&1 || fail "srun -n 2 --mpi=pmix evolve failed: $(cat srun.log)"
same_results ref srun

# (c) The long job under the same script, scancel-led once both runs have a checkpoint, then resumed by the
# same script with --resume: the files of the uninterrupted run.
job="$(sbatch --parsable --nodes=1 --ntasks-per-node=2 --cpus-per-task=1 --time=3 --output=cut.out \
  "$sbatch_script" "${long[@]}" --runs 2 --out cut)" || fail "sbatch of the long job: refused"
for _ in $(seq 600); do
  [ -f cut/run-000/checkpoint.json ] && [ -f cut/run-001/checkpoint.json ] && break
  sleep 0.1
done
[ -f cut/run-001/checkpoint.json ] || fail "job $job: no checkpoints after 60 s: $(cat cut.out)"
scancel "$job"
cancelled="$(job_end "$job" 60)"
[ "$cancelled" = CANCELLED ] || fail "job $job $cancelled, not CANCELLED (make the long job longer?): $(cat cut.out)"
[ -f cut/summary.json ] && fail "job $job wrote its summary before scancel reached it"
grep -q "srun --mpi=pmix ... evolve --resume cut" cut.out || fail "job $job: evolve did not say how to continue: $(cat cut.out)"
say "job $job scancel-led with run-000 at $(($(wc -l <cut/run-000/generations.csv) - 1)) of 90 generations"
sbatch_run resume --resume cut --no-plot --no-report --quiet
wait "$ref_long" || fail "evolve --threads 1 (long): $(cat ref-long.log)"
same_results ref-long cut
grep -q '"resumes"' cut/manifest.json || fail "cut/manifest.json records no resume"

# (d) A tiny study through the same script (--study): 2 conditions x 2 runs, its jobs over this node's 2 tasks, against
# the same study run in one process.
study="$(dirname "$evolve")/../study/study"
cat > plan.json <<'JSON'
{"format": "layered-evolution-study", "version": 1, "name": "slurm", "runs": 2,
 "conditions": [{"label": "E1", "experiment": "monolithic", "set": ["ga.population=6", "ga.trials=2"]},
                {"label": "E5", "experiment": "layered", "set": ["ga.population=6", "ga.trials=2"]}]}
JSON
scale=(--generations 2 --retest-trials 5 --no-plot --no-report)
"$study" run plan.json --out study-ref --jobs 2 --quiet "${scale[@]}" >study-ref.log 2>&1 || fail "study run: $(cat study-ref.log)"
sbatch_run study --study plan.json --out study-slurm "${scale[@]}"
grep -q "rank 1" study.out || fail "sbatch --study: no task 1 ran jobs: $(cat study.out)"
cmp -s study-ref/study.json study-slurm/study.json || fail "study-slurm/study.json differs from study-ref's"
same_results study-ref/E1 study-slurm/E1
same_results study-ref/E5 study-slurm/E5

say "passed: sbatch scripts/evolve.sbatch, srun -n 2 --mpi=pmix and scancel + --resume give the --threads 1 files; --study runs a study"
