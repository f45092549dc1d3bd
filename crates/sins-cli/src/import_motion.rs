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
//! max time" (README). pathgen moves towards the target with, each step dt = 1/fs:
//! - velocity: a 0.9 low-pass of the target, `vel_dot = (filtered target − vel)/dt` clipped to
//!   ±max_acc (1 m/s²) per axis — in effect 1 m/s² until the target is reached;
//! - attitude: a PD loop per Euler angle, `att_ddot = 5·(target − att) − 10·att_dot` clipped to
//!   ±max_dw (0.5 rad/s²), `att_dot` clipped to ±max_w (2 rad/s) — all angles at once;
//! - the command is complete when |att − target| < 1e-4 rad and |vel − target| < 1e-4 m/s
//!   (Euclidean norms); then the rates are zeroed and the next row starts. An incomplete
//!   command leaves its rates to the next row.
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
//!   time comes from running pathgen's controller as written above, at gnss-ins-sim's
//!   default mobility and the demos' 100 Hz, over the whole file (so a command inherits the
//!   rates an earlier one left, as in pathgen); it is a whole number of 10 ms steps, at most
//!   the row's duration. Relative targets are taken from the attitude and speed the imported
//!   trajectory has at the row's start. When gnss-ins-sim does not complete a command within
//!   its maximum time, the segment makes the change gnss-ins-sim makes in that time instead
//!   (and says so in a comment). A row whose duration is shorter than half a step executes no
//!   step in gnss-ins-sim and is left out. Non-zero vy/vz targets are rejected.
//! - The GPS visibility column is checked to be a number and otherwise ignored (the output
//!   says so).
//! - Everything else ([imu], [turntable], [nav], [output]) is left to sinsrot's defaults.
//!
//! The result is checked with [`Scenario::from_toml_str`]; its errors (e.g. a pitch beyond
//! ±89°, a negative speed) come back prefixed with the source file and the row they come from.

use crate::error::CliError;
use sins_core::scenario::Scenario;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

/// Number of columns of every data row.
const N_COLUMNS: usize = 9;

/// Column names of row 2 (README table).
const INIT_COLUMNS: [&str; N_COLUMNS] = [
    "ini lat (deg)",
    "ini lon (deg)",
    "ini alt (m)",
    "ini vx_body (m/s)",
    "ini vy_body (m/s)",
    "ini vz_body (m/s)",
    "ini yaw (deg)",
    "ini pitch (deg)",
    "ini roll (deg)",
];

/// Column names of the command rows (README table).
const CMD_COLUMNS: [&str; N_COLUMNS] = [
    "command type",
    "yaw (deg)",
    "pitch (deg)",
    "roll (deg)",
    "vx_body (m/s)",
    "vy_body (m/s)",
    "vz_body (m/s)",
    "command duration (s)",
    "GPS visibility",
];

/// Longest segment sinsrot accepts, s (scenarios/README.md: `segment.duration_s`).
const MAX_DURATION_S: f64 = 2_592_000.0;
/// Longest cell echoed in a message.
const MAX_CELL_CHARS: usize = 40;

/// gnss-ins-sim's simulation rate for the emulation: the IMU rate of its demos, Hz.
const GIS_FS_HZ: f64 = 100.0;
/// pathgen: `dt = 1.0 / sim_freq`.
const GIS_DT: f64 = 1.0 / GIS_FS_HZ;
/// pathgen: `alpha`, the low-pass of the commands.
const GIS_ALPHA: f64 = 0.9;
/// ins_sim.py `high_mobility[0]`: maximum acceleration, m/s².
const GIS_MAX_ACC: f64 = 1.0;
/// ins_sim.py `high_mobility[1]`: maximum angular acceleration, rad/s².
const GIS_MAX_DW: f64 = 0.5;
/// ins_sim.py `high_mobility[2]`: maximum angular rate, rad/s.
const GIS_MAX_W: f64 = 2.0;
/// pathgen: PD gains of the attitude loop.
const GIS_KP: f64 = 5.0;
const GIS_KD: f64 = 10.0;
/// pathgen: `att_converge_threshold` (rad) and `vel_converge_threshold` (m/s).
const GIS_ATT_TOL: f64 = 1e-4;
const GIS_VEL_TOL: f64 = 1e-4;
/// attitude.py `D2R`.
const D2R: f64 = PI / 180.0;

/// Reads `path` and converts it; see [`import_motion_str`].
pub fn import_motion(path: &Path) -> Result<String, CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::read(path, &e))?;
    import_motion_str(&text, &path.display().to_string())
}

/// Converts the text of a gnss-ins-sim motion definition into a complete sinsrot scenario
/// TOML text (see the module doc). `source_name` names the input in the output's header, in
/// every error and, through its file stem, in the scenario's `name`.
pub fn import_motion_str(text: &str, source_name: &str) -> Result<String, CliError> {
    let file = parse_file(text, source_name)?;
    let plan = plan(&file, source_name)?;
    let toml = render(&file, &plan, source_name);
    if let Err(e) = Scenario::from_toml_str(&toml) {
        let origin = origin_of(&e.key, &plan);
        return Err(CliError::usage(format!(
            "{source_name}: the imported scenario is not valid: {e}{origin}"
        )));
    }
    Ok(toml)
}

// ---------------------------------------------------------------------------------------
// Reading the CSV

