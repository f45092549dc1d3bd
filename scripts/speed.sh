#!/usr/bin/env bash
# Measures today's speed and writes docs/speed.md from the figures, so that the page holds
# this build's numbers and nothing older: the chain's thread-CPU throughput
# (benches/chain_cpu.rs, one and two axes), criterion's medians of the prediction, the error
# budget and a sweep over both cores (benches/analytic.rs, budget.rs, sweep.rs), and, unless
# --no-pyins, the comparison with pyins (scripts/bench_vs_pyins.sh, which needs the network).
# The cost of the MCAP log (benches/mcap.rs) is in docs/mcap.md. The fast paths' table is
# scripts/numerics_cost.md, written by scripts/numerics_cost.sh (callgrind, ten minutes).
#
# Usage: bash scripts/speed.sh [--quick] [--no-pyins] [--out FILE]
#   --quick     one chain run per row and criterion's shortest measurement: a check that the
#               script and the benches work, not figures to quote (the page says so)
#   --no-pyins  leave out the pyins comparison (the page says it was not measured)
#   --out FILE  write FILE instead of docs/speed.md
# The whole measurement takes about 10 minutes of both cores (--quick: the build and about
# two minutes); run it on a quiet machine.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
QUICK=0
PYINS=1
OUT="docs/speed.md"
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) QUICK=1 ;;
        --no-pyins) PYINS=0 ;;
        --out)
            [ $# -ge 2 ] || { echo "speed.sh: --out needs a file name" >&2; exit 2; }
            OUT="$2"
            shift
            ;;
        *) echo "speed.sh: unknown argument '$1' (allowed: --quick, --no-pyins, --out FILE)" >&2; exit 2 ;;
    esac
    shift
done
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

if [ "$QUICK" = 1 ]; then
    CHAIN_RUNS=1
    CRITERION=(--warm-up-time 0.1 --measurement-time 0.1)
else
    CHAIN_RUNS=15
    CRITERION=()
fi

# Criterion's results of this invocation only: older ones in target/criterion are ignored.
touch "$WORK/start"
echo "speed.sh: building the benches" >&2
cargo bench --quiet --no-run >&2
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"

echo "speed.sh: chain_cpu ($CHAIN_RUNS runs per row)" >&2
cargo bench --quiet --bench chain_cpu -- "$CHAIN_RUNS" >"$WORK/chain.txt"
cargo bench --quiet --bench chain_cpu -- axes "$CHAIN_RUNS" >"$WORK/axes.txt"
for bench in analytic budget sweep; do
    echo "speed.sh: criterion $bench" >&2
    cargo bench --quiet --bench "$bench" -- "${CRITERION[@]}" >"$WORK/$bench.txt" 2>&1
done

PYINS_STATUS="left out (--no-pyins)"
if [ "$PYINS" = 1 ]; then
    echo "speed.sh: bash scripts/bench_vs_pyins.sh" >&2
    if BENCH_REPEATS=$([ "$QUICK" = 1 ] && echo 1 || echo 3) bash scripts/bench_vs_pyins.sh \
        >"$WORK/pyins.txt" 2>&1; then
        PYINS_STATUS="ok"
    else
        PYINS_STATUS="failed: $(tail -n 1 "$WORK/pyins.txt")"
    fi
fi
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)"

python3 - "$WORK" "$TARGET_DIR/criterion" "$OUT" "$QUICK" "$PYINS_STATUS" \
    "$LOAD_BEFORE" "$LOAD_AFTER" "$(git rev-parse --short HEAD)" "$(rustc --version)" \
    "$(nproc)" "$(date -u +%Y-%m-%d)" <<'PY'
import json, os, pathlib, sys

work, crit, out, quick, pyins, load0, load1, commit, rustc, cores, day = sys.argv[1:]
work, crit = pathlib.Path(work), pathlib.Path(crit)
start = (work / "start").stat().st_mtime

# Criterion's median of every benchmark measured by this invocation, by its full id.
median_ns, elements = {}, {}
for bench in crit.glob("**/new/benchmark.json"):
    est = bench.parent / "estimates.json"
    if not est.exists() or est.stat().st_mtime < start:
        continue
    b = json.loads(bench.read_text())
    median_ns[b["full_id"]] = json.loads(est.read_text())["median"]["point_estimate"]
    t = b.get("throughput") or {}
    if "Elements" in t:
        elements[b["full_id"]] = t["Elements"]

