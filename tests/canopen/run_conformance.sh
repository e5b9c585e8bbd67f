#!/usr/bin/env bash
# The node-canopen conformance suite (conformance.js) against the joint boards of the given
# antsm-canopen-bridge, with the master configured from the given EDS. node-canopen comes
# from scripts/install_canopen_master.sh (run by scripts/bootstrap.sh host).
# Usage: tests/canopen/run_conformance.sh BRIDGE EDS [joint-board|arm-controller] [NODE_MODULES_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bridge="$1"
eds="$2"
device="${3:-joint-board}"
modules="${4:-$here/../../build/canopen-master/node_modules}"
if [[ ! -d "$modules/canopen" ]]; then
  echo "run_conformance: node-canopen is not installed in $modules; run scripts/install_canopen_master.sh" >&2
  exit 1
fi
NODE_PATH="$modules" exec node "$here/conformance.js" --bridge "$bridge" --eds "$eds" --device "$device"