/// Row 2: the initial state, in the file's units.
#[derive(Clone, Copy, Debug)]
struct Initial {
    lat_deg: f64,
    lon_deg: f64,
    alt_m: f64,
    vx_mps: f64,
    yaw_deg: f64,
    pitch_deg: f64,
    roll_deg: f64,
}

/// One command row, in the file's units.
#[derive(Clone, Copy, Debug)]
struct Command {
    /// 1-based row number in the file.
    row: usize,
    /// Command type 1-5.
    kind: u8,
    /// Yaw, pitch, roll: °/s for type 1, ° otherwise.
    att: [f64; 3],
    /// vx: m/s² for type 1, m/s otherwise.
    vx: f64,
    /// Command duration (maximum time for types 2-5), s.
    duration_s: f64,
}

#[derive(Debug)]
struct MotionFile {
    initial: Initial,
    commands: Vec<Command>,
}

/// `name: row r, column c `col`: value `v` …` — the start of every cell error.
fn cell_error(src: &str, row: usize, col: usize, name: &str, cell: &str, what: &str) -> CliError {
    CliError::usage(format!(
        "{src}: row {row}, column {} `{name}`: value `{}` {what}",
        col + 1,
        shorten(cell)
    ))
}

fn shorten(s: &str) -> String {
    if s.chars().count() <= MAX_CELL_CHARS {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(MAX_CELL_CHARS).collect();
        t.push('…');
        t
    }
}

/// A cell as a finite number. Empty cells are 0 where gnss-ins-sim makes them 0
/// (`allow_empty`, the command rows) and an error elsewhere.
fn number(
    src: &str,
    row: usize,
    col: usize,
    name: &str,
    cell: &str,
    allow_empty: bool,
) -> Result<f64, CliError> {
    if cell.is_empty() {
        if allow_empty {
            return Ok(0.0);
        }
        return Err(CliError::usage(format!(
            "{src}: row {row}, column {} `{name}`: the cell is empty: expected a finite number",
            col + 1
        )));
    }
    match cell.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(cell_error(
            src,
            row,
            col,
            name,
            cell,
            "is not allowed: expected a finite number",
        )),
        Err(_) => Err(cell_error(
            src,
            row,
            col,
            name,
            cell,
            "is not a number: expected a finite number",
        )),
    }
}

/// The cells of a data row, or an error if it does not have 9 columns.
fn cells<'a>(
    src: &str,
    row: usize,
    line: &'a str,
    columns: &[&str],
) -> Result<Vec<&'a str>, CliError> {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    if cells.len() != N_COLUMNS {
        return Err(CliError::usage(format!(
            "{src}: row {row}: `{}` has {} column{}: expected {N_COLUMNS} columns ({})",
            shorten(line.trim()),
            cells.len(),
            if cells.len() == 1 { "" } else { "s" },
            columns.join(", ")
        )));
    }
    Ok(cells)
}

fn parse_file(text: &str, src: &str) -> Result<MotionFile, CliError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<&str> = text.split('\n').map(|l| l.trim_end_matches('\r')).collect();
    let missing = |row: usize, what: &str| {
        CliError::usage(format!(
            "{src}: row {row} ({what}) is missing: a gnss-ins-sim motion definition has a \
             header in row 1, the initial state in row 2 ({N_COLUMNS} columns: {}), a header \
             in row 3 and one motion command per row from row 4 ({N_COLUMNS} columns: {})",
            INIT_COLUMNS.join(", "),
            CMD_COLUMNS.join(", ")
        ))
    };
    // Rows 1 and 3 are headers whose text is not read (it varies between gnss-ins-sim's own
    // demo files); they must be there because gnss-ins-sim skips them by position.
    let non_blank = |i: usize| lines.get(i).is_some_and(|l| !l.trim().is_empty());
    if !non_blank(0) {
        return Err(missing(1, "the header of the initial state"));
    }
    if !non_blank(1) {
        return Err(missing(2, "the initial state"));
    }

    // Row 2.
    let c = cells(src, 2, lines[1], &INIT_COLUMNS)?;
    let mut v = [0.0; N_COLUMNS];
    for (k, cell) in c.iter().enumerate() {
        v[k] = number(src, 2, k, INIT_COLUMNS[k], cell, false)?;
    }
    for k in [4, 5] {
        if v[k] != 0.0 {
            return Err(cell_error(
                src,
                2,
                k,
                INIT_COLUMNS[k],
                c[k],
                "is not supported: sinsrot's velocity follows the body forward axis, so the \
                 initial body velocity must be [vx, 0, 0]: expected 0",
            ));
        }
    }
    let initial = Initial {
        lat_deg: v[0],
        lon_deg: v[1],
        alt_m: v[2],
        vx_mps: v[3],
        yaw_deg: v[6],
        pitch_deg: v[7],
        roll_deg: v[8],
    };

    if !non_blank(2) {
        return Err(missing(3, "the header of the motion commands"));
    }

    // Rows 4…; blank rows (the end of the file, or `,,,,,,,,` from a spreadsheet) are
    // skipped.
    let mut commands = Vec::new();
    for (i, line) in lines.iter().enumerate().skip(3) {
        if line.split(',').all(|c| c.trim().is_empty()) {
            continue;
        }
        let row = i + 1;
        let c = cells(src, row, line, &CMD_COLUMNS)?;
        let mut v = [0.0; N_COLUMNS];
        for (k, cell) in c.iter().enumerate() {
            // Column 1 (the type) and 8 (the duration) must be written; gnss-ins-sim reads
            // other empty cells as 0.
            v[k] = number(src, row, k, CMD_COLUMNS[k], cell, !matches!(k, 0 | 7))?;
        }
        let kind = match v[0] {
            // Exactly 1-5 ("1.0" is 1); pathgen compares the type with `==`.
            x if (1.0..=5.0).contains(&x) && x.fract() == 0.0 => x as u8,
            _ => {
                return Err(cell_error(
                    src,
                    row,
                    0,
                    CMD_COLUMNS[0],
                    c[0],
                    "is not allowed: expected a command type 1, 2, 3, 4 or 5 (1 rates, \
                     2 absolute attitude and velocity, 3 relative attitude and velocity, \
                     4 absolute attitude and relative velocity, 5 relative attitude and \
                     absolute velocity)",
                ))
            }
        };
        let duration_s = v[7];
        if !(duration_s > 0.0 && duration_s <= MAX_DURATION_S) {
            return Err(cell_error(
                src,
                row,
                7,
                CMD_COLUMNS[7],
                c[7],
                "is not allowed: expected a duration in (0, 2592000] s",
            ));
        }
        for k in [5, 6] {
            if v[k] != 0.0 {
                let what = if kind == 1 {
                    "is not supported: in a type-1 row it is a body-frame acceleration (m/s²) \
                     and sinsrot's velocity follows the body forward axis: expected 0 (or an \
                     empty cell)"
                } else {
                    "is not supported: sinsrot's velocity follows the body forward axis, so \
                     only vx can be commanded: expected 0 (or an empty cell)"
                };
                return Err(cell_error(src, row, k, CMD_COLUMNS[k], c[k], what));
            }
        }
        commands.push(Command {
            row,
            kind,
            att: [v[1], v[2], v[3]],
            vx: v[4],
            duration_s,
        });
    }
    if commands.is_empty() {
        return Err(missing(4, "the first motion command"));
    }
    Ok(MotionFile { initial, commands })
}

