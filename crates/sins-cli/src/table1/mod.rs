//! The Table-1 report: the paper's Table 1 (maximum errors for the static, land and air
//! motion states) beside ours, as Markdown for a file and as an aligned text table for the
//! terminal.
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

use std::fmt::Write as _;

/// Our maximum errors for one run, in the quantities of the paper's Table 1: each is the signed
/// value where |error| is largest (the `max_*` statistics of the summary), in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Table1Row {
    /// Run label; matched against the paper's motion states (see [`table1_markdown`]).
    pub label: String,
    /// Roll error, °.
    pub max_roll_err_deg: f64,
    /// Pitch error, °.
    pub max_pitch_err_deg: f64,
    /// Heading error, °.
    pub max_heading_err_deg: f64,
    /// Latitude error, °.
    pub max_lat_err_deg: f64,
    /// Longitude error, °.
    pub max_lon_err_deg: f64,
}

impl Table1Row {
    /// The five values in the column order of [`PAPER_TABLE1`].
    pub fn values(&self) -> [f64; 5] {
        [
            self.max_roll_err_deg,
            self.max_pitch_err_deg,
            self.max_heading_err_deg,
            self.max_lat_err_deg,
            self.max_lon_err_deg,
        ]
    }
}

/// The paper's Table 1, "Maximum values of system errors" (°), exactly as printed: motion state,
/// then roll, pitch, heading, latitude and longitude error. Gyro 0.1°/h, g-s misalignment
/// [1.2°, 1.3°, 1.5°], 6°/s rotation, 1 h at 20° N (§3.2). These are the authors' results, not
/// ground truth.
pub const PAPER_TABLE1: [(&str, [f64; 5]); 3] = [
    ("Static motion", [0.0131, 0.0063, 0.2021, -0.0152, -0.0239]),
    ("Land-motion", [0.0249, 0.0588, 3.4048, -0.1050, 0.8974]),
    ("Air-motion", [2.8832, 2.9230, 1.8963, -1.0299, -5.0984]),
];

/// Column headings of Table 1, in the order of [`PAPER_TABLE1`]'s values.
const TABLE1_QUANTITIES: [&str; 5] = [
    "Roll error",
    "Pitch error",
    "Heading error",
    "Latitude error",
    "Longitude error",
];

/// The note on the paper's own inconsistencies that closes every report: a reader comparing
/// with Table 1 should know which of its numbers disagree with each other. Numbers: at 20° N
/// the WGS-84 meridian radius is 6343 km, so 1° of latitude is 110.7 km.
const PAPER_NOTE: &str = "\
The paper's printed numbers are not self-consistent. In §3.1 the steady-state latitude error \
from eq. (13) is given as δL = −0.0025°, and the text then calls it \"0.002° and equal to \
180 m\"; at 20° N one degree of latitude is about 110.7 km (WGS-84), so 0.0025° is about 277 m \
(278 m on a 6371 km sphere), 0.002° about 221 m, and 180 m would be 0.0016°. The formulas of \
eq. (13) are garbled in print, and the text around Figs. 3-6 speaks of errors \"of about 0.01°\" \
while the static heading error of Table 1 is 0.2021°. The values of Table 1 are therefore the \
authors' results to compare against, not ground truth; ours are checked against physics \
(exact identities and textbook error theory) and against the paper's qualitative claims.";

/// Lower-case letters and digits only, without a trailing "motion": "Land-motion", "land",
/// "LAND_MOTION" all become "land".
fn normalize_state(s: &str) -> String {
    let n: String = s
        .chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect();
    match n.strip_suffix("motion") {
        Some(stem) if !stem.is_empty() => stem.to_string(),
        _ => n,
    }
}

/// Index into [`PAPER_TABLE1`] of the motion state a run reproduces, if any.
fn paper_row_of(label: &str, paper_labels: &[&str]) -> Option<usize> {
    paper_labels
        .iter()
        .take(PAPER_TABLE1.len())
        .position(|l| *l == label)
        .or_else(|| {
            let n = normalize_state(label);
            PAPER_TABLE1
                .iter()
                .position(|(state, _)| normalize_state(state) == n)
        })
}

