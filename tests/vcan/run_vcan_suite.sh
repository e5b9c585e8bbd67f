#!/usr/bin/env bash
# tests/vcan/run_vcan_suite.sh — entry point of the vcan test tier (SocketCAN
# tests on vcan0); see tests/vcan/README.md.
#
# Usage: tests/vcan/run_vcan_suite.sh [options] [TEST_SCRIPT...] [-- RUN_IN_VM_ARGS...]
#   TEST_SCRIPT       guest-side test scripts (POSIX sh, run with /bin/sh);
#                     default: the suite_tests list below
#   --bin-dir DIR     directory of host test binaries (default: $VCAN_BIN_DIR,
#                     else none); each executable file in it is on PATH for the
#                     tests: natively DIR itself, in the VM /opt/vcan/bin
#   --mode MODE       auto (default, or $VCAN_MODE): native when this host can
#                     use vcan0 (it exists, or root can create it), else vm;
#                     native / vm force one
#   --build-dir DIR   VM cache and outputs (default: build/vcan-vm under the repo)
#   --results DIR     results, one subdirectory per test (what the test wrote
#                     to $VCAN_RESULTS_DIR) plus summary.txt
#                     (default: BUILD_DIR/results/suite, replaced each run)
#   --test-timeout S  per-test limit (default 60)
#   --timeout S       limit of the whole VM run, boot included (default 100)
#   -- ARGS           passed on to tests/vcan/vm/run_in_vm.sh (e.g. --smp 1,
#                     --mem 1024, --file HOST:GUEST, --env NAME=VALUE)
# Environment: VCAN_NO_BOOTSTRAP=1 skips `scripts/bootstrap.sh vcan` (run first
# otherwise; it only installs missing Debian packages).
# Each test gets VCAN_IF=vcan0, VCAN_RESULTS_DIR (its own results directory),
# VCAN_BIN_DIR (where the binaries are) and runs in a scratch directory.
# canopen_conformance.sh also gets node (packed from the host's PATH into the VM) and
# CANOPEN_SUITE, CANOPEN_MODULES, CANOPEN_EDS_DIR (tests/canopen, node-canopen from
# scripts/install_canopen_master.sh in build/canopen-master, the committed EDS files).
# Prints one line per test and "vcan: N passed, N failed"; exits non-zero
# when any test fails or the VM does.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo_root="$(cd "$here/../.." && pwd)"
prog=run_vcan_suite.sh

# The suite: guest-side test scripts, relative to tests/vcan/. Add new ones here.
suite_tests=(
  smoke_candump_cansend.sh
  socketcan_gtest.sh
  candump_nodes.sh
  closed_loop_1khz.sh
  canopen_conformance.sh
)

log() { printf '%s: %s\n' "$prog" "$*" >&2; }
die() { printf '%s: error: %s\n' "$prog" "$*" >&2; exit 1; }
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed -e '$d' -e 's/^# \{0,1\}//' >&2; exit 2; }

bin_dir="${VCAN_BIN_DIR:-}"
mode="${VCAN_MODE:-auto}"
build_dir="$repo_root/build/vcan-vm"
results_dir=""
test_timeout=60
vm_timeout=100
tests=()
vm_args=()
while (($#)); do
  case "$1" in
    -h|--help) usage ;;
    --bin-dir|--mode|--build-dir|--results|--test-timeout|--timeout)
      (($# >= 2)) || { log "$1 needs a value"; usage; }
      case "$1" in
        --bin-dir) bin_dir="$2" ;; --mode) mode="$2" ;; --build-dir) build_dir="$2" ;;
        --results) results_dir="$2" ;; --test-timeout) test_timeout="$2" ;; --timeout) vm_timeout="$2" ;;
      esac
      shift 2 ;;
    --) shift; vm_args=("$@"); break ;;
    -*) log "unknown option '$1'"; usage ;;
    *) tests+=("$1"); shift ;;
  esac