def crit_row(full_id, what, rate=True):
    if full_id not in median_ns:
        sys.exit(f"speed.sh: criterion measured no `{full_id}` (renamed in benches/?)")
    ms = median_ns[full_id] / 1e6
    if rate and full_id in elements:
        per_s = elements[full_id] / (median_ns[full_id] * 1e-9)
        return f"| `{full_id}` | {what} | {per_s / 1e6:.2f} M samples/s ({ms:.0f} ms) |"
    return f"| `{full_id}` | {what} | {ms:.0f} ms |"

def chain_rows(path):
    lines = [l for l in path.read_text().splitlines() if l.strip()]
    if not lines:
        sys.exit(f"speed.sh: {path.name} is empty (did chain_cpu run?)")
    return lines

chain = chain_rows(work / "chain.txt")
axes = chain_rows(work / "axes.txt")

def figure(line):
    # "chain_cpu static/physical: 55.1 ms (thread CPU, least of 15 runs), 3.27 M samples/s"
    name, rest = line.split(": ", 1)
    ms, _, tail = rest.partition(" ms (")
    rate = tail.rsplit("), ", 1)[1]
    return name, float(ms), rate

one = {figure(l)[0].split(" ")[1]: figure(l) for l in axes}
md = []
w = md.append
w("# Speed")
w("")
w("<!-- Written by scripts/speed.sh; edit the script, not this page. -->")
w("")
if quick == "1":
    w("**These figures come from `scripts/speed.sh --quick`** (one chain run per row, criterion's")
    w("shortest measurement): they show that the benches run, not how fast. Run")
    w("`bash scripts/speed.sh` for figures to quote.")
    w("")
w(f"Measured on {day} at {commit} ({rustc}) on this {cores}-core machine,")
w(f"load average {load0} before and {load1} after (1, 5 and 15 min): other jobs share the cores, so")
w("wall-clock figures move by 10-50% from minute to minute; the chain's thread-CPU minimum")
w("moves by a few percent. The workload is the paper's 0.1°/h preset, 6°/s rotation and")
w("[1.2°, 1.3°, 1.5°] tilts, 1 h at 50 Hz (180 000 IMU samples) unless a row says otherwise.")
w("`bash scripts/speed.sh` writes this page; `--quick` checks the script and the benches.")
w("")
w("## The chain")
w("")
w("`benches/chain_cpu.rs` runs `benches/chain.rs`'s rows and keeps the least thread CPU time of")
w("each (criterion's wall-clock `chain` moves with the load; this minimum is close to an idle")
w("core's time). Compare two versions by building both from the same bench source and running")
w("them alternately; for a deterministic count run one row under")
w("`valgrind --tool=callgrind` (`chain_cpu 1 static/physical`).")
w("")
w("```console")
runs = " 1" if quick == "1" else " 15"
w(f"$ cargo bench --bench chain_cpu --{runs}")
md.extend(chain)
w(f"$ cargo bench --bench chain_cpu -- axes{runs}")
md.extend(axes)
w("```")
w("")
w("`chain_axes` is the static run with every sensor on the rotating gimbal: PSINS's 4-stage")
w("single-axis scheme against the 16-position-improved dual-axis one. While the outer gimbal")
w("stands still (three quarters of a step scheme's time) an interval runs the single-axis code")
w("on the chain's matrices at that outer angle; only while it turns does it evaluate the")
w("nine-matrix chain at three instants.")
for mode in ["equivalent", "physical"]:
    a = one.get(f"4-stage/{mode}")
    b = one.get(f"16-position-improved/{mode}")
    if a and b:
        w(f"In the {mode} mode a dual-axis sample costs {b[1] / a[1]:.2f}× a single-axis one.")