/// `x` with `digits` significant digits; scientific notation below 10⁻³ and from 10⁶.
fn sig(x: f64, digits: usize) -> String {
    if x.is_nan() {
        return "n/a".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let digits = digits.max(1);
    let mut e = x.abs().log10().floor() as i32;
    // Rounding can carry into the next decade (9.9996 → 10.00): redo with that exponent.
    let decimals = |e: i32| (digits as i32 - 1 - e).max(0) as usize;
    if format!("{:.*}", decimals(e), x.abs())
        .parse::<f64>()
        .unwrap_or(0.0)
        >= 10f64.powi(e + 1)
    {
        e += 1;
    }
    if !(-3..6).contains(&e) {
        format!("{:.*e}", digits - 1, x)
    } else if e >= digits as i32 {
        // More integer digits than significant ones: round them off (12345.6 → 12350).
        let unit = 10f64.powi(e + 1 - digits as i32);
        format!("{:.0}", (x / unit).round() * unit)
    } else {
        format!("{:.*}", decimals(e), x)
    }
}

/// Text for a Markdown table cell: pipes escaped, line breaks flattened.
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The Table-1 reproduction as a Markdown document: [`table1_markdown_with`] without a
/// section of interpretations.
pub fn table1_markdown(
    ours: &[Table1Row],
    paper_labels: &[&str],
    interpretations: &[String],
) -> String {
    table1_markdown_with(ours, paper_labels, interpretations, None)
}

/// The Table-1 reproduction as a Markdown document.
///
/// (a) One table row per motion state, quantity and run: the paper's value as printed, ours,
/// and the ratio ours/paper (negative when the signs differ). A run reproduces
/// `PAPER_TABLE1[k]` when its label equals `paper_labels[k]` (so `paper_labels` names, in the
/// paper's order static, land, air, the runs of ours; extra entries are ignored) or, failing
/// that, when it names the state itself ("static", "Land-motion", "air_motion"). States no run
/// reproduces are shown with "—"; runs that reproduce no state get a table of their own.
/// (b) `extra`, if given: Markdown sections placed here (the comparison of every
/// interpretation, [`interpretations_markdown`]).
/// (c) `interpretations`: how the paper's set-up was read, one bullet each.
/// (d) A fixed note on the paper's inconsistencies.
pub fn table1_markdown_with(
    ours: &[Table1Row],
    paper_labels: &[&str],
    interpretations: &[String],
    extra: Option<&str>,
) -> String {
    let matched: Vec<Option<usize>> = ours
        .iter()
        .map(|r| paper_row_of(&r.label, paper_labels))
        .collect();
    let mut s = String::new();
    s.push_str("# Table 1 reproduction\n\n");
    s.push_str(
        "Maximum errors (the signed value where |error| is largest), in degrees. Paper: Zhang, \
         Lai, Liu, Lü, \"Analysis of un-coincide coordinate error in single-axis rotating fiber \
         optic SINS\", Trans. NUAA 28(2), 2011, Table 1 \"Maximum values of system errors\". \
         Ratio = ours / paper; a negative ratio means the signs differ.\n\n",
    );
    s.push_str("| Motion state | Quantity | Paper (°) | Run | Ours (°) | Ours / paper |\n");
    s.push_str("|---|---|---:|---|---:|---:|\n");
    for (k, (state, paper)) in PAPER_TABLE1.iter().enumerate() {
        let runs: Vec<&Table1Row> = ours
            .iter()
            .zip(&matched)
            .filter(|(_, m)| **m == Some(k))
            .map(|(r, _)| r)
            .collect();
        for (q, quantity) in TABLE1_QUANTITIES.iter().enumerate() {
            // The paper prints four decimals; {:.4} reproduces its values digit for digit.
            let p = paper[q];
            if runs.is_empty() {
                let _ = writeln!(s, "| {state} | {quantity} | {p:.4} | — | — | — |");
            }
            for r in &runs {
                let o = r.values()[q];
                let _ = writeln!(
                    s,
                    "| {state} | {quantity} | {p:.4} | {} | {} | {} |",
                    md_cell(&r.label),
                    sig(o, 4),
                    sig(o / p, 3)
                );
            }
        }
    }

    let others: Vec<&Table1Row> = ours
        .iter()
        .zip(&matched)
        .filter(|(_, m)| m.is_none())
        .map(|(r, _)| r)
        .collect();
    if !others.is_empty() {
        s.push_str("\n## Runs without a counterpart in the paper\n\n| Run |");
        for q in TABLE1_QUANTITIES {
            let _ = write!(s, " {q} (°) |");
        }
        s.push_str("\n|---|");
        s.push_str(&"---:|".repeat(TABLE1_QUANTITIES.len()));
        s.push('\n');
        for r in others {
            let _ = write!(s, "| {} |", md_cell(&r.label));
            for v in r.values() {
                let _ = write!(s, " {} |", sig(v, 4));
            }
            s.push('\n');
        }
    }

    if let Some(extra) = extra {
        s.push('\n');
        s.push_str(extra.trim_end());
        s.push('\n');
    }

    s.push_str("\n## How the paper's set-up was interpreted\n\n");
    if interpretations.is_empty() {
        s.push_str("- (none recorded)\n");
    }
    for i in interpretations {
        // A bullet is one line; continuation lines are indented to stay inside it.
        let _ = writeln!(s, "- {}", i.trim().replace('\n', "\n  "));
    }

    s.push_str("\n## On the paper's numbers\n\n");
    s.push_str(PAPER_NOTE);
    s.push('\n');
    s
}

/// Table-1 quantities of our runs as an aligned text table for the terminal, 4 significant
/// digits, numbers right-aligned.
pub fn table1_text(ours: &[Table1Row]) -> String {
    const HEAD: [&str; 6] = [
        "run",
        "roll (°)",
        "pitch (°)",
        "heading (°)",
        "lat (°)",
        "lon (°)",
    ];
    let rows: Vec<[String; 6]> = ours
        .iter()
        .map(|r| {
            let v = r.values();
            [
                r.label.replace(['\n', '\r'], " "),
                sig(v[0], 4),
                sig(v[1], 4),
                sig(v[2], 4),
                sig(v[3], 4),
                sig(v[4], 4),
            ]
        })
        .collect();
    // Widths in chars, not bytes: "°" is two bytes.
    let mut width = HEAD.map(|h| h.chars().count());
    for row in &rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: &[&str]| -> String {
        let mut l = String::new();
        for (c, (cell, w)) in cells.iter().zip(width).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            if c == 0 {
                let _ = write!(l, "{cell}{pad}");
            } else {
                let _ = write!(l, "  {pad}{cell}");
            }
        }
        l.push('\n');
        l
    };
    let mut s = line(&HEAD);
    let total: usize = width.iter().sum::<usize>() + 2 * (width.len() - 1);
    s.push_str(&"-".repeat(total));
    s.push('\n');
    for row in &rows {
        s.push_str(&line(&row.each_ref().map(String::as_str)));
    }
    s
}

