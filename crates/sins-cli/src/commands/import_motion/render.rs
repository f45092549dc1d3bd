//! Writing the scenario: the TOML text of a plan, with comments that say how each part was
//! read.

use super::csv::MotionFile;
use super::literal::fmt_num;
use super::plan::Plan;
use sins_core::scenario::string_literal;
use std::fmt::Write as _;
use std::path::Path;

/// The scenario name from the file stem: `[A-Za-z0-9_.-]`, at most 64 characters.
pub(super) fn scenario_name(source_name: &str) -> String {
    let stem = Path::new(source_name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-') {
                c
            } else {
                '_'
            }
        })
        .take(64)
        .collect();
    if name.is_empty() || name == "." || name == ".." {
        "imported".to_string()
    } else {
        name
    }
}

/// Heading in [0, 360).
fn wrap360(x: f64) -> f64 {
    let h = x.rem_euclid(360.0);
    if h >= 360.0 {
        0.0
    } else {
        h
    }
}

/// Roll in (−180, 180].
fn wrap180(x: f64) -> f64 {
    let r = x.rem_euclid(360.0);
    if r > 180.0 {
        r - 360.0
    } else {
        r
    }
}

/// The complete scenario TOML of `plan` (from `file`, read from `src`).
pub(super) fn render(file: &MotionFile, plan: &Plan, src: &str) -> String {
    // The source name goes into comments: keep it on one line.
    let shown: String = src
        .chars()
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    let ini = &file.initial;
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(
        w,
        "# Imported by `sinsrot import-motion` from the gnss-ins-sim motion definition\n\
         # `{shown}`.\n\
         #\n\
         # gnss-ins-sim: navigation frame NED, body frame x forward, y right, z down, attitude =\n\
         # Euler angles yaw, pitch, roll of the ZYX sequence (yaw clockwise from north, pitch\n\
         # nose up, roll right wing down). sinsrot: ENU, body x right, y forward, z up,\n\
         # C_b^n = R_z(-heading) R_x(pitch) R_y(roll). Both describe the same rotations, so\n\
         # heading = yaw (wrapped to [0, 360)), pitch = pitch, roll = roll (wrapped to\n\
         # (-180, 180]), and Euler-angle rates carry over unchanged; speed = body vx (body vy\n\
         # and vz must be 0: sinsrot's velocity follows the forward axis).\n\
         # Command type 1: the row's yaw/pitch/roll rates (deg/s) and vx acceleration (m/s^2)\n\
         # held for its duration. Types 2-5 (a target attitude and vx: 2 absolute, 3 relative,\n\
         # 4 absolute attitude and relative vx, 5 relative attitude and absolute vx): constant\n\
         # rates that reach the target in the time gnss-ins-sim's controller takes (pathgen.py:\n\
         # PD attitude loop kp 5, kd 10; limits 1 m/s^2, 0.5 rad/s^2, 2 rad/s = its default\n\
         # \"high_mobility\"; 100 Hz as in its demos), at most the row's duration; angles and\n\
         # speed change together.\n\
         # The GPS visibility column is ignored.\n\
         # IMU, turntable, navigation and output settings are sinsrot's defaults."
    );
    for s in &plan.skipped {
        let _ = writeln!(w, "# {s}");
    }
    let duration: f64 = plan.segments.iter().map(|s| s.duration_s).sum();
    let _ = writeln!(w);
    let _ = writeln!(w, "name = {}", string_literal(&scenario_name(src)));
    let _ = writeln!(w, "# The sum of the segment durations.");
    let _ = writeln!(w, "duration_s = {}", fmt_num(duration));
    let _ = writeln!(w, "seed = 0");
    let _ = writeln!(w);
    let _ = writeln!(w, "[start]");
    let _ = writeln!(w, "# Row 2.");
    let _ = writeln!(w, "lat_deg = {}", fmt_num(ini.lat_deg));
    let _ = writeln!(w, "lon_deg = {}", fmt_num(ini.lon_deg));
    let _ = writeln!(w, "height_m = {}", fmt_num(ini.alt_m));
    let _ = writeln!(w, "roll_deg = {}", fmt_num(wrap180(ini.roll_deg)));
    let _ = writeln!(w, "pitch_deg = {}", fmt_num(ini.pitch_deg));
    let _ = writeln!(w, "heading_deg = {}", fmt_num(wrap360(ini.yaw_deg)));
    let _ = writeln!(w, "speed_mps = {}", fmt_num(ini.vx_mps));
    for s in &plan.segments {
        let _ = writeln!(w);
        for n in &s.notes {
            let _ = writeln!(w, "# {n}");
        }
        let _ = writeln!(w, "[[segment]]");
        let _ = writeln!(w, "duration_s = {}", fmt_num(s.duration_s));
        for (key, v) in [
            ("roll_rate_dps", s.roll_rate_dps),
            ("pitch_rate_dps", s.pitch_rate_dps),
            ("heading_rate_dps", s.heading_rate_dps),
            ("accel_mps2", s.accel_mps2),
        ] {
            if v != 0.0 {
                let _ = writeln!(w, "{key} = {}", fmt_num(v));
            }
        }
    }
    o
}
