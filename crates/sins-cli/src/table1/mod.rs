//! The Table-1 report: the paper's Table 1 (maximum errors for the static, land and air
//! motion states) beside ours, as Markdown for a file and as an aligned text table for the
//! terminal; and Table 1 under every reading of the set-up ([`interpretations_markdown`]).
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

mod interpretations;

pub use interpretations::{
    closest_cells, interpretations_markdown, interpretations_text, log_distance, typical_ratio,
    Closest, InterpretationRow,
};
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
    crate::output::aligned(&HEAD, &rows, |c| c == 0, None)
}

/// An aligned text table: the first column left-aligned, the others right-aligned, except the
/// last when it is text (left-aligned too); widths in chars ("°" is two bytes).
fn aligned(head: &[String], rows: &[Vec<String>]) -> String {
    let n = head.len();
    let text_last = rows.iter().any(|r| {
        r.last()
            .is_some_and(|c| c.parse::<f64>().is_err() && !c.is_empty())
    });
    crate::output::aligned(head, rows, |c| c == 0 || (c + 1 == n && text_last), None)
}

#[cfg(test)]
mod tests;
