#!/usr/bin/env bash
# The target stage (toolchain/README.md): install what is missing, build the Cortex-M7 and
# Cortex-M4F presets and the host step-count program, then run every check: the images free
# of any allocator, the on-target math tests and both images under QEMU, the size budgets,
# the worst-case stack, the M7 instruction counts of the control steps against their share
# of the 1 kHz period, the host callgrind counts. Every check runs even if one fails; the
# summary lists them and the exit status is non-zero if any failed.
# The Cortex-M7 build compiles the whole firmware library for the target; the Cortex-M4F
# build here compiles what its image needs (the joint board is header-only):
# `cmake --build --preset cortex-m4f` builds the whole library for the M4F as well.
# The host step-count program is part of the host-release preset (ANTSM_STEP_COUNTS).
# Environment: ANTSM_JOBS (build parallelism, default 2).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs="${ANTSM_JOBS:-2}"
host_build=build/host-release
out=build/cortex-m7/target-checks
m7=build/cortex-m7
m4=build/cortex-m4f
checks=toolchain/checks

declare -a timings=() failed=()
stage() {  # a build step: stops the stage on failure
  local name="$1"; shift
  echo; echo "=== ${name}"
  local t0=$SECONDS
  "$@"
  timings+=("$(printf '%-34s %-4s %4ds' "$name" ok $((SECONDS - t0)))")
}
check() {  # a check: recorded, the stage goes on
  local name="$1"; shift
  echo; echo "=== ${name}"
  local t0=$SECONDS result=ok
  "$@" || { result=FAIL; failed+=("$name"); }
  timings+=("$(printf '%-34s %-4s %4ds' "$name" "$result" $((SECONDS - t0)))")
}
no_heap() {
  local elf
  for elf in "$@"; do
    cmake -DNM=arm-none-eabi-nm -DARCHIVE="$elf" -P toolchain/cmake/check_no_heap_symbols.cmake
  done
}

t_start=$SECONDS
stage "bootstrap" bash -c "scripts/bootstrap.sh target && scripts/bootstrap.sh host"
stage "configure cortex-m7" cmake --preset cortex-m7
stage "build cortex-m7" cmake --build --preset cortex-m7 -j "$jobs"
stage "configure cortex-m4f" cmake --preset cortex-m4f
stage "build cortex-m4f" cmake --build --preset cortex-m4f -j "$jobs" --target joint-board
stage "configure host-release" cmake --preset host-release
stage "build host step counts" cmake --build --preset host-release -j "$jobs" --target antsm_step_counts
mkdir -p "$out"

# The arm controller, one image per law role (toolchain/images/arm_image.hpp).
roles=(consensus consensus-ukf teleop-master teleop-slave smms-leader smms-follower)
arms=()
for r in "${roles[@]}"; do arms+=("$m7/toolchain/arm-controller-$r.elf"); done
joint="$m4/toolchain/joint-board.elf"
tests="$m7/tests/target/m7-math-tests.elf"
timing="$m7/tests/target/m7-step-timing.elf"
check "no heap in the images" no_heap "${arms[@]}" "$joint" "$tests" "$timing"
# The node and law entry points, where the compiler kept them out of line.
entry_points='(12control_step|8on_frame|7on_tick|9on_sample|4step)E'
for r in "${roles[@]}"; do
  check "stack arm-controller-$r" "$checks/check_stack.py" --elf "$m7/toolchain/arm-controller-$r.elf" \
    --build-dir "$m7" --budget 24576 --report "$entry_points" --json "$out/stack.arm-controller-$r.json"
done
check "stack joint-board" "$checks/check_stack.py" --elf "$joint" --build-dir "$m4" \
  --budget 4096 --report "$entry_points" --json "$out/stack.joint-board.json"
check "stack per control step (M7)" "$checks/check_stack.py" --elf "$timing" --build-dir "$m7" \
  --budget 24576 --report "$entry_points" --json "$out/stack.m7-step-timing.json"
check "math tests on the M7 (QEMU)" "$checks/run_qemu.py" --machine mps2-an500 --elf "$tests" \
  --log "$out/m7-math-tests.log"
for r in "${roles[@]}"; do
  check "arm-controller-$r image (QEMU)" "$checks/run_qemu.py" --machine mps2-an500 \
    --elf "$m7/toolchain/arm-controller-$r.elf" --stack-json "$out/stack.arm-controller-$r.json" \
    --period-budget "arm-controller-$r" --json "$out/period.arm-controller-$r.json" \
    --log "$out/arm-controller-$r.log"
done
check "joint-board image (QEMU)" "$checks/run_qemu.py" --machine mps2-an386 --elf "$joint" \
  --stack-json "$out/stack.joint-board.json" --log "$out/joint-board.log"
for r in "${roles[@]}"; do
  check "size arm-controller-$r" "$checks/check_size.py" --elf "$m7/toolchain/arm-controller-$r.elf" \
    --image "arm-controller-$r" --json "$out/size.arm-controller-$r.json"
done
check "size joint-board" "$checks/check_size.py" --elf "$joint" --image joint-board \
  --json "$out/size.joint-board.json"
check "M7 step timing (QEMU -icount)" "$checks/wcet_campaign.py" --elf "$timing" \
  --stack-json "$out/stack.m7-step-timing.json" --json "$out/wcet.json"
check "host step counts (callgrind)" "$checks/host_callgrind.py" \
  --program "$host_build/tests/target/antsm_step_counts" --out-dir "$out/callgrind" --json "$out/host.json"

echo
echo "=== summary (figures in $out)"
python3 "$checks/summary.py" "$out"
echo
printf '  %s\n' "${timings[@]}"
echo "  target stage: $((SECONDS - t_start)) s"
if ((${#failed[@]} > 0)); then
  printf 'target checks FAILED: %s\n' "${failed[*]}" >&2
  exit 1
fi
echo "=== all target checks passed"
