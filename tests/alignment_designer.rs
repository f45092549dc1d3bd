//! The designer's table of docs/alignment.md (issue #24): what aligning still and aligning on
//! the turning table cost, against today's start from truth, for the paper's static case
//! (0.1 °/h) and a 0.01 °/h one. The test renders the table from real runs and compares it
//! with the page's, between its `<!-- designer-table -->` markers, and its first three rows
//! (the paper's case) with the README's headline; `SINSROT_BLESS=1 cargo test --release
//! --test alignment_designer` rewrites both from the runs.
//!
//! It is a reproduction check, not a physics test: its numbers are results (the page shows
//! what the runs give, and the test fails when a change moves them without the page), and
//! the physics behind them is tested with derived tolerances in tests/alignment.rs.

use sins_core::scenario::Scenario;
use sins_core::{run, NullSink, ARCSEC};

const PAGE: &str = "docs/alignment.md";
const README: &str = "README.md";
const BEGIN: &str =
    "<!-- designer-table: rendered by tests/alignment_designer.rs; SINSROT_BLESS=1 rewrites it -->";
const END: &str = "<!-- /designer-table -->";

/// How the navigation starts.
#[derive(Clone, Copy)]
enum Start {
    Truth,
    Still,
    Turning,
}

impl Start {
    fn label(self) -> &'static str {
        match self {
            Start::Truth => "from truth (`aligned`)",
            Start::Still => "self-aligned, table still",
            Start::Turning => "self-aligned, table turning 6 °/s",
        }
    }
    fn overrides(self) -> Vec<(String, String)> {
        let init = |t: &str| {
            vec![
                ("nav.init".to_string(), "\"self-align\"".to_string()),
                ("alignment.table".to_string(), format!("\"{t}\"")),
            ]
        };
        match self {
            Start::Truth => Vec::new(),
            Start::Still => init("still"),
            Start::Turning => init("continuous"),
        }
    }
}

/// One case: the static scenario with gyro bias `gyro_dph` on every axis, the accelerometers'
/// Gauss-Markov part on or off.
struct Case {
    gyro_dph: f64,
    markov: bool,
}

struct Row {
    heading_handover_arcsec: f64,
    heading_1h_arcsec: f64,
    max_horiz_m: f64,
}

fn scenario(case: &Case, start: Start) -> Scenario {
    let g = case.gyro_dph;
    let mut pairs = vec![("imu.gyro.bias_dph".to_string(), format!("[{g}, {g}, {g}]"))];
    if !case.markov {
        pairs.push((
            "imu.accel.markov_sigma_ug".to_string(),
            "[0.0, 0.0, 0.0]".to_string(),
        ));
    }
    pairs.extend(start.overrides());
    Scenario::shipped("static")
        .and_then(|s| s.with_overrides(&pairs))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn measure(case: &Case, start: Start) -> Row {
    let cfg = scenario(case, start).to_sim_config();
    let s = run(&cfg, 1.0, &mut NullSink).unwrap_or_else(|e| panic!("{e}"));
    let heading_handover_arcsec = s.alignment.map_or(0.0, |o| o.heading_err_rad / ARCSEC);
    let get = |k: &str| s.get(k).unwrap_or_else(|| panic!("summary has no {k}"));
    Row {
        heading_handover_arcsec,
        heading_1h_arcsec: get("final_heading_err_deg") * 3600.0,
        max_horiz_m: get("max_horiz_err_m"),
    }
}

fn cases() -> [Case; 3] {
    [
        Case {
            gyro_dph: 0.1,
            markov: false,
        },
        Case {
            gyro_dph: 0.01,
            markov: false,
        },
        Case {
            gyro_dph: 0.1,
            markov: true,
        },
    ]
}

fn render(rows: &[(String, Row)]) -> String {
    let mut t = String::from(
        "| case | start | heading error handed over (″) | heading error after 1 h (″) | largest horizontal error in 1 h (m) |\n|---|---|---:|---:|---:|\n",
    );
    for (label, r) in rows {
        t += &format!(
            "| {label} | {:.1} | {:.1} | {:.0} |\n",
            r.heading_handover_arcsec, r.heading_1h_arcsec, r.max_horiz_m
        );
    }
    t
}

#[test]
fn the_designers_table_is_the_runs() {
    let mut rows = Vec::new();
    for case in cases() {
        let name = format!(
            "{} °/h{}",
            case.gyro_dph,
            if case.markov {
                ", accelerometer Markov on (the preset's)"
            } else {
                ""
            }
        );
        for start in [Start::Truth, Start::Still, Start::Turning] {
            let r = measure(&case, start);
            rows.push((format!("{name} | {}", start.label()), r));
        }
    }
    let table = render(&rows);
    // The README's headline: the paper's static case, its first three rows.
    let headline = render(&rows[..3]);
    let bless = std::env::var_os("SINSROT_BLESS").is_some_and(|v| v == "1");
    for (page, text) in [(PAGE, &table), (README, &headline)] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(page);
        let body = std::fs::read_to_string(&path).expect("the page");
        let (Some(b), Some(e)) = (body.find(BEGIN), body.find(END)) else {
            panic!("{page} lacks the markers {BEGIN} … {END}");
        };
        let want = format!("\n{text}");
        if bless {
            let new = format!("{}{want}{}", &body[..b + BEGIN.len()], &body[e..]);
            std::fs::write(&path, new).expect("write the page");
        } else {
            assert_eq!(
                &body[b + BEGIN.len()..e],
                want,
                "{page}'s designer table is not the runs' (SINSROT_BLESS=1 cargo test --release --test alignment_designer rewrites it)"
            );
        }
    }
}
