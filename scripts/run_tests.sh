#!/usr/bin/env bash
# The whole test suite, as `make test` and CI run it: install what is missing, check
# formatting, build and test the optimised host build (every test), build and test the
# ASan+UBSan build (all but the scenario specs, which are full SIL runs and 10x slower
# there, and the benchmark smoke runs), then clang-tidy.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

declare -a timings=()
stage() {
  local name="$1"; shift
  echo
  echo "=== ${name}"
  local t0=$SECONDS
  "$@"
  timings+=("$(printf '%-28s %4ds' "$name" $((SECONDS - t0)))")
}

stage "bootstrap" scripts/bootstrap.sh host
stage "format" scripts/lint.sh format
stage "configure host-release" cmake --preset host-release
stage "build host-release" cmake --build --preset host-release
stage "test host-release" ctest --preset host-release -j "$(nproc)"
stage "configure host-asan" cmake --preset host-asan
# Only what the ASan test stage runs (the tools and benchmarks are built and run above).
stage "build host-asan" cmake --build --preset host-asan --target antsm_unit_tests \
  antsm_no_heap_runtime_test antsm_component_tests antsm_firmware
stage "test host-asan" ctest --preset host-asan -j "$(nproc)"
stage "clang-tidy" scripts/lint.sh tidy build/host-release

echo
echo "=== all tests passed"
printf '  %s\n' "${timings[@]}"
