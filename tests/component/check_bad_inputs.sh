#!/usr/bin/env bash
# The antsm binary on bad inputs (sil/scenarios/README.md, "Limits"): every one ends with the
# expected exit code (2: refused before anything ran; 1: a run that went non-finite), a
# message naming the key or option, within a few seconds, and never a crash (an exit code of
# 128 or more is a signal; a sanitizer report fails too).
# Usage: check_bad_inputs.sh ANTSM_BINARY
set -euo pipefail
antsm="${1:?usage: check_bad_inputs.sh ANTSM_BINARY}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

# expect CODE MESSAGE -- ARGS...: runs antsm ARGS (10 s at most) and checks its exit code and
# that its standard error holds MESSAGE.
expect() {
  local code="$1" message="$2"
  shift 3
  local rc=0
  timeout 10 "$antsm" --quiet "$@" >"$tmp/out" 2>"$tmp/err" </dev/null || rc=$?
  local what="antsm ${*:1:3}..."
  if ((rc >= 124)); then
    echo "FAIL $what: exit code $rc (a timeout, a signal or a crash)"; failures=$((failures + 1))
  elif ((rc != code)); then
    echo "FAIL $what: exit code $rc, expected $code"; failures=$((failures + 1))
  elif grep -q -E 'AddressSanitizer|runtime error:|terminate called' "$tmp/err"; then
    echo "FAIL $what: a sanitizer or runtime report"; failures=$((failures + 1))
  elif [[ -n "$message" ]] && ! grep -q -F -- "$message" "$tmp/err"; then
    echo "FAIL $what: the message lacks '$message'"; failures=$((failures + 1))
  else
    echo "ok   exit $rc: $(head -c 160 "$tmp/err")"
    return 0
  fi
  head -c 600 "$tmp/err"; echo
}

repeat() { local s="" i; for ((i = 0; i < $2; i++)); do s+="$1"; done; printf '%s' "$s"; }

# A scenario file with a leader position expression too deep for any stack (100000 levels):
# too long for a command-line argument, so written into a copy of a bundled-style scenario.
deep="$(repeat '(' 100000)t$(repeat ')' 100000)"
cat >"$tmp/deep.toml" <<EOF
[scenario]
name = "deep"
duration_s = 1.0
[leader]
kind = "task"
position = ["$deep", "0", "0"]
[network]
adjacency = [[0]]
leader_weights = [1]
[controller]
kind = "consensus_pd"
kp = [60, 60, 60]
kd = [2, 2, 2]
[[arm]]
model = "omni"
q0 = [0.0, 0.5, -1.0]
EOF
expect 2 "deep.toml:6: leader.position[1]: expression" -- check "$tmp/deep.toml"
expect 2 "is 200001 characters long; expected at most 4096" -- run "$tmp/deep.toml" --no-plots --out "$tmp/o1"

s="omni-network-pd"
expect 2 "leader.q[1]: expression" -- check "$s" --set "leader.q.0=$(repeat '(' 70)t$(repeat ')' 70)"
expect 2 "nested more than 64 levels deep" -- check "$s" --set "leader.q.0=$(repeat 'sin(' 70)t$(repeat ')' 70)"
expect 2 "has more than 1024 terms" -- check "$s" --set "leader.q.0=$(repeat 't+' 600)t"
expect 2 "its symbolic time derivative has more than 65536 terms" -- check "$s" --set "leader.q.0=$(repeat 'sin(t)*' 120)t"
expect 2 "the value is 20000 characters long; expected at most 16384" -- check "$s" --set "leader.q.0=$(repeat 1 20000)"
expect 2 'leader.file = "/dev/zero": /dev/zero is a character device; expected a regular file' -- check "$s" --set 'leader.kind="csv"' --set 'leader.file="/dev/zero"'
expect 2 "is a directory; expected a regular file" -- check "$s" --set 'leader.kind="csv"' --set "leader.file=\"$tmp\""
mkfifo "$tmp/fifo.csv"
expect 2 "is a FIFO (named pipe); expected a regular file" -- check "$s" --set 'network.delay={ kind = "trace", file = "'"$tmp/fifo.csv"'" }'
truncate -s 65M "$tmp/big.csv"
expect 2 "network.delay.file = \"$tmp/big.csv\": $tmp/big.csv: 68157440 B; expected a file of at most 64 MiB" -- check "$s" --set 'network.delay={ kind = "trace", file = "'"$tmp/big.csv"'" }'
expect 2 "/dev/zero is a character device; expected a regular file (a scenario or sweep file)" -- run /dev/zero --no-plots --out "$tmp/o2"
truncate -s 2M "$tmp/big.toml"
expect 2 "2097152 B; expected a file of at most 1 MiB" -- check "$tmp/big.toml"

