#!/usr/bin/env bash
# Counted instructions of one M1 control period (observe + step) on the LWR-4, with callgrind:
# the difference between runs of 2000 and 1000 periods, divided by 1000, so start-up and
# model loading cancel. Instruction counts do not depend on machine load, so a change that
# slows the step shows here whatever else the machine is doing.
# Usage: benches/callgrind_m1.sh [compensation]   (needs valgrind; compensation: none,
# prediction, passivity or both, over a loop delay of 5 periods)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --example m1_steps
bin=target/release/examples/m1_steps
comp="${1:-}"
count() {
  local out
  out="$(mktemp)"
  valgrind --tool=callgrind --callgrind-out-file="$out" "$bin" "$1" ${comp:+"$comp"} > /dev/null 2>&1
  callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1 }'
  rm -f "$out"
}
a="$(count 1000)"
b="$(count 2000)"
echo "instructions per M1 period: $(( (b - a) / 1000 ))  (1000 periods: $a, 2000 periods: $b)"
