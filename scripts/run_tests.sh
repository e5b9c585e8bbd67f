#!/usr/bin/env bash
# The whole test suite, as `make test` and CI run it: install what is missing, check
# formatting, build and test the optimised host build (component tests, scenario specs,
# benchmark smoke runs, the firmware link check, the Python module, the Octave read-back, the
# Slurm sweep), build the Debian package and check it, build and test the ASan+UBSan build (unit
# and component tests; not the scenario specs, which are full SIL runs and 10x slower there,
# nor the benchmarks), the vcan suite (the node processes over SocketCAN, in a VM when the
# kernel has no CAN), the Cortex-M builds with their checks under QEMU (toolchain/README.md),
# the fuzz targets for a bounded time, then clang-tidy.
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
# What ccache served during this run (the compilers run through it: AntsmCompilerCache.cmake).
ccache_stats() {
  command -v ccache >/dev/null || { echo "0 0"; return 0; }
  ccache --print-stats 2>/dev/null |
    awk '$1 ~ /^(direct_cache_hit|preprocessed_cache_hit)$/ {h += $2} $1 == "cache_miss" {m = $2}
         END {print h + 0, m + 0}'
}
read -r ccache_hits0 ccache_misses0 < <(ccache_stats)
stage "format" scripts/lint.sh format
stage "configure host-release" cmake --preset host-release
stage "build host-release" cmake --build --preset host-release
stage "test host-release" ctest --preset host-release -j "$(nproc)"
# The Debian package: built by CPack, checked by lintian, unpacked into a throw-away root and
# run from there (tests/install/check_package.sh).
package_check() {
  rm -f build/host-release/antsm_*.deb
  cmake --build --preset host-release --target package
  local debs=(build/host-release/antsm_*.deb)
  tests/install/check_package.sh "${debs[0]}"
}
stage "package" package_check
# The nodes as processes over SocketCAN on vcan0: natively where the kernel has CAN, else in
# the project's QEMU Linux VM (tests/vcan/README.md).
stage "vcan suite" tests/vcan/run_vcan_suite.sh --bin-dir build/host-release/vcan-bin
# The firmware for the Cortex-M7 and Cortex-M4F: on-target tests and both images under QEMU,
# no heap, size and stack budgets, instructions per control step (toolchain/README.md).
stage "target checks" scripts/run_target_checks.sh
stage "configure host-asan" cmake --preset host-asan
stage "build host-asan" cmake --build --preset host-asan
stage "test host-asan" ctest --preset host-asan -j "$(nproc)"
stage "fuzz (20 s per target)" scripts/run_fuzz.sh 20
stage "clang-tidy" scripts/lint.sh tidy build/host-release

echo
echo "=== all tests passed"
printf '  %s\n' "${timings[@]}"
echo "  total                        $((SECONDS))s"
if command -v ccache >/dev/null; then
  read -r ccache_hits ccache_misses < <(ccache_stats)
  echo "  ccache: $((ccache_hits - ccache_hits0)) objects from the cache," \
    "$((ccache_misses - ccache_misses0)) compiled"
fi
