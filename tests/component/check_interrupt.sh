#!/usr/bin/env bash
# The antsm tool on signals and bad output paths (README, "The antsm tool"):
#  1. SIGINT during `antsm sweep --jobs 2 --plots`, once the first runs have finished: exit 130;
#     table.csv and table.md list the finished runs ("ok") and the others ("interrupted");
#     table.md says the sweep is incomplete; only the finished runs have folders; no temporary
#     file or folder anywhere; no plotter process left.
#  2. SIGTERM during `antsm run` into an earlier run's folder: exit 143, the folder as it was,
#     no temporary folder, no plotter process left.
#  3. --out under a regular file, a misspelled --vary key, a bad --vary value: exit 2 within a
#     second, the message naming the option and the key or path, nothing created.
# Usage: check_interrupt.sh ANTSM_BINARY
set -euo pipefail
antsm="${1:?usage: check_interrupt.sh ANTSM_BINARY}"
antsm=$(realpath "$antsm")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() {
  echo "check_interrupt: $*" >&2
  [[ -f log ]] && { echo "--- antsm output:" >&2; cat log >&2; }
  exit 1
}
now_ms() { date +%s%3N; }

# The plotters inherit this variable: any process still holding it is one of ours left behind.
export ANTSM_CHECK_INTERRUPT_TAG="check-interrupt-$$-$RANDOM"
our_processes() {
  local env pid
  for env in /proc/[0-9]*/environ; do
    pid=${env#/proc/}; pid=${pid%/environ}
    [[ "$pid" == "$$" || "$pid" == "$BASHPID" ]] && continue
    if grep -qzx "ANTSM_CHECK_INTERRUPT_TAG=$ANTSM_CHECK_INTERRUPT_TAG" "$env" 2>/dev/null; then
      echo "$pid $(tr '\0' ' ' 2>/dev/null <"/proc/$pid/cmdline")"
    fi
  done
}
no_temporaries() {
  local left
  left=$(find "$tmp" -name '*.tmp*' -o -name '*.old.*' -o -name '.plots.*')
  [[ -z "$left" ]] || fail "$1: temporary files left: $left"
}
no_processes() {
  local left
  sleep 0.2  # a process that is going away
  left=$(our_processes)
  [[ -z "$left" ]] || fail "$1: processes left: $left"
}
# Sends signal $2 to pid $1 and waits at most 20 s for it; sets rc and latency_ms.
signal_and_wait() {
  local t0
  t0=$(now_ms)
  kill "-$2" "$1"
  for _ in $(seq 400); do
    kill -0 "$1" 2>/dev/null || break
    sleep 0.05
  done
  kill -0 "$1" 2>/dev/null && { kill -KILL "$1"; fail "antsm still running 20 s after SIG$2"; }
  rc=0
  wait "$1" || rc=$?
  latency_ms=$(($(now_ms) - t0))
}

# 1. SIGINT during a sweep of 6 runs, 2 at a time, with plots.
short=(--set scenario.duration_s=6 --set output.metrics_from_s=2)
"$antsm" sweep omni-network-pd --vary network.delay.mean_s=0.01,0.02,0.03,0.04,0.05,0.06 \
  "${short[@]}" --jobs 2 --plots --out sweep >log 2>&1 &
pid=$!
for _ in $(seq 1200); do
  compgen -G 'sweep/runs/*/report.md' >/dev/null && break
  kill -0 "$pid" 2>/dev/null || fail "the sweep ended before any run finished"
  sleep 0.05
done
compgen -G 'sweep/runs/*/report.md' >/dev/null || fail "no run finished within 60 s"
signal_and_wait "$pid" INT
((rc == 130)) || fail "sweep on SIGINT: exit status $rc, expected 130"
grep -q "sweep interrupted by SIGINT" log || fail "the sweep did not say what it kept"
[[ -f sweep/table.csv && -f sweep/table.md ]] || fail "no table.csv / table.md after SIGINT"
ok=$(grep -c '^[0-9]*,[^,]*,0,[0-9]*,ok,' sweep/table.csv || true)
stopped=$(grep -c '^[0-9]*,[^,]*,0,[0-9]*,interrupted' sweep/table.csv || true)
((ok >= 1 && stopped >= 1 && ok + stopped == 6)) ||
  fail "table.csv: $ok ok and $stopped interrupted rows, expected both and 6 in all: $(cat sweep/table.csv)"
grep -q '^\*\*Incomplete:\*\*' sweep/table.md || fail "table.md does not say the sweep is incomplete"
folders=$(find sweep/runs -mindepth 1 -maxdepth 1 | wc -l)
((folders == ok)) || fail "$folders run folders for $ok finished runs"
for d in sweep/runs/*; do
  for f in report.md summary.json timeseries.csv timeseries.schema.json run.mat tracking.png; do
    [[ -f "$d/$f" ]] || fail "$d has no $f (a run folder must be complete)"
  done
done
no_temporaries "sweep on SIGINT"
no_processes "sweep on SIGINT"
sweep_latency=$latency_ms

# 2. SIGTERM during a run into an earlier run's folder (while it simulates, then while it plots).
"$antsm" run omni-network-pd --set scenario.duration_s=1 --set output.metrics_from_s=0.5 \
  --no-plots --out run >log 2>&1 || fail "the first run failed"
before=$(cd run && find . -type f -exec md5sum {} + | sort)
# The moment is found by what the run has written, not by a delay, so a fast or a slow machine
# (the sanitizer build) catches the same phase: while it simulates (no staging folder with a
# summary yet; a 600 s run takes seconds even here) and while it plots (the staged summary is
# there, the plots are not done).
for phase in simulating plotting; do
  if [[ $phase == simulating ]]; then
    length=(--set scenario.duration_s=600 --set output.metrics_from_s=2)
  else
    length=("${short[@]}")
  fi
  "$antsm" run omni-network-pd "${length[@]}" --set network.delay.mean_s=0.2 --out run >log 2>&1 &
  pid=$!
  for _ in $(seq 1200); do
    if [[ $phase == simulating ]]; then
      sleep 0.3 && break
    fi
    compgen -G 'run.tmp.*/summary.json' >/dev/null && break
    sleep 0.02
  done
  staged=no
  compgen -G 'run.tmp.*/summary.json' >/dev/null && staged=yes
  kill -0 "$pid" 2>/dev/null || fail "the run ended before SIGTERM while $phase: $(cat log)"
  if [[ $phase == simulating && $staged == yes ]]; then
    fail "the run had written its outputs within 0.3 s; expected it to be simulating"
  fi
  if [[ $phase == plotting && $staged == no ]]; then
    fail "the run never staged its summary before it ended"
  fi
  delay=$phase
  signal_and_wait "$pid" TERM
  ((rc == 143)) || fail "run on SIGTERM while $delay: exit status $rc, expected 143"
  grep -q "run is as it was" log || fail "the run did not say that its folder is as it was"
  after=$(cd run && find . -type f -exec md5sum {} + | sort)
  [[ "$after" == "$before" ]] || fail "SIGTERM while $delay changed the earlier run's folder"
  no_temporaries "run on SIGTERM while $delay"
  no_processes "run on SIGTERM while $delay"
  echo "check_interrupt: SIGTERM while $delay: exit 143 in $latency_ms ms"
done

# 3. Refused before any run: exit 2 at once, naming the option.
rejected() {  # $1: what is expected in the message; the rest: antsm's arguments
  local want=$1 t0 took
  shift
  t0=$(now_ms)
  rc=0
  "$antsm" "$@" >log 2>&1 || rc=$?
  took=$(($(now_ms) - t0))
  ((rc == 2)) || fail "antsm $*: exit status $rc, expected 2"
  grep -qF -- "$want" log || fail "antsm $*: the message does not name '$want'"
  ((took < 1000)) || fail "antsm $*: refused after $took ms, expected at once"
}
touch a-file
rejected "--out a-file/sweep: cannot create the folder: $tmp/a-file is a file" \
  sweep omni-network-pd --vary network.delay.mean_s=0.01,0.02 --out a-file/sweep
rejected "--out a-file: is a file" run omni-network-pd --out a-file
rejected "--vary network.dealy.mean_s=0.01: " \
  sweep omni-network-pd --vary network.dealy.mean_s=0.01,0.02 --out typo
grep -qF "unknown key network.dealy" log || fail "the --vary message does not carry the loader's"
rejected "--vary network.delay.mean_s=-1: " \
  sweep omni-network-pd --vary network.delay.mean_s=0.01,-1 --out bad-value
[[ ! -e typo && ! -e bad-value && ! -e a-file.tmp ]] || fail "a refused sweep created its folder"
no_temporaries "refused commands"
echo "check_interrupt: ok (sweep: exit 130 $sweep_latency ms after SIGINT, $ok runs kept, $stopped interrupted)"