/// One run of one interpretation of the paper's set-up, in the quantities of Table 1.
#[derive(Clone, Debug, PartialEq)]
pub struct InterpretationRow {
    /// How the set-up was read, in full ("physical, uncalibrated, body-initialised").
    pub interpretation: String,
    /// Where the g-s tilt sits ("all sensors", "gyros only").
    pub tilt: String,
    /// The family the reading belongs to, for the summary of what the numbers imply: runs of
    /// one family share what the computer knows of the table ("equivalent", "calibrated",
    /// "uncalibrated aligned", "uncalibrated body-initialised").
    pub family: String,
    /// The motion as run ("static", "land, straight", "land, turns", "air").
    pub motion: String,
    /// Index into [`PAPER_TABLE1`] of the motion state it is compared with.
    pub state: usize,
    /// Our maximum errors (signed value of largest magnitude), °, in the order of
    /// [`PAPER_TABLE1`]'s values.
    pub ours: [f64; 5],
    /// The analytic prediction of the same maxima, °, when it was asked for.
    pub predicted: Option<[f64; 5]>,
}

impl InterpretationRow {
    /// "interpretation; tilt on …", as tables name the row.
    pub fn label(&self) -> String {
        format!("{}; tilt on {}", self.interpretation, self.tilt)
    }
}

/// The interpretation that comes closest to one paper cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closest {
    /// Index of the row in the slice given to [`closest_cells`].
    pub row: usize,
    /// |ln(|ours| / |paper|)|: 0 for the same magnitude.
    pub distance: f64,
    /// ours / paper (negative when the signs differ).
    pub ratio: f64,
    /// Whether ours and the paper's value have the same sign.
    pub signs_agree: bool,
}

/// How far `ours` is from `paper` in magnitude: |ln(|ours| / |paper|)|, infinite for a zero
/// or non-finite value (no magnitude to compare). The sign does not enter: a sign
/// disagreement is reported beside it ([`Closest::signs_agree`]).
pub fn log_distance(ours: f64, paper: f64) -> f64 {
    let d = (ours.abs() / paper.abs()).ln().abs();
    if d.is_finite() && ours != 0.0 {
        d
    } else {
        f64::INFINITY
    }
}

/// For each motion state of [`PAPER_TABLE1`] and each of its five quantities, the row (among
/// those compared with that state) whose value is closest to the paper's by
/// [`log_distance`]; the first such row on a tie; `None` where no row has a finite
/// distance.
pub fn closest_cells(rows: &[InterpretationRow]) -> Vec<[Option<Closest>; 5]> {
    (0..PAPER_TABLE1.len())
        .map(|k| {
            let paper = PAPER_TABLE1[k].1;
            core::array::from_fn(|q| {
                let mut best: Option<Closest> = None;
                for (i, r) in rows.iter().enumerate().filter(|(_, r)| r.state == k) {
                    let (o, p) = (r.ours[q], paper[q]);
                    let distance = log_distance(o, p);
                    if distance.is_finite() && best.is_none_or(|b| distance < b.distance) {
                        best = Some(Closest {
                            row: i,
                            distance,
                            ratio: o / p,
                            signs_agree: o.signum() == p.signum(),
                        });
                    }
                }
                best
            })
        })
        .collect()
}