# Run sizes and sweep grids, refused before anything runs (and nothing written).
expect 2 "scenario.duration_s = 86400 s recorded every output.record_period_s = 0.002 s" -- run "$s" --set scenario.duration_s=86400 --no-plots --out "$tmp/o3"
[[ ! -e "$tmp/o3" ]] || { echo "FAIL: a refused run wrote $tmp/o3"; failures=$((failures + 1)); }
expect 2 "the metrics window (output.metrics_from_s = 20 s" -- run ch6-bilateral --case "Fig. 6.2 Case I: without self-delay, T = 0.3 s" --set scenario.duration_s=86400 --set output.record_period_s=10 --no-plots --out "$tmp/o4"
vals=$(seq -s, 1 400)
expect 2 "--vary scenario.seed (400 values) x --vary network.delay.mean_s (400 values) x --repeat 1 is 160000 runs; expected at most 100000" -- sweep "$s" --vary "scenario.seed=$vals" --vary "network.delay.mean_s=$vals" --out "$tmp/o5"
[[ ! -e "$tmp/o5" ]] || { echo "FAIL: a refused sweep wrote $tmp/o5"; failures=$((failures + 1)); }

# Runs that go non-finite fail (exit 1) naming the signal, the time and the expression; their
# outputs stay for diagnosis.
expect 1 'the leader'"'"'s L_x is NaN at t = 0.5 s (its state is sent to the followers every control period); leader.q[2] = "0.8 + 0*log(0.5-t)" is NaN there' -- run "$s" --set scenario.duration_s=1 --set output.metrics_from_s=0 --set 'leader.q.1=0.8 + 0*log(0.5-t)' --no-plots --out "$tmp/o6"
[[ -f "$tmp/o6/timeseries.csv" ]] || { echo "FAIL: no outputs for diagnosis in $tmp/o6"; failures=$((failures + 1)); }
expect 1 "leader.q[1] = \"1/(t-1)\" is inf there" -- run "$s" --set scenario.duration_s=2 --set output.metrics_from_s=0 --set 'leader.q.0=1/(t-1)' --no-plots --out "$tmp/o7"
expect 1 'fh_x is NaN at t = 0.3' -- run ch6-bilateral --case "Fig. 6.2 Case I: without self-delay, T = 0.3 s" --set scenario.duration_s=0.5 --set output.metrics_from_s=0 --set 'arm.0.human_force.0=sqrt(0.3-t)' --no-plots --out "$tmp/o8"
# A data folder with a FIFO among its scenarios: antsm list skips it instead of waiting.
mkdir -p "$tmp/data/scenarios"
touch "$tmp/data/plot_timeseries.py"
printf '# A scenario\n' >"$tmp/data/scenarios/one.toml"
mkfifo "$tmp/data/scenarios/fifo.toml"
rc=0
ANTSM_DATA_DIR="$tmp/data" timeout 10 "$antsm" list >"$tmp/out" 2>&1 || rc=$?
if ((rc != 0)) || ! grep -q "^ *one" "$tmp/out" || grep -q fifo "$tmp/out"; then
  echo "FAIL antsm list with a FIFO among the scenarios: exit $rc"; cat "$tmp/out"; failures=$((failures + 1))
else
  echo "ok   exit 0: antsm list skips a FIFO named fifo.toml"
fi
# And a sound run still passes.
expect 0 "" -- run "$s" --set scenario.duration_s=0.2 --set output.metrics_from_s=0 --no-plots --out "$tmp/o9"

if ((failures > 0)); then
  echo "check_bad_inputs: $failures failed"
  exit 1
fi
echo "check_bad_inputs: ok"
