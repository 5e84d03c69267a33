#!/usr/bin/env bash
# Builds the release artifacts of the Python package into dist/:
#   - an abi3 wheel for x86_64 Linux tagged manylinux_2_28 (glibc 2.28: RHEL 8, Ubuntu 20.04,
#     Debian 10 and newer), linked with zig against glibc 2.28's symbols;
#   - the sdist.
# and checks them: `auditwheel show` must allow the wheel's tag, no symbol of the extension may
# need a glibc newer than 2.28, and the sdist must build into a wheel with the same files.
#
# Usage: scripts/build-wheels.sh   (from anywhere; needs cargo and python3 >= 3.11)
#
# It installs what it needs into a virtual environment of its own (target/wheel-venv: maturin,
# ziglang, auditwheel), so it runs on a fresh machine. The sdist is built with
# CARGO_TARGET_DIR=target (the repository's), so that dependencies already compiled there are
# reused. ORBHLS_SKIP_SDIST_BUILD=1 skips that last check.
# aarch64 (documented, not run in CI): `rustup target add aarch64-unknown-linux-gnu`, then
#   maturin build --release --zig --compatibility manylinux_2_28 --target aarch64-unknown-linux-gnu --out dist
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"

MAX_GLIBC="2.28"
TAG="manylinux_2_28"
venv="${ORBHLS_WHEEL_VENV:-$repo/target/wheel-venv}"