/// The typical ratio |ours| / |paper| of a row over the five quantities: the exponential of
/// the median of ln(|ours| / |paper|) (quantities without a magnitude left out; NaN if none
/// has one). Below 1: ours are smaller than the paper's.
pub fn typical_ratio(row: &InterpretationRow) -> f64 {
    let paper = PAPER_TABLE1[row.state].1;
    let mut logs: Vec<f64> = row
        .ours
        .iter()
        .zip(paper)
        .filter(|(o, p)| log_distance(**o, *p).is_finite())
        .map(|(o, p)| (o.abs() / p.abs()).ln())
        .collect();
    if logs.is_empty() {
        return f64::NAN;
    }
    logs.sort_by(f64::total_cmp);
    let n = logs.len();
    let median = if n % 2 == 1 {
        logs[n / 2]
    } else {
        0.5 * (logs[n / 2 - 1] + logs[n / 2])
    };
    median.exp()
}

/// A typical ratio as a factor: "0.031×", "2.4×".
fn factor(x: f64) -> String {
    format!("{}×", sig(x, 2))
}

/// The families in the order they first appear.
fn families(rows: &[InterpretationRow]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for r in rows {
        if !out.contains(&r.family.as_str()) {
            out.push(&r.family);
        }
    }
    out
}

/// The row of `family` compared with state `k` whose typical ratio is closest to 1, and it.
fn best_of_family<'a>(
    rows: &'a [InterpretationRow],
    k: usize,
    family: &str,
) -> Option<(&'a InterpretationRow, f64)> {
    rows.iter()
        .filter(|r| r.state == k && r.family == family)
        .map(|r| (r, typical_ratio(r)))
        .filter(|(_, t)| t.is_finite())
        .min_by(|a, b| a.1.ln().abs().total_cmp(&b.1.ln().abs()))
}

/// Within a factor of three of the paper, typically: what the summary counts as reaching the
/// paper's magnitudes (the paper's own cells disagree with each other by more, see
/// [`PAPER_NOTE`]).
const REACH: f64 = 3.0;

