#!/usr/bin/env bash
# Criterion baselines of the algorithm and HLS benches, to compare a change against.
#   benches/baseline.sh save [NAME]      runs the benches and stores them as baseline NAME
#   benches/baseline.sh compare [NAME]   runs them again against NAME and prints the change of
#                                        each median, slowest first (NAME defaults to "main")
# Wall-clock medians on a shared machine move by several percent between runs; read a change
# of a few percent as noise and confirm it with the instruction counts (benches/instructions.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
name="${2:-main}"
case "$mode" in
  save) flag=--save-baseline ;;
  compare) flag=--baseline ;;
  *) echo "usage: benches/baseline.sh save|compare [NAME]" >&2; exit 2 ;;
esac
cargo bench --quiet --bench algorithms --bench hls -- "$flag" "$name"
[ "$mode" = compare ] || exit 0
python3 - <<'PY'
import json, pathlib
rows = []
for est in pathlib.Path("target/criterion").glob("**/change/estimates.json"):
    bench = est.parent.parent.relative_to("target/criterion").as_posix()
    change = json.loads(est.read_text())["median"]["point_estimate"]
    rows.append((change, bench))
print(f"{'benchmark':48} {'median change':>14}")
for change, bench in sorted(rows, reverse=True):
    print(f"{bench:48} {change * 100:+13.1f}%")
PY