// ---------------------------------------------------------------------------------------
// gnss-ins-sim's controller (pathgen.py `path_gen`), for the time types 2-5 take

/// The part of pathgen's state that decides how commands execute: Euler angles
/// [yaw, pitch, roll] (rad) and their rates, and the body vx and its rate. vy and vz are 0
/// throughout (non-zero values are rejected before this runs).
#[derive(Clone, Copy, Debug, Default)]
struct Gis {
    att: [f64; 3],
    att_dot: [f64; 3],
    vel: f64,
    vel_dot: f64,
}

/// Number of simulation steps of a row: pathgen's `round(duration · fs · osr)` (numpy rounds
/// halves to even).
fn gis_steps(duration_s: f64) -> u64 {
    // duration_s ≤ 2592000 s, so this is at most 2.6e8.
    (duration_s * GIS_FS_HZ).round_ties_even() as u64
}

impl Gis {
    /// A type-1 row: low-passed rates and acceleration for `n` steps.
    fn run_rates(&mut self, rate: [f64; 3], acc: f64, n: u64) {
        let b = 1.0 - GIS_ALPHA;
        let mut k = 0;
        while k < n {
            let mut att_dot = self.att_dot;
            for (r, c) in att_dot.iter_mut().zip(rate) {
                *r = GIS_ALPHA * *r + b * c;
            }
            let vel_dot = GIS_ALPHA * self.vel_dot + b * acc;
            let settled = att_dot == self.att_dot && vel_dot == self.vel_dot;
            self.att_dot = att_dot;
            self.vel_dot = vel_dot;
            self.integrate(1.0);
            k += 1;
            if settled {
                // The filter has reached its fixed point: the remaining steps only integrate.
                self.integrate((n - k) as f64);
                break;
            }
        }
    }

    /// A type 2-5 row: steer to `att_com`, `vel_com` for at most `n` steps. Returns the steps
    /// taken and whether the command completed.
    fn run_target(&mut self, att_com: [f64; 3], vel_com: f64, n: u64) -> (u64, bool) {
        let b = 1.0 - GIS_ALPHA;
        let mut vel_com_filt = self.vel;
        let mut k = 0;
        let mut complete = false;
        while k < n && !complete {
            vel_com_filt = GIS_ALPHA * vel_com_filt + b * vel_com;
            self.vel_dot = ((vel_com_filt - self.vel) / GIS_DT).clamp(-GIS_MAX_ACC, GIS_MAX_ACC);
            for ((w, a), com) in self.att_dot.iter_mut().zip(&self.att).zip(att_com) {
                let att_ddot =
                    (GIS_KP * (com - a) + GIS_KD * (0.0 - *w)).clamp(-GIS_MAX_DW, GIS_MAX_DW);
                *w = (*w + att_ddot * GIS_DT).clamp(-GIS_MAX_W, GIS_MAX_W);
            }
            complete = self.within(att_com, vel_com);
            self.integrate(1.0);
            k += 1;
        }
        if complete {
            self.att_dot = [0.0; 3];
            self.vel_dot = 0.0;
        }
        (k, complete)
    }

