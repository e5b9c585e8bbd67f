#!/usr/bin/env bash
# The main job, as `make demo` runs it: install what is missing, build the optimised host
# tools, run the SIL demo and leave its CSV and plot in out/pd-demo.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/bootstrap.sh host
cmake --preset host-release >/dev/null
cmake --build --preset host-release --target antsm-pd-demo
build/host-release/sil/antsm-pd-demo --out out/pd-demo
