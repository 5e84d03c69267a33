#!/usr/bin/env bash
# Side-by-side peer comparison on this machine (not part of CI): Pinocchio 4 (C++, header-only,
# -O3 -march=native, headers from the libpinocchio and cmeel-eigen wheels) and dynibo (Rust,
# from crates.io, fat LTO, target-cpu=native) against orbhls (LTO, target-cpu=native), on the
# same LWR-4 models and states, in the same run. The dynibo harness first checks its outputs
# against those orbhls writes for the same states (dynibo's fixed gravity, 9.80665) and stops
# the run if they disagree beyond 1e-9 relative. The harnesses run ROUNDS times (default 5),
# interleaved; the table shows the median of the medians and the ratios to Pinocchio and
# to the fastest peer.
# The dynibo harness is a standalone cargo project (benches/peers/dynibo), built into WORKDIR.
# Usage: [ROUNDS=5] benches/peers/run.sh [WORKDIR]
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

echo "building the dynibo harness..." >&2
CARGO_TARGET_DIR="$work/dynibo-target" RUSTFLAGS="-C target-cpu=native" \
  cargo build --release --quiet --manifest-path "$here/dynibo/Cargo.toml"
dynibo_bin="$work/dynibo-target/release/orbhls-peer-dynibo"
(cd "$root" && "$orbhls_bin" --reference "$work/orbhls_reference.txt" --gravity 9.80665)

: > "$work/results.txt"
rounds="${ROUNDS:-5}"
for round in $(seq "$rounds"); do
  "$work/pinocchio_bench" "$work/lwr4_fixed.txt" "$work/orbital_lwr4_floating.txt" >> "$work/results.txt"
  "$dynibo_bin" "$root/assets/lwr4.urdf" "$root/assets/orbital_lwr4.urdf" "$work/orbhls_reference.txt" \
    >> "$work/results.txt" 2> "$work/dynibo_check.txt" || { cat "$work/dynibo_check.txt" >&2; exit 1; }
  (cd "$root" && "$orbhls_bin") >> "$work/results.txt"
done
cat "$work/dynibo_check.txt" >&2

"$py" - "$work/results.txt" "$rounds" <<'PY'
import collections, math, statistics, sys, platform
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    peer, name, ns = line.split()
    runs[(peer, name)].append(float(ns))
names = sorted({n for _, n in runs})
med = lambda peer, n: statistics.median(runs[(peer, n)]) if runs[(peer, n)] else math.nan
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
print(f"machine: {cpu}, {len(open('/proc/cpuinfo').read().split('processor')) - 1} cores; medians of {sys.argv[2]} runs, ns per call")
print(f"| {'operation':32} | {'Pinocchio 4':>11} | {'dynibo':>8} | {'orbhls':>8} | {'orbhls / Pinocchio':>18} | {'orbhls / fastest peer':>21} |")
print(f"|{'-'*34}|{'-'*13}|{'-'*10}|{'-'*10}|{'-'*20}|{'-'*23}|")
for n in names:
    p, d, o = med("pinocchio", n), med("dynibo", n), med("orbhls", n)
    peers = [x for x in (p, d) if not math.isnan(x)]
    fastest = min(peers) if peers else math.nan
    cell = lambda x: f"{x:.1f}" if not math.isnan(x) else "n/a"
    print(f"| {n:32} | {cell(p):>11} | {cell(d):>8} | {cell(o):>8} | {o / p:18.2f} | {o / fastest:21.2f} |")
print("dynibo: checked against orbhls (1e-9 relative) before timing; its gravity is fixed at 9.80665;")
print("its frame Jacobian is the world-aligned one at the tool origin (it has no body-frame one).")
PY