    /// pathgen's completion test.
    fn within(&self, att_com: [f64; 3], vel_com: f64) -> bool {
        let e2: f64 = (0..3).map(|i| (self.att[i] - att_com[i]).powi(2)).sum();
        e2.sqrt() < GIS_ATT_TOL && (self.vel - vel_com).abs() < GIS_VEL_TOL
    }

    /// `steps` steps of `vel_b += vel_dot_b·dt`, `att += att_dot·dt`.
    fn integrate(&mut self, steps: f64) {
        self.vel += self.vel_dot * GIS_DT * steps;
        for i in 0..3 {
            self.att[i] += self.att_dot[i] * GIS_DT * steps;
        }
    }
}

// ---------------------------------------------------------------------------------------
// Segments

/// One `[[segment]]` and where it comes from.
#[derive(Clone, Debug)]
struct Seg {
    /// Source row.
    row: usize,
    duration_s: f64,
    roll_rate_dps: f64,
    pitch_rate_dps: f64,
    heading_rate_dps: f64,
    accel_mps2: f64,
    /// Comment lines (without `# `).
    notes: Vec<String>,
}

#[derive(Debug)]
struct Plan {
    segments: Vec<Seg>,
    /// Comment lines for rows that produce no segment.
    skipped: Vec<String>,
}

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

