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
