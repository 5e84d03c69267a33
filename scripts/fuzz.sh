#!/usr/bin/env bash
# Coverage-guided fuzzing of orbhls with cargo fuzz (libFuzzer): the URDF loader, the scenario
# parser and checks, every HLS modality's step, the safety supervisor and the link codecs
# (fuzz/).
# Each target runs for SECONDS from its committed corpus (fuzz/corpus/<target>/); an input
# that runs longer than 10 s counts as a hang. Any crash, hang or out-of-memory fails the
# script; its reproducer is written to fuzz/artifacts/<target>/.
# Usage: scripts/fuzz.sh [SECONDS]   (default 60; e.g. scripts/fuzz.sh 3600 for a longer run)
#        FUZZ_TARGETS="urdf scenario" scripts/fuzz.sh 60   (a subset)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
targets="${FUZZ_TARGETS:-urdf scenario hls_step supervisor link}"

# libFuzzer instrumentation needs `-Z` flags; the stable toolchain accepts them with this.
export RUSTC_BOOTSTRAP=1

if ! cargo fuzz --version > /dev/null 2>&1; then
  echo "installing cargo-fuzz"
  cargo install cargo-fuzz --locked --version 0.13.2
fi

# Optimized (-O) with debug assertions and overflow checks (-a); AddressSanitizer (default).
flags=(-O -a)
(cd fuzz && cargo fuzz build "${flags[@]}")

failed=()
for t in $targets; do
  printf '\n==> fuzz %s for %s s\n' "$t" "$seconds"
  # New inputs go to a scratch folder; the committed corpus is only read.
  work="$(mktemp -d)"
  if (cd fuzz && cargo fuzz run "${flags[@]}" "$t" "$work" "corpus/$t" -- \
      -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      2> "$work.log"); then
    grep -E '^stat::number_of_executed_units|^Done' "$work.log" || true
  else
    tail -n 60 "$work.log"
    failed+=("$t")
  fi
  rm -rf "$work" "$work.log"
done

if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzzing failed: ${failed[*]} (reproducers in fuzz/artifacts/)" >&2
  exit 1
fi
echo "fuzzing: no crash in $targets (${seconds} s each)"
