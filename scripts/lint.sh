#!/usr/bin/env bash
# Static checks: `lint.sh format` (clang-format, no changes allowed) and
# `lint.sh tidy BUILD_DIR` (clang-tidy with .clang-tidy on every firmware/hal/sil source,
# findings are errors). Test sources are compiled with the full warning set but not
# clang-tidied: at ~25 s per translation unit that would double the CI time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

case "${1:-}" in
  format)
    mapfile -t files < <(git ls-files -co --exclude-standard -- '*.cpp' '*.hpp' '*.h')
    clang-format --dry-run --Werror "${files[@]}"
    echo "clang-format: ${#files[@]} files clean"
    ;;
  tidy)
    build="${2:?usage: lint.sh tidy BUILD_DIR}"
    [[ -f "$build/compile_commands.json" ]] || { echo "lint: no $build/compile_commands.json (configure first)" >&2; exit 2; }
    # GCC-only warning flags in the compile database are not clang errors.
    run-clang-tidy -p "$build" -j "$(nproc)" -quiet -extra-arg=-Wno-unknown-warning-option \
      "$root/(firmware|hal|sil)/.*\.cpp\$" \
      > "$build/clang-tidy.log" 2>&1 || true
    if grep -qE "(warning|error):" "$build/clang-tidy.log"; then
      grep -E -A3 "(warning|error):" "$build/clang-tidy.log" | head -200
      echo "clang-tidy: findings above (full log: $build/clang-tidy.log)" >&2
      exit 1
    fi
    echo "clang-tidy: clean ($(git ls-files -co --exclude-standard -- 'firmware/*.cpp' 'hal/*.cpp' 'sil/*.cpp' | wc -l) translation units)"
    ;;
  *)
    echo "usage: lint.sh format | tidy BUILD_DIR" >&2
    exit 2
    ;;
esac
