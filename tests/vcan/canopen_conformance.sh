#!/bin/sh
# tests/vcan/canopen_conformance.sh — node-canopen, a third-party CANopen master, against
# the project's devices as processes on vcan0 (guest side): the suite of tests/canopen
# (conformance.js --can) with antsm-vcan-canopen as the master's line relay and as the
# device processes (a joint board; the arm controller with its three boards as a second
# process, which it boots as a CiA 302 master). Passes when both runs report no mismatch;
# their output comes back in $VCAN_RESULTS_DIR (joint-board.txt, arm-controller.txt).
# run_vcan_suite.sh provides node (on PATH) and, in the environment, CANOPEN_SUITE (the
# directory of conformance.js), CANOPEN_MODULES (node-canopen's node_modules) and
# CANOPEN_EDS_DIR (joint_board.eds, arm_controller.eds).
set -eu
ifname="${VCAN_IF:-vcan0}"
out="${VCAN_RESULTS_DIR:-$(mktemp -d)}"
mkdir -p "$out"
fail() { echo "canopen_conformance: FAIL: $*" >&2; exit 1; }
for v in CANOPEN_SUITE CANOPEN_MODULES CANOPEN_EDS_DIR; do
  eval "val=\${$v:-}"
  [ -n "$val" ] || fail "$v is not set (run this test through tests/vcan/run_vcan_suite.sh)"
done
command -v node >/dev/null || fail "node is not on PATH (Debian package nodejs)"
relay="$(command -v antsm-vcan-canopen)" ||
  fail "antsm-vcan-canopen is not on PATH (run_vcan_suite.sh --bin-dir build/host-release/vcan-bin)"
for device in joint-board arm-controller; do
  eds="$CANOPEN_EDS_DIR/$(echo "$device" | tr - _).eds"
  rc=0
  NODE_PATH="$CANOPEN_MODULES" node "$CANOPEN_SUITE/conformance.js" --bridge "$relay" \
    --eds "$eds" --device "$device" --can "$ifname" >"$out/$device.txt" 2>&1 || rc=$?
  cat "$out/$device.txt"
  [ "$rc" -eq 0 ] || fail "$device: conformance.js exited with $rc (output above)"
done
echo "canopen_conformance: ok"
