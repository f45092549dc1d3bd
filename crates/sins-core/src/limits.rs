//! Every limit sinsrot holds its inputs and its work to, in one place, each with its reason
//! (the tests' `LIMITS` is the table `docs/limits.md` is generated from, and checked
//! against), and the one bounded reader of the files a user names ([`read_bounded`]).
//!
//! The run limits guard against a typo such as `duration_s = 3600000` with `rate_hz = 1000`,
//! which would otherwise run for days or fill a disk; the input limits against a file that
//! never ends (`/dev/zero`, a pipe fed forever) or is far larger than any real one (a
//! misnamed 100 MB file): such a read stops at once with an error naming the file, the limit
//! and the flag that raises it (`--max-input-mib`), holding nothing beyond the cap. The CLI
//! and the Python package both enforce them.

pub use crate::table::scheme::{MAX_TABLE_ACCEL_DPS2, MAX_TABLE_RATE_DPS};
use std::fmt;
use std::fs::File;
use std::io::{self, Read};
use std::path::{Path, PathBuf};
use std::string::String;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// One mebibyte, bytes.
pub const MIB: u64 = 1 << 20;

/// Most IMU samples one run may have (≈ 10 minutes of compute at 1.5 M samples/s).
pub const MAX_STEPS_PER_RUN: u64 = 1_000_000_000;
/// Most logged instants one run may keep (an MCAP file or a Python series of that many
/// samples is already gigabytes).
pub const MAX_LOGGED_PER_RUN: u64 = 2_000_000;
/// Most runs one sweep may expand to ([`crate::analysis::sweep::expand`] refuses more before it builds
/// any).
pub const MAX_RUNS: usize = 100_000;
/// Most Monte Carlo runs per combination of a sweep (`sinsrot sweep --runs`, Python's
/// `sweep(runs=…)`).
pub const MAX_RUNS_PER_COMBINATION: u32 = 10_000;

/// Largest scenario or scheme file (TOML), bytes: the shipped scenarios are under 4 KiB and
/// a 100,000-element array under 1 MiB, so 4 MiB passes any real file.
pub const MAX_SCENARIO_BYTES: u64 = 4 * MIB;
/// Largest motion definition (CSV) `import-motion` reads, bytes: gnss-ins-sim's files are a
/// few KiB; 4 MiB is tens of thousands of command rows.
pub const MAX_MOTION_CSV_BYTES: u64 = 4 * MIB;
/// Largest finished-run row file `sweep --resume` reads back, bytes (sinsrot writes about
/// 10 KiB; a bigger one was not written by it).
pub(crate) const MAX_ROW_BYTES: u64 = MIB;
/// Largest MCAP log read from a pipe or process substitution, bytes. A regular file is read
/// to its real length (known before reading, so nothing endless can come from it); a pipe
/// has no length, and this cap keeps what a pipe fed forever can make the reader hold.
pub const MAX_PIPED_MCAP_BYTES: u64 = 32 * MIB;
/// Longest MCAP record the log reader accepts when the file is longer, bytes (the reader's
/// own bound on what a corrupt length can make it allocate).
pub const MAX_MCAP_RECORD_BYTES: u64 = 64 * MIB;
/// Largest `--max-input-mib` value, MiB: 64 GiB.
pub const MAX_INPUT_MIB: u64 = 65_536;

/// Most runs a command starts without `--yes` (Python: `yes=True`) when stdin is not a
/// terminal: above it a typo that multiplies a sweep could start days of work unseen.
pub const MAX_RUNS_WITHOUT_YES: usize = 1_000;
/// Most simulated run-hours (the sum of every run's `duration_s`) a command starts without
/// `--yes` (Python: `yes=True`) when stdin is not a terminal.
pub const MAX_RUN_HOURS_WITHOUT_YES: f64 = 1_000.0;
/// The limit that `runs` runs of `run_s` simulated seconds in all pass, by its name
/// (`"MAX_RUNS_WITHOUT_YES"`, `"MAX_RUN_HOURS_WITHOUT_YES"`), or `None` within both: the one
/// rule the command line's `--yes` and Python's `yes=True` apply.
pub fn work_limit_passed(runs: usize, run_s: f64) -> Option<&'static str> {
    if runs > MAX_RUNS_WITHOUT_YES {
        Some("MAX_RUNS_WITHOUT_YES")
    } else if run_s / 3600.0 > MAX_RUN_HOURS_WITHOUT_YES {
        Some("MAX_RUN_HOURS_WITHOUT_YES")
    } else {
        None
    }
}

