#!/usr/bin/env bash
# The main job, as `make demo` runs it: install what is missing, build the optimised host
# tools, run the bundled SIL demo scenario through the antsm tool; its report, summary,
# time series and plots land in out/omni-network-pd/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/bootstrap.sh host
# Configured once (again when the presets change); the build re-runs CMake itself whenever a
# CMakeLists.txt changes.
[[ build/host-release/build.ninja -nt CMakePresets.json ]] || cmake --preset host-release >/dev/null
cmake --build --preset host-release --target antsm
build/host-release/sil/antsm run omni-network-pd --out out/omni-network-pd