step() { printf '\n==> %s\n' "$*"; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f s", b - a }'; }

step "build environment: $venv (maturin, ziglang, auditwheel)"
t0="$(now)"
# A venv's scripts name its interpreter by absolute path: one moved with target/ (or made
# for another checkout) is made again.
shebang="$(head -n 1 "$venv/bin/pip" 2> /dev/null || true)"
if [ ! -x "$venv/bin/python" ] || [ "${shebang#"#!$venv/bin/"}" = "$shebang" ]; then
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --upgrade pip
fi
"$venv/bin/python" -m pip install --quiet "maturin==1.16.0" "ziglang==0.17.1" "auditwheel==6.8.2"
# maturin finds zig (python-zig) and auditwheel on PATH.
export PATH="$venv/bin:$PATH"
echo "ready in $(since "$t0")"

mkdir -p dist
rm -f dist/orbhls-*.whl dist/orbhls-*.tar.gz

step "wheel: maturin build --release --zig --compatibility $TAG"
t0="$(now)"
maturin build --release --zig --compatibility "$TAG" --out dist
echo "wheel built in $(since "$t0")"

step "sdist: maturin sdist"
maturin sdist --out dist

shopt -s nullglob
wheels=(dist/orbhls-*.whl)
sdists=(dist/orbhls-*.tar.gz)
shopt -u nullglob
if [ "${#wheels[@]}" -ne 1 ] || [ "${#sdists[@]}" -ne 1 ]; then
  echo "expected one wheel and one sdist in dist/, found: ${wheels[*]:-} ${sdists[*]:-}" >&2
  exit 1
fi
wheel="${wheels[0]}"
sdist="${sdists[0]}"

step "checks of $(basename "$wheel")"
# The tags in the file name: abi3 and a manylinux platform no newer than MAX_GLIBC.
"$venv/bin/python" - "$wheel" "$MAX_GLIBC" <<'EOF'
import re
import sys
from pathlib import Path

name, max_glibc = Path(sys.argv[1]).name, tuple(map(int, sys.argv[2].split(".")))
m = re.fullmatch(r"orbhls-[^-]+-(cp3\d+)-(abi3)-(manylinux_(\d+)_(\d+)_x86_64)\.whl", name)
if not m:
    sys.exit(f"{name}: not an abi3 manylinux x86_64 wheel")
if (int(m[4]), int(m[5])) > max_glibc:
    sys.exit(f"{name}: tagged {m[3]}, newer than glibc {sys.argv[2]}")
print(f"tags: python {m[1]}, abi {m[2]}, platform {m[3]}")
EOF

# auditwheel must find the wheel consistent with a tag at least as old as the wheel's own.
audit="$(auditwheel show "$wheel")"
echo "$audit"
"$venv/bin/python" - "$wheel" "$audit" <<'EOF'
import re
import sys
from pathlib import Path

name, audit = Path(sys.argv[1]).name, " ".join(sys.argv[2].split())
tagged = re.search(r"manylinux_(\d+)_(\d+)_x86_64", name)
if not tagged:
    sys.exit(f"{name}: no manylinux tag")
found = re.search(r'is consistent with the following platform tag: "manylinux_(\d+)_(\d+)_x86_64"', audit)
if not found:
    sys.exit(f"auditwheel: {name} is not consistent with any manylinux tag")
if (int(found[1]), int(found[2])) > (int(tagged[1]), int(tagged[2])):
    sys.exit(f"auditwheel: {name} needs manylinux_{found[1]}_{found[2]}, newer than its tag")
print(f"auditwheel: consistent with manylinux_{found[1]}_{found[2]}_x86_64, the wheel's tag "
      f"manylinux_{tagged[1]}_{tagged[2]} is allowed")
EOF

# The newest glibc symbol version any shared object of the wheel needs (.gnu.version_r, read
# with pyelftools, which auditwheel brings).
"$venv/bin/python" - "$wheel" "$MAX_GLIBC" <<'EOF'
import io
import sys
import zipfile

from elftools.elf.elffile import ELFFile
from elftools.elf.gnuversions import GNUVerNeedSection

wheel, limit = sys.argv[1], tuple(map(int, sys.argv[2].split(".")))
newest, objects = (0,), []
with zipfile.ZipFile(wheel) as z:
    for entry in z.namelist():
        if not entry.endswith(".so") and ".so." not in entry:
            continue
        objects.append(entry)
        elf = ELFFile(io.BytesIO(z.read(entry)))
        for section in elf.iter_sections():
            if not isinstance(section, GNUVerNeedSection):
                continue
            for _, auxes in section.iter_versions():
                for aux in auxes:
                    if aux.name.startswith("GLIBC_") and aux.name[6:][0].isdigit():
                        newest = max(newest, tuple(map(int, aux.name[6:].split("."))))
if not objects:
    sys.exit(f"{wheel}: no shared object in the wheel")
version = ".".join(map(str, newest))
print(f"newest GLIBC symbol version needed by {', '.join(objects)}: GLIBC_{version}")
if newest > limit:
    sys.exit(f"GLIBC_{version} is newer than {sys.argv[2]}: the wheel would not load there")
EOF

if [ "${ORBHLS_SKIP_SDIST_BUILD:-0}" != 1 ]; then
  step "sdist: pip wheel $(basename "$sdist") (CARGO_TARGET_DIR=target)"
  t0="$(now)"
  out="$(mktemp -d)"
  CARGO_TARGET_DIR="$repo/target" "$venv/bin/python" -m pip wheel --quiet --no-cache-dir --no-deps \
    --wheel-dir "$out" "$sdist"
  echo "sdist built in $(since "$t0")"
  # The same package files (the extension under its own name aside) as the release wheel.
  "$venv/bin/python" - "$wheel" "$out"/orbhls-*.whl <<'EOF'
import sys
import zipfile

def files(path):
    with zipfile.ZipFile(path) as z:
        return {n for n in z.namelist() if ".dist-info/" not in n}

release, from_sdist = files(sys.argv[1]), files(sys.argv[2])
if release != from_sdist:
    sys.exit(f"the sdist's wheel differs: only in the release wheel {sorted(release - from_sdist)}, "
             f"only in the sdist's {sorted(from_sdist - release)}")
print(f"the sdist builds a wheel with the same {len(release)} files")
EOF
  rm -rf "$out"
fi

step "dist/"
ls -l dist/