/// The paragraph on what the paper's numbers imply, from the numbers: for each motion state,
/// the best typical ratio of each family, and which families reach the paper (typically
/// within a factor of [`REACH`]).
fn implications(rows: &[InterpretationRow]) -> String {
    let fams = families(rows);
    let mut s = String::new();
    let mut reach: Vec<Vec<&str>> = Vec::new();
    for (k, (state, _)) in PAPER_TABLE1.iter().enumerate() {
        let parts: Vec<String> = fams
            .iter()
            .filter_map(|f| {
                best_of_family(rows, k, f)
                    .map(|(r, t)| format!("{f} {} ({}, {})", factor(t), r.motion, r.tilt))
            })
            .collect();
        if parts.is_empty() {
            reach.push(Vec::new());
            continue;
        }
        let _ = writeln!(
            s,
            "- {state}: best typical |ours| / |paper| of each family: {}.",
            parts.join("; ")
        );
        reach.push(
            fams.iter()
                .copied()
                .filter(|f| {
                    best_of_family(rows, k, f).is_some_and(|(_, t)| t.ln().abs() <= REACH.ln())
                })
                .collect(),
        );
    }
    s.push('\n');
    // "no reading", "the calibrated reading", "the equivalent and calibrated readings".
    let said = |v: &[&str]| match v {
        [] => "no reading".to_string(),
        [one] => format!("the {one} reading"),
        [init @ .., last] => format!("the {} and {last} readings", init.join(", ")),
    };
    for (k, (state, _)) in PAPER_TABLE1.iter().enumerate() {
        let _ = write!(
            s,
            "{state}: {} typically within a factor of {REACH} of the paper. ",
            match reach[k].len() {
                0 => "no reading comes".to_string(),
                1 => format!("{} comes", said(&reach[k])),
                _ => format!("{} come", said(&reach[k])),
            }
        );
    }
    let everywhere: Vec<&str> = fams
        .iter()
        .copied()
        .filter(|f| reach.iter().all(|r| r.contains(f)))
        .collect();
    if !everywhere.is_empty() {
        let _ = write!(
            s,
            "So {} {} every motion state: the paper's numbers are consistent with that. ",
            said(&everywhere),
            if everywhere.len() == 1 {
                "reaches"
            } else {
                "reach"
            }
        );
    } else {
        s.push_str("No single reading reaches every motion state. ");
        let (first, last) = (&reach[0], &reach[reach.len() - 1]);
        if !first.is_empty() && !last.is_empty() && first.iter().all(|f| !last.contains(f)) {
            let _ = write!(
                s,
                "The paper's {} row asks for {}, its {} row for {}: no one computer gives both. ",
                PAPER_TABLE1[0].0,
                said(first),
                PAPER_TABLE1[PAPER_TABLE1.len() - 1].0,
                said(last)
            );
        }
        for (k, (state, _)) in PAPER_TABLE1.iter().enumerate() {
            if !reach[k].is_empty() {
                continue;
            }
            // The closest family on either side of the paper.
            let best: Vec<(&str, f64)> = fams
                .iter()
                .filter_map(|f| best_of_family(rows, k, f).map(|(_, t)| (*f, t)))
                .collect();
            let below = best
                .iter()
                .filter(|(_, t)| *t < 1.0)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let above = best
                .iter()
                .filter(|(_, t)| *t >= 1.0)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let (Some((fb, tb)), Some((fa, ta))) = (below, above) {
                let _ = write!(
                    s,
                    "The paper's {state} row lies between the readings: the {fb} one is \
                     typically {} of it, the {fa} one {}. ",
                    factor(*tb),
                    factor(*ta)
                );
            }
        }
    }
    let cells: Vec<Closest> = closest_cells(rows)
        .into_iter()
        .flatten()
        .flatten()
        .collect();
    let differ = cells.iter().filter(|c| !c.signs_agree).count();
    let _ = write!(
        s,
        "In {differ} of the {} paper cells the closest reading has the opposite sign. ",
        cells.len()
    );
    s.push_str(
        "(Physics, whatever the numbers: a computer that takes the tilted sensor frame for the \
         body reports the tilt itself in roll and pitch, about √(α² + β²) = 1.77° for the \
         paper's tilts, on any motion, which the paper's static roll and pitch of 0.013° and \
         0.006° rule out for its static run.)\n",
    );
    s
}

/// The comparison of every interpretation with the paper, as Markdown sections: one table per
/// motion state (the paper's row first, then every run compared with it; the value closest
/// to the paper's in each column in bold, with its sign disagreement marked), the closest
/// interpretation of each paper cell, and what the numbers imply. `notes` (one bullet each)
/// say what the interpretations and motions are.
pub fn interpretations_markdown(rows: &[InterpretationRow], notes: &[String]) -> String {
    let closest = closest_cells(rows);
    let predicted = rows.iter().any(|r| r.predicted.is_some());
    let mut s = String::new();
    s.push_str("## Every interpretation beside the paper\n\n");
    s.push_str(
        "The paper leaves open how its computer treats the turntable's misalignment. Every \
         reading below is run on the same sensors, tilts, rotation and motions; values are \
         maximum errors in degrees. In each column the value closest to the paper's, by \
         |ln(|ours| / |paper|)|, is in bold; † marks a sign that differs from the paper's.",
    );
    if predicted {
        s.push_str(
            " \"pred.\" is the analytic prediction of the same maximum; it covers the sensor \
             errors only, so it does not describe an uncalibrated computer or calibration \
             residuals (their geometric errors are outside the linear model).",
        );
    }
    s.push_str("\n\n");
    for n in notes {
        let _ = writeln!(s, "- {}", n.trim().replace('\n', "\n  "));
    }
    if !notes.is_empty() {
        s.push('\n');
    }
    for (k, (state, paper)) in PAPER_TABLE1.iter().enumerate() {
        let _ = writeln!(s, "### {state}\n");
        s.push_str("| Interpretation | Tilt on | Motion |");
        for q in TABLE1_QUANTITIES {
            let _ = write!(s, " {q} (°) |");
            if predicted {
                s.push_str(" pred. |");
            }
        }
        s.push_str("\n|---|---|---|");
        let cols = TABLE1_QUANTITIES.len() * if predicted { 2 } else { 1 };
        s.push_str(&"---:|".repeat(cols));
        s.push_str("\n| **Paper** | | |");
        for p in paper {
            let _ = write!(s, " {p:.4} |");
            if predicted {
                s.push_str(" |");
            }
        }
        s.push('\n');
        for (i, r) in rows.iter().enumerate().filter(|(_, r)| r.state == k) {
            let _ = write!(
                s,
                "| {} | {} | {} |",
                md_cell(&r.interpretation),
                md_cell(&r.tilt),
                md_cell(&r.motion)
            );
            for q in 0..TABLE1_QUANTITIES.len() {
                let o = r.ours[q];
                let mut cell = sig(o, 4);
                if o.signum() != paper[q].signum() && o != 0.0 && o.is_finite() {
                    cell.push('†');
                }
                if closest[k][q].is_some_and(|c| c.row == i) {
                    cell = format!("**{cell}**");
                }
                let _ = write!(s, " {cell} |");
                if predicted {
                    let p = r.predicted.map_or("—".to_string(), |p| sig(p[q], 4));
                    let _ = write!(s, " {p} |");
                }
            }
            s.push('\n');
        }
        s.push('\n');
    }

    s.push_str("### Closest interpretation of each paper cell\n\n");
    s.push_str(
        "| Motion state | Quantity | Paper (°) | Closest interpretation | Tilt on | Motion | Ours (°) | Ours / paper | Signs |\n",
    );
    s.push_str("|---|---|---:|---|---|---|---:|---:|---|\n");
    for (k, (state, paper)) in PAPER_TABLE1.iter().enumerate() {
        for (q, quantity) in TABLE1_QUANTITIES.iter().enumerate() {
            let p = paper[q];
            match closest[k][q] {
                None => {
                    let _ = writeln!(
                        s,
                        "| {state} | {quantity} | {p:.4} | — | — | — | — | — | — |"
                    );
                }
                Some(c) => {
                    let r = &rows[c.row];
                    let _ = writeln!(
                        s,
                        "| {state} | {quantity} | {p:.4} | {} | {} | {} | {} | {} | {} |",
                        md_cell(&r.interpretation),
                        md_cell(&r.tilt),
                        md_cell(&r.motion),
                        sig(r.ours[q], 4),
                        sig(c.ratio, 3),
                        if c.signs_agree { "agree" } else { "differ" }
                    );
                }
            }
        }
    }

    s.push_str("\n### What the paper's numbers imply\n\n");
    s.push_str(
        "Typical |ours| / |paper| is the median over the five quantities of the ratio of \
         magnitudes (below 1: ours are smaller). Computed from the runs above:\n\n",
    );
    s.push_str(&implications(rows));
    s
}

