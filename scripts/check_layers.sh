#!/usr/bin/env bash
# Checks the layering rules of DESIGN.md that the compiler cannot:
#  - firmware/ includes only firmware/, hal/ interfaces, Eigen and non-allocating std headers;
#  - firmware/ never includes a HAL backend, sil/, an OS header or an allocating std header;
#  - no source file in firmware/, hal/ or sil/ is longer than 400 lines (DESIGN.md: files stay small).
set -euo pipefail
root="${1:-$(git rev-parse --show-toplevel)}"
cd "$root"
fail=0

forbidden_std='iostream|string|vector|map|unordered_map|set|unordered_set|memory|thread|mutex|chrono|functional|list|deque|regex|sstream|fstream|filesystem|any'
hits=$(grep -rnE "#include[[:space:]]*<(${forbidden_std})>" firmware || true)
if [[ -n "$hits" ]]; then
  echo "firmware/ includes a header that allocates or needs an OS:"; echo "$hits"; fail=1
fi
hits=$(grep -rnE '#include[[:space:]]*[<"](sil/|hal/(loopback|socketcan|udp|target)/|tests/|unistd|sys/|pthread|linux/)' firmware || true)
if [[ -n "$hits" ]]; then
  echo "firmware/ includes a backend, the SIL, tests or an OS header:"; echo "$hits"; fail=1
fi
hits=$(grep -rnE '\b(malloc|calloc|realloc|free)\(|[^_[:alnum:]]new[[:space:]]+[A-Za-z_]|std::(vector|string|function|shared_ptr|unique_ptr)\b' firmware \
  | grep -vE '^\S+:[0-9]+:\s*(//|\*)' || true)
if [[ -n "$hits" ]]; then
  echo "firmware/ seems to allocate:"; echo "$hits"; fail=1
fi
while IFS= read -r f; do
  n=$(wc -l <"$f")
  if ((n > 400)); then echo "$f has $n lines (split it by concept; limit 400)"; fail=1; fi
done < <(find firmware hal sil -name '*.hpp' -o -name '*.cpp' -o -name '*.h')
if ((fail == 0)); then echo "layering: ok"; fi
exit "$fail"
