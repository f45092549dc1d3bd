//! Helpers shared by the end-to-end tests: configurations built in code, and the shipped
//! scenarios read from `scenarios/`.

use sins_core::attitude::Euler;
use sins_core::earth::Position;
use sins_core::math::DEG;
use sins_core::nav::{FidelityMode, NavConfig};
use sins_core::sensor::ImuErrors;
use sins_core::sim::{ImuConfig, SimConfig};
use sins_core::trajectory::{StartState, Trajectory};
use sins_core::turntable::{Schedule, TurntableConfig};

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
