#!/usr/bin/env bash
# Installs node-canopen (npm `canopen`, a third-party CANopen master) for tests/canopen from
# the npm registry, pinned by tests/canopen/package-lock.json, into build/canopen-master
# (never into the source tree). Idempotent: nothing to do when the installed lock file equals
# the committed one. No install scripts run: node-canopen's one native dependency, node-crc,
# is replaced by tests/canopen/node-crc-js (package.json "overrides").
# Usage: scripts/install_canopen_master.sh [DIR]   (default: build/canopen-master)
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:-build/canopen-master}"
src=tests/canopen

for tool in node npm; do
  command -v "$tool" >/dev/null || {
    echo "install_canopen_master: '$tool' not found; run scripts/bootstrap.sh host" >&2
    exit 1
  }
done
if [[ -f "$dir/node_modules/.antsm-lock" ]] && cmp -s "$src/package-lock.json" "$dir/node_modules/.antsm-lock"; then
  exit 0
fi
echo "install_canopen_master: npm ci into $dir"
mkdir -p "$dir"
rm -rf "$dir/node_modules" "$dir/node-crc-js"
cp "$src/package.json" "$src/package-lock.json" "$dir/"
cp -r "$src/node-crc-js" "$dir/"
(cd "$dir" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
cp "$src/package-lock.json" "$dir/node_modules/.antsm-lock"
