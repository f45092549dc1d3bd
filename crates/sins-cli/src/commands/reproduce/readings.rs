//! The readings of the paper's set-up that `sinsrot reproduce` runs beside Table 1.
//!
//! The paper does not say how its navigation computer treats the turntable's misalignment,
//! nor which sensors the g-s tilt moves, and its land motion is "10 m/s uniform motion".
//! `reproduce` therefore runs the paper's three motions (and land with turns) under every
//! reading: the equivalent model; the physical model with a computer that knows the table
//! exactly, knows it up to calibration residuals of 10″, 60″ and 300″, or assumes coincident
//! frames (aligned, or initialised from the body attitude); each with the tilt on every
//! rotating sensor and on the gyros only. The readings are two generic sweep axes (`nav` as
//! a whole table, `turntable.tilted_sensors`) over the shipped motions and over the land
//! motion with turns, so they run in parallel through [`crate::commands::sweep::execute`], are
//! named by the hash of their resolved scenarios and resume like any sweep.

use crate::commands::sweep::SweepResult;
use crate::error::CliError;
use crate::table1::InterpretationRow;
use sins_core::row::Row;
use sins_core::scenario::{NavSpec, Scenario, Shipped};
use sins_core::sweep::{Axis, Base, SweepSpec};

/// One reading of what the paper's navigation computer knows of its turntable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// In full, for table1.md.
    pub interpretation: &'static str,
    /// What the computer knows of the table (see [`InterpretationRow::family`]).
    pub family: &'static str,
    /// The `[nav]` keys of this reading (without the vertical channel, which every reading
    /// keeps from the shipped scenarios), as the text inside an inline TOML table.
    nav: &'static str,
}

/// The readings, in the order of the tables.
pub const READINGS: [Reading; 7] = [
    Reading {
        interpretation: "equivalent (the paper's model)",
        family: "equivalent",
        nav: r#"mode = "equivalent""#,
    },
    Reading {
        interpretation: "physical, calibrated exactly",
        family: "calibrated",
        nav: r#"mode = "physical", assumed_geometry = "true""#,
    },
    Reading {
        interpretation: "physical, calibrated, residuals 10″",
        family: "calibrated",
        nav: r#"mode = "physical", assumed_geometry = "calibrated", calibration = { residual_gs_arcsec = [10.0, 10.0, 10.0], residual_sf_arcsec = [10.0, 10.0, 10.0], residual_fixed_to_body_arcsec = [10.0, 10.0, 10.0], residual_encoder_arcsec = [10.0] }"#,
    },
    Reading {
        interpretation: "physical, calibrated, residuals 60″",
        family: "calibrated",
        nav: r#"mode = "physical", assumed_geometry = "calibrated", calibration = { residual_gs_arcsec = [60.0, 60.0, 60.0], residual_sf_arcsec = [60.0, 60.0, 60.0], residual_fixed_to_body_arcsec = [60.0, 60.0, 60.0], residual_encoder_arcsec = [60.0] }"#,
    },
    Reading {
        interpretation: "physical, calibrated, residuals 300″",
        family: "calibrated",
        nav: r#"mode = "physical", assumed_geometry = "calibrated", calibration = { residual_gs_arcsec = [300.0, 300.0, 300.0], residual_sf_arcsec = [300.0, 300.0, 300.0], residual_fixed_to_body_arcsec = [300.0, 300.0, 300.0], residual_encoder_arcsec = [300.0] }"#,
    },
    Reading {
        interpretation: "physical, uncalibrated, aligned",
        family: "uncalibrated aligned",
        nav: r#"mode = "physical", assumed_geometry = "nominal", init = "aligned""#,
    },
    Reading {
        interpretation: "physical, uncalibrated, body-initialised",
        family: "uncalibrated body-initialised",
        nav: r#"mode = "physical", assumed_geometry = "nominal", init = "body""#,
    },
];

/// Where the g-s tilt sits: the word of `turntable.tilted_sensors` and how tables say it.
pub const TILTS: [(&str, &str); 2] = [("all", "all sensors"), ("gyros", "gyros only")];

