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

/// The one-line message (naming the keys) of a scenario the engine cannot simulate yet:
/// a dual-axis scheme, a bounded acceleration, or a single-axis step list that is not a
/// continuous, reciprocating or indexed motion. Such scenarios are parsed and validated, but
/// running one would simulate the wrong table.
pub fn check_simulable(s: &Scenario) -> Result<(), String> {
    let t = &s.turntable;
    let Some(scheme) = t.resolved_scheme() else {
        if let Some(a) = t.max_accel_dps2 {
            return Err(format!(
                "turntable.max_accel_dps2 = {a}: a bounded table acceleration is parsed but not \
                 simulated yet (leave it out for a step in rate)"
            ));
        }
        return Ok(());
    };
    let (key, value) = match t.scheme {
        Some(p) => ("turntable.scheme", format!("\"{p}\"")),
        None => ("turntable.steps", "[[turntable.steps]]".to_string()),
    };
    if scheme.is_dual() {
        return Err(format!(
            "{key} = {value}: dual-axis schemes are parsed but not simulated yet (the engine \
             drives one axis today)"
        ));
    }
    if let Some(a) = t.max_accel_dps2 {
        return Err(format!(
            "turntable.max_accel_dps2 = {a}: a bounded table acceleration is parsed but not \
             simulated yet (leave it out for a step in rate)"
        ));
    }
    if crate::turntable::Schedule::from_scheme(&scheme).is_none() {
        return Err(format!(
            "{key} = {value}: this single-axis step list is parsed but not simulated yet (the \
             engine runs continuous, reciprocating (+φ then −φ at one rate) and indexed (one \
             step at a rate, dwell after) schemes today)"
        ));
    }
    Ok(())
}

/// The number of IMU intervals of `s`, or the one-line message (naming the keys) of a run
/// beyond [`MAX_STEPS_PER_RUN`] or of a scheme the engine cannot simulate yet
/// ([`check_simulable`]).
pub fn checked_steps(s: &Scenario) -> Result<u64, String> {
    check_simulable(s)?;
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

    /// What the engine cannot drive yet is refused with one line naming the key and value;
    /// the single-axis schemes it can drive pass.
    #[test]
    fn schemes_the_engine_cannot_drive_are_refused() {
        let sc = |t: &str| Scenario::from_toml_str(&format!("[turntable]\n{t}")).unwrap();
        for ok in [
            "scheme = \"continuous\"",
            "scheme = \"reciprocating\"",
            "scheme = \"indexed\"",
        ] {
            assert!(check_simulable(&sc(ok)).is_ok(), "{ok}");
        }
        let refused = [
            ("scheme = \"4-stage\"", "turntable.scheme = \"4-stage\": this single-axis step list is parsed but not simulated yet"),
            ("scheme = \"8-position\"\nstructure = \"traditional\"", "turntable.scheme = \"8-position\": dual-axis schemes are parsed but not simulated yet"),
            ("scheme = \"continuous\"\nmax_accel_dps2 = 1", "turntable.max_accel_dps2 = 1: a bounded table acceleration is parsed but not simulated yet"),
            ("schedule = \"continuous\"\nmax_accel_dps2 = 2", "turntable.max_accel_dps2 = 2: a bounded table acceleration is parsed but not simulated yet"),
        ];
        for (text, msg) in refused {
            let e = checked_steps(&sc(text)).unwrap_err();
            assert!(e.starts_with(msg) && !e.contains('\n'), "{e}");
        }
    }
}
