#!/bin/bash
# ctest slurm_sweep_shards: a sweep as a Slurm job array on a private single-node cluster, the
# shards merged by `antsm sweep-merge`, against the same sweep in one process.
#
#   run_slurm_sweep.sh ANTSM RECIPE      (RECIPE: scripts/slurm_sweep.sbatch)
#
# 1. Starts munged with a key, socket, pid, log and seed file of its own in a temporary folder
#    (never /etc/munge), and a slurmctld + slurmd whose slurm.conf, ports, state, spool, pid
#    and log files are all in that folder: SlurmUser root, auth/munge on that socket,
#    proctrack/linuxproc, task/none, no cgroup plugin, select/cons_tres with CR_CPU, one node
#    with the CPUs and memory `slurmd -C` reports.
# 2. Submits omni-network-pd shortened to 0.3 s (network.delay.mean_s x controller.kp, 2 x 2
#    points, repeat 2: 8 runs; kp's values hold commas, so table.csv quotes them) with
#    `sbatch --wait --array=0-3 RECIPE`: 4 shards of 2 runs.
# 3. Merges the shards and runs the same sweep in one process. The two table.csv have the same
#    header and rows byte for byte except the two wall-clock columns, run.wall_s and
#    run.realtime_factor, which measure this machine's speed; the check removes those columns
#    from both and compares the rest with cmp.
# 4. Always (EXIT trap) cancels the jobs, stops slurmd, slurmctld and munged by the ids it
#    started them with, kills any process left with this test's marker in its environment
#    (a slurmstepd or a job step), checks that none of them still runs and removes the folder.
# Exit status: 0 passed; 77 (ctest SKIP_RETURN_CODE) when Slurm/munge are not installed or the
# test is not root (slurmd must be root to start jobs); anything else is a failure.
set -euo pipefail

readonly skip_code=77
antsm=${1:?usage: run_slurm_sweep.sh ANTSM RECIPE}
recipe=${2:?usage: run_slurm_sweep.sh ANTSM RECIPE}
export PATH="$PATH:/usr/sbin:/sbin"
start_s=$SECONDS

say() { echo "slurm_sweep: $*"; }
skip() {
  echo "slurm_sweep: SKIP: $*" >&2
  exit "$skip_code"
}