/// Seconds between the plain progress lines printed when stderr is not a terminal (a log
/// file gets a line every few seconds, not a bar redrawn many times a second).
pub const PROGRESS_INTERVAL_S: u64 = 5;
/// Seconds a FIFO may wait for a writer before a note on stderr says so (Unix's open waits
/// for one; the note keeps it from looking like a hang).
pub(crate) const FIFO_NOTE_AFTER_S: u64 = 2;
/// Longest run, and longest motion segment, s: 30 days (the scenario reader's range of
/// `duration_s` and `segment.duration_s`, and `import-motion`'s).
pub const MAX_DURATION_S: f64 = 2_592_000.0;
/// Most worker threads `--jobs` may ask for.
pub const MAX_JOBS: u16 = 1024;

/// A value as `docs/limits.md` and the messages write it: an integer with thousands
/// separators, or the number as it is.
fn value_text(x: f64) -> String {
    if x.fract() != 0.0 || x.abs() >= 1e15 {
        return format!("{x}");
    }
    let digits = format!("{}", x as i64);
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// What kind of file a user named: each has its own cap and its own words in messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A scenario file (TOML).
    Scenario,
    /// A scheme file (`--scheme-file`, TOML).
    SchemeFile,
    /// A gnss-ins-sim motion definition (`import-motion`, CSV).
    MotionCsv,
    /// A finished run's row file (`sweep --resume`, JSON).
    ResumeRow,
    /// An MCAP log (`plot`, Python's `read_mcap`).
    Mcap,
}

/// The first bytes of every MCAP file.
const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

impl InputKind {
    /// The kind in a message: "a scenario file".
    pub fn what(self) -> &'static str {
        match self {
            Self::Scenario => "a scenario file",
            Self::SchemeFile => "a scheme file",
            Self::MotionCsv => "a motion definition",
            Self::ResumeRow => "a finished run's row file",
            Self::Mcap => "an MCAP log read from a pipe",
        }
    }
    /// The `LIMITS` entry of its cap.
    pub fn limit_name(self) -> &'static str {
        match self {
            Self::Scenario | Self::SchemeFile => "MAX_SCENARIO_BYTES",
            Self::MotionCsv => "MAX_MOTION_CSV_BYTES",
            Self::ResumeRow => "MAX_ROW_BYTES",
            Self::Mcap => "MAX_PIPED_MCAP_BYTES",
        }
    }
    /// Its cap, bytes, without `--max-input-mib`.
    pub fn default_cap(self) -> u64 {
        match self {
            Self::Scenario | Self::SchemeFile => MAX_SCENARIO_BYTES,
            Self::MotionCsv => MAX_MOTION_CSV_BYTES,
            Self::ResumeRow => MAX_ROW_BYTES,
            Self::Mcap => MAX_PIPED_MCAP_BYTES,
        }
    }
    /// Its cap, bytes: `--max-input-mib` if given ([`set_max_input_mib`]), else
    /// [`InputKind::default_cap`].
    pub fn cap(self) -> u64 {
        match MAX_INPUT_OVERRIDE_MIB.load(Ordering::Relaxed) {
            0 => self.default_cap(),
            mib => mib * MIB,
        }
    }
}

/// `--max-input-mib`, MiB (0: not given).
static MAX_INPUT_OVERRIDE_MIB: AtomicU64 = AtomicU64::new(0);
/// Set by [`interrupt_reads`]: a read waiting for a FIFO's writer gives up.
static READS_INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Sets the cap of every kind of input to `mib` MiB for the rest of the process
/// (`--max-input-mib`), or back to the defaults with `None`. (A process-wide setting: the
/// readers are called from deep inside commands that know nothing of flags.)
pub fn set_max_input_mib(mib: Option<u64>) {
    MAX_INPUT_OVERRIDE_MIB.store(mib.unwrap_or(0).min(MAX_INPUT_MIB), Ordering::Relaxed);
}

/// Makes a read that waits for a FIFO's writer give up with [`InputError::Interrupted`]
/// (the CLI's Ctrl-C handler calls it: the handler keeps Ctrl-C from killing the process,
/// and an `open` waiting for a writer would otherwise wait on).
pub fn interrupt_reads() {
    READS_INTERRUPTED.store(true, Ordering::SeqCst);
}

