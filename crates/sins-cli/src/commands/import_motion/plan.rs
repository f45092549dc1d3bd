//! From commands to segments: one `[[segment]]` per command row, with the time gnss-ins-sim
//! takes for it, and the comment lines that say where it comes from.

use super::csv::{MotionFile, MAX_DURATION_S};
use super::literal::fmt_num;
use crate::error::CliError;
use sins_core::{steps, Controller, SIM_RATE_HZ};
use std::f64::consts::PI;

/// attitude.py `D2R`.
const D2R: f64 = PI / 180.0;

/// One `[[segment]]` and where it comes from.
#[derive(Clone, Debug)]
pub(super) struct Seg {
    /// Source row.
    pub(super) row: usize,
    /// Duration, s.
    pub(super) duration_s: f64,
    /// Roll rate, °/s.
    pub(super) roll_rate_dps: f64,
    /// Pitch rate, °/s.
    pub(super) pitch_rate_dps: f64,
    /// Heading rate, °/s (clockwise from north).
    pub(super) heading_rate_dps: f64,
    /// Forward acceleration, m/s².
    pub(super) accel_mps2: f64,
    /// Comment lines (without `# `).
    pub(super) notes: Vec<String>,
}

/// The segments of a motion definition, in order.
#[derive(Debug)]
pub(super) struct Plan {
    pub(super) segments: Vec<Seg>,
    /// Comment lines for rows that produce no segment.
    pub(super) skipped: Vec<String>,
}

/// What the attitude and velocity columns of a command type mean.
fn type_words(kind: u8) -> &'static str {
    match kind {
        1 => "Euler-angle rates and body vx acceleration",
        2 => "absolute attitude, absolute velocity",
        3 => "relative attitude, relative velocity",
        4 => "absolute attitude, relative velocity",
        _ => "relative attitude, absolute velocity",
    }
}

/// An error naming the last segment's row if `total_s`, the sum of the segment durations
/// so far (s), is beyond the longest run.
fn check_total(total_s: f64, segments: &[Seg], src: &str) -> Result<(), CliError> {
    if total_s <= MAX_DURATION_S {
        return Ok(());
    }
    let row = segments.last().map_or(0, |s| s.row);
    Err(CliError::usage(format!(
        "{src}: row {row}: the segments up to this row last more than {MAX_DURATION_S} s (at \
         least {} s): expected a total duration in (0, {MAX_DURATION_S}] s (the scenario's \
         duration_s is the sum of the segment durations)",
        fmt_num(total_s),
    )))
}

