#!/usr/bin/env bash
# Counted instructions per call of RNEA, CRBA, ABA and the frame Jacobian on the LWR-4, fixed
# and floating base, with callgrind: the difference between runs of 2000 and 1000 calls,
# divided by 1000, so start-up and model loading cancel. Machine load does not change them.
# Usage: benches/callgrind_algorithms.sh [OP ...]   (needs valgrind; OP: rnea crba aba jacobian)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --example algorithm_calls
bin=target/release/examples/algorithm_calls
count() {
  local out
  out="$(mktemp)"
  valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" "$@" > /dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1 }'
  rm -f "$out"
}
ops=("$@")
[ ${#ops[@]} -gt 0 ] || ops=(rnea crba aba jacobian)
for op in "${ops[@]}"; do
  for base in fixed floating; do
    a="$(count "$op" "$base" 1000)"
    b="$(count "$op" "$base" 2000)"
    printf '%-9s %-9s %7d instructions per call\n' "$op" "$base" $(( (b - a) / 1000 ))
  done
done
