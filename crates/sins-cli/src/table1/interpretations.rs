//! Table 1 under every reading of the paper's set-up: each reading's row, the reading that
//! comes closest to each paper cell, and what the numbers imply, as Markdown and as text.

use super::{aligned, md_cell, sig, PAPER_TABLE1, TABLE1_QUANTITIES};
use std::fmt::Write as _;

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
