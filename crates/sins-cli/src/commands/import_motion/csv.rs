//! Reading a gnss-ins-sim motion definition: rows, cells and the checks that give each
//! error its row, column and value.
//!
//! The file is split on commas as gnss-ins-sim's `numpy.genfromtxt` does (it knows no
//! quoting); empty cells of the command rows are 0, as gnss-ins-sim makes them.

use crate::error::CliError;

/// Number of columns of every data row.
pub(super) const N_COLUMNS: usize = 9;

/// Column names of row 2 (README table).
pub(super) const INIT_COLUMNS: [&str; N_COLUMNS] = [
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
pub(super) const CMD_COLUMNS: [&str; N_COLUMNS] = [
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

/// Longest segment, and longest run, sinsrot accepts, s (scenarios/README.md:
/// `segment.duration_s`, `duration_s`).
pub(super) const MAX_DURATION_S: f64 = 2_592_000.0;
/// Longest cell echoed in a message.
const MAX_CELL_CHARS: usize = 40;

/// Row 2: the initial state, in the file's units.
#[derive(Clone, Copy, Debug)]
pub(super) struct Initial {
    /// Latitude, °.
    pub(super) lat_deg: f64,
    /// Longitude, °.
    pub(super) lon_deg: f64,
    /// Altitude, m.
    pub(super) alt_m: f64,
    /// Body forward velocity, m/s.
    pub(super) vx_mps: f64,
    /// Yaw (clockwise from north), °.
    pub(super) yaw_deg: f64,
    /// Pitch (nose up), °.
    pub(super) pitch_deg: f64,
    /// Roll (right wing down), °.
    pub(super) roll_deg: f64,
}

/// One command row, in the file's units.
#[derive(Clone, Copy, Debug)]
pub(super) struct Command {
    /// 1-based row number in the file.
    pub(super) row: usize,
    /// Command type 1-5.
    pub(super) kind: u8,
    /// Yaw, pitch, roll: °/s for type 1, ° otherwise.
    pub(super) att: [f64; 3],
    /// vx: m/s² for type 1, m/s otherwise.
    pub(super) vx: f64,
    /// Command duration (maximum time for types 2-5), s.
    pub(super) duration_s: f64,
}

/// A motion definition as read: the initial state and the command rows.
#[derive(Debug)]
pub(super) struct MotionFile {
    /// Row 2.
    pub(super) initial: Initial,
    /// Rows 4…, blank rows left out.
    pub(super) commands: Vec<Command>,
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

/// The rows of a motion definition's text, checked; `src` names it in errors.
pub(super) fn parse_file(text: &str, src: &str) -> Result<MotionFile, CliError> {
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