fn plan(file: &MotionFile, src: &str) -> Result<Plan, CliError> {
    let ini = &file.initial;
    // The imported trajectory's state, in gnss-ins-sim's terms: [yaw, pitch, roll] (°,
    // unwrapped) and vx (m/s).
    let mut att = [ini.yaw_deg, ini.pitch_deg, ini.roll_deg];
    let mut speed = ini.vx_mps;
    let mut gis = Gis {
        att: att.map(|a| a * D2R),
        vel: ini.vx_mps,
        ..Gis::default()
    };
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
        let left_steps = ((MAX_DURATION_S - total_s) * GIS_FS_HZ).floor() as u64;
        let n = gis_steps(cmd.duration_s);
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
        let (steps, complete) = gis.run_target(gis_att_com, gis_vel_com, n.min(left_steps + 2));
        let duration_s = steps as f64 / GIS_FS_HZ;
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

// ---------------------------------------------------------------------------------------
// Writing the TOML

/// A float that reads back as the same `f64`, always with a `.` or an exponent (`1.0`, not
/// `1`): Rust's `{:?}` is the shortest round-tripping form. `-0.0` is written `0.0`.
fn fmt_num(x: f64) -> String {
    format!("{:?}", x + 0.0)
}

/// The scenario name from the file stem: `[A-Za-z0-9_.-]`, at most 64 characters.
fn scenario_name(source_name: &str) -> String {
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

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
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

fn render(file: &MotionFile, plan: &Plan, src: &str) -> String {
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
    let _ = writeln!(w, "name = {}", toml_string(&scenario_name(src)));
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

/// " (… comes from row N …)" for a scenario error's key, to point back into the CSV.
fn origin_of(key: &str, plan: &Plan) -> String {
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
    format!(" (from row 2, column {} `{}`)", col + 1, INIT_COLUMNS[col])
}

#[cfg(test)]
mod tests {
    use super::*;
    use sins_core::scenario::SegmentSpec;

    const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

    fn fixture(name: &str) -> (String, Scenario) {
        let path = Path::new(DATA).join(name);
        let toml = import_motion(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let sc = Scenario::from_toml_str(&toml).unwrap_or_else(|e| panic!("{name}: {e}"));
        (toml, sc)
    }

    fn import(text: &str) -> Result<Scenario, CliError> {
        let toml = import_motion_str(text, "test.csv")?;
        Ok(Scenario::from_toml_str(&toml).expect("import_motion_str validated it"))
    }

    fn err(text: &str) -> String {
        match import_motion_str(text, "bad.csv") {
            Ok(t) => panic!("expected an error, got\n{t}"),
            Err(e) => {
                assert_eq!(e.code, crate::error::EXIT_USAGE);
                assert!(!e.message.contains('\n'), "one line: {}", e.message);
                assert!(e.message.starts_with("bad.csv: "), "{}", e.message);
                e.message
            }
        }
    }

    fn assert_has(msg: &str, parts: &[&str]) {
        for p in parts {
            assert!(msg.contains(p), "`{p}` not in: {msg}");
        }
    }

    /// [heading, pitch, roll, speed] at the end of the segments, integrated by hand
    /// (piecewise-constant rates; the raised-sine transitions do not change the end values).
    fn end_state(sc: &Scenario) -> [f64; 4] {
        let s = &sc.start;
        let mut x = [s.heading_deg, s.pitch_deg, s.roll_deg, s.speed_mps];
        for g in &sc.segments {
            x[0] += g.heading_rate_dps * g.duration_s;
            x[1] += g.pitch_rate_dps * g.duration_s;
            x[2] += g.roll_rate_dps * g.duration_s;
            x[3] += g.accel_mps2 * g.duration_s;
        }
        x
    }

    fn seg(d: f64, roll: f64, pitch: f64, heading: f64, accel: f64) -> SegmentSpec {
        SegmentSpec {
            duration_s: d,
            roll_rate_dps: roll,
            pitch_rate_dps: pitch,
            heading_rate_dps: heading,
            accel_mps2: accel,
            coordinated_turn: false,
        }
    }

    const HEAD1: &str = "ini lat (deg),ini lon (deg),ini alt (m),ini vx_body (m/s),\
        ini vy_body (m/s),ini vz_body (m/s),ini yaw (deg),ini pitch (deg),ini roll (deg)";
    const HEAD3: &str = "command type,yaw (deg),pitch (deg),roll (deg),vx_body (m/s),\
        vy_body (m/s),vz_body (m/s),command duration (s),GPS visibility";

    fn csv(init: &str, rows: &[&str]) -> String {
        let mut s = format!("{HEAD1}\n{init}\n{HEAD3}\n");
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    // --- gnss-ins-sim's demo files ------------------------------------------------------

    #[test]
    fn static_demo() {
        // demo_motion_def_files/motion_def-static.csv: pitched up 30°, still for 500 s, the
        // old layout with empty vy/vz cells and "reserved" headers.
        let (toml, sc) = fixture("motion_def-static.csv");
        assert_eq!(sc.name, "motion_def-static");
        assert_eq!(sc.duration_s, 500.0);
        assert_eq!(sc.seed, 0);
        let s = sc.start;
        assert_eq!(
            [
                s.lat_deg,
                s.lon_deg,
                s.height_m,
                s.roll_deg,
                s.pitch_deg,
                s.heading_deg
            ],
            [32.0, 120.0, 0.0, 0.0, 30.0, 0.0]
        );
        assert_eq!(s.speed_mps, 0.0);
        assert_eq!(sc.segments, vec![seg(500.0, 0.0, 0.0, 0.0, 0.0)]);
        // The rest is sinsrot's defaults.
        let d = Scenario::default();
        assert_eq!(sc.imu, d.imu);
        assert_eq!(sc.turntable, d.turntable);
        assert_eq!(sc.nav, d.nav);
        assert_eq!(sc.log_rate_hz, d.log_rate_hz);
        // Header and layout of the text.
        assert!(toml.starts_with("# Imported by `sinsrot import-motion`"));
        assert_has(
            &toml,
            &[
                "motion_def-static.csv`",
                "# The GPS visibility column is ignored.",
                "duration_s = 500.0\n",
                "lat_deg = 32.0\n",
                "height_m = 0.0\n",
                "pitch_deg = 30.0\n",
            ],
        );
        for section in ["[imu", "[turntable", "[nav", "[output"] {
            assert!(!toml.contains(section), "{section} written");
        }
    }

    #[test]
    fn turn_demo_type1_matches_hand_calculation() {
        // demo_motion_def_files/motion_def-90deg_turn.csv: heading 90° at 10 m/s, then a
        // -15 °/s yaw rate for 6 s: 90 - 15·6 = 0°, speed unchanged.
        let (_, sc) = fixture("motion_def-90deg_turn.csv");
        assert_eq!(sc.start.heading_deg, 90.0);
        assert_eq!(sc.start.speed_mps, 10.0);
        assert_eq!(
            sc.segments,
            vec![
                seg(1.0, 0.0, 0.0, 0.0, 0.0),
                seg(6.0, 0.0, 0.0, -15.0, 0.0),
                seg(3.0, 0.0, 0.0, 0.0, 0.0),
            ]
        );
        assert_eq!(sc.duration_s, 10.0);
        assert_eq!(end_state(&sc), [0.0, 0.0, 0.0, 10.0]);
    }

    #[test]
    fn zero_to_100_demo_type1_acceleration() {
        // demo_motion_def_files/motion_def-0to100.csv: 10 m/s² for 10 s from rest = 100 m/s
        // (its header says "(rad)" but gnss-ins-sim reads the columns as degrees).
        let (_, sc) = fixture("motion_def-0to100.csv");
        assert_eq!(sc.segments, vec![seg(10.0, 0.0, 0.0, 0.0, 10.0)]);
        assert_eq!(end_state(&sc), [0.0, 0.0, 0.0, 100.0]);
    }

    #[test]
    fn ins_demo_types_3_and_5_take_gnss_ins_sim_time() {
        // demo_motion_def_files/motion_def-ins.csv (= the README's example). The step counts
        // are those of a line-by-line transcription of pathgen.py's loop at 100 Hz and the
        // default mobility: pitch +45° and 0 → 10 m/s complete after 1744 steps, yaw +90° with
        // pitch -45° after 1924, each ±180° turn after 2097; the last row (10 → 0 m/s at
        // 1 m/s²) uses its whole 10 s.
        let (toml, sc) = fixture("motion_def-ins.csv");
        let mut expected = vec![
            seg(200.0, 0.0, 0.0, 0.0, 0.0),
            seg(17.44, 0.0, 45.0 / 17.44, 0.0, 10.0 / 17.44),
            seg(10.0, 0.0, 0.0, 0.0, 0.0),
            seg(19.24, 0.0, -45.0 / 19.24, 90.0 / 19.24, 0.0),
        ];
        for k in 0..6 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            expected.push(seg(50.0, 0.0, 0.0, 0.0, 0.0));
            expected.push(seg(20.97, 0.0, 0.0, sign * 180.0 / 20.97, 0.0));
        }
        expected.push(seg(50.0, 0.0, 0.0, 0.0, 0.0));
        expected.push(seg(10.0, 0.0, 0.0, 0.0, -1.0));
        assert_eq!(sc.segments, expected);
        let total: f64 = expected.iter().map(|s| s.duration_s).sum();
        assert_eq!(sc.duration_s, total);
        assert!((total - 732.5).abs() < 1e-9);
        let [h, p, r, v] = end_state(&sc);
        assert!((h - 90.0).abs() < 1e-9, "{h}");
        assert!(p.abs() < 1e-9 && r == 0.0 && v.abs() < 1e-9, "{p} {r} {v}");
        assert_has(
            &toml,
            &[
                "# row 5: type 5 (relative attitude, absolute velocity), at most 250.0 s",
                "gnss-ins-sim completes it in 17.44 s",
                "gnss-ins-sim reaches it at the end of its 10.0 s",
            ],
        );
    }

    #[test]
    fn demo_3d_is_rejected_for_its_lateral_velocity() {
        // demo_motion_def_files/motion_def-3d.csv commands vy = 10 m/s in row 7.
        let path = Path::new(DATA).join("motion_def-3d.csv");
        let e = import_motion(&path).unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_USAGE);
        assert_has(
            &e.message,
            &[
                "motion_def-3d.csv: row 7, column 6 `vy_body (m/s)`: value `10` is not supported",
                "body forward axis",
                "expected 0",
            ],
        );
    }

    // --- types 2, 3 and 4 -----------------------------------------------------------------

    #[test]
    fn types_2_to_4_reach_their_targets() {
        // Start heading west (yaw -90° → heading 270°) at rest. Step counts from the pathgen
        // transcription: 1911, 1590, 1747 and 59 steps.
        let (toml, sc) = fixture("motion_def-types2to4.csv");
        assert_eq!(sc.name, "motion_def-types2to4");
        let s = sc.start;
        assert_eq!([s.lat_deg, s.lon_deg, s.height_m], [45.0, -73.5, 100.0]);
        assert_eq!(s.heading_deg, 270.0);
        assert_eq!(
            sc.segments,
            vec![
                seg(5.0, 0.0, 0.0, 0.0, 0.0),
                // type 2: absolute yaw 0 (+90° from -90°), roll 20°, vx 5 m/s, all at once.
                seg(19.11, 20.0 / 19.11, 0.0, 90.0 / 19.11, 5.0 / 19.11),
                // type 1: 0.5 m/s² for 10 s: 5 → 10 m/s.
                seg(10.0, 0.0, 0.0, 0.0, 0.5),
                // type 3: pitch -10°, roll -20° relative, vx unchanged.
                seg(15.9, -20.0 / 15.9, -10.0 / 15.9, 0.0, 0.0),
                // type 4: absolute attitude [45, 0, 0] (yaw +45°, pitch +10°), vx -5 m/s.
                seg(17.47, 0.0, 10.0 / 17.47, 45.0 / 17.47, -5.0 / 17.47),
                // type 2 to where the vehicle already is: one controller run of 59 steps.
                seg(0.59, 0.0, 0.0, 0.0, 0.0),
            ]
        );
        let [h, p, r, v] = end_state(&sc);
        assert!(
            (h - 405.0).abs() < 1e-9 && p.abs() < 1e-9 && r.abs() < 1e-9,
            "{h} {p} {r}"
        );
        assert!((v - 5.0).abs() < 1e-9, "{v}");
        assert_has(&toml, &["at most 60.0 s", "completes it in 19.11 s"]);
    }

    #[test]
    fn incomplete_command_makes_gnss_ins_sims_change() {
        // Yaw +90° with 5 s allowed: pathgen's PD loop gets to 80.59606847007362° (pathgen
        // transcription), so the segment turns by that much.
        let sc = import(&csv(
            "32,120,0,0,0,0,0,0,0",
            &["2,90,0,0,0,0,0,5,1", "1,0,0,0,0,0,0,5,1"],
        ))
        .unwrap();
        assert_eq!(sc.segments.len(), 2);
        assert_eq!(sc.segments[0].duration_s, 5.0);
        let turned = sc.segments[0].heading_rate_dps * 5.0;
        assert!((turned - 80.59606847007362).abs() < 1e-9, "{turned}");
        let toml = import_motion_str(
            &csv("32,120,0,0,0,0,0,0,0", &["2,90,0,0,0,0,0,5,1"]),
            "x.csv",
        )
        .unwrap();
        assert_has(&toml, &["does NOT reach in 5.0 s", "yaw +80.5961°"]);
    }

    #[test]
    fn absolute_yaw_is_unwrapped_like_gnss_ins_sim() {
        // From yaw 350°, an absolute yaw of 0 turns back by -350° (pathgen does not wrap).
        let sc = import(&csv("0,0,0,0,0,0,350,0,0", &["2,0,0,0,0,0,0,300,1"])).unwrap();
        let g = sc.segments[0];
        assert!(g.heading_rate_dps < 0.0);
        assert!((g.heading_rate_dps * g.duration_s + 350.0).abs() < 1e-9);
        assert!(g.duration_s < 300.0);
        // Start angles are wrapped into sinsrot's ranges.
        let sc = import(&csv("0,0,0,0,0,0,-450,0,190", &["1,0,0,0,0,0,0,1,1"])).unwrap();
        assert_eq!(sc.start.heading_deg, 270.0);
        assert_eq!(sc.start.roll_deg, -170.0);
    }

    #[test]
    fn short_type2_row_is_left_out_and_type1_kept() {
        let toml = import_motion_str(
            &csv(
                "0,0,0,0,0,0,0,0,0",
                &["2,10,0,0,0,0,0,0.004,1", "1,0,0,0,0,0,0,0.004,1"],
            ),
            "s.csv",
        )
        .unwrap();
        let sc = Scenario::from_toml_str(&toml).unwrap();
        assert_eq!(sc.segments, vec![seg(0.004, 0.0, 0.0, 0.0, 0.0)]);
        assert_has(&toml, &["# row 4: type 2", "left out"]);
        let e = err(&csv("0,0,0,0,0,0,0,0,0", &["2,10,0,0,0,0,0,0.004,1"]));
        assert_has(&e, &["row 4", "no command row gives a segment"]);
    }

    #[test]
    fn emulation_matches_pathgen_transcription_for_a_type1_lag() {
        // After a type-1 acceleration, pathgen's low-pass leaves vx 0.045 m/s short
        // (0.5 m/s² · 9 steps · 10 ms; the transcription gives the same 5 → 9.955 m/s in
        // motion_def-types2to4.csv's row 6).
        let mut g = Gis::default();
        g.run_rates([0.0; 3], 0.5, 1000);
        assert!((g.vel - 4.955).abs() < 1e-9, "{}", g.vel);
        // A long type-1 row is fast-forwarded once the filter settles.
        let mut g = Gis::default();
        g.run_rates([0.01, 0.0, 0.0], 0.0, gis_steps(2_592_000.0));
        assert!((g.att[0] - 0.01 * 2_592_000.0).abs() < 1e-3, "{}", g.att[0]);
    }

    // --- numbers and names ------------------------------------------------------------------

    #[test]
    fn numbers_round_trip_and_are_written_as_floats() {
        let (toml, sc) = fixture("motion_def-ins.csv");
        // Every `key = value` number line has a '.' or an exponent.
        for line in toml
            .lines()
            .filter(|l| !l.starts_with('#') && l.contains(" = "))
        {
            let v = line.split(" = ").nth(1).unwrap();
            if v.starts_with('"') || line.starts_with("seed") {
                continue;
            }
            assert!(v.contains('.') || v.contains('e'), "{line}");
        }
        assert_eq!(sc.segments[1].pitch_rate_dps, 45.0 / 17.44);
        assert_eq!(fmt_num(1.0), "1.0");
        assert_eq!(fmt_num(-0.0), "0.0");
        assert_eq!(fmt_num(1e-7), "1e-7");
        for x in [0.1, 1.0 / 3.0, 2.580275229357798, 1e20, -123.456] {
            assert_eq!(fmt_num(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn name_is_sanitised_file_stem() {
        assert_eq!(scenario_name("dir/motion_def-ins.csv"), "motion_def-ins");
        assert_eq!(scenario_name("my motion (v2).csv"), "my_motion__v2_");
        assert_eq!(scenario_name("vitesse_élevée.csv"), "vitesse__lev_e");
        assert_eq!(
            scenario_name(&format!("{}.csv", "a".repeat(100))),
            "a".repeat(64)
        );
        assert_eq!(scenario_name(""), "imported");
        assert_eq!(scenario_name("..csv"), "imported");
        let toml = import_motion_str(
            &csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"]),
            "a b\"c.csv",
        )
        .unwrap();
        assert_has(&toml, &["name = \"a_b_c\"", "`a b\"c.csv`"]);
    }

    #[test]
    fn tolerant_of_crlf_bom_spaces_and_blank_lines() {
        let text = format!(
            "\u{feff}{HEAD1}\r\n 32 , 120 ,0,5,0,0,0,0,0\r\n{HEAD3}\r\n\r\n1, 1,0,0,0,,,2,\r\n,,,,,,,,\r\n\r\n"
        );
        let sc = import(&text).unwrap();
        assert_eq!(sc.start.speed_mps, 5.0);
        assert_eq!(sc.segments, vec![seg(2.0, 0.0, 0.0, 1.0, 0.0)]);
    }

    // --- errors -----------------------------------------------------------------------------

    #[test]
    fn missing_rows() {
        assert_has(&err(""), &["row 1", "is missing", "9 columns"]);
        assert_has(
            &err(HEAD1),
            &["row 2 (the initial state) is missing", "columns"],
        );
        assert_has(
            &err(&format!("{HEAD1}\n0,0,0,0,0,0,0,0,0\n")),
            &["row 3 (the header of the motion commands) is missing"],
        );
        assert_has(
            &err(&format!("{HEAD1}\n0,0,0,0,0,0,0,0,0\n{HEAD3}\n\n")),
            &[
                "row 4 (the first motion command) is missing",
                "command duration (s)",
            ],
        );
    }

    #[test]
    fn wrong_column_count() {
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
            &[
                "row 2:",
                "has 8 columns: expected 9 columns (ini lat (deg),",
            ],
        );
        assert_has(
            &err(&csv(
                "0,0,0,0,0,0,0,0,0",
                &["1,0,0,0,0,0,0,1,1", "1,0,0,0,0,0,0,1,1,7"],
            )),
            &[
                "row 5:",
                "has 10 columns: expected 9 columns (command type,",
            ],
        );
    }

    #[test]
    fn non_numeric_and_non_finite_values() {
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1", "1,abc,0,0,0,0,0,1,1"])),
            &["row 5, column 2 `yaw (deg)`: value `abc` is not a number: expected a finite number"],
        );
        assert_has(
            &err(&csv("inf,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
            &["row 2, column 1 `ini lat (deg)`: value `inf` is not allowed: expected a finite"],
        );
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,NaN,0,0,0,1,1"])),
            &["row 4, column 4 `roll (deg)`: value `NaN` is not allowed"],
        );
        assert_has(
            &err(&csv("0,,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
            &["row 2, column 2 `ini lon (deg)`: the cell is empty"],
        );
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,yes"])),
            &["row 4, column 9 `GPS visibility`: value `yes` is not a number"],
        );
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &[",0,0,0,0,0,0,1,1"])),
            &["row 4, column 1 `command type`: the cell is empty"],
        );
    }

    #[test]
    fn unknown_command_type() {
        for t in ["6", "0", "1.5", "-1"] {
            let row = format!("{t},0,0,0,0,0,0,1,1");
            assert_has(
                &err(&csv("0,0,0,0,0,0,0,0,0", &[&row])),
                &[
                    &format!("row 4, column 1 `command type`: value `{t}` is not allowed"),
                    "expected a command type 1, 2, 3, 4 or 5",
                ],
            );
        }
        // "1.0" is the number 1.
        assert!(import(&csv("0,0,0,0,0,0,0,0,0", &["1.0,0,0,0,0,0,0,1,1"])).is_ok());
    }

    #[test]
    fn non_positive_or_too_long_duration() {
        for d in ["0", "-5", "2592001", ""] {
            let row = format!("1,0,0,0,0,0,0,{d},1");
            let e = err(&csv("0,0,0,0,0,0,0,0,0", &[&row]));
            assert_has(&e, &["row 4, column 8 `command duration (s)`"]);
            if !d.is_empty() {
                assert_has(
                    &e,
                    &[
                        &format!("value `{d}`"),
                        "expected a duration in (0, 2592000] s",
                    ],
                );
            }
        }
    }

    #[test]
    fn lateral_or_vertical_velocity_is_rejected() {
        assert_has(
            &err(&csv("0,0,0,10,1.5,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
            &[
                "row 2, column 5 `ini vy_body (m/s)`: value `1.5` is not supported",
                "[vx, 0, 0]",
            ],
        );
        assert_has(
            &err(&csv("0,0,0,10,0,-2,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
            &["row 2, column 6 `ini vz_body (m/s)`: value `-2` is not supported"],
        );
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0.2,1,1"])),
            &[
                "row 4, column 7 `vz_body (m/s)`: value `0.2` is not supported",
                "body-frame acceleration",
            ],
        );
        assert_has(
            &err(&csv(
                "0,0,0,0,0,0,0,0,0",
                &["1,0,0,0,0,0,0,1,1", "3,0,0,0,0,-1,0,9,1"],
            )),
            &[
                "row 5, column 6 `vy_body (m/s)`: value `-1` is not supported",
                "only vx",
            ],
        );
    }

    #[test]
    fn invalid_scenario_names_the_row() {
        // 10 °/s of pitch for 10 s from level: 100° > 89°.
        let e = err(&csv(
            "0,0,0,0,0,0,0,0,0",
            &["1,0,0,0,0,0,0,1,1", "1,0,10,0,0,0,0,10,1"],
        ));
        assert_has(
            &e,
            &[
                "the imported scenario is not valid",
                "segment[1].pitch_rate_dps",
                "(segment[1] comes from row 5)",
            ],
        );
        // A relative velocity change below 0 m/s.
        let e = err(&csv("0,0,0,3,0,0,0,0,0", &["3,0,0,0,-5,0,0,20,1"]));
        assert_has(&e, &["segment[0].accel_mps2", "row 4"]);
        // A start beyond sinsrot's latitude range.
        let e = err(&csv("89.5,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"]));
        assert_has(&e, &["start.lat_deg", "row 2, column 1 `ini lat (deg)`"]);
        // A rate beyond sinsrot's ±200 °/s.
        let e = err(&csv("0,0,0,0,0,0,0,0,0", &["1,300,0,0,0,0,0,1,1"]));
        assert_has(&e, &["segment[0].heading_rate_dps", "row 4"]);
    }

    #[test]
    fn unreadable_file() {
        let e = import_motion(Path::new("/nonexistent/motion.csv")).unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_USAGE);
        assert_has(&e.message, &["cannot read `/nonexistent/motion.csv`"]);
    }

    #[test]
    fn never_panics_on_truncated_or_mangled_input() {
        let good =
            std::fs::read_to_string(Path::new(DATA).join("motion_def-types2to4.csv")).unwrap();
        let mut cuts: Vec<usize> = (0..=good.len())
            .filter(|&i| good.is_char_boundary(i))
            .collect();
        cuts.dedup();
        for i in cuts {
            let _ = import_motion_str(&good[..i], "t.csv");
        }
        for (from, to) in [
            (",", ",,"),
            ("0", "-"),
            ("1", "1e999"),
            ("\n", ",\n"),
            ("2", "9"),
            ("5", "0.001"),
        ] {
            let _ = import_motion_str(&good.replace(from, to), "t.csv");
        }
    }
}
