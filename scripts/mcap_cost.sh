#!/usr/bin/env bash
# What the MCAP log costs a whole `sinsrot` process, as docs/mcap.md quotes it: the single
# 1 h run (`sinsrot run static`) and the main job (the README's first command, the paper's
# sweep, `sinsrot sweep --gyro 0.1 --tilt 1.2,1.3,1.5`), each with its log and with
# `--no-mcap`, and the bytes of the logs per run-hour.
#
# The two commands of a row run in turn, A B A B ..., and the ratio is taken pair by pair, so
# that load from other jobs on the machine hits both alike; the script prints the median
# (and the least and largest) of the pairs' wall and CPU (user + system, every thread, as the
# kernel accounts the finished child) and the load average before and after. Run it on a
# quiet machine for figures to quote; on a loaded one the writer's threads compete with the
# simulation for the cores and the wall ratio tends to the CPU ratio.
#
# Usage: bash scripts/mcap_cost.sh [PAIRS]   (default 9 pairs per row, after one warm-up pair)
# Builds `target/release/sinsrot` first (cargo build --release -p sins-cli).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PAIRS="${1:-9}"
cargo build --quiet --release -p sins-cli >&2
BIN="${CARGO_TARGET_DIR:-$ROOT/target}/release/sinsrot"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

python3 - "$BIN" "$WORK" "$PAIRS" <<'PY'
import os, statistics, subprocess, sys, time

bin_, work, pairs = sys.argv[1], sys.argv[2], int(sys.argv[3])

def timed(args):
    """Wall and CPU seconds (user + system of the child and its threads) of one run."""
    t0 = time.perf_counter()
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"mcap_cost.sh: {' '.join(args)} failed")
    return wall, ru.ru_utime + ru.ru_stime

def row(name, cmd):
    out = f"{work}/{cmd[0]}"
    a = [bin_, *cmd, "--force", "--out", f"{out}-log"]
    b = [bin_, *cmd, "--no-mcap", "--force", "--out", f"{out}-no-mcap"]
    timed(a), timed(b)  # warm-up pair
    ra, rb = [], []
    for _ in range(pairs):
        ra.append(timed(a))
        rb.append(timed(b))
    med = lambda xs: statistics.median(xs)
    wa, ca = med([x[0] for x in ra]), med([x[1] for x in ra])
    wb, cb = med([x[0] for x in rb]), med([x[1] for x in rb])
    wr = sorted(x[0] / y[0] for x, y in zip(ra, rb))
    cr = sorted(x[1] / y[1] for x, y in zip(ra, rb))
    logs = [os.path.join(d, f) for d, _, fs in os.walk(f"{out}-log") for f in fs if f.endswith(".mcap")]
    size = sum(os.path.getsize(f) for f in logs)
    print(f"| {name} | {wa:.3f} s wall, {ca:.3f} s CPU | {wb:.3f} s wall, {cb:.3f} s CPU "
          f"| {med(wr):.2f} ({wr[0]:.2f}-{wr[-1]:.2f}) | {med(cr):.2f} "
          f"| {len(logs)} log(s), {size / max(len(logs), 1) / 1e6:.1f} MB each |")

load0 = " ".join(open("/proc/loadavg").read().split()[:3])
print(f"{pairs} pairs per row, {os.cpu_count()} cores, load average before: {load0}")
print("| run | with log (median) | `--no-mcap` (median) | wall ratio (median, range) | CPU ratio | logs (1 h each) |")
print("|---|---|---|---|---|---|")
row("`sinsrot run static`", ["run", "static"])
row("`sinsrot sweep --gyro 0.1 --tilt 1.2,1.3,1.5`", ["sweep", "--gyro", "0.1", "--tilt", "1.2,1.3,1.5"])
load1 = " ".join(open("/proc/loadavg").read().split()[:3])
print(f"load average after: {load1}")
PY