/// The land motion with turns: the shipped land scenario (10 m/s, heading north, 1 h) with a
/// 90° right turn every five minutes, 270 s straight then 30 s at 3°/s, twelve times, so
/// that the vehicle drives a square three times over (side 2.7 km plus the turns' arcs of
/// 191 m radius, centripetal 0.52 m/s²) and its heading visits every quadrant.
pub const TURN_PERIOD_S: f64 = 300.0;
/// Length of each turn, s.
pub const TURN_S: f64 = 30.0;
/// Heading rate in a turn, °/s (90° in [`TURN_S`]).
pub const TURN_RATE_DPS: f64 = 3.0;
/// Name and sweep label of the land motion with turns.
pub const LAND_TURNS: &str = "land-turns";

/// The land scenario with turns (see [`TURN_PERIOD_S`]), built from its `[[segment]]` keys.
pub fn land_turns() -> Result<Scenario, CliError> {
    let land = Shipped::Land.scenario()?;
    let turns = (land.duration_s / TURN_PERIOD_S).round().max(1.0) as usize;
    let mut set = vec![("name".to_string(), format!("\"{LAND_TURNS}\""))];
    for k in 0..turns {
        let (straight, turn) = (2 * k, 2 * k + 1);
        set.push((
            format!("segment[{straight}].duration_s"),
            format!("{:?}", TURN_PERIOD_S - TURN_S),
        ));
        set.push((format!("segment[{turn}].duration_s"), format!("{TURN_S:?}")));
        set.push((
            format!("segment[{turn}].heading_rate_dps"),
            format!("{TURN_RATE_DPS:?}"),
        ));
    }
    Ok(land.with_overrides(&set)?)
}

/// The vertical channel every shipped scenario uses, which every reading keeps.
fn shipped_vertical() -> Result<&'static str, CliError> {
    let mut words = Vec::new();
    for m in Shipped::ALL {
        words.push(m.scenario()?.nav.vertical.as_str());
    }
    words.dedup();
    match words.as_slice() {
        [one] => Ok(one),
        _ => Err(CliError::failure(format!(
            "the shipped scenarios disagree on nav.vertical ({}); reproduce needs one",
            words.join(", ")
        ))),
    }
}

/// The `nav` table of a reading, as an inline TOML table.
fn nav_literal(r: &Reading, vertical: &str) -> String {
    format!("{{ {}, vertical = \"{vertical}\" }}", r.nav)
}

/// The two axes: `nav` over the readings, `turntable.tilted_sensors` over [`TILTS`].
fn axes(vertical: &str) -> Vec<Axis> {
    vec![
        Axis {
            key: "nav".to_string(),
            values: READINGS.iter().map(|r| nav_literal(r, vertical)).collect(),
        },
        Axis {
            key: "turntable.tilted_sensors".to_string(),
            values: TILTS.iter().map(|(w, _)| format!("\"{w}\"")).collect(),
        },
    ]
}

/// The sweeps of the readings, each with the subdirectory it goes to: the shipped motions
/// (static, land straight, air) and the land motion with turns, all at the paper's 0.1°/h
/// and [1.2°, 1.3°, 1.5°], for `duration_s`.
pub fn sweeps(duration_s: f64) -> Result<Vec<(&'static str, SweepSpec)>, CliError> {
    let vertical = shipped_vertical()?;
    let spec = |base: Base| SweepSpec {
        base,
        duration_s: Some(duration_s),
        vary: axes(vertical),
        ..SweepSpec::default()
    };
    Ok(vec![
        ("motions", spec(Base::Motions(Shipped::ALL.to_vec()))),
        (
            LAND_TURNS,
            spec(Base::Scenario {
                label: LAND_TURNS.to_string(),
                scenario: Box::new(land_turns()?),
            }),
        ),
    ])
}

/// The motion as tables name it, and the paper's motion state it is compared with.
fn motion_of(motion: &str) -> Option<(&'static str, usize)> {
    match motion {
        "static" => Some(("static", 0)),
        "land" => Some(("land, straight", 1)),
        LAND_TURNS => Some(("land, turns", 1)),
        "air" => Some(("air", 2)),
        _ => None,
    }
}

/// The five Table-1 maxima of a row, with `prefix` (`""` or `"pred_"`).
fn maxima(row: &Row, prefix: &str) -> [f64; 5] {
    ["roll", "pitch", "heading", "lat", "lon"].map(|q| {
        row.number(&format!("{prefix}max_{q}_err_deg"))
            .unwrap_or(f64::NAN)
    })
}