missing=()
for tool in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$tool" > /dev/null || missing+=("$tool")
done
if ((${#missing[@]} > 0)); then
  skip "not installed: ${missing[*]} (Debian packages slurm-wlm, munge, python3)"
fi
if [[ $(id -u) -ne 0 ]]; then
  skip "running as $(id -un), not root: this test starts a private slurmd, which must be" \
    "root to start jobs (CI runs it as root)"
fi
[[ -x $antsm ]] || { echo "slurm_sweep: $antsm: not an executable; expected antsm" >&2; exit 1; }
[[ -r $recipe ]] || { echo "slurm_sweep: $recipe: cannot read the sbatch recipe" >&2; exit 1; }
antsm=$(realpath "$antsm")
recipe=$(realpath "$recipe")

work=$(mktemp -d "${TMPDIR:-/tmp}/antsm-slurm.XXXXXX")
chmod 700 "$work"
# Every process this test starts, directly or through Slurm, carries this in its environment.
marker="ANTSM_SLURM_TEST=$work"
munged_pid=""
ctld_pid=""
slurmd_pid=""
sbatch_pid=""

# The processes whose environment holds the marker (this script's own does not).
marked_processes() {
  local p
  for p in /proc/[0-9]*; do
    if grep -qzxF "$marker" "$p/environ" 2> /dev/null; then
      echo "${p#/proc/}"
    fi
  done
}

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1 k
  shift
  for ((k = 0; k < seconds * 10; ++k)); do
    "$@" > /dev/null 2>&1 && return 0
    sleep 0.1
  done
  return 1
}

# Stops one daemon this script started: TERM, up to 10 s, then KILL; reaps it.
stop_pid() {
  local name=$1 pid=$2 k
  [[ -n $pid ]] || return 0
  kill -TERM "$pid" 2> /dev/null || true
  for ((k = 0; k < 100; ++k)); do
    kill -0 "$pid" 2> /dev/null || break
    # A reaped child no longer answers kill -0; a zombie does until wait.
    [[ $(cut -d' ' -f3 "/proc/$pid/stat" 2> /dev/null) == Z ]] && break
    sleep 0.1
  done
  if kill -0 "$pid" 2> /dev/null && [[ $(cut -d' ' -f3 "/proc/$pid/stat" 2> /dev/null) != Z ]]; then
    say "$name ($pid) ignored SIGTERM for 10 s; killing it"
    kill -KILL "$pid" 2> /dev/null || true
  fi
  wait "$pid" 2> /dev/null || true
}

show_logs() {
  local f
  for f in "$work"/log/* "$work"/jobs/*.out; do
    [[ -f $f ]] || continue
    echo "----- ${f#"$work"/} (last 30 lines)"
    tail -n 30 "$f"
  done
}

cleanup() {
  local rc=$? left pid
  set +e
  trap - EXIT INT TERM
  ((rc == 0)) || show_logs
  [[ -n $sbatch_pid ]] && stop_pid "sbatch --wait" "$sbatch_pid"
  if [[ -n $ctld_pid ]] && kill -0 "$ctld_pid" 2> /dev/null; then
    timeout 10 scancel --quiet --user="$(id -un)"  # every job of the private cluster is ours
    queue_empty() { [[ -z $(squeue -h -o %i) ]]; }
    wait_for 15 queue_empty || say "jobs still queued 15 s after scancel: $(squeue -h)"
  fi
  stop_pid slurmd "$slurmd_pid"
  stop_pid slurmctld "$ctld_pid"
  # A slurmstepd or job step that outlived its slurmd: a Slurm daemon of this test all the same.
  for pid in $(marked_processes); do
    [[ $pid == "$munged_pid" ]] && continue
    say "left behind: $pid $(tr '\0' ' ' < "/proc/$pid/cmdline" 2> /dev/null); killing it"
    kill -KILL "$pid" 2> /dev/null
  done
  stop_pid munged "$munged_pid"
  sleep 0.2
  # The check: nothing this test started still runs.
  for pid in $munged_pid $ctld_pid $slurmd_pid $(marked_processes); do
    if kill -0 "$pid" 2> /dev/null; then
      say "FAIL: process $pid ($(tr '\0' ' ' < "/proc/$pid/cmdline" 2> /dev/null)) still runs"
      rc=1
    fi
  done
  rm -rf "$work"
  ((rc == 0)) && say "passed in $((SECONDS - start_s)) s; daemons stopped, $work removed"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# A TCP port of 127.0.0.1 nobody listens on (and not $1).
free_port() {
  local p k
  for ((k = 0; k < 100; ++k)); do
    p=$((20000 + RANDOM % 20000))
    [[ $p == "${1:-}" ]] && continue
    if ! (exec 3<> "/dev/tcp/127.0.0.1/$p") 2> /dev/null; then
      echo "$p"
      return 0
    fi
  done
  return 1
}

mkdir -p "$work"/{munge,etc,state,spool,run,log,jobs}
chmod 700 "$work/munge"

# --- munge: its own key and socket --------------------------------------------------------
if command -v mungekey > /dev/null; then
  mungekey --create --keyfile="$work/munge/munge.key"
else
  dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
fi
chmod 600 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
setsid env "$marker" munged --foreground --force --key-file="$work/munge/munge.key" \
  --socket="$socket" --pid-file="$work/munge/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/munge/munged.seed" > "$work/log/munged.out" 2>&1 &
munged_pid=$!
if ! wait_for 10 bash -c "munge -n -S '$socket' | unmunge -S '$socket'"; then
  echo "slurm_sweep: munged did not answer on $socket within 10 s" >&2
  exit 1
fi
say "munged $munged_pid on $socket"

# --- Slurm: controller and one node, everything in $work ----------------------------------
node=$(hostname -s)
# "NodeName=x CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=N"
hardware=$(slurmd -C | head -n 1 | sed -e 's/^NodeName=[^ ]* //')
[[ $hardware == CPUs=* ]] || { echo "slurm_sweep: slurmd -C printed '$hardware'" >&2; exit 1; }
ctld_port=$(free_port)
slurmd_port=$(free_port "$ctld_port")
conf="$work/etc/slurm.conf"
: > "$work/etc/plugstack.conf"
cat > "$conf" << EOF
# Private single-node cluster of tests/slurm/run_slurm_sweep.sh; removed with $work.
ClusterName=antsmtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$work/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SlurmdTimeout=60
# sbatch --wait polls after 2 s, then every 8 s while MinJobAge/2 < 8 (every 32 s with the
# default 300); a finished task's record stays 10 s, longer than a poll interval.
MinJobAge=10
KillWait=5
InactiveLimit=0
NodeName=$node NodeAddr=127.0.0.1 $hardware State=UNKNOWN
PartitionName=antsm Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf
setsid env "$marker" slurmctld -D -c -f "$conf" > "$work/log/slurmctld.out" 2>&1 &
ctld_pid=$!
if ! wait_for 20 scontrol ping; then
  echo "slurm_sweep: slurmctld did not answer within 20 s" >&2
  exit 1
fi
setsid env "$marker" slurmd -D -f "$conf" -N "$node" > "$work/log/slurmd.out" 2>&1 &
slurmd_pid=$!
node_idle() { [[ $(sinfo -h -n "$node" -o %T) == idle ]]; }
if ! wait_for 30 node_idle; then
  echo "slurm_sweep: node $node not idle within 30 s: $(sinfo -h -n "$node" -o '%T %E')" >&2
  exit 1
fi
say "slurmctld $ctld_pid (port $ctld_port), slurmd $slurmd_pid (port $slurmd_port), node" \
  "$node: $hardware; up after $((SECONDS - start_s)) s"

# --- The sweep: 4 array tasks, then the merge, then one process ----------------------------
sweep=(omni-network-pd --set scenario.duration_s=0.3 --set output.metrics_from_s=0.1
  --vary network.delay.mean_s=0.02,0.04 --vary 'controller.kp=[50,50,50],[70,70,70]'
  --repeat 2)
t0=$SECONDS
# In the background, so that a signal to this script runs the EXIT trap at once.
timeout 60 sbatch --wait --quiet --array=0-3 --chdir="$work/jobs" \
  --output="$work/jobs/slurm-%A_%a.out" --export="ALL,$marker,ANTSM=$antsm" \
  "$recipe" "$work/sweep" "${sweep[@]}" &
sbatch_pid=$!
if ! wait "$sbatch_pid"; then
  echo "slurm_sweep: the job array failed (sbatch --wait's status is the worst task's)" >&2
  exit 1
fi
sbatch_pid=""
say "job array of 4 shards done in $((SECONDS - t0)) s"
for k in 1 2 3 4; do
  rows=$(($(wc -l < "$work/sweep/shard-$k/table.csv") - 1))
  [[ $rows == 2 ]] || { echo "slurm_sweep: shard-$k has $rows runs, expected 2" >&2; exit 1; }
done
"$antsm" sweep-merge "$work/merged" "$work/sweep/shard-"{1,2,3,4}
"$antsm" sweep "${sweep[@]}" --jobs 2 --out "$work/single" -q

# Both tables without the wall-clock columns, written the same way, then compared by cmp.
strip_clock() {
  python3 - "$1" "$2" << 'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
clock = {"run.wall_s", "run.realtime_factor"}
keep = [i for i, name in enumerate(rows[0]) if name not in clock]
assert len(keep) == len(rows[0]) - 2, "expected the columns run.wall_s and run.realtime_factor"
with open(sys.argv[2], "w", newline="") as out:
    w = csv.writer(out, lineterminator="\n")
    for r in rows:
        w.writerow([r[i] for i in keep])
EOF
}
cmp <(head -n 1 "$work/single/table.csv") <(head -n 1 "$work/merged/table.csv")
strip_clock "$work/single/table.csv" "$work/single.csv"
strip_clock "$work/merged/table.csv" "$work/merged.csv"
cmp "$work/single.csv" "$work/merged.csv"
rows=$(($(wc -l < "$work/merged.csv") - 1))
[[ $rows == 8 ]] || { echo "slurm_sweep: merged table has $rows rows, expected 8" >&2; exit 1; }
if grep -v '^run,' "$work/merged.csv" | grep -vq ',ok,'; then
  echo "slurm_sweep: a run did not finish ok:" >&2
  grep -v ',ok,' "$work/merged.csv" >&2
  exit 1
fi
grep -q 'merged by `antsm sweep-merge` from 4 of 4 shards' "$work/merged/table.md"
say "merged table.csv = one-process table.csv (8 runs; all columns but run.wall_s and" \
  "run.realtime_factor byte for byte)"
