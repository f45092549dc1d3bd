#!/usr/bin/env bash
# The one command that runs every test of sinsrot on a fresh machine.
#
#   bash scripts/test.sh
#
# It needs only a Rust toolchain (cargo) and python3; it fetches the Rust crates and creates
# the Python virtual environment it uses (.venv, with maturin, numpy, pytest and mcap).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "format and lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --release -- -D warnings

step "no_std build of sins-core (alloc only, nalgebra with libm)"
cargo build -p sins-core --no-default-features --release
if rustup target list --installed 2>/dev/null | grep -qx thumbv7em-none-eabihf \
    || rustup target add thumbv7em-none-eabihf >/dev/null 2>&1; then
  cargo build -p sins-core --no-default-features --release --target thumbv7em-none-eabihf
else
  echo "thumbv7em-none-eabihf target not installable here: skipped the embedded build"
fi

step "Rust tests (unit, physics, end-to-end)"
cargo test --release

step "benchmarks compile"
cargo bench --no-run -q

if [ -d crates/sins-py/tests ]; then
  step "Python package (maturin) and pytest"
  if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
  fi
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q maturin numpy pytest mcap
  .venv/bin/python -m pip install -q ./crates/sins-py
  .venv/bin/python -m pytest -q crates/sins-py/tests
fi