/// The interpretation rows of a sweep of [`sweeps`]: each run's reading is recognised by its
/// resolved `[nav]` table and `turntable.tilted_sensors`, not by its position.
pub fn rows(res: &SweepResult) -> Result<Vec<InterpretationRow>, CliError> {
    let vertical = shipped_vertical()?;
    let mut out = Vec::with_capacity(res.runs.len());
    for (run, row) in res.runs.iter().zip(&res.rows) {
        let unknown =
            || CliError::failure(format!("run {}: not a reading of reproduce", run.run_id));
        let (motion, state) = motion_of(&run.motion).ok_or_else(unknown)?;
        let mut reading = None;
        for r in &READINGS {
            let nav: NavSpec = run
                .scenario
                .with_override("nav", &nav_literal(r, vertical))?
                .nav;
            if nav == run.scenario.nav {
                reading = Some(r);
                break;
            }
        }
        let reading = reading.ok_or_else(unknown)?;
        let word = run.scenario.turntable.tilted_sensors.as_str();
        let tilt = TILTS
            .iter()
            .find(|(w, _)| *w == word)
            .map(|(_, t)| *t)
            .ok_or_else(unknown)?;
        out.push(InterpretationRow {
            interpretation: reading.interpretation.to_string(),
            tilt: tilt.to_string(),
            family: reading.family.to_string(),
            motion: motion.to_string(),
            state,
            ours: maxima(row, ""),
            predicted: row.has_prediction().then(|| maxima(row, "pred_")),
        });
    }
    Ok(out)
}

/// The rows of both sweeps in the order of the report: by reading, then tilt, then motion
/// (static, land straight, land with turns, air).
pub fn ordered(mut rows: Vec<InterpretationRow>) -> Vec<InterpretationRow> {
    let rank = |r: &InterpretationRow| {
        let reading = READINGS
            .iter()
            .position(|x| x.interpretation == r.interpretation)
            .unwrap_or(usize::MAX);
        let tilt = TILTS
            .iter()
            .position(|(_, t)| *t == r.tilt)
            .unwrap_or(usize::MAX);
        let motion = ["static", "land, straight", "land, turns", "air"]
            .iter()
            .position(|m| *m == r.motion)
            .unwrap_or(usize::MAX);
        (reading, tilt, motion)
    };
    rows.sort_by_key(rank);
    rows
}

/// What the readings and motions are, for table1.md.
pub fn notes() -> Vec<String> {
    vec![
        "equivalent: the paper's model, sensor errors carried into the body frame through the \
         true geometry (the rows of the table above)."
            .to_string(),
        "physical: every sensor measures on its own layer and the navigation computer rebuilds \
         the increments with the geometry it assumes: exactly the true one (\"calibrated \
         exactly\"), the true one less a residual of 10″, 60″ or 300″ on every angle (g-s and \
         s-f tilts, mounting of the fixed layer, encoder offset; aligned start), or coincident \
         frames (\"uncalibrated\"), started either aligned (the navigated sensor frame at its \
         true attitude) or from the body attitude (its g frame off by the whole tilt from the \
         start)."
            .to_string(),
        "Tilt on all sensors: the g-s tilt moves the gyros and accelerometers of the rotating \
         layer alike (`turntable.tilted_sensors = \"all\"`); on gyros only: the rotating \
         accelerometers sit on the untilted layer (`\"gyros\"`)."
            .to_string(),
        format!(
            "Land, straight: the shipped land motion, 10 m/s due north. Land, turns: the same \
             with a 90° right turn every {} min ({} s straight, then {} s at {}°/s), a square \
             driven three times in the hour; both are compared with the paper's Land-motion.",
            TURN_PERIOD_S / 60.0,
            TURN_PERIOD_S - TURN_S,
            TURN_S,
            TURN_RATE_DPS
        ),
        "The runs are in interpretations/motions and interpretations/land-turns \
         (summary.csv, summary.json, runs/*.json; no MCAP logs: `sinsrot sweep` with the \
         same keys writes them)."
            .to_string(),
    ]
}