/// A named input that was not read: why, with the path. Display is one line naming the
/// file and, for a limit, the limit and the flag that raises it.
#[derive(Debug)]
pub enum InputError {
    /// The operating system's error (no such file, no permission, not UTF-8).
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        error: io::Error,
    },
    /// Not a regular file or a pipe: a directory, a device or a socket, refused by its type
    /// before anything is read.
    NotAFile {
        /// The file.
        path: PathBuf,
        /// The kind expected.
        kind: InputKind,
        /// What it is: "a directory", "a character device", …
        is: &'static str,
    },
    /// The file holds more than the cap of its kind.
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The kind.
        kind: InputKind,
        /// The cap, bytes.
        cap: u64,
    },
    /// An MCAP log that does not begin with the MCAP magic bytes (found after reading them
    /// alone, so that a misnamed large file is not read whole).
    NotMcap {
        /// The file.
        path: PathBuf,
    },
    /// Waiting for a FIFO's writer was interrupted ([`interrupt_reads`]).
    Interrupted {
        /// The file.
        path: PathBuf,
    },
}

/// A size in MiB for messages: `4 MiB`, `0.5 MiB`.
fn mib_text(bytes: u64) -> String {
    let mib = bytes as f64 / MIB as f64;
    format!("{} MiB", value_text((mib * 1000.0).round() / 1000.0))
}

impl InputError {
    /// The file.
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::NotAFile { path, .. }
            | Self::TooLarge { path, .. }
            | Self::NotMcap { path }
            | Self::Interrupted { path } => path,
        }
    }
    /// The name of the `LIMITS` entry the error is about, if it is about one (a limit
    /// passed, or a device or directory refused by type).
    pub fn limit(&self) -> Option<&'static str> {
        match self {
            Self::NotAFile { kind, .. } | Self::TooLarge { kind, .. } => Some(kind.limit_name()),
            _ => None,
        }
    }
    /// The message without the leading "cannot read `FILE`: ".
    pub fn reason(&self) -> String {
        match self {
            Self::Io { error, .. } => error.to_string(),
            Self::NotAFile { kind, is, .. } => format!(
                "it is {is}{}; allowed: {} as a regular file or a pipe, read up to {} = {}",
                if is.ends_with("device") {
                    ", which may never end"
                } else {
                    ""
                },
                kind.what(),
                kind.limit_name(),
                mib_text(kind.cap())
            ),
            Self::TooLarge { kind, cap, .. } => format!(
                "it holds more than the limit of {} for {} ({}); --max-input-mib N raises it to N MiB",
                mib_text(*cap),
                kind.what(),
                kind.limit_name()
            ),
            Self::NotMcap { .. } => "it does not begin with the MCAP magic bytes".into(),
            Self::Interrupted { .. } => "interrupted while waiting for a writer".into(),
        }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotMcap { path } => write!(
                f,
                "`{}` is not a complete MCAP file: it does not begin with the MCAP magic bytes",
                path.display()
            ),
            _ => write!(
                f,
                "cannot read `{}`: {}",
                self.path().display(),
                self.reason()
            ),
        }
    }
}

impl std::error::Error for InputError {}

/// What `meta` is when it is not a file sinsrot reads, or `None` for a regular file or a
/// pipe.
#[cfg(unix)]
fn refused_type(meta: &std::fs::Metadata) -> Option<&'static str> {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_dir() {
        Some("a directory")
    } else if t.is_char_device() {
        Some("a character device")
    } else if t.is_block_device() {
        Some("a block device")
    } else if t.is_socket() {
        Some("a socket")
    } else {
        None
    }
}

/// What `meta` is when it is not a file sinsrot reads, or `None` for a regular file.
#[cfg(not(unix))]
fn refused_type(meta: &std::fs::Metadata) -> Option<&'static str> {
    if meta.is_dir() {
        Some("a directory")
    } else if !meta.is_file() {
        Some("not a regular file")
    } else {
        None
    }
}

/// Whether `meta` is a FIFO (a named pipe, or the pipe of a process substitution).
#[cfg(unix)]
fn is_fifo(meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt;
    meta.file_type().is_fifo()
}

#[cfg(not(unix))]
fn is_fifo(_: &std::fs::Metadata) -> bool {
    false
}