/// The interpretations for the terminal: one line per interpretation, its typical
/// |ours| / |paper| ([`typical_ratio`]) for each motion, and in how many of the paper's
/// cells it is the closest; then the closest interpretation of each paper cell.
pub fn interpretations_text(rows: &[InterpretationRow]) -> String {
    let closest = closest_cells(rows);
    let mut motions: Vec<&str> = Vec::new();
    let mut readings: Vec<String> = Vec::new();
    for r in rows {
        if !motions.contains(&r.motion.as_str()) {
            motions.push(&r.motion);
        }
        if !readings.contains(&r.label()) {
            readings.push(r.label());
        }
    }
    let mut head: Vec<String> = vec!["interpretation (typical |ours|/|paper|)".to_string()];
    head.extend(motions.iter().map(|m| m.to_string()));
    head.push("closest".to_string());
    let mut table: Vec<Vec<String>> = Vec::new();
    for label in &readings {
        let mut line = vec![label.clone()];
        for m in &motions {
            let cell = rows
                .iter()
                .find(|r| &r.label() == label && r.motion == *m)
                .map_or("—".to_string(), |r| factor(typical_ratio(r)));
            line.push(cell);
        }
        let wins = closest
            .iter()
            .flatten()
            .flatten()
            .filter(|c| rows[c.row].label() == *label)
            .count();
        line.push(if wins == 0 {
            String::new()
        } else {
            format!("{wins}")
        });
        table.push(line);
    }
    let mut s = aligned(&head, &table);
    s.push_str("\nclosest interpretation of each paper cell:\n");
    let mut cells: Vec<Vec<String>> = Vec::new();
    for (k, (state, paper)) in PAPER_TABLE1.iter().enumerate() {
        for (q, quantity) in TABLE1_QUANTITIES.iter().enumerate() {
            let mut line = vec![
                format!("{state}, {}", quantity.trim_end_matches(" error")),
                format!("{:.4}", paper[q]),
            ];
            match closest[k][q] {
                None => line.extend(["—".to_string(), String::new(), String::new()]),
                Some(c) => {
                    let r = &rows[c.row];
                    line.push(sig(r.ours[q], 4));
                    line.push(format!(
                        "{}{}",
                        sig(c.ratio, 3),
                        if c.signs_agree { "" } else { " (sign differs)" }
                    ));
                    line.push(format!("{} ({})", r.label(), r.motion));
                }
            }
            cells.push(line);
        }
    }
    let head: Vec<String> = [
        "cell",
        "paper (°)",
        "ours (°)",
        "ours/paper",
        "interpretation",
    ]
    .iter()
    .map(|h| h.to_string())
    .collect();
    s.push_str(&aligned(&head, &cells));
    s
}