# (one paragraph: the sentences above follow each other)
w("")
w("## Fast paths")
w("")
w("A fast path of the numerics stays only where it saves at least 3% of a whole run's")
w("instructions on the shipped presets, with its plain formula beside it behind the feature")
w("`reference-math` (scripts/test.sh runs the physics tests under both). The anchored series")
w("is one type, `model::math::Near` (sine and cosine, or atan2, of an angle that moves in")
w("small steps, from an anchor with the library's values); the SSE2 kernels are the one")
w("`unsafe` module, `model::simd`. Removed, each saving less than 3% of an air run when")
w("measured before removal: the truth attitude's series and the error evaluation's latitude")
w("series (cached while the latitude stands still); the separate latitude series `LatTrig`")
w("and `LatNear` became `Near`. A series value is within 2 ulp(1) (sine, cosine) or 3.3 EPS")
w("(atan2) of the exact value, against the library's half ulp, so results move only by")
w("rounding. The table: instructions saved per whole run, millions (share of the run).")
w("")
cost = pathlib.Path("scripts/numerics_cost.md")
if not cost.exists():
    sys.exit("speed.sh: scripts/numerics_cost.md is missing (bash scripts/numerics_cost.sh)")
w(cost.read_text().rstrip())
w("")
w("## Prediction, budget and sweep (criterion)")
w("")
w("Criterion's median of `cargo bench --bench analytic`, `budget` and `sweep`; one core except")
w("the sweep, which runs on all of them.")
w("")
w("| bench | what | median |")
w("|---|---|---|")
w(crit_row("predict_1h_50Hz/static/log_1Hz", "the prediction alone (`predict`), samples at 1 Hz"))
w(crit_row("predict_1h_50Hz/static/log_10Hz", "the same, samples at 10 Hz"))
w(crit_row("predict_1h_50Hz/air/log_1Hz", "the air run's prediction, 1 Hz"))
w(crit_row("predict_1h_50Hz/air/log_10Hz", "the same, 10 Hz"))
w(crit_row("budget_1h_50Hz/static/budget", "the error budget without `--verify` (every source and the product rows in one pass)", False))
w(crit_row("budget_1h_50Hz/static/full_prediction", "the full prediction, for comparison", False))
w(crit_row("budget_1h_50Hz/air/budget", "the air run's budget", False))
w(crit_row("budget_1h_50Hz/air/full_prediction", "its full prediction", False))
w(crit_row("sweep_6runs_10min_50Hz/no_mcap", "a sweep: three motions × two gyro grades, each with its twin, 10 min each, no logs"))
w(crit_row("sweep_6runs_10min_50Hz/with_mcap", "the same writing the six MCAP logs of the first seeds (10 Hz)"))
w("")
w("The prediction steps its drive every IMU interval and closes a covariance step once a")
w("second; a sample asked for between those grid points (nine in ten at 10 Hz) propagates a")
w("copy there, which is what the 10 Hz rows pay for. A sweep's rows sample at 1 Hz.")
w("")
w("## sinsrot against pyins")
w("")
w("`scripts/bench_vs_pyins.sh` runs one job in sinsrot and in")
w("[pyins](https://pypi.org/project/python-ins/) (`python-ins`, numba-compiled), each the way its")
w("users run it: 1 h at 50 Hz at rest and level at 20°N, 110°E, 500 m, a constant 0.1 °/h bias on")
w("every gyro, ideal accelerometers, no turntable, height held at truth. sinsrot is")
w("`sinsrot run static` with overrides, timed as a whole process (start-up, reading the")
w("scenario, writing the summaries) with its default MCAP log and with `--no-mcap`; pyins is its")
w("own API in one warm Python process (`scripts/bench_vs_pyins.py`), after one call that")
w("compiles its numba kernels. pyins' body axes are forward-right-down and sinsrot's")
w("right-forward-up, so pyins gets the same physical bias as +0.1, +0.1, −0.1 °/h on its axes.")
w("The script creates `.bench-venv/` (gitignored) and installs pinned versions from PyPI.")
w("")
if pyins == "ok":
    w("```console")
    w("$ bash scripts/bench_vs_pyins.sh")
    md.extend((work / "pyins.txt").read_text().rstrip("\n").splitlines())
    w("```")
    w("")
    w("(the first lines are each timed run, on stderr). The two tools' final errors agree to")
    w("about five significant figures except the east metres: sinsrot scales δλ by the radius at")
    w("the true latitude, pyins at the mean of the true and navigated latitudes.")
else:
    w(f"Not measured in this run: {pyins}.")
md.append("")
pathlib.Path(out).write_text("\n".join(md))
print(f"speed.sh: wrote {out}", file=sys.stderr)
PY
