#!/usr/bin/env bash
# Runs every test of orbhls on a fresh machine: Rust tests, lints, docs, the examples, the
# shipped scenarios, the fuzz targets, the counted instructions, the release wheel and sdist
# (scripts/build-wheels.sh) with the wheel installed into a fresh virtual environment for the
# Python tests, the crates' publish dry run, and the documentation site with a browser check.
# Usage: scripts/test-all.sh   (from anywhere; needs cargo and python3 >= 3.11)
set -euo pipefail
cd "$(dirname "$0")/.."

# Each step prints the time it starts, so that a CI log shows what every step costs.
step() { printf '\n==> %s  [%s]\n' "$*" "$(date -u +%T)"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo doc (warnings are errors)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "cargo test"
# The property suites draw a fresh seed every run; it is printed so a failure can be replayed
# (PROPTEST_RNG_SEED=N cargo test), and proptest keeps each failing case in the
# proptest-regressions/ folder beside its suite, which is committed and replayed first.
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-$(od -An -N4 -tu4 /dev/urandom | tr -d ' ')}"
echo "proptest seed: PROPTEST_RNG_SEED=$PROPTEST_RNG_SEED"
cargo test

step "Rust example: the M1 step in a user's 1 kHz loop"
cargo run --quiet --example m1_loop

step "crates: cargo publish --workspace --dry-run (packages orbhls-core, orbhls-sim, orbhls and builds each)"
# --allow-dirty: a local run with uncommitted changes checks them too (CI's clone is clean).
cargo publish --workspace --dry-run --allow-dirty --quiet

if [ -d assets/scenarios ]; then
  step "every shipped scenario on the simulated facility (release build)"
  cargo build --release --quiet -p orbhls-sim --bin orbhls
  out="$(mktemp -d)"
  for s in assets/scenarios/*.toml; do
    name="$(basename "$s" .toml)"
    target/release/orbhls run "$s" --out "$out/$name.mcap" --summary "$out/$name.json"
  done
fi

step "fuzzing: each cargo fuzz target for 60 s (scripts/fuzz.sh)"
scripts/fuzz.sh 60

step "counted instructions against benches/instructions.txt (valgrind)"
if ! command -v valgrind > /dev/null; then
  echo "installing valgrind"
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && apt-get install -y -qq valgrind > /dev/null
  else sudo apt-get update -qq && sudo apt-get install -y -qq valgrind > /dev/null; fi
fi
benches/instructions.sh

step "Python wheel and sdist (scripts/build-wheels.sh: manylinux_2_28, auditwheel, glibc, sdist build)"
scripts/build-wheels.sh

step "Python package: the built wheel in a fresh virtual environment, its pytest suite"
venv="$(mktemp -d)/venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet dist/orbhls-*-manylinux_*.whl
"$venv/bin/python" -m pip install --quiet pytest pin mcap mcap-protobuf-support protobuf matplotlib "ruff~=0.17.0" pyarrow tomli-w "dask[distributed]" \
  "example-robot-data==6.0.0"
# The tests import the installed wheel, not python/orbhls (python/tests/test_installed.py).
ORBHLS_EXPECT_INSTALLED=1 "$venv/bin/python" -m pytest -q python/tests
step "Python example: an HLS loop with the user's OBSW"
MPLBACKEND=Agg "$venv/bin/python" examples/m1_loop.py "$(mktemp -d)/m1_momentum.png"

step "documentation site: scripts/build-docs.sh (mkdocs build --strict, Python and Rust API, scenario keys)"
scripts/build-docs.sh

step "documentation site: every code example of its pages (scripts/check_doc_examples.py)"
"$venv/bin/python" scripts/check_doc_examples.py target/site-src

step "documentation site in headless chromium (scripts/check_site.py: pages, search, API)"
if ! command -v chromium > /dev/null; then
  echo "installing chromium"
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && apt-get install -y -qq chromium > /dev/null
  else sudo apt-get update -qq && sudo apt-get install -y -qq chromium > /dev/null; fi
fi
target/docs-venv/bin/python scripts/check_site.py site

step "campaign: the shipped campaign through orbhls campaign run, replay and report"
cdir="$(mktemp -d)"
export ORBHLS_PYTHON="$venv/bin/python"
target/release/orbhls campaign run assets/campaigns/scenario1_errors_delays.toml --out "$cdir/c"
target/release/orbhls campaign replay "$cdir/c" r000013 --method p1 --summary "$cdir/r13.json"
target/release/orbhls campaign report "$cdir/c" --out "$cdir/report" \
  --replay-dir campaign-out/scenario1_errors_delays
if ! diff -u docs/campaigns/report.md "$cdir/report/report.md"; then
  echo "docs/campaigns/report.md is not what the code gives now: run" \
    "python3 scripts/make_campaign_report.py and commit docs/campaigns/" >&2
  exit 1
fi
echo "campaign report: docs/campaigns/report.md is up to date"

step "Python lint: ruff check and ruff format --check (python/, scripts/, benches/campaign.py)"
"$venv/bin/ruff" check python scripts benches/campaign.py
"$venv/bin/ruff" format --check python scripts benches/campaign.py

step "validation report: a fresh full run against docs/validation.md"
fresh="$(mktemp -d)"
"$venv/bin/python" scripts/make_validation.py --out "$fresh"
if ! diff -u docs/validation.md "$fresh/validation.md"; then
  echo "docs/validation.md is not what the code gives now: run python3 scripts/make_validation.py" \
    "and commit docs/validation.md and docs/validation/" >&2
  exit 1
fi
echo "validation report: docs/validation.md is up to date"
