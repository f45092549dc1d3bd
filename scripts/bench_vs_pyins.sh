#!/usr/bin/env bash
# sinsrot and pyins (PyPI `python-ins`) side by side on one job: 1 h at 50 Hz, at rest and
# level at 20°N, 110°E, 500 m, 0.1 °/h constant bias on every gyro, ideal otherwise, no
# turntable, height held at truth. Each tool is run the way its users run it: sinsrot as the
# `sinsrot run static` command (with its default MCAP log and with --no-mcap), pyins through
# its Python API in one process (scripts/bench_vs_pyins.py).
#
# Needs the network (pip install from PyPI), so it is not part of scripts/test.sh.
# Usage: bash scripts/bench_vs_pyins.sh    (BENCH_REPEATS=3, BENCH_VENV=.bench-venv)
set -euo pipefail

# Versions this was run with (docs/speed.md, "sinsrot against pyins"); pinned so that a rerun
# measures the same code.
PYINS_VERSION=1.0.1
PIP_PINS=("python-ins==$PYINS_VERSION" "numpy==2.4.6" "pandas==3.1.2" "numba==0.68.1" "scipy==1.17.1")

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
REPEATS="${BENCH_REPEATS:-3}"
VENV="${BENCH_VENV:-$ROOT/.bench-venv}"
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
SINSROT="$TARGET_DIR/release/sinsrot"

die() { echo "bench_vs_pyins: $*" >&2; exit 1; }
case "$REPEATS" in '' | *[!0-9]* | 0) die "BENCH_REPEATS must be a positive integer, not '$REPEATS'" ;; esac

# --- 1. scratch virtual environment with pyins -------------------------------------------
PY="${PYTHON:-python3}"
command -v "$PY" >/dev/null || die "$PY not found (set PYTHON to a Python 3 interpreter)"
if [ ! -x "$VENV/bin/python" ]; then
    echo "creating $VENV" >&2
    "$PY" -m venv "$VENV" || die "could not create a virtual environment in $VENV ($PY -m venv failed)"
fi
if ! "$VENV/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('python-ins') != '$PYINS_VERSION')" 2>/dev/null; then
    echo "installing ${PIP_PINS[*]} into $VENV" >&2
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PIP_PINS[@]}" >&2 ||
        die "pip install ${PIP_PINS[*]} failed (is PyPI reachable? see the pip output above)"
fi

# --- 2. sinsrot's release binary ---------------------------------------------------------
if [ ! -x "$SINSROT" ]; then
    echo "building $SINSROT" >&2
    (cd "$ROOT" && cargo build --release -p sins-cli) || die "cargo build --release -p sins-cli failed"
fi

SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT

# The static scenario made the job above: ideal sensors but for the gyro bias, no table turn
# and no tilt. The rest of scenarios/static.toml already is the job (1 h, 50 Hz, 20°N 110°E
# 500 m, level, heading north, equivalent mode, vertical channel held at truth).
SETS=(--set imu.preset=ideal --set 'imu.gyro.bias_dph=[0.1,0.1,0.1]'
      --set turntable.schedule=none --set 'turntable.tilt_gs_deg=[0,0,0]')

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4f", b - a }'; }
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else printf "%.4f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

# One `sinsrot run static` per call, wall time of the whole process; prints the seconds.
run_sinsrot() {
    local out="$SCRATCH/sinsrot" t0 t1
    t0="$(now)"
    "$SINSROT" run static "${SETS[@]}" --out "$out" --force "$@" >"$SCRATCH/sinsrot.txt" ||
        die "sinsrot run static ${SETS[*]} $* failed: $(cat "$SCRATCH/sinsrot.txt")"
    t1="$(now)"
    elapsed "$t0" "$t1"
}

# --- 3. time both ------------------------------------------------------------------------
declare -A MEDIAN
for mode in mcap no-mcap; do
    flags=()
    [ "$mode" = no-mcap ] && flags=(--no-mcap)
    run_sinsrot "${flags[@]}" >/dev/null # warm-up: page cache, first write of the output dir
    times=()
    for _ in $(seq "$REPEATS"); do times+=("$(run_sinsrot "${flags[@]}")"); done
    MEDIAN["sinsrot $mode"]="$(median "${times[@]}")"
    echo "sinsrot $mode runs (s): ${times[*]}" >&2
