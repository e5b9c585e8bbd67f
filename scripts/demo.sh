#!/usr/bin/env bash
# The main job, as `make demo` runs it: install what is missing (the demo's few packages,
# scripts/bootstrap.sh demo), build the antsm tool (preset demo: optimised, no tests), run the
# bundled SIL demo scenario; its report, summary, time series, run.mat and plots land in
# out/omni-network-pd/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/bootstrap.sh demo
# Configured once (again when the presets change); the build re-runs CMake itself whenever a
# CMakeLists.txt changes.
[[ build/demo/build.ninja -nt CMakePresets.json ]] || cmake --preset demo >/dev/null
cmake --build --preset demo --target antsm
build/demo/sil/antsm run omni-network-pd --out out/omni-network-pd
