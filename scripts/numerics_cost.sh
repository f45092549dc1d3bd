#!/usr/bin/env bash
# What each fast path of the numerics saves on a whole run, by instruction counts
# (valgrind --tool=callgrind on `chain_cpu 1 ROW`, the four rows of benches/chain_cpu.rs):
# the bench built as it ships and with `--features reference-math` (the plain formula in
# place of every fast path kept), and the cost of each path read from the two profiles by
# caller. Writes scripts/numerics_cost.md, which scripts/speed.sh puts into docs/speed.md
# (callgrind takes about ten minutes here, more than speed.sh's budget).
#
# Per anchored-series site (`model::math::Near`): the plain cost is the library calls it
# makes in the reference build (every query is one); the fast cost is its re-anchoring
# calls in the shipped build plus its series hits times the series' mean instructions a hit
# (the Ir of `Near`'s series lines over all hits). The SSE2 Philox is a function of its
# own (`Stream::refill`). The SSE2 paired sums are inlined into the IMU's `sense` and are
# in the rest: the whole-run difference less the other paths, which also holds what the two
# builds differ by otherwise (the equivalent rows, which never pair, show that part).
# Two bit-keyed memos are under `reference-math` too and have no row of their own (they are
# inlined, so no caller tree shows them); they fall in the rest: the last two table angles
# (`TurntableImu::angle_at`, 5.2% of static/equivalent, 3.4% of air/equivalent, 0.9% and
# 0.6% of the physical rows) and the truth's radii at an unchanged latitude and height
# (`RunChain::evaluate`, 5.4% and 5.6% of the static rows, none of the moving ones), each
# measured as the whole run built with and without it.
#
# Usage: bash scripts/numerics_cost.sh [--out FILE]
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT="scripts/numerics_cost.md"
if [ "${1:-}" = "--out" ]; then
    [ $# -ge 2 ] || { echo "numerics_cost.sh: --out needs a file name" >&2; exit 2; }
    OUT="$2"
elif [ $# -gt 0 ]; then
    echo "numerics_cost.sh: unknown argument '$1' (allowed: --out FILE)" >&2
    exit 2
fi
command -v valgrind >/dev/null || { echo "numerics_cost.sh: needs valgrind" >&2; exit 2; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

bench_binary() {
    cargo bench --bench chain_cpu --no-run "$@" --message-format=json 2>/dev/null \
        | python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "chain_cpu" and m.get("executable"):
        print(m["executable"])'
}
echo "numerics_cost.sh: building the bench twice" >&2
cp "$(bench_binary)" "$WORK/fast"
cp "$(bench_binary --features reference-math)" "$WORK/plain"
for build in fast plain; do
    for row in static/equivalent static/physical air/equivalent air/physical; do
        echo "numerics_cost.sh: callgrind $build $row" >&2
        valgrind --tool=callgrind --callgrind-out-file="$WORK/$build.${row/\//_}.out" \
            "$WORK/$build" 1 "$row" >/dev/null 2>&1
        callgrind_annotate --tree=caller --inclusive=yes --threshold=100 "$WORK/$build.${row/\//_}.out" \
            >"$WORK/$build.${row/\//_}.tree" 2>/dev/null
        callgrind_annotate --inclusive=no "$WORK/$build.${row/\//_}.out" \
            >"$WORK/$build.${row/\//_}.lines" 2>/dev/null
    done
done

python3 - "$WORK" "$OUT" "$(git rev-parse --short HEAD)" <<'PY'
import pathlib, re, sys

work, out, commit = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3]
src = pathlib.Path("crates/sins-core/src/model/math.rs").read_text().splitlines()

# The series lines of Near::sin_cos and Near::atan2: from the test of the step to the
# return of the series' value (1-based, as callgrind numbers them).
def span(start, end):
    a = next(i for i, l in enumerate(src) if start in l)
    b = next(i for i in range(a, len(src)) if end in src[i])
    return set(range(a + 1, b + 2))
SIN = span("pub fn sin_cos(&mut self", "return (s0 + ")
ATAN = span("pub fn atan2(&mut self", "return theta;")

# A site is the function the query is inlined into: (name, what it tracks).
SITES = [
    ("TurntableImu::sin_cos", "table angle (IMU, 3 a sample while turning)"),
    ("TurntableImu::sense", "table angle (IMU, 3 a sample while turning)"),
    ("TurntableImu::layer_increments", "table angle (IMU, 3 a sample while turning)"),
    ("RunChain::step", "encoder reading (navigation computer)"),
    ("Mechanization<X>::update", "navigated latitude (mechanization)"),
    ("TruthGenerator::integrate", "true latitude (RK4 stages of the truth)"),
    ("Euler::from_c_b_n_entries_with", "navigated roll and heading (atan2, errors)"),
    ("RunChain::evaluate", "navigated roll and heading (atan2, errors)"),
]
ATAN_SITES = {"Euler::from_c_b_n_entries_with", "RunChain::evaluate"}

def num(s):
    return int(s.replace(",", ""))

def callers(tree, callee):
    """Inclusive Ir and call counts of `callee` by caller function, from --tree=caller."""
    lines = tree.splitlines()
    got = {}
    for i, l in enumerate(lines):
        if re.search(r"\*\s+\S*:" + re.escape(callee) + r" \[", l):
            j = i - 1
            while j >= 0 and "<" in lines[j]:
                m = re.match(r"\s*([\d,]+) .*< \S*?:(\S+) \(([\d,]+)x\)", lines[j])
                if m:
                    # The site is the end of the caller's path (`sins_core::…::Name::fn`).
                    name = next((n for n, _ in SITES if m.group(2).endswith(n)), m.group(2))
                    ir, n = got.get(name, (0, 0))
                    got[name] = (ir + num(m.group(1)), n + num(m.group(3)))
                j -= 1
    return got

def total(tree):
    return num(re.search(r"([\d,]+) \(100.0%\)\s+PROGRAM TOTALS", tree).group(1))

def inclusive(tree, fn):
    m = re.search(r"^\s*([\d,]+) \([ \d.]+%\)\s+\*?\s*\S*:" + re.escape(fn) + r" \[", tree, re.M)
    return num(m.group(1)) if m else 0

def series_ir(text, lines):
    """Ir on the given lines of math.rs in callgrind_annotate's annotated source: chunks
    start at "-- line N ----", one row per source line; "=>" rows are calls, not lines."""
    s, k, here = 0, None, False
    for l in text.splitlines():
        if l.startswith("-- Auto-annotated source:"):
            here = l.strip().endswith("src/model/math.rs")
            k = None
            continue
        m = re.match(r"-- line (\d+) -", l)
        if m:
            k = int(m.group(1))
            continue
        if not here or k is None or "=>" in l:
            continue
        m = re.match(r"^\s*(?:([\d,]+) \([ \d.]+%\)|\.)\s", l)
        if m:
            if k in lines and m.group(1):
                s += num(m.group(1))
            k += 1
    return s

rows = ["static/equivalent", "static/physical", "air/equivalent", "air/physical"]
md = []
w = md.append
w(f"Measured by `bash scripts/numerics_cost.sh` at {commit} (callgrind, `chain_cpu 1 ROW`, 1 h at")
w("50 Hz; instructions of the whole run, millions). *shipped*: this build; *plain*: built with")
w("`--features reference-math`, every path below replaced by its plain formula.")
w("")
w("| fast path | " + " | ".join(rows) + " | kept |")
w("|---|" + "---|" * len(rows) + "---|")
table, totals = {}, {}
for row in rows:
    key = row.replace("/", "_")
    ft, pt = (work / f"fast.{key}.tree").read_text(), (work / f"plain.{key}.tree").read_text()
    fl, pl = (work / f"fast.{key}.lines").read_text(), (work / f"plain.{key}.lines").read_text()
    totals[row] = (total(ft), total(pt))
    plain_a = callers(pt, "Near::anchor")
    plain_t = callers(pt, "libm::math::atan2::atan2")
    fast_a = callers(ft, "Near::anchor")
    # Series hits: queries (the plain build's calls) less the shipped build's anchorings.
    hits_sin = hits_atan = 0
    site = {}
    for name, what in SITES:
        if name in ATAN_SITES:
            p_ir, q = plain_t.get(name, (0, 0))
            a_ir, a_n = fast_a.get(name, (0, 0))
            hits_atan += q - a_n
        else:
            p_ir, q = plain_a.get(name, (0, 0))
            a_ir, a_n = fast_a.get(name, (0, 0))
            hits_sin += q - a_n
        site[name] = (what, p_ir, q, a_ir, a_n)
    per_sin = series_ir(fl, SIN) / max(hits_sin, 1)
    per_atan = series_ir(fl, ATAN) / max(hits_atan, 1)
    saved = {}
    for name, (what, p_ir, q, a_ir, a_n) in site.items():
        per = per_atan if name in ATAN_SITES else per_sin
        saved[what] = saved.get(what, 0) + p_ir - a_ir - (q - a_n) * per
    refill = inclusive(pt, "Stream::refill") - inclusive(ft, "Stream::refill")
    saved["Philox in SSE2 lanes (`model::simd::philox`)"] = refill
    rest = (totals[row][1] - totals[row][0]) - sum(saved.values())
    saved["the rest: paired turned sums in SSE2 lanes (`model::simd::turned`, physical rows"
          " only) and what else the two builds differ by (inlining, code layout)"] = rest
    table[row] = saved
w("| whole run, shipped | " + " | ".join(f"{totals[r][0] / 1e6:.1f}" for r in rows) + " | |")
w("| whole run, plain | " + " | ".join(f"{totals[r][1] / 1e6:.1f}" for r in rows) + " | |")
for what in table[rows[0]]:
    cells = []
    best = 0.0
    for r in rows:
        s = table[r].get(what, 0)
        pct = 100 * s / totals[r][0]
        best = max(best, pct)
        cells.append(f"{s / 1e6:.1f} ({pct:.1f}%)")
    w(f"| {what} | " + " | ".join(cells) + f" | {'yes' if best >= 3.0 else 'no'} |")
pathlib.Path(out).write_text("\n".join(md) + "\n")
print("\n".join(md))
PY
