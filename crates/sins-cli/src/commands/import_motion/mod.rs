//! `sinsrot import-motion FILE.csv`: a gnss-ins-sim motion definition as a sinsrot scenario.
//!
//! # The gnss-ins-sim format (what this reads)
//!
//! Sources, all in the repository Aceinna/gnss-ins-sim:
//! - `README.md`, "Step 2 Create a motion profile": the two tables of the file layout and of
//!   the five command types;
//! - `gnss_ins_sim/sim/ins_sim.py`: the `Sim` docstring (same layout), `__parse_motion`
//!   (reads the file with `numpy.genfromtxt`, converts the degree columns to radians,
//!   replaces empty cells (NaN) of the command rows by 0 "to be compatible with older version
//!   motion def files") and `__parse_mode` (with `mode=None`, as in every demo, the vehicle's
//!   "mobility" is the built-in `high_mobility = [1.0, 0.5, 2.0]`: m/s², rad/s², rad/s);
//! - `gnss_ins_sim/pathgen/pathgen.py`: `path_gen` (the loop that executes the commands),
//!   `parse_motion_def` (what the values of each type mean), `calc_true_sensor_output`;
//! - `gnss_ins_sim/attitude/attitude.py`: `euler2dcm(angles, 'zyx')`;
//! - `demo_motion_def_files/*.csv` (e.g. `motion_def-static.csv`, `motion_def-90deg_turn.csv`,
//!   `motion_def-0to100.csv`, `motion_def-3d.csv`, `motion_def-ins.csv`) and `demo_no_algo.py`
//!   (IMU rate `fs = 100.0`, `mode=None`).
//!
//! Layout (9 comma-separated columns; rows as a spreadsheet numbers them):
//! - row 1: a header (its text varies between the demo files, some even say "(rad)" for
//!   columns that are read as degrees; it is not read);
//! - row 2: initial state: lat (°), lon (°), alt (m), velocity in the BODY frame vx, vy, vz
//!   (m/s), attitude yaw, pitch, roll (°, Euler angles of the ZYX sequence);
//! - row 3: a second header (not read);
//! - rows 4…: one motion command each: command type, yaw, pitch, roll, vx, vy, vz, command
//!   duration (s), GPS visibility (1/0).
//!
//! Frames (pathgen.py docstring and `euler2dcm`): navigation frame NED, body frame
//! front-right-down; C_n^b = R1(roll)·R2(pitch)·R3(yaw), so yaw is from north towards east
//! (clockwise seen from above), pitch is nose up and roll right wing down, all positive.
//! The body velocity is held in the body frame (`vel_b += vel_dot_b·dt`), so it turns with
//! the body, as sinsrot's does.
//!
//! Command types (README table, `parse_motion_def`, `path_gen`):
//! 1. yaw/pitch/roll are Euler-angle RATES (°/s) and vx/vy/vz body-frame ACCELERATIONS
//!    (m/s²), held for the whole duration. pathgen passes them through a first-order low-pass
//!    (`x ← 0.9·x + 0.1·command` each simulation step).
//! 2. absolute attitude and absolute body velocity to reach;
//! 3. attitude change and velocity change (relative to the state at the row's start);
//! 4. absolute attitude, velocity change;
//! 5. attitude change, absolute velocity.
//!
//! For types 2-5 the duration is a MAXIMUM: "If actual executing time is less than max time,
//! the remaining time will not be used and the next command will be executed immediately. If
//! the command cannot be finished within max time, the next command will be executed after
//! max time" (README). How pathgen steers towards the target, and so how long a command takes,
//! is emulated by [`sins_core::Controller`].
//!
//! # The mapping (what this writes)
//!
//! sinsrot: ENU, body right-forward-up, C_b^n = R_z(−heading)·R_x(pitch)·R_y(roll). Changing
//! coordinates (x_FRD → y_RFU, y_FRD → x_RFU, z_FRD → −z_RFU, same for NED → ENU) turns
//! gnss-ins-sim's C_b^n = R_z(yaw)·R_y(pitch)·R_x(roll) into exactly R_z(−yaw)·R_x(pitch)·
//! R_y(roll): heading = yaw, pitch = pitch, roll = roll, and the Euler-angle rates carry over
//! unchanged. Heading is wrapped to [0°, 360°) and roll to (−180°, 180°] at the start; angles
//! are otherwise tracked unwrapped as gnss-ins-sim does (an absolute yaw of 0 after +350°
//! turns back by −350°, as it would there).
//!
//! - Row 2 → `[start]`; speed = vx. sinsrot's velocity always follows the forward axis, so a
//!   non-zero vy or vz is rejected.
//! - Type 1 → one segment of the row's duration (as written: gnss-ins-sim rounds it to whole
//!   steps) with heading/pitch/roll rate = yaw/pitch/roll rate and `accel_mps2` = vx
//!   acceleration (sinsrot's 0.5 s raised-sine transition stands in for gnss-ins-sim's
//!   low-pass); non-zero vy/vz accelerations are rejected.
//! - Types 2-5 → one constant-rate segment (all angles and the speed changing together) that
//!   reaches the row's target in the time gnss-ins-sim takes to complete the command. That
//!   time comes from running pathgen's controller ([`sins_core::Controller`]), at
//!   gnss-ins-sim's default mobility and the demos' 100 Hz, over the whole file (so a command inherits the
//!   rates an earlier one left, as in pathgen); it is a whole number of 10 ms steps, at most
//!   the row's duration. Relative targets are taken from the attitude and speed the imported
//!   trajectory has at the row's start. When gnss-ins-sim does not complete a command within
//!   its maximum time, the segment makes the change gnss-ins-sim makes in that time instead
//!   (and says so in a comment). A row whose duration is shorter than half a step executes no
//!   step in gnss-ins-sim and is left out. Non-zero vy/vz targets are rejected.
//! - The GPS visibility column is checked to be a number and otherwise ignored (the output
//!   says so).
//! - Everything else (`[imu]`, `[turntable]`, `[nav]`, `[output]`) is left to sinsrot's defaults.
//!
//! The result is checked with [`Scenario::from_toml_str`]; its errors (e.g. a pitch beyond
//! ±89°, a negative speed) come back prefixed with the source file and the row they come from.
//!
//! The steps, one module each: `csv` reads the file, `plan` turns its commands into segments
//! (running the controller), `render` writes the TOML text (with `literal`'s number and
//! string forms).

