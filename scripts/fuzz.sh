#!/usr/bin/env bash
# Fuzzes one parser for a given time with libFuzzer (cargo-fuzz):
#
#   bash scripts/fuzz.sh TARGET SECONDS      # TARGET: scenario, import_motion, mcap_reader
#
# It needs the nightly toolchain and cargo-fuzz (`rustup toolchain install nightly`,
# `cargo install cargo-fuzz`) and says so, with exit status 3, when either is missing.
# The checked-in seed corpus fuzz/corpus/TARGET and the inputs of past crashes
# tests/data/fuzz/TARGET (tests/fuzz_regressions.rs runs them too) are copied into
# fuzz/scratch/TARGET, where the fuzzer keeps the inputs it finds (kept between runs,
# ignored by git). A crash, a
# panic, a timeout or an out-of-memory leaves its input in fuzz/artifacts/TARGET and makes
# the script exit non-zero; the full log is fuzz/scratch/TARGET.log.
set -euo pipefail
cd "$(dirname "$0")/.."

targets=$(cd fuzz/fuzz_targets && ls -- *.rs | sed 's/\.rs$//' | tr '\n' ' ')
if [ $# -ne 2 ] || [ ! -f "fuzz/fuzz_targets/$1.rs" ] || ! [[ $2 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bash scripts/fuzz.sh TARGET SECONDS   (TARGET: ${targets% })" >&2
  exit 2
fi
target=$1
seconds=$2

if ! cargo +nightly --version >/dev/null 2>&1; then
  echo "fuzz.sh: the nightly Rust toolchain is missing (rustup toolchain install nightly)" >&2
  exit 3
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  echo "fuzz.sh: cargo-fuzz is missing (cargo install cargo-fuzz)" >&2
  exit 3
fi

scratch=fuzz/scratch/$target
mkdir -p "$scratch"
cp fuzz/corpus/"$target"/* "$scratch"/
if [ -d tests/data/fuzz/"$target" ]; then
  cp tests/data/fuzz/"$target"/* "$scratch"/
fi
log=fuzz/scratch/$target.log

# Optimised (-O) so that a short run does real work, with debug assertions and overflow
# checks (-a) so that an overflow is a crash; no sanitizer: the code under test is safe Rust
# and the sanitizer would halve the rate. -timeout: no single input may take 30 s (the
# slowest legal input, a 30-day motion command that gnss-ins-sim's controller never
# completes, takes about 3 s); -rss_limit_mb: an input that makes the parser allocate
# beyond 2 GB is a crash.
echo "fuzzing ${target} for ${seconds} s (log: ${log})"
status=0
cargo +nightly fuzz run -O -a -s none "$target" "$scratch" -- \
  -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
  >"$log" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then
  # The panic and the input's name; lines are cut because cargo-fuzz prints the input.
  grep -a -E "panicked at|memory allocation|ERROR: libFuzzer|SUMMARY|Test unit written|^(thread|Error)" \
    "$log" | cut -c1-300 | tail -n 20
  echo "fuzz.sh: ${target} failed (exit ${status}); the input is in fuzz/artifacts/${target}/" >&2
  exit 1
fi
# The last status line: inputs run, coverage, corpus size, rate.
grep -E '^#[0-9]+' "$log" | tail -n 1
grep -E '^stat::number_of_executed_units' "$log" || true
echo "fuzz.sh: ${target} ran ${seconds} s without a crash"