done
# The last run's summary table: rows are error names, column 5 the final value.
final_of() { awk -v k="$1" '$1 == k { print $5 }' "$SCRATCH/sinsrot.txt"; }

"$VENV/bin/python" "$ROOT/scripts/bench_vs_pyins.py" --repeats "$REPEATS" >"$SCRATCH/pyins.txt" ||
    die "the pyins job failed: $(cat "$SCRATCH/pyins.txt")"
pyins_times() { awk -v k="$1" '$1 == "time" && $2 == k { print $3 }' "$SCRATCH/pyins.txt"; }
pyins_final() { awk -v k="$1" '$1 == "final" && $2 == k { print $3 }' "$SCRATCH/pyins.txt"; }
mapfile -t total < <(pyins_times total)
mapfile -t navt < <(pyins_times nav)
echo "pyins whole-job runs (s): ${total[*]}" >&2
MEDIAN["pyins job"]="$(median "${total[@]}")"
MEDIAN["pyins nav"]="$(median "${navt[@]}")"
WARMUP="$(awk '$1 == "warmup" { print $3 }' "$SCRATCH/pyins.txt")"

# --- 4. report ---------------------------------------------------------------------------
echo "job: 1 h at 50 Hz (180 000 IMU intervals), static and level at 20°N 110°E 500 m,"
echo "     0.1 °/h bias on every gyro, ideal accelerometers, no turntable, height held at truth"
echo "sinsrot $("$SINSROT" --version 2>/dev/null | awk '{ print $NF }'), pyins $PYINS_VERSION" \
    "(numpy $("$VENV/bin/python" -c 'import numpy; print(numpy.__version__)')," \
    "numba $("$VENV/bin/python" -c 'import numba; print(numba.__version__)')), median of $REPEATS runs after one warm-up"
echo
printf '%-8s %-52s %s\n' tool mode "median wall (s)"
printf '%-8s %-52s %s\n' sinsrot "run static (default: writes the MCAP log)" "${MEDIAN[sinsrot mcap]}"
printf '%-8s %-52s %s\n' sinsrot "run static --no-mcap" "${MEDIAN[sinsrot no-mcap]}"
printf '%-8s %-52s %s\n' pyins "whole job: sim.generate_imu + errors + Integrator" "${MEDIAN[pyins job]}"
printf '%-8s %-52s %s\n' pyins "  of which navigation (increments + Integrator)" "${MEDIAN[pyins nav]}"
printf '%-8s %-52s %s\n' pyins "first whole job in the process (numba JIT)" "$WARMUP (1 run)"
echo
echo "final errors after 1 h (navigation − truth; heading clockwise from north, both tools):"
printf '%-8s %16s %14s %14s %16s %16s\n' tool "heading (deg)" "north (m)" "east (m)" "v north (m/s)" "v east (m/s)"
printf '%-8s %16s %14s %14s %16s %16s\n' sinsrot "$(final_of heading)" "$(final_of north)" \
    "$(final_of east)" "$(final_of vel_north)" "$(final_of vel_east)"
printf '%-8s %16s %14s %14s %16s %16s\n' pyins "$(pyins_final heading_deg)" "$(pyins_final north_m)" \
    "$(pyins_final east_m)" "$(pyins_final vel_north_mps)" "$(pyins_final vel_east_mps)"
echo "heading: mostly the up gyro's bias integrated (0.1 °/h × 1 h = 0.1°), partly offset by the"
echo "  Earth-rate coupling of the level errors; north/east: the level gyros' biases tilt the"
echo "  solution, which drives the Schuler loop (84 min period, so still growing at 1 h) and,"
echo "  through the Earth rate, a drift growing with t. The east values differ by about 5 m"
echo "  because sinsrot scales δλ by the radius at the true latitude, pyins at the mean of the"
echo "  true and navigated latitudes (0.12° apart)."