/// The segments of `file`, by running gnss-ins-sim's controller over all its commands (so
/// that a command inherits the rates an earlier one left, as in pathgen).
pub(super) fn plan(file: &MotionFile, src: &str) -> Result<Plan, CliError> {
    let ini = &file.initial;
    // The imported trajectory's state, in gnss-ins-sim's terms: [yaw, pitch, roll] (°,
    // unwrapped) and vx (m/s).
    let mut att = [ini.yaw_deg, ini.pitch_deg, ini.roll_deg];
    let mut speed = ini.vx_mps;
    let mut gis = Controller::new(att.map(|a| a * D2R), ini.vx_mps);
    let mut segments = Vec::new();
    let mut skipped = Vec::new();
    // The sum of the segment durations so far, s, summed in the order `render` sums them.
    // The emulation of a type 2-5 row runs up to 2.6e8 steps, so a file is rejected as soon
    // as this passes the longest run, and a row runs at most 2 steps past what is left of
    // it: a row that does not complete within that leaves the sum beyond the limit whatever
    // it would have done after, and the work for any file stays that of one longest row.
    let mut total_s = 0.0;
    for cmd in &file.commands {
        check_total(total_s, &segments, src)?;
        let left_steps = ((MAX_DURATION_S - total_s) * SIM_RATE_HZ).floor() as u64;
        let n = steps(cmd.duration_s);
        if cmd.kind == 1 {
            total_s += cmd.duration_s;
            gis.run_rates(cmd.att.map(|r| r * D2R), cmd.vx, n);
            for (a, r) in att.iter_mut().zip(cmd.att) {
                *a += r * cmd.duration_s;
            }
            speed += cmd.vx * cmd.duration_s;
            segments.push(Seg {
                row: cmd.row,
                duration_s: cmd.duration_s,
                heading_rate_dps: cmd.att[0],
                pitch_rate_dps: cmd.att[1],
                roll_rate_dps: cmd.att[2],
                accel_mps2: cmd.vx,
                notes: vec![format!(
                    "row {}: type 1 ({}), {} s",
                    cmd.row,
                    type_words(1),
                    fmt_num(cmd.duration_s)
                )],
            });
            continue;
        }
        let rel_att = matches!(cmd.kind, 3 | 5);
        let rel_vel = matches!(cmd.kind, 3 | 4);
        let head = format!(
            "row {}: type {} ({}), at most {} s",
            cmd.row,
            cmd.kind,
            type_words(cmd.kind),
            fmt_num(cmd.duration_s)
        );
        if n == 0 {
            skipped.push(format!(
                "{head}: shorter than half a step of gnss-ins-sim's 100 Hz simulation, which \
                 executes no step of it; left out"
            ));
            continue;
        }
        let target: [f64; 3] = std::array::from_fn(|i| {
            if rel_att {
                att[i] + cmd.att[i]
            } else {
                cmd.att[i]
            }
        });
        let target_speed = if rel_vel { speed + cmd.vx } else { cmd.vx };
        let gis_att_com: [f64; 3] = std::array::from_fn(|i| {
            let v = cmd.att[i] * D2R;
            if rel_att {
                gis.att[i] + v
            } else {
                v
            }
        });
        let gis_vel_com = if rel_vel { gis.vel + cmd.vx } else { cmd.vx };
        let before = gis;
        let (taken, complete) = gis.run_target(gis_att_com, gis_vel_com, n.min(left_steps + 2));
        let duration_s = taken as f64 / SIM_RATE_HZ;
        total_s += duration_s;
        let reached = complete || gis.within(gis_att_com, gis_vel_com);
        let (end, end_speed, note) = if reached {
            let how = if complete {
                format!("gnss-ins-sim completes it in {} s", fmt_num(duration_s))
            } else {
                format!(
                    "gnss-ins-sim reaches it at the end of its {} s",
                    fmt_num(duration_s)
                )
            };
            (
                target,
                target_speed,
                format!(
                    "  target yaw {}°, pitch {}°, roll {}°, vx {} m/s; {how}",
                    fmt_num(target[0]),
                    fmt_num(target[1]),
                    fmt_num(target[2]),
                    fmt_num(target_speed)
                ),
            )
        } else {
            let d: [f64; 3] = std::array::from_fn(|i| (gis.att[i] - before.att[i]) / D2R);
            let dv = gis.vel - before.vel;
            (
                std::array::from_fn(|i| att[i] + d[i]),
                speed + dv,
                format!(
                    "  target yaw {}°, pitch {}°, roll {}°, vx {} m/s, which gnss-ins-sim does \
                     NOT reach in {} s: this segment makes the change it makes in that time \
                     (yaw {:+.4}°, pitch {:+.4}°, roll {:+.4}°, vx {:+.4} m/s; gnss-ins-sim \
                     then carries its remaining rates into the next row, this import does not)",
                    fmt_num(target[0]),
                    fmt_num(target[1]),
                    fmt_num(target[2]),
                    fmt_num(target_speed),
                    fmt_num(duration_s),
                    d[0],
                    d[1],
                    d[2],
                    dv
                ),
            )
        };
        let rate = |i: usize| (end[i] - att[i]) / duration_s;
        segments.push(Seg {
            row: cmd.row,
            duration_s,
            heading_rate_dps: rate(0),
            pitch_rate_dps: rate(1),
            roll_rate_dps: rate(2),
            accel_mps2: (end_speed - speed) / duration_s,
            notes: vec![head, note],
        });
        att = end;
        speed = end_speed;
    }
    check_total(total_s, &segments, src)?;
    if segments.is_empty() {
        return Err(CliError::usage(format!(
            "{src}: row {}: no command row gives a segment (every one is shorter than the \
             0.005 s gnss-ins-sim needs to execute a step): expected at least one command \
             with a longer duration",
            file.commands[0].row
        )));
    }
    Ok(Plan { segments, skipped })
}
