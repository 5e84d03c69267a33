#!/usr/bin/env bash
# Counted instructions (valgrind's callgrind) of one M1 period (without delay compensation,
# with prediction, with prediction and passivity) and of RNEA, CRBA, ABA and the
# frame Jacobian on the LWR-4, against the counts committed in benches/instructions.txt.
# Counts do not depend on machine load, so a slower change shows here whatever the machine is
# doing. Fails when a count exceeds its committed value by more than 3 %.
#   benches/instructions.sh            compare
#   benches/instructions.sh --update   rewrite benches/instructions.txt with the new counts
# Needs valgrind. Counts are for the default x86-64 target of this toolchain.
set -euo pipefail
cd "$(dirname "$0")/.."
file=benches/instructions.txt
now="$(mktemp)"
m1="$(benches/callgrind_m1.sh | awk '{print $5}')"
echo "m1_period $m1" > "$now"
for comp in prediction both; do
  echo "m1_period_$comp $(benches/callgrind_m1.sh "$comp" | awk '{print $5}')" >> "$now"
done
benches/callgrind_algorithms.sh | awk '{print $1 "_" $2, $3}' >> "$now"
if [ "${1:-}" = --update ]; then
  cp "$now" "$file"
  cat "$file"
  exit 0
fi
python3 - "$file" "$now" <<'PY'
import sys
base = dict(l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("#"))
now = dict(l.split() for l in open(sys.argv[2]) if l.strip())
worse = []
print(f"{'operation':18} {'committed':>10} {'now':>10} {'change':>8}")
for k, v in now.items():
    b = int(base.get(k, 0)) or None
    change = (int(v) / b - 1) * 100 if b else float("nan")
    print(f"{k:18} {b or '-':>10} {v:>10} {change:+7.1f}%")
    if b and int(v) > 1.03 * b:
        worse.append(k)
if worse:
    sys.exit(f"more instructions than committed (> 3 %): {', '.join(worse)}")
PY
