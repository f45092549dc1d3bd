#!/usr/bin/env bash
# The one command that runs every test of sinsrot on a fresh machine.
#
#   bash scripts/test.sh
#
# It needs only a Rust toolchain (cargo) and python3; it fetches the Rust crates and creates
# the Python virtual environment it uses (.venv, with maturin, numpy, pytest, mcap,
# mcap-protobuf-support, dask, pandas, mypy and ruff) and builds the Python package into it.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings

step "API docs (no broken intra-doc links, no malformed doc comments)"
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -q -p sins-core -p sins-mcap -p sins-cli -p sins-py

step "no_std build of sins-core (alloc only, nalgebra with libm)"
cargo build -p sins-core --no-default-features --release
if rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf \
    || rustup target add thumbv7em-none-eabihf >/dev/null 2>&1; then
  cargo build -p sins-core --no-default-features --release --target thumbv7em-none-eabihf
else
  echo "thumbv7em-none-eabihf target not installable here: skipped the embedded build"
fi

step "Rust tests (unit, physics, end-to-end)"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
cargo test --release 2>&1 | tee "$log"
rust_passed=$(awk '/^test result:/ {s += $4} END {print s + 0}' "$log")
rust_failed=$(awk '/^test result:/ {s += $6} END {print s + 0}' "$log")

step "benchmarks compile"
cargo bench --no-run -q

# One closing line over every Rust test binary (the last cargo line is a doc-test summary).
echo
echo "rust: ${rust_passed} passed, ${rust_failed} failed"

step "physics tests under reference-math (the plain formulas in place of the fast paths)"
# The fast paths (model::math::Near's anchored series, model::simd's SSE2 kernels) against
# the formulas they stand for: the core's unit tests and the end-to-end physics tests must
# hold with the same theory-derived tolerances under both (docs/speed.md, "Fast paths").
# Built into target/, beside the shipped build; about three minutes.
cargo test --release -q -p sins-core --lib --features reference-math
cargo test --release -q --features reference-math --test physics --test tilted_sensors \
  --test dual_axis

step "miri on the unsafe module (model::simd)"
# The SSE2 kernels are the crate's only unsafe code; miri checks them on their tests. Needs
# the nightly toolchain with the miri component: with nightly and no miri, the component is
# added first (a download of a few tens of MB); without nightly, or if that fails, skipped as
# the fuzz step is. The first run builds miri's sysroot (a few minutes).
if rustup toolchain list 2>/dev/null | grep '^nightly' >/dev/null \
    && ! cargo +nightly miri --version >/dev/null 2>&1; then
  echo "adding miri (rustup component add --toolchain nightly miri)"
  rustup component add --toolchain nightly miri rust-src >/dev/null 2>&1 \
    || echo "miri could not be added here"
fi
if cargo +nightly miri --version >/dev/null 2>&1; then
  cargo +nightly miri test -p sins-core --lib model::simd
else
  echo "skipped: miri needs the nightly toolchain with miri" \
    "(rustup +nightly component add miri)"
fi

step "fuzz targets, 20 s each (scripts/fuzz.sh)"
# Optimised builds with overflow checks, seeded with fuzz/corpus and the past crash inputs;
# the first target builds the instrumented crates (a few minutes). With the nightly toolchain
# and no cargo-fuzz, cargo-fuzz is installed first; without the nightly toolchain, or if the
# install fails, the step says so and passes.
if rustup toolchain list 2>/dev/null | grep '^nightly' >/dev/null \
    && ! cargo +nightly fuzz --version >/dev/null 2>&1; then
  # The nightly toolchain is here but not cargo-fuzz: install it (about a minute and a half).
  echo "installing cargo-fuzz (cargo install cargo-fuzz --version ^0.13 --locked)"
  cargo install -q cargo-fuzz --version '^0.13' --locked \
    || echo "cargo-fuzz could not be installed here"
fi
if cargo +nightly fuzz --version >/dev/null 2>&1; then
  for t in fuzz/fuzz_targets/*.rs; do
    bash scripts/fuzz.sh "$(basename "$t" .rs)" 20
  done
else
  echo "skipped: fuzzing needs the nightly toolchain and cargo-fuzz" \
    "(rustup toolchain install nightly; cargo install cargo-fuzz)"
fi

step "Python package (maturin) and pytest"
# The virtual environment is created on a fresh clone and reused after; the package is
# rebuilt from this checkout every time (pip keeps an installed sinsrot of the same version).
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q "maturin>=1.9.4,<2" numpy pytest mcap mcap-protobuf-support grpcio-tools \
  "dask[distributed]" pandas "mypy>=2,<3" "ruff>=0.17,<0.18"
.venv/bin/python -m pip uninstall -q -y sinsrot >/dev/null 2>&1 || true
.venv/bin/python -m pip install -q ./crates/sins-py
# The stubs against the native module they describe, then the lints and the formatting of
# the package, its tests and examples (configured in crates/sins-py/pyproject.toml).
.venv/bin/python -m mypy.stubtest sinsrot._core
.venv/bin/python -m ruff check --no-cache crates/sins-py
.venv/bin/python -m ruff format --no-cache --check crates/sins-py
# The tests compare with target/release/sinsrot, built by `cargo test --release` above.
# The last line is pytest's summary.
.venv/bin/python -m pytest -q crates/sins-py/tests
