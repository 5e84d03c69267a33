#!/usr/bin/env bash
# Side-by-side peer comparison on this machine (not part of CI): Pinocchio 4 (C++, header-only,
# -O3 -march=native, headers from the libpinocchio and cmeel-eigen wheels) against orbhls (LTO,
# target-cpu=native), on the same LWR-4 models and states, in the same run. Each harness runs
# three times, interleaved; the table shows the median of the three medians and the ratio.
# Usage: benches/peers/run.sh [WORKDIR]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="${1:-$(mktemp -d)}"
mkdir -p "$work"

if [ ! -x "$work/venv/bin/python" ]; then
  python3 -m venv "$work/venv"
  "$work/venv/bin/pip" install --quiet pin cmeel-eigen
fi
py="$work/venv/bin/python"
prefix="$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix"

"$py" "$here/dump_pinocchio_model.py" "$root/assets/lwr4.urdf" fixed "$work/lwr4_fixed.txt"
"$py" "$here/dump_pinocchio_model.py" "$root/assets/orbital_lwr4.urdf" floating "$work/orbital_lwr4_floating.txt"

if [ ! -x "$work/pinocchio_bench" ] || [ "$here/pinocchio_bench.cpp" -nt "$work/pinocchio_bench" ]; then
  echo "building the Pinocchio harness (a few minutes)..." >&2
  g++ -O3 -march=native -DNDEBUG -std=c++17 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -w -I"$prefix/include" -I"$prefix/include/eigen3" \
    "$here/pinocchio_bench.cpp" -o "$work/pinocchio_bench"
fi

echo "building the orbhls harness..." >&2
(cd "$root" && CARGO_TARGET_DIR="$root/target/peers" RUSTFLAGS="-C target-cpu=native" \
  cargo bench --bench peers --no-run --quiet 2>/dev/null)
orbhls_bin="$(ls -t "$root"/target/peers/release/deps/peers-* | grep -v '\.d$' | head -n 1)"

: > "$work/results.txt"
for round in 1 2 3; do
  "$work/pinocchio_bench" "$work/lwr4_fixed.txt" "$work/orbital_lwr4_floating.txt" >> "$work/results.txt"
  (cd "$root" && "$orbhls_bin") >> "$work/results.txt"
done

"$py" - "$work/results.txt" <<'PY'
import collections, statistics, sys, platform
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    peer, name, ns = line.split()
    runs[(peer, name)].append(float(ns))
names = sorted({n for _, n in runs})
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
print(f"machine: {cpu}, {len(open('/proc/cpuinfo').read().split('processor')) - 1} cores; medians of 3 runs, ns per call")
print(f"| {'operation':32} | {'Pinocchio 4':>11} | {'orbhls':>8} | {'orbhls / Pinocchio':>18} |")
print(f"|{'-'*34}|{'-'*13}|{'-'*10}|{'-'*20}|")
for n in names:
    p = statistics.median(runs[("pinocchio", n)]) if runs[("pinocchio", n)] else float("nan")
    o = statistics.median(runs[("orbhls", n)]) if runs[("orbhls", n)] else float("nan")
    print(f"| {n:32} | {p:11.1f} | {o:8.1f} | {o / p:18.2f} |")
PY
