#!/bin/sh
# run.mat read back by GNU Octave (check_mat.m) from real antsm runs of the three kinds, each
# shortened: omni-network-pd (consensus), every case of ch6-bilateral (teleop) and of ch7-smms
# (smms). Then the check must fail on a perturbed copy of the consensus run: one CSV value off
# by 1e-12 relative, and one summary.json figure changed.
# usage: run_octave_check.sh ANTSM [OCTAVE]
set -eu
antsm=$1
octave=${2:-octave-cli}
if ! command -v "$octave" > /dev/null 2>&1; then
  echo "run_octave_check: $octave not found; expected GNU Octave (Debian package octave)" >&2
  exit 1
fi
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/antsm-octave.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# check KIND DIR...: check_mat on each DIR in one Octave session.
check() {
  kind=$1
  shift
  dirs=""
  for d in "$@"; do
    dirs="$dirs '$d'"
  done
  "$octave" --no-gui --norc --no-history --quiet \
    --eval "addpath('$here'); for d = {$dirs}, check_mat(d{1}, '$kind'); end"
}

# run NAME [OPTION...]: antsm run NAME shortened into $tmp/NAME (its log shown on failure).
run() {
  name=$1
  shift
  if ! "$antsm" run "$name" --no-plots --out "$tmp/$name" --set scenario.duration_s=1 \
       --set output.metrics_from_s=0.5 "$@" > "$tmp/$name.log" 2>&1; then
    cat "$tmp/$name.log"
    echo "run_octave_check: antsm run $name failed" >&2
    exit 1
  fi
}

run omni-network-pd
run ch6-bilateral
run ch7-smms
check consensus "$tmp/omni-network-pd"
check teleop "$tmp"/ch6-bilateral/case-*
check smms "$tmp"/ch7-smms/case-*

# The check itself: it must reject a copy that differs.
expect_failure() {
  what=$1
  if check consensus "$tmp/perturbed" > "$tmp/perturbed.log" 2>&1; then
    cat "$tmp/perturbed.log"
    echo "run_octave_check: check_mat accepted $what" >&2
    exit 1
  fi
  grep -q "check_mat: " "$tmp/perturbed.log" || { cat "$tmp/perturbed.log"; exit 1; }
  echo "run_octave_check: rejected as expected ($what): $(grep -m1 'check_mat: ' "$tmp/perturbed.log")"
}
cp -r "$tmp/omni-network-pd" "$tmp/perturbed"
awk -F, -v OFS=, 'NR == 3 { $2 = sprintf("%.17g", $2 * (1 + 1e-12)) } { print }' \
  "$tmp/omni-network-pd/timeseries.csv" > "$tmp/perturbed/timeseries.csv"
expect_failure "a CSV value changed by 1e-12 relative"
cp "$tmp/omni-network-pd/timeseries.csv" "$tmp/perturbed/timeseries.csv"
sed 's/"simulated_s" : [0-9.e+-]*/"simulated_s" : 1.5/' "$tmp/omni-network-pd/summary.json" \
  > "$tmp/perturbed/summary.json"
expect_failure "a changed summary.json figure"