/// Opens a FIFO for reading. Unix's `open` waits until something opens it for writing;
/// after [`FIFO_NOTE_AFTER_S`] a note on stderr says so, and [`interrupt_reads`] ends the
/// wait (by opening the FIFO for writing itself, which lets `open` return, then closing it,
/// so that the read sees an end of file).
fn open_fifo(path: &Path) -> Result<File, InputError> {
    let opened = Arc::new(AtomicBool::new(false));
    let cancelled = Arc::new(AtomicBool::new(false));
    let watcher = {
        let (opened, cancelled, path) = (opened.clone(), cancelled.clone(), path.to_path_buf());
        std::thread::spawn(move || {
            let tick = Duration::from_millis(50);
            let mut waited = Duration::ZERO;
            let mut noted = false;
            while !opened.load(Ordering::SeqCst) {
                if READS_INTERRUPTED.load(Ordering::SeqCst) {
                    cancelled.store(true, Ordering::SeqCst);
                    // A reader is waiting in open, so this open does not wait.
                    let _ = std::fs::OpenOptions::new().write(true).open(&path);
                    return;
                }
                if !noted && waited >= Duration::from_secs(FIFO_NOTE_AFTER_S) {
                    eprintln!(
                        "sinsrot: note: waiting for a writer on FIFO `{}` (a FIFO's reader waits until something opens it for writing; Ctrl-C to stop)",
                        path.display()
                    );
                    noted = true;
                }
                std::thread::sleep(tick);
                waited += tick;
            }
        })
    };
    let file = File::open(path);
    opened.store(true, Ordering::SeqCst);
    let _ = watcher.join();
    if cancelled.load(Ordering::SeqCst) {
        return Err(InputError::Interrupted {
            path: path.to_path_buf(),
        });
    }
    file.map_err(|error| InputError::Io {
        path: path.to_path_buf(),
        error,
    })
}

/// Reads `reader` to its end, up to `cap` bytes: `Ok(None)` if it holds more. Nothing
/// beyond `cap + 1` bytes is read, and the buffer grows with what arrives, not with the cap.
fn read_capped(reader: impl Read, cap: u64, mut out: Vec<u8>) -> io::Result<Option<Vec<u8>>> {
    let start = out.len() as u64;
    let mut limited = reader.take(cap.saturating_add(1).saturating_sub(start));
    let mut chunk = vec![0u8; 64 * 1024];
    loop {
        let n = match limited.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        out.extend_from_slice(&chunk[..n]);
    }
    Ok((out.len() as u64 <= cap).then_some(out))
}

/// The whole of the file at `path`, a file of `kind`, read within its cap
/// ([`InputKind::cap`]; for an MCAP log in a regular file, the file's length).
///
/// - A directory, a character or block device or a socket is refused by its type before
///   anything is read ([`InputError::NotAFile`]).
/// - A regular file longer than the cap is refused by its length, before it is read.
/// - A pipe (a FIFO, a process substitution `<(…)`) is read up to the cap and refused as
///   soon as one byte more arrives ([`InputError::TooLarge`]): a pipe fed forever ends the
///   read at once, holding at most the cap. A FIFO without a writer waits for one, as Unix
///   does, with a note on stderr after `FIFO_NOTE_AFTER_S` s.
/// - An MCAP log's first 8 bytes are read first and must be the MCAP magic
///   ([`InputError::NotMcap`]).
pub fn read_bounded(path: &Path, kind: InputKind) -> Result<Vec<u8>, InputError> {
    let io_err = |error| InputError::Io {
        path: path.to_path_buf(),
        error,
    };
    let meta = std::fs::metadata(path).map_err(io_err)?;
    if let Some(is) = refused_type(&meta) {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            kind,
            is,
        });
    }
    let fifo = is_fifo(&meta);
    let cap = if kind == InputKind::Mcap && meta.is_file() {
        meta.len()
    } else {
        kind.cap()
    };
    let too_large = || InputError::TooLarge {
        path: path.to_path_buf(),
        kind,
        cap,
    };
    if meta.is_file() && meta.len() > cap {
        return Err(too_large());
    }
    let mut file = if fifo {
        open_fifo(path)?
    } else {
        File::open(path).map_err(io_err)?
    };
    let mut head = Vec::new();
    if kind == InputKind::Mcap {
        (&mut file)
            .take(MCAP_MAGIC.len() as u64)
            .read_to_end(&mut head)
            .map_err(io_err)?;
        if head != MCAP_MAGIC {
            return Err(InputError::NotMcap {
                path: path.to_path_buf(),
            });
        }
    }
    if meta.is_file() {
        head.reserve_exact(meta.len() as usize + 1 - head.len());
    }
    match read_capped(file, cap, head).map_err(io_err)? {
        Some(bytes) => Ok(bytes),
        // A regular MCAP file that grew while it was read is refused like a long pipe.
        None => Err(too_large()),
    }
}

