//! The limits every run and sweep is held to, whoever starts it (the CLI and the Python
//! package both enforce them): guards against a typo such as `duration_s = 3600000` with
//! `rate_hz = 1000`, which would otherwise run for days or fill a disk.

use crate::scenario::Scenario;
pub use crate::scheme::{MAX_TABLE_ACCEL_DPS2, MAX_TABLE_RATE_DPS};
use std::string::String;

/// Most IMU samples one run may have (≈ 10 minutes of compute at 1.5 M samples/s).
pub const MAX_STEPS_PER_RUN: u64 = 1_000_000_000;
/// Most logged instants one run may keep (an MCAP file or a Python series of that many
/// samples is already gigabytes).
pub const MAX_LOGGED_PER_RUN: u64 = 2_000_000;
/// Most runs one sweep may expand to ([`crate::sweep::expand`] refuses more before it builds
/// any).
pub const MAX_RUNS: usize = 100_000;

/// The number of IMU intervals of `s`, or the one-line message (naming the keys) of a run
/// beyond [`MAX_STEPS_PER_RUN`].
pub fn checked_steps(s: &Scenario) -> Result<u64, String> {
    let steps = s.to_sim_config().steps();
    if steps > MAX_STEPS_PER_RUN {
        return Err(format!(
            "duration_s × imu.rate_hz = {} × {} = {steps} IMU samples: more than the limit of {MAX_STEPS_PER_RUN} per run",
            s.duration_s, s.imu.rate_hz
        ));
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every preset, a bounded acceleration and a schedule on an accelerating table are
    /// simulable: the engine drives both axes and accelerating profiles.
    #[test]
    fn every_scheme_is_simulable() {
        let sc = |t: &str| Scenario::from_toml_str(&format!("[turntable]\n{t}")).unwrap();
        for p in crate::scheme::SchemePreset::ALL {
            let text = format!("scheme = \"{p}\"\nstructure = \"traditional\"\nmax_accel_dps2 = 2");
            assert!(checked_steps(&sc(&text)).is_ok(), "{text}");
        }
        assert!(checked_steps(&sc("schedule = \"continuous\"\nmax_accel_dps2 = 2")).is_ok());
    }
}