/// An aligned text table: the first column left-aligned, the others right-aligned, except the
/// last when it is text (left-aligned too); widths in chars ("°" is two bytes).
fn aligned(head: &[String], rows: &[Vec<String>]) -> String {
    let n = head.len();
    let mut width: Vec<usize> = head.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let text_last = rows.iter().any(|r| {
        r.last()
            .is_some_and(|c| c.parse::<f64>().is_err() && !c.is_empty())
    });
    let line = |cells: &[String]| {
        let mut l = String::new();
        for (c, (cell, w)) in cells.iter().zip(&width).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            if c == 0 {
                let _ = write!(l, "{cell}{pad}");
            } else if c == n - 1 && text_last {
                let _ = write!(l, "  {cell}{pad}");
            } else {
                let _ = write!(l, "  {pad}{cell}");
            }
        }
        l.truncate(l.trim_end().len());
        l.push('\n');
        l
    };
    let mut s = line(head);
    let total: usize = width.iter().sum::<usize>() + 2 * (n.saturating_sub(1));
    s.push_str(&"-".repeat(total));
    s.push('\n');
    for r in rows {
        s.push_str(&line(r));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_table1_constants_as_printed() {
        // Table 1 of the paper, digits as printed (the paper groups them: "0.013 1").
        assert_eq!(PAPER_TABLE1[0].0, "Static motion");
        assert_eq!(PAPER_TABLE1[1].1[2], 3.4048);
        assert_eq!(PAPER_TABLE1[2].1[4], -5.0984);
    }

    fn row(label: &str, v: [f64; 5]) -> Table1Row {
        Table1Row {
            label: label.into(),
            max_roll_err_deg: v[0],
            max_pitch_err_deg: v[1],
            max_heading_err_deg: v[2],
            max_lat_err_deg: v[3],
            max_lon_err_deg: v[4],
        }
    }

    #[test]
    fn plot_table1_markdown() {
        let paper_static = PAPER_TABLE1[0].1;
        let ours = [
            row("paper-static", paper_static.map(|x| 2.0 * x)),
            row("land", PAPER_TABLE1[1].1.map(|x| -0.5 * x)),
            row("two-axis | extra", [1e-5, 2e-5, 3e-5, 4e-5, 5e-5]),
        ];
        let interp = vec![
            "Gyro accuracy 0.1°/h read as a constant bias on each gyro".to_string(),
            "Eulerian angles [1.2°, 1.3°, 1.5°] read as (α, β, γ)".to_string(),
        ];
        let md = table1_markdown(&ours, &["paper-static"], &interp);
        for (_, values) in PAPER_TABLE1 {
            for v in values {
                assert!(
                    md.contains(&format!("| {v:.4} |")),
                    "paper value {v:.4} missing"
                );
            }
        }
        for printed in [
            "0.0131", "-0.0152", "2.9230", "-0.1050", "3.4048", "-5.0984",
        ] {
            assert!(md.contains(printed));
        }
        // Ratio is ours / paper.
        let line = |state: &str, q: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {state} | {q} |")))
                .unwrap_or_else(|| panic!("no row {state} {q}"))
                .to_string()
        };
        assert_eq!(
            line("Static motion", "Roll error"),
            "| Static motion | Roll error | 0.0131 | paper-static | 0.02620 | 2.00 |"
        );
        assert!(line("Land-motion", "Heading error").ends_with("| -1.702 | -0.500 |"));
        assert!(line("Air-motion", "Pitch error").ends_with("| — | — | — |"));
        assert!(md.contains("## Runs without a counterpart in the paper"));
        assert!(md.contains("| two-axis \\| extra | 1.000e-5 |"));
        for i in &interp {
            assert!(md.contains(&format!("- {i}\n")));
        }
        assert!(md.contains("δL = −0.0025°") && md.contains("180 m") && md.contains("277 m"));
        assert!(md.contains("not ground truth"));
    }

    #[test]
    fn plot_table1_text_aligned() {
        let ours = [
            row("static", [0.0123456, 0.006, 0.2021, -0.0152, -0.0239]),
            row(
                "a much longer label",
                [1.23456, 12345.6, 9.99996, -1e-7, 0.0],
            ),
        ];
        let text = table1_text(&ours);
        let widths: Vec<usize> = text.lines().map(|l| l.chars().count()).collect();
        assert_eq!(widths.len(), 4);
        assert!(widths.iter().all(|w| *w == widths[0]), "{text}");
        for cell in [
            "0.01235",
            "0.006000",
            "1.235",
            "12350",
            "10.00",
            "-1.000e-7",
            " 0",
        ] {
            assert!(text.contains(cell), "{cell} missing in\n{text}");
        }
    }

    fn reading(name: &str, state: usize, ours: [f64; 5]) -> InterpretationRow {
        InterpretationRow {
            interpretation: name.into(),
            tilt: "all sensors".into(),
            family: name.into(),
            motion: "m".into(),
            state,
            ours,
            predicted: None,
        }
    }

    /// The closest interpretation of a paper cell is the one with the smallest
    /// |ln(|ours| / |paper|)|, whatever its sign (reported beside it), the first on a tie,
    /// among the rows compared with that state only; a zero or non-finite value has no
    /// magnitude and never wins.
    #[test]
    fn the_closest_interpretation_is_marked_by_log_distance() {
        assert!((log_distance(2.0, 1.0) - 2f64.ln()).abs() < 1e-15);
        assert_eq!(log_distance(-0.5, 1.0), log_distance(2.0, 1.0));
        assert_eq!(log_distance(0.0, 1.0), f64::INFINITY);
        assert_eq!(log_distance(f64::NAN, 1.0), f64::INFINITY);
        let p = PAPER_TABLE1[0].1;
        let scaled = |k: [f64; 5]| core::array::from_fn(|q| p[q] * k[q]);
        let rows = [
            // roll ×2, pitch ×0.25, heading ×2 (ties with B), lat 0, lon NaN.
            reading("A", 0, scaled([2.0, 0.25, 2.0, 0.0, f64::NAN])),
            // roll ×−1.5 (closer, sign differs), pitch ×3 (closer than ×0.25), heading ×0.5.
            reading("B", 0, scaled([-1.5, 3.0, 0.5, 0.0, f64::NAN])),
            // The paper's values exactly, but for another state: not a candidate here.
            reading("C", 1, PAPER_TABLE1[1].1),
        ];
        let c = closest_cells(&rows);
        assert_eq!(c.len(), PAPER_TABLE1.len());
        let roll = c[0][0].unwrap();
        assert_eq!((roll.row, roll.signs_agree), (1, false));
        assert!((roll.ratio + 1.5).abs() < 1e-12 && (roll.distance - 1.5f64.ln()).abs() < 1e-12);
        let pitch = c[0][1].unwrap();
        assert_eq!((pitch.row, pitch.signs_agree), (1, true));
        assert_eq!(c[0][2].unwrap().row, 0, "a tie goes to the first row");
        assert_eq!((c[0][3], c[0][4]), (None, None));
        // State 1: only C, off by nothing.
        assert!(c[1]
            .iter()
            .all(|x| x.is_some_and(|x| x.row == 2 && x.distance == 0.0)));
        assert!(c[2].iter().all(Option::is_none), "no row for air");
        // Typical ratio: the median of ln|ratio| over the quantities with a magnitude.
        let t = typical_ratio(&rows[1]);
        assert!((t - 1.5).abs() < 1e-12, "median of 1.5, 3, 0.5 is 1.5: {t}");
        assert!(typical_ratio(&reading("D", 0, [0.0; 5])).is_nan());

        let md = interpretations_markdown(&rows, &["a note".to_string()]);
        // The closest cells are bold, a sign that differs carries †, the others are plain.
        let line = |name: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {name} |")))
                .unwrap_or_else(|| panic!("no row {name} in\n{md}"))
                .to_string()
        };
        let a = line("A");
        let b = line("B");
        assert!(a.contains(&format!("| {} |", sig(2.0 * p[0], 4))), "{a}");
        assert!(
            b.contains(&format!("| **{}†** |", sig(-1.5 * p[0], 4))),
            "{b}"
        );
        assert!(
            b.contains(&format!("| **{}** |", sig(3.0 * p[1], 4))),
            "{b}"
        );
        assert!(
            a.contains(&format!("| **{}** |", sig(2.0 * p[2], 4))),
            "{a}"
        );
        assert!(md.contains("- a note\n"));
        assert!(md.contains(
            "| Static motion | Roll error | 0.0131 | B | all sensors | m | -0.01965 | -1.50 | differ |"
        ));
        assert!(md.contains("| Static motion | Latitude error | -0.0152 | — | — | — | — | — | — |"));
        assert!(md.contains("| Land-motion | Heading error | 3.4048 | C |"));
        let text = interpretations_text(&rows);
        assert!(text.contains("Static motion, Roll"), "{text}");
        assert!(text.contains("(sign differs)"), "{text}");
    }
}