/// [`read_bounded`] as text: a file that is not UTF-8 is an [`InputError::Io`] of kind
/// `InvalidData`, as `std::fs::read_to_string` gives.
pub fn read_bounded_to_string(path: &Path, kind: InputKind) -> Result<String, InputError> {
    let bytes = read_bounded(path, kind)?;
    String::from_utf8(bytes).map_err(|_| InputError::Io {
        path: path.to_path_buf(),
        error: io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ),
    })
}

/// What [`checked_steps`] reads of a run (the scenario implements it; a trait, so that this
/// module, which the scenario reader uses, does not import the scenario back).
pub trait RunSize {
    /// The run's IMU intervals.
    fn imu_steps(&self) -> u64;
    /// Its `duration_s`.
    fn run_duration_s(&self) -> f64;
    /// Its `imu.rate_hz`.
    fn imu_rate_hz(&self) -> f64;
}

/// The number of IMU intervals of `s`, or the one-line message (naming the keys) of a run
/// beyond [`MAX_STEPS_PER_RUN`].
pub fn checked_steps(s: &impl RunSize) -> Result<u64, String> {
    let steps = s.imu_steps();
    if steps > MAX_STEPS_PER_RUN {
        return Err(format!(
            "duration_s × imu.rate_hz = {} × {} = {steps} IMU samples: more than the limit of {MAX_STEPS_PER_RUN} per run",
            s.run_duration_s(),
            s.imu_rate_hz()
        ));
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One row of [`LIMITS`].
    #[derive(Clone, Copy, Debug, PartialEq)]
    struct Limit {
        /// The constant's name in this module.
        pub name: &'static str,
        /// Its value, in `unit`.
        pub value: f64,
        /// The unit of `value`.
        pub unit: &'static str,
        /// The flag or argument that raises it, if one does.
        pub raised_by: &'static str,
        /// Why it is there.
        pub reason: &'static str,
    }

    /// Every limit of the tool, from which `docs/limits.md` is generated ([`limits_markdown`]).
    const LIMITS: &[Limit] = &[
    Limit {
        name: "MAX_SCENARIO_BYTES",
        value: MAX_SCENARIO_BYTES as f64,
        unit: "bytes",
        raised_by: "--max-input-mib",
        reason: "a scenario or scheme file (TOML); real ones are a few KiB, so a longer read is a wrong file or an endless one",
    },
    Limit {
        name: "MAX_MOTION_CSV_BYTES",
        value: MAX_MOTION_CSV_BYTES as f64,
        unit: "bytes",
        raised_by: "--max-input-mib",
        reason: "a motion definition (CSV) for import-motion; gnss-ins-sim's are a few KiB",
    },
    Limit {
        name: "MAX_ROW_BYTES",
        value: MAX_ROW_BYTES as f64,
        unit: "bytes",
        raised_by: "--max-input-mib",
        reason: "a finished run's row file that sweep --resume reads back (sinsrot writes about 10 KiB)",
    },
    Limit {
        name: "MAX_PIPED_MCAP_BYTES",
        value: MAX_PIPED_MCAP_BYTES as f64,
        unit: "bytes",
        raised_by: "--max-input-mib",
        reason: "an MCAP log read from a pipe, which has no length; a regular MCAP file is read to its real length",
    },
    Limit {
        name: "MAX_MCAP_RECORD_BYTES",
        value: MAX_MCAP_RECORD_BYTES as f64,
        unit: "bytes",
        raised_by: "",
        reason: "one MCAP record, if the file is longer: bounds what a corrupt length can make the reader allocate",
    },
    Limit {
        name: "MAX_STEPS_PER_RUN",
        value: MAX_STEPS_PER_RUN as f64,
        unit: "IMU samples",
        raised_by: "",
        reason: "duration_s × imu.rate_hz of one run: about 10 minutes of compute; more is a typo",
    },
    Limit {
        name: "MAX_DURATION_S",
        value: MAX_DURATION_S,
        unit: "s",
        raised_by: "",
        reason: "duration_s and segment.duration_s (30 days)",
    },
    Limit {
        name: "MAX_LOGGED_PER_RUN",
        value: MAX_LOGGED_PER_RUN as f64,
        unit: "samples",
        raised_by: "",
        reason: "logged instants of one run (duration × --log-rate): that many samples are already gigabytes of MCAP or of Python series",
    },
    Limit {
        name: "MAX_RUNS",
        value: MAX_RUNS as f64,
        unit: "runs",
        raised_by: "",
        reason: "runs one sweep may expand to, refused before any is built",
    },
    Limit {
        name: "MAX_RUNS_PER_COMBINATION",
        value: MAX_RUNS_PER_COMBINATION as f64,
        unit: "runs",
        raised_by: "",
        reason: "Monte Carlo runs per sweep combination (--runs)",
    },
    Limit {
        name: "MAX_RUNS_WITHOUT_YES",
        value: MAX_RUNS_WITHOUT_YES as f64,
        unit: "runs",
        raised_by: "--yes (Python: yes=True)",
        reason: "sweep, budget --verify and tolerance start more only with --yes when stdin is not a terminal (on a terminal they ask)",
    },
    Limit {
        name: "MAX_RUN_HOURS_WITHOUT_YES",
        value: MAX_RUN_HOURS_WITHOUT_YES,
        unit: "simulated run-hours",
        raised_by: "--yes (Python: yes=True)",
        reason: "as MAX_RUNS_WITHOUT_YES, for the sum of the runs' durations",
    },
    Limit {
        name: "MAX_TABLE_RATE_DPS",
        value: MAX_TABLE_RATE_DPS,
        unit: "°/s",
        raised_by: "",
        reason: "a turntable rate: beyond a real table's, and the IMU rate must sample the rotation",
    },
    Limit {
        name: "MAX_TABLE_ACCEL_DPS2",
        value: MAX_TABLE_ACCEL_DPS2,
        unit: "°/s²",
        raised_by: "",
        reason: "a turntable's angular acceleration (turntable.max_accel_dps2)",
    },
    Limit {
        name: "MAX_JOBS",
        value: MAX_JOBS as f64,
        unit: "threads",
        raised_by: "",
        reason: "worker threads of --jobs",
    },
    Limit {
        name: "MAX_INPUT_MIB",
        value: MAX_INPUT_MIB as f64,
        unit: "MiB",
        raised_by: "",
        reason: "the largest --max-input-mib",
    },
    Limit {
        name: "PROGRESS_INTERVAL_S",
        value: PROGRESS_INTERVAL_S as f64,
        unit: "s",
        raised_by: "",
        reason: "between plain progress lines when stderr is not a terminal",
    },
    Limit {
        name: "FIFO_NOTE_AFTER_S",
        value: FIFO_NOTE_AFTER_S as f64,
        unit: "s",
        raised_by: "",
        reason: "a FIFO without a writer: after this long a note on stderr says the read waits for one",
    },
];

    /// The generated table of `docs/limits.md`: one row per [`LIMITS`] entry.
    fn limits_markdown() -> String {
        let mut s =
            String::from("| limit | value | unit | raised by | reason |\n|---|---:|---|---|---|\n");
        for l in LIMITS {
            let by = if l.raised_by.is_empty() {
                "—"
            } else {
                l.raised_by
            };
            s.push_str(&format!(
                "| `{}` | {} | {} | {} | {} |\n",
                l.name,
                value_text(l.value),
                l.unit,
                by,
                l.reason
            ));
        }
        s
    }

    fn temp(name: &str, bytes: &[u8]) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sins-limits-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }

    /// A file within its cap reads whole; one byte past it is refused by its length, with
    /// a message naming the file, the limit and the flag.
    #[test]
    fn regular_files_are_read_up_to_their_cap() {
        let ok = temp("ok.toml", b"name = \"x\"\n");
        assert_eq!(
            read_bounded_to_string(&ok, InputKind::Scenario).unwrap(),
            "name = \"x\"\n"
        );
        let cap = InputKind::ResumeRow.default_cap();
        let at = temp("at.json", &vec![b' '; cap as usize]);
        assert_eq!(
            read_bounded(&at, InputKind::ResumeRow).unwrap().len() as u64,
            cap
        );
        let over = temp("over.json", &vec![b' '; cap as usize + 1]);
        let e = read_bounded(&over, InputKind::ResumeRow).unwrap_err();
        assert!(matches!(e, InputError::TooLarge { .. }), "{e:?}");
        let m = e.to_string();
        for part in ["over.json", "1 MiB", "MAX_ROW_BYTES", "--max-input-mib"] {
            assert!(m.contains(part), "{m}");
        }
        assert_eq!(e.limit(), Some("MAX_ROW_BYTES"));
        let bad = temp("bad.toml", b"\xff\xfe");
        let e = read_bounded_to_string(&bad, InputKind::Scenario).unwrap_err();
        assert!(e.to_string().contains("valid UTF-8"), "{e}");
    }

    /// Devices and directories are refused by type; an MCAP log must begin with the magic,
    /// which is all that is read of a file that does not.
    #[cfg(unix)]
    #[test]
    fn devices_directories_and_non_mcap_are_refused_before_reading() {
        for (p, is) in [
            ("/dev/zero", "a character device"),
            ("/dev/urandom", "a character device"),
            ("/", "a directory"),
        ] {
            let e = read_bounded(Path::new(p), InputKind::Scenario).unwrap_err();
            assert!(
                matches!(e, InputError::NotAFile { is: i, .. } if i == is),
                "{p}: {e:?}"
            );
            assert!(e.to_string().contains(is), "{e}");
        }
        let not = temp("not.mcap", b"this is not a log");
        let e = read_bounded(&not, InputKind::Mcap).unwrap_err();
        assert!(matches!(e, InputError::NotMcap { .. }), "{e:?}");
        let mut log = MCAP_MAGIC.to_vec();
        log.extend_from_slice(&[7u8; 100]);
        let p = temp("ok.mcap", &log);
        assert_eq!(read_bounded(&p, InputKind::Mcap).unwrap(), log);
    }

    /// A pipe fed forever ends the read at its cap + 1 bytes.
    #[test]
    fn an_endless_reader_stops_past_the_cap() {
        assert!(read_capped(io::repeat(b'a'), 1000, Vec::new())
            .unwrap()
            .is_none());
        assert_eq!(
            read_capped(&b"abc"[..], 3, Vec::new()).unwrap().unwrap(),
            b"abc"
        );
        assert!(read_capped(&b"abcd"[..], 3, Vec::new()).unwrap().is_none());
    }

    #[test]
    fn work_limits_start_past_their_values_not_at_them() {
        // At each limit the work still starts; one run or a second of run-hours past it
        // names the limit passed (the runs' first, when both are).
        assert_eq!(work_limit_passed(MAX_RUNS_WITHOUT_YES, 3.6e6), None);
        assert_eq!(
            work_limit_passed(MAX_RUNS_WITHOUT_YES + 1, 0.0),
            Some("MAX_RUNS_WITHOUT_YES")
        );
        assert_eq!(
            work_limit_passed(1, 3.6e6 + 1.0),
            Some("MAX_RUN_HOURS_WITHOUT_YES")
        );
        assert_eq!(
            work_limit_passed(MAX_RUNS_WITHOUT_YES + 1, 3.6e6 + 1.0),
            Some("MAX_RUNS_WITHOUT_YES")
        );
    }

    /// `docs/limits.md` holds the current table (regenerate with `SINSROT_BLESS=1 cargo
    /// test -p sins-core limits_page`).
    #[test]
    fn limits_page_is_current() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/limits.md");
        let page = std::fs::read_to_string(&path).unwrap_or_default();
        let begin = "<!-- limits table: generated from sins_core::limits::LIMITS -->\n";
        let end = "<!-- end of the limits table -->";
        let table = limits_markdown();
        let (Some(b), Some(e)) = (page.find(begin), page.find(end)) else {
            panic!("{}: no generated table between its markers", path.display());
        };
        let current = &page[b + begin.len()..e];
        if current != table {
            if std::env::var_os("SINSROT_BLESS").is_some() {
                let new = format!("{}{begin}{table}{}", &page[..b], &page[e..]);
                std::fs::write(&path, new).unwrap();
            } else {
                panic!(
                    "{} is not current: run `SINSROT_BLESS=1 cargo test --release -p sins-core limits_page`",
                    path.display()
                );
            }
        }
    }
}
