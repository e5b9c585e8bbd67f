#!/usr/bin/env bash
# Static checks: `lint.sh format` (clang-format, no changes allowed) and
# `lint.sh tidy BUILD_DIR` (clang-tidy with .clang-tidy on every firmware/hal/sil source,
# findings are errors; clean results are cached by content, scripts/clang_tidy_cached.py).
# Test sources are compiled with the full warning set but not clang-tidied (clang-tidy 22
# takes ~14 s per unit: the 101 test units would add ~12 min on two cores).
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
    # GCC-only warning flags in the compile database are not clang errors (the script adds
    # -Wno-unknown-warning-option). Clean results are cached by content: see the script.
    python3 "$root/scripts/clang_tidy_cached.py" "$build" "$root/(firmware|hal|sil)/.*\.cpp\$" \
      -j "$(nproc)" --log "$build/clang-tidy.log" --tool clang-tidy-22
    ;;
  *)
    echo "usage: lint.sh format | tidy BUILD_DIR" >&2
    exit 2
    ;;
esac