mod csv;
mod literal;
mod plan;
mod render;
#[cfg(test)]
mod tests;

use crate::error::CliError;
use sins_core::scenario::Scenario;
use std::path::Path;

/// Reads `path` (within [`sins_core::limits::MAX_MOTION_CSV_BYTES`]) and converts it; see
/// [`import_motion_str`].
pub fn import_motion(path: &Path) -> Result<String, CliError> {
    let text =
        sins_core::limits::read_bounded_to_string(path, sins_core::limits::InputKind::MotionCsv)?;
    import_motion_str(&text, &path.display().to_string())
}

/// Converts the text of a gnss-ins-sim motion definition into a complete sinsrot scenario
/// TOML text (see the module doc). `source_name` names the input in the output's header, in
/// every error and, through its file stem, in the scenario's `name`.
pub fn import_motion_str(text: &str, source_name: &str) -> Result<String, CliError> {
    let file = csv::parse_file(text, source_name)?;
    let plan = plan::plan(&file, source_name)?;
    let toml = render::render(&file, &plan, source_name);
    if let Err(e) = Scenario::from_toml_str(&toml) {
        let origin = origin_of(&e.key, &plan);
        return Err(CliError::usage(format!(
            "{source_name}: the imported scenario is not valid: {e}{origin}"
        )));
    }
    Ok(toml)
}

/// " (… comes from row N …)" for a scenario error's key, to point back into the CSV.
fn origin_of(key: &str, plan: &plan::Plan) -> String {
    if let Some(rest) = key.strip_prefix("segment[") {
        if let Some(i) = rest.split(']').next().and_then(|s| s.parse::<usize>().ok()) {
            if let Some(seg) = plan.segments.get(i) {
                return format!(" (segment[{i}] comes from row {})", seg.row);
            }
        }
        return String::new();
    }
    let col = match key {
        "start.lat_deg" => 0,
        "start.lon_deg" => 1,
        "start.height_m" => 2,
        "start.speed_mps" => 3,
        "start.heading_deg" => 6,
        "start.pitch_deg" => 7,
        "start.roll_deg" => 8,
        "duration_s" => return " (duration_s is the sum of the segment durations)".to_string(),
        _ => return String::new(),
    };
    format!(
        " (from row 2, column {} `{}`)",
        col + 1,
        csv::INIT_COLUMNS[col]
    )
}
