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