done
case "$mode" in auto|native|vm) ;; *) die "--mode must be auto, native or vm, got '$mode'" ;; esac
[[ "$test_timeout" =~ ^[1-9][0-9]*$ && "$vm_timeout" =~ ^[1-9][0-9]*$ ]] || die "timeouts must be positive integers"
if ((${#tests[@]} == 0)); then
  for t in "${suite_tests[@]}"; do tests+=("$here/$t"); done
fi
declare -A seen=()
for t in "${tests[@]}"; do
  [[ -f "$t" ]] || die "test script not found: $t"
  n="$(basename "$t")"
  [[ "$n" =~ ^[A-Za-z0-9._-]+$ ]] || die "test script names may only use [A-Za-z0-9._-]: $n"
  [[ -z "${seen[$n]:-}" ]] || die "two test scripts named $n"
  seen[$n]=1
done

bins=()
if [[ -n "$bin_dir" ]]; then
  [[ -d "$bin_dir" ]] || die "--bin-dir $bin_dir is not a directory (expected the host test binaries)"
  bin_dir="$(cd "$bin_dir" && pwd)"
  while IFS= read -r -d '' b; do bins+=("$b"); done < <(find "$bin_dir" -maxdepth 1 -type f -perm -u+x -print0 | sort -z)
  ((${#bins[@]} > 0)) || log "warning: no executables in $bin_dir"
fi

# What the tier needs from Debian (qemu, busybox-static, can-utils, ...);
# only queries dpkg when everything is there. VCAN_NO_BOOTSTRAP=1 skips it.
if [[ "${VCAN_NO_BOOTSTRAP:-0}" != 1 ]]; then
  "$repo_root/scripts/bootstrap.sh" vcan || die "scripts/bootstrap.sh vcan failed"
fi

mkdir -p "$build_dir"
build_dir="$(cd "$build_dir" && pwd)"
if [[ -z "$results_dir" ]]; then
  results_dir="$build_dir/results/suite"
  rm -rf "$results_dir"
fi
mkdir -p "$results_dir" "$build_dir/tmp"
results_dir="$(cd "$results_dir" && pwd)"
work="$(mktemp -d "$build_dir/tmp/suite.XXXXXX")"
created_vcan0=0
cleanup() {
  if ((created_vcan0)); then ip link del dev vcan0 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# --- native or VM ----------------------------------------------------------------
native_possible() {
  command -v ip >/dev/null 2>&1 || return 1
  if ip link show dev vcan0 >/dev/null 2>&1; then
    if ! ip link show dev vcan0 | grep -q '[<,]UP[,>]'; then
      if [[ $(id -u) -ne 0 ]] || ! ip link set up vcan0 2>/dev/null; then
        log "vcan0 exists but is down (and cannot be brought up)"; return 1
      fi
    fi
    return 0
  fi
  [[ $(id -u) -eq 0 ]] || return 1
  modprobe vcan >/dev/null 2>&1 || true
  ip link add dev vcan0 type vcan >/dev/null 2>&1 || return 1
  created_vcan0=1
  ip link set dev vcan0 txqueuelen 1000 && ip link set up vcan0 || return 1
  return 0
}
if [[ "$mode" == auto || "$mode" == native ]]; then
  if native_possible; then
    mode=native
  elif [[ "$mode" == native ]]; then
    die "--mode native: this host cannot use vcan0 (no vcan0, and 'ip link add dev vcan0 type vcan' failed or not root)"
  else
    mode=vm
  fi
fi

# --- the driver: runs the tests in order, in the guest or natively -------------
# Arguments: test script paths. Environment: VCAN_RESULTS_DIR (suite results),
# VCAN_TEST_TIMEOUT. Writes summary.txt ("name rc seconds" lines).
cat >"$work/vcan_suite.sh" <<'EOF'
#!/bin/sh
# Generated by tests/vcan/run_vcan_suite.sh: runs each test script in turn.
set -u
suite_results="$VCAN_RESULTS_DIR"
summary="$suite_results/summary.txt"
: >"$summary"
now() { awk '{ print $1 }' /proc/uptime; }
for t in "$@"; do
  name="$(basename "$t" .sh)"
  res="$suite_results/$name"
  scratch="$(mktemp -d)"
  mkdir -p "$res"
  echo "=== vcan test $name"
  t0="$(now)"
  (
    cd "$scratch" || exit 125
    VCAN_RESULTS_DIR="$res" VCAN_IF=vcan0
    export VCAN_RESULTS_DIR VCAN_IF
    exec timeout "$VCAN_TEST_TIMEOUT" /bin/sh "$t"
  ) </dev/null
  rc=$?
  t1="$(now)"
  secs="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')"
  rm -rf "$scratch"
  if [ "$rc" -eq 0 ]; then verdict=PASS; else verdict=FAIL; fi
  note=""
  if { [ "$rc" -eq 124 ] || [ "$rc" -eq 143 ]; } &&
     awk -v s="$secs" -v t="$VCAN_TEST_TIMEOUT" 'BEGIN { exit !(s + 0.5 >= t) }'; then
    note=", timed out after ${VCAN_TEST_TIMEOUT}s"
  fi
  echo "=== vcan test $name: $verdict (exit status $rc, ${secs}s$note)"
  echo "$name $rc $secs" >>"$summary"
done
! awk '$2 != 0 { bad = 1 } END { exit !bad }' "$summary"
EOF

test_names=()
for t in "${tests[@]}"; do test_names+=("$(basename "$t" .sh)"); done

# node-canopen for canopen_conformance.sh: node itself, the installed package, the suite and
# the EDS files; a missing one is an error, not a skipped test.
canopen_native_env=()
canopen_vm_args=()
if [[ " ${test_names[*]} " == *" canopen_conformance "* ]]; then
  node_bin="$(command -v node || true)"
  modules="$repo_root/build/canopen-master/node_modules"
  [[ -n "$node_bin" ]] || die "canopen_conformance needs node (Debian package nodejs; scripts/bootstrap.sh host installs it)"
  [[ -d "$modules/canopen" ]] || die "canopen_conformance needs node-canopen in $modules; run scripts/install_canopen_master.sh"
  canopen_native_env=(CANOPEN_SUITE="$repo_root/tests/canopen" CANOPEN_MODULES="$modules"
                      CANOPEN_EDS_DIR="$repo_root/firmware/node")
  canopen_vm_args=(--bin "$node_bin" --file "$modules:/opt/canopen/node_modules"
                   --file "$repo_root/tests/canopen/conformance.js:/opt/canopen/suite/conformance.js"
                   --file "$repo_root/firmware/node/joint_board.eds:/opt/canopen/eds/joint_board.eds"
                   --file "$repo_root/firmware/node/arm_controller.eds:/opt/canopen/eds/arm_controller.eds"
                   --env CANOPEN_SUITE=/opt/canopen/suite --env CANOPEN_MODULES=/opt/canopen/node_modules
                   --env CANOPEN_EDS_DIR=/opt/canopen/eds)
fi

log "mode: $mode; tests: ${test_names[*]}; binaries: ${#bins[@]}${bin_dir:+ from $bin_dir}"
set +e
if [[ "$mode" == native ]]; then
  command -v candump >/dev/null || log "warning: candump not on PATH (Debian package can-utils; scripts/bootstrap.sh vcan)"
  env ${canopen_native_env[@]+"${canopen_native_env[@]}"} \
    PATH="${bin_dir:+$bin_dir:}$PATH" VCAN_BIN_DIR="${bin_dir:-}" VCAN_RESULTS_DIR="$results_dir" \
    VCAN_TEST_TIMEOUT="$test_timeout" sh "$work/vcan_suite.sh" "${tests[@]}"
  rc=$?
else
  # The driver runs as the VM's script; the tests are packed as files.
  guest_tests=()
  run_args=(--build-dir "$build_dir" --script "$work/vcan_suite.sh" --results "$results_dir"
            --timeout "$vm_timeout" --env "VCAN_TEST_TIMEOUT=$test_timeout" --env "VCAN_BIN_DIR=/opt/vcan/bin")
  for t in "${tests[@]}"; do
    run_args+=(--file "$t:/vcan-run/tests/$(basename "$t")")
    guest_tests+=("/vcan-run/tests/$(basename "$t")")
  done
  for b in ${bins[@]+"${bins[@]}"}; do run_args+=(--bin "$b"); done
  run_args+=(${canopen_vm_args[@]+"${canopen_vm_args[@]}"})
  # The driver takes the test paths as arguments; wrap it with them.
  {
    echo '#!/bin/sh'
    printf 'set --'; printf ' %s' "${guest_tests[@]}"; echo
    cat "$work/vcan_suite.sh"
  } >"$work/vcan_suite.run" && mv "$work/vcan_suite.run" "$work/vcan_suite.sh"
  "$here/vm/run_in_vm.sh" "${run_args[@]}" ${vm_args[@]+"${vm_args[@]}"}
  rc=$?
fi
set -e

# --- summary -----------------------------------------------------------------------
passed=0 failed=0
for n in "${test_names[@]}"; do
  line="$(awk -v n="$n" '$1 == n' "$results_dir/summary.txt" 2>/dev/null || true)"
  if [[ -z "$line" ]]; then
    printf '  %-40s NOT RUN (the %s run failed before reaching it)\n' "$n" "$mode"
    failed=$((failed + 1))
  else
    read -r _ trc tsecs <<<"$line"
    if [[ "$trc" == 0 ]]; then
      printf '  %-40s PASS  %ss\n' "$n" "$tsecs"; passed=$((passed + 1))
    else
      printf '  %-40s FAIL  exit status %s, %ss (results: %s)\n' "$n" "$trc" "$tsecs" "$results_dir/$n"; failed=$((failed + 1))
    fi
  fi
done
echo "vcan: $passed passed, $failed failed"
if ((rc != 0 || failed != 0)); then
  log "FAILED ($mode mode, exit status $rc; results in $results_dir)"
  ((rc != 0)) || rc=1
  exit "$rc"
fi
log "all passed ($mode mode; results in $results_dir)"
