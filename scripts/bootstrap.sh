#!/usr/bin/env bash
# Installs the Debian packages the build needs, and nothing else.
# Idempotent: when everything is present it only queries dpkg and exits.
# Usage: scripts/bootstrap.sh [demo|host|vcan|target|all]   (default: host)
#   demo:   what `make demo` needs: the compiler, the tool's libraries and the plots' Python.
#   host:   compilers, libraries and tools for building and testing everything on the host.
#   vcan:   what tests/vcan needs to boot its own small Linux VM with vcan0
#           (qemu, busybox-static for the initramfs, can-utils, iproute2, ...).
#   target: the Cortex-M cross toolchain with newlib and QEMU's Arm system emulator
#           (toolchain/README.md, scripts/run_target_checks.sh).
#   all:    host + vcan + target.
set -euo pipefail

profile="${1:-host}"

demo_packages=(
  cmake ninja-build g++ make pkg-config ccache
  libeigen3-dev
  libcli11-dev
  libtomlplusplus-dev
  # run.mat, the MATLAB/Octave copy of each run (sil/report/mat_file.hpp).
  libmatio-dev
  # The agent link's MAC and key generation on the host (hal/sodium, antsm keygen).
  libsodium-dev
  python3 python3-matplotlib
)

host_packages=(
  "${demo_packages[@]}"
  libgtest-dev libgmock-dev
  catch2
  libbenchmark-dev
  # The Python module (sil/python) and its pytest suite.
  pybind11-dev python3-dev python3-numpy python3-pytest
  # The Octave read-back of run.mat (tests/octave).
  octave
  # The Debian package: dpkg-shlibdeps for its dependencies, lintian to check it
  # (tests/install).
  dpkg-dev lintian
  # A single-node Slurm cluster for the sharded sweep (tests/slurm), GNU parallel beside it.
  slurm-wlm munge parallel
  clang clang-format libclang-rt-14-dev
  # clang-tidy 22 (Debian 12's security archive) does not walk the system headers' declarations:
  # a quarter of clang-tidy 14's time on the same units (BENCHMARKS.md, the test suite).
  clang-tidy-22
  valgrind
  tshark
  # MuJoCo 2.2, the simulator our plant is compared with (tests/bench/bench_mujoco.cpp).
  libmujoco-dev
  # node-canopen, the third-party CANopen master of tests/canopen, runs on Node.js.
  nodejs
)

# tests/vcan: the guest kernel itself is not installed; tests/vcan/vm/build_vm.sh
# fetches it with `apt-get download` into the build tree.
vcan_packages=(
  qemu-system-x86
  busybox-static
  can-utils
  iproute2
  cpio gzip xz-utils zstd kmod
  apt dpkg coreutils util-linux dash
)

# toolchain/: arm-none-eabi GCC 12, newlib (with nano) and libstdc++ for it, QEMU's mps2
# machines; the host side of the target checks needs cmake, ninja, python3 and valgrind.
target_packages=(
  gcc-arm-none-eabi
  libnewlib-arm-none-eabi
  libstdc++-arm-none-eabi-newlib
  qemu-system-arm
  cmake ninja-build g++ libeigen3-dev python3 valgrind
)

case "$profile" in
  demo)   packages=("${demo_packages[@]}") ;;
  host)   packages=("${host_packages[@]}") ;;
  vcan)   packages=("${vcan_packages[@]}") ;;
  target) packages=("${target_packages[@]}") ;;
  all)    packages=("${host_packages[@]}" "${vcan_packages[@]}" "${target_packages[@]}") ;;
  *) echo "bootstrap: unknown profile '$profile' (expected: demo, host, vcan, target or all)" >&2; exit 2 ;;
esac

# One dpkg query for all of them (a package dpkg has never heard of is simply not listed).
declare -A installed=()
while read -r name state; do
  [[ "$state" == "install ok installed" ]] && installed["${name%%:*}"]=1
done < <(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true)
missing=()
for p in "${packages[@]}"; do
  [[ -n "${installed[$p]:-}" ]] || missing+=("$p")
done

# Debian's nodejs comes without npm (a separate package); other builds of nodejs bring it.
if [[ "$profile" == host || "$profile" == all ]] && ! command -v npm >/dev/null; then
  missing+=(npm)
fi

install_packages() {
  echo "bootstrap: installing missing Debian packages: ${missing[*]}"
  local sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "bootstrap: not root and no sudo; install: ${missing[*]}" >&2; exit 1; }
    # sudo resets the environment: the non-interactive front end is passed through env(1),
    # so no package's configuration dialog can stop the install.
    sudo_cmd=(sudo env DEBIAN_FRONTEND=noninteractive)
  fi
  export DEBIAN_FRONTEND=noninteractive
  if ! "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
    "${sudo_cmd[@]}" apt-get update
    "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
  fi
}

if ((${#missing[@]} > 0)); then
  install_packages
fi

# The npm packages of tests/canopen, pinned by its lock file, into the build tree.
if [[ "$profile" == host || "$profile" == all ]]; then
  "$(dirname "$0")/install_canopen_master.sh"
fi
