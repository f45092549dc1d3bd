//! Helpers shared by the end-to-end tests: configurations built in code, and the shipped
//! scenarios read from `scenarios/`.

use sins_core::Euler;
use sins_core::ImuErrors;
use sins_core::Position;
use sins_core::DEG;
use sins_core::{FidelityMode, NavConfig};
use sins_core::{Geometry, Schedule, Structure, TurntableConfig};
use sins_core::{ImuConfig, SimConfig};
use sins_core::{OuterAxis, Scheme, Step};
use sins_core::{StartState, Trajectory};

/// The paper's start point: 20°N, 110°E, 500 m.
pub fn paper_start(speed_mps: f64) -> StartState {
    StartState {
        position: Position {
            lat: 20.0 * DEG,
            lon: 110.0 * DEG,
            height: 500.0,
        },
        attitude: Euler::new(0.0, 0.0, 0.0),
        speed_mps,
    }
}

/// A 1 h, 50 Hz run with ideal sensors, no rotation, equivalent mode, fixed vertical channel.
pub fn base_config(speed_mps: f64) -> SimConfig {
    SimConfig {
        name: "test".into(),
        duration_s: 3600.0,
        seed: 1,
        trajectory: Trajectory {
            start: paper_start(speed_mps),
            segments: Vec::new(),
        },
        imu: ImuConfig {
            rate_hz: 50.0,
            errors: ImuErrors::default(),
        },
        turntable: TurntableConfig::default(),
        nav: NavConfig::default(),
    }
}

/// Continuous rotation at `rate_dps` °/s.
pub fn rotating(mut cfg: SimConfig, rate_dps: f64) -> SimConfig {
    cfg.turntable.schedule = Schedule::Continuous {
        rate_rps: rate_dps * DEG,
    };
    cfg
}

/// The same configuration in another fidelity mode.
pub fn with_mode(mut cfg: SimConfig, mode: FidelityMode) -> SimConfig {
    cfg.nav.mode = mode;
    cfg
}

/// The text of a shipped scenario file, by stem (`static`, `land`, `air`).
pub fn scenario_text(stem: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(format!("{stem}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The `sinsrot` binary built by this `cargo test` invocation (cargo builds the binaries of
/// every package it tests before running any test).
pub fn sinsrot_bin() -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    // target/<profile>/deps/<test> → target/<profile>/sinsrot
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target/<profile>");
    let bin = dir.join(format!("sinsrot{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} not built: run `cargo test` from the workspace root (it builds sins-cli)",
        bin.display()
    );
    bin
}

/// Runs `sinsrot` with `args` in `dir`; returns (status, stdout, stderr).
pub fn sinsrot(dir: &std::path::Path, args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(sinsrot_bin())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run sinsrot");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh empty directory under the target directory (kept for inspection after a failure).
pub fn scratch_dir(name: &str) -> std::path::PathBuf {
    // target/<profile>/deps/<test> → target/tmp/<name>
    let exe = std::env::current_exe().expect("test executable path");
    let target = exe
        .ancestors()
        .nth(3)
        .expect("target directory")
        .to_path_buf();
    let d = target.join("tmp").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// PSINS's 8-position sequence (rows about the IMU's body z and y axes) as gimbal steps on a
/// y-outer table, fast: 180° turns at `rate_dps`, `dwell_s` after each. A body-z row turns the
/// inner axis; a body-y row comes at an inner angle of 0 or 180° and turns the outer axis by
/// the row's angle times cos θ_i (the `8-position` preset's mapping, at PSINS's timing).
pub fn eight_position(rate_dps: f64, dwell_s: f64) -> Scheme {
    use sins_core::GimbalAxis::{Inner, Outer};
    Scheme::Steps(
        [
            (Inner, 180.0),
            (Outer, 180.0),
            (Inner, 180.0),
            (Outer, -180.0),
            (Outer, -180.0),
            (Inner, 180.0),
            (Outer, 180.0),
            (Inner, 180.0),
        ]
        .map(|(axis, angle_deg)| Step {
            dwell_after_s: dwell_s,
            ..Step::at_rate(axis, angle_deg * DEG, rate_dps * DEG)
        })
        .to_vec(),
    )
}

/// A dual-axis configuration commanded by `scheme`: every sensor on the inner gimbal, the
/// outer axis along f's y.
pub fn dual(mut cfg: SimConfig, scheme: Scheme) -> SimConfig {
    cfg.turntable.schedule = Schedule::None;
    cfg.turntable.scheme = Some(scheme);
    cfg.turntable.structure = Structure::Traditional;
    cfg.turntable.outer_axis = OuterAxis::Y;
    cfg
}

/// Every angle of the chain non-zero: the g-s tilt, the inner axis's tilt on the outer
/// gimbal (non-orthogonality), the outer bearing's tilt, the mounting.
pub fn tilt_everything(mut cfg: SimConfig) -> SimConfig {
    cfg.turntable.geometry = Geometry {
        tilt_gs: [1.2 * DEG, 1.3 * DEG, 1.5 * DEG],
        tilt_sf: [0.3 * DEG, -0.2 * DEG, 0.1 * DEG],
        fixed_to_body: [0.05 * DEG, 0.1 * DEG, -0.2 * DEG],
    };
    cfg.turntable.outer.tilt = [0.2 * DEG, 0.4 * DEG, -0.3 * DEG];
    cfg
}

/// A shipped scenario (`static`, `land`, `air`) with `overrides` (values as TOML literals or
/// bare words, as `--set` takes them): the runs the benches time.
pub fn shipped_config(stem: &str, overrides: &[(&str, &str)]) -> SimConfig {
    let pairs: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    sins_core::scenario::Scenario::shipped(stem)
        .and_then(|s| s.with_overrides(&pairs))
        .unwrap_or_else(|e| panic!("{e}"))
        .to_sim_config()
}

/// One axis against two (`chain_axes`): the static scenario with every sensor on the rotating
/// gimbal (traditional structure) and its table commanded by `scheme`, in fidelity `mode`.
pub fn axes_config(scheme: &str, mode: &str) -> SimConfig {
    shipped_config(
        "static",
        &[
            ("turntable.structure", "traditional"),
            ("turntable.schedule", "none"),
            ("turntable.scheme", scheme),
            ("nav.mode", mode),
        ],
    )
}
