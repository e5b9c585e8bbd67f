#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan+UBSan) into build/fuzz and runs each
# for a bounded time, as CI does:  scripts/run_fuzz.sh [SECONDS_PER_TARGET]   (default 20)
# Each target starts from a scratch copy of its committed corpus (tests/fuzz/corpus/<target>,
# never modified) with its dictionary, if any. Targets run side by side, one per core
# (ANTSM_FUZZ_JOBS overrides). Fails if any target crashes, trips an invariant, hangs for
# more than 5 s on one input or exceeds 2 GB, and prints the reproducer to run again.
# ANTSM_FUZZ_KNOWN_ISSUES=name,... tolerates reported, unfixed bugs by name (see the targets).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

seconds=${1:-20}
jobs=${ANTSM_FUZZ_JOBS:-$(nproc)}
build=build/fuzz
targets=(fuzz_can_frames fuzz_sdo_server fuzz_agent_packet fuzz_joint_board fuzz_scenario)

if ! command -v clang++ >/dev/null; then
  echo "run_fuzz.sh: clang++ not found (Debian: apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi

t0=$SECONDS
echo "=== build ${build}"
cmake -S tests/fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build"
build_s=$((SECONDS - t0))

run_one() {
  local t="$1" work="$build/run/$1"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  cp -R "tests/fuzz/corpus/$t/." "$work/corpus/"
  local dict=()
  [[ -f "tests/fuzz/$t.dict" ]] && dict=("-dict=tests/fuzz/$t.dict")
  # fuzz_scenario: inputs up to its kMaxInput, so that an expression can outgrow the loader's
  # limits (sil/scenario/expression.hpp); the others keep libFuzzer's guess from the corpus.
  local len=()
  [[ "$t" == fuzz_scenario ]] && len=(-max_len=20000)
  local rc=0
  "$build/$t" "$work/corpus" "${dict[@]}" "${len[@]}" -max_total_time="$seconds" -timeout=5 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    </dev/null >"$work/log" 2>&1 || rc=$?
  echo "$rc" >"$work/rc"
}

echo "=== fuzz ${#targets[@]} targets, ${seconds} s each, ${jobs} at a time" \
  "${ANTSM_FUZZ_KNOWN_ISSUES:+(known issues tolerated: $ANTSM_FUZZ_KNOWN_ISSUES)}"
# Scratch files of fuzz_scenario (one scenario file per input) on tmpfs, gone at the end even
# if a target crashed.
shm_base=/dev/shm
[[ -d "$shm_base" && -w "$shm_base" ]] || shm_base=${TMPDIR:-/tmp}
ANTSM_FUZZ_TMPDIR=$(mktemp -d "$shm_base/antsm-fuzz.XXXXXX")
export ANTSM_FUZZ_TMPDIR
trap 'rm -rf "$ANTSM_FUZZ_TMPDIR"' EXIT

t1=$SECONDS
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
run_s=$((SECONDS - t1))

stat() {  # stat <name> <log>: a -print_final_stats value
  sed -n "s/^stat::$1: *//p" "$2" | tail -1
}

failed=0
echo
printf '%-18s %-6s %12s %9s %6s %7s %8s\n' target result executions exec/s cov features corpus
for t in "${targets[@]}"; do
  work="$build/run/$t"
  log="$work/log"
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  result=ok
  [[ "$(cat "$work/rc")" == 0 ]] || { result=FAILED; failed=1; }
  printf '%-18s %-6s %12s %9s %6s %7s %8s\n' "$t" "$result" "$(stat number_of_executed_units "$log")" \
    "$(stat average_exec_per_sec "$log")" "${cov:--}" "${ft:--}" "$(find "$work/corpus" -type f | wc -l)"
done

for t in "${targets[@]}"; do
  work="$build/run/$t"
  [[ "$(cat "$work/rc")" == 0 ]] && continue
  echo
  echo "=== $t failed (log: $work/log)"
  grep -m 6 -E 'invariant violated|^  [^ ]|runtime error|ERROR: |SUMMARY: ' "$work/log" || tail -20 "$work/log"
  for a in "$work"/artifacts/*; do
    [[ -e "$a" ]] || continue
    echo "reproducer: $a ($(wc -c <"$a") bytes)"
    echo "  run again:  $build/$t $a"
    echo "  hex:        $(od -An -v -tx1 "$a" | tr -d ' \n' | cut -c1-512)"
  done
done

if ((failed)) && [[ -z "${ANTSM_FUZZ_KNOWN_ISSUES:-}" ]]; then
  echo
  echo "(a bug already reported can be tolerated by name until fixed: see tests/fuzz/README.md)"
fi
echo
echo "build ${build_s} s, fuzzing ${run_s} s, total $((SECONDS - t0)) s"
exit "$failed"
