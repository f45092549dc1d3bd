//! Command-line arguments and their value parsers. Every parser's message names what is
//! allowed; clap adds the flag and the value.

use crate::mcap::Encoding;
use clap::{Args, Parser, Subcommand};
use sins_core::limits::{MAX_JOBS, MAX_RUNS_PER_COMBINATION};
use sins_core::scenario::Shipped;
use sins_core::sweep::Axis;
use sins_core::FidelityMode;
use sins_core::SchemePreset;
use sins_core::Structure;
use std::path::PathBuf;

/// Rotation-modulated strapdown INS error analysis.
#[derive(Parser, Debug)]
#[command(name = "sinsrot", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// The most any file named on the command line may hold, MiB, instead of its kind's
    /// limit (scenario and scheme files 4, motion CSV 4, --resume row files 1, an MCAP log
    /// from a pipe 32; a regular MCAP file is read to its length). See docs/limits.md.
    #[arg(long = "max-input-mib", value_name = "MIB", global = true,
          value_parser = clap::value_parser!(u64).range(1..=sins_core::limits::MAX_INPUT_MIB))]
    pub max_input_mib: Option<u64>,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// One run of a scenario: summary.json, summary.csv and an MCAP log.
    Run(RunArgs),
    /// The Cartesian product of parameter lists, in parallel, each run with a coincident-frame twin.
    Sweep(Box<SweepArgs>),
    /// SVG figures of error histories (like the paper's Figs. 3-6) from MCAP logs or sweep directories.
    Plot(PlotArgs),
    /// Run the paper's §3.2 experiments and write table1.md beside the paper's Table 1, with figures.
    Reproduce(ReproduceArgs),
    /// Convert a gnss-ins-sim motion_def CSV file into a scenario TOML (on stdout).
    ImportMotion(ImportArgs),
    /// Calibration tolerances: the largest residual of each turntable angle that keeps an error inside a budget.
    Tolerance(ToleranceArgs),
    /// The error budget: what each error source, taken alone, contributes to each error.
    Budget(BudgetArgs),
    /// Every rotation scheme side by side on a static base: biases, scale factors and axis errors, biases with the paper's tilt.
    CompareSchemes(CompareSchemesArgs),
    /// The self-alignment alone: the final attitude error against truth, the filter's 1σ, the bias estimates; align.json, align.csv, align.svg.
    Align(AlignArgs),
}

/// `sinsrot align`.
#[derive(Args, Debug)]
pub struct AlignArgs {
    /// The scenario file (TOML), or the name of a shipped scenario: static, land, air. It is
    /// aligned with `nav.init = "self-align"` (set before `--set`).
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: String,
    /// Override a scenario key, e.g. `--set alignment.table=still` (value as a TOML literal).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = key_value)]
    pub set: Vec<(String, String)>,
    /// Align with the table still, turning continuously and on its scheme, side by side.
    #[arg(long = "compare-table")]
    pub compare_table: bool,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/align")]
    pub out: PathBuf,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// `sinsrot compare-schemes`.
#[derive(Args, Debug)]
pub struct CompareSchemesArgs {
    /// Length of every run, hours.
    #[arg(long, value_name = "H", value_parser = positive_hours, default_value_t = 24.0)]
    pub hours: f64,
    /// Also compare the `[[steps]]` of these scheme files (labelled by file name).
    #[arg(long = "scheme-file", value_name = "STEPS.toml")]
    pub scheme_file: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/compare-schemes")]
    pub out: PathBuf,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_JOBS)))]
    pub jobs: Option<u16>,
}

/// A `--hours` value: finite, in (0, 720].
fn positive_hours(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(h) if h.is_finite() && h > 0.0 && h <= 720.0 => Ok(h),
        _ => Err(format!(
            "'{s}' is not allowed: expected a number of hours in (0, 720]"
        )),
    }
}

/// `sinsrot budget`.
#[derive(Args, Debug)]
pub struct BudgetArgs {
    /// The scenario file (TOML), or the name of a shipped scenario: static, land, air.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: String,
    /// Override a scenario key (value as a TOML literal).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = key_value)]
    pub set: Vec<(String, String)>,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    /// The instant of the `at` values, s [default: the end of the run].
    #[arg(long = "at", value_name = "SECONDS", value_parser = finite_seconds)]
    pub at_s: Option<f64>,
    /// Simulate each deterministic source alone and run `--runs` Monte Carlo seeds per random
    /// source, beside the prediction.
    #[arg(long)]
    pub verify: bool,
    /// Monte Carlo runs per random source with `--verify`.
    #[arg(long, value_name = "N", default_value_t = sins_core::budget::DEFAULT_RUNS, value_parser = runs)]
    pub runs: usize,
    /// The quantity to sort by and chart (roll, pitch, heading, lat, lon, north, east, up,
    /// horiz, vel_east, vel_north, vel_up).
    #[arg(long, value_name = "QUANTITY", default_value = "horiz", value_parser = sins_core::budget::parse_quantity)]
    pub sort: usize,
    /// Worker threads of `--verify` (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_JOBS)))]
    pub jobs: Option<u16>,
    /// Start without asking even above 1,000 runs or 1,000 simulated run-hours (needed then
    /// when stdin is not a terminal; on a terminal the command asks). The count and a
    /// wall-time estimate are printed first either way (docs/limits.md).
    #[arg(long)]
    pub yes: bool,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/budget")]
    pub out: PathBuf,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
}

/// A `--runs` value.
fn runs(s: &str) -> Result<usize, String> {
    let n: usize = s
        .parse()
        .map_err(|_| format!("--runs: '{s}' is not an integer; allowed: an integer >= 2"))?;
    sins_core::budget::check_runs(n)?;
    Ok(n)
}

/// An `--at` value: a finite number of seconds (checked against the run later).
fn finite_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!(
            "--at: '{s}' is not a number of seconds; allowed: a time in [0, duration_s]"
        )),
    }
}

/// `sinsrot tolerance`.
#[derive(Args, Debug)]
pub struct ToleranceArgs {
    /// The scenario file (TOML), or the name of a shipped scenario: static, land, air. It must
    /// be in the physical mode (`--set nav.mode=physical`).
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: String,
    /// The budget: `<q>_err_<unit>=MAX` bounds the largest |error| over the run that the
    /// residual adds, `final_<q>_err_<unit>=MAX` the one at the end (e.g. heading_err_deg=0.05).
    #[arg(long, value_name = "KEY=MAX", value_parser = sins_core::tolerance::Budget::parse)]
    pub budget: sins_core::tolerance::Budget,
    /// Override a scenario key (value as a TOML literal).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = key_value)]
    pub set: Vec<(String, String)>,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    /// Start without asking even above 1,000 runs or 1,000 simulated run-hours (needed then
    /// when stdin is not a terminal; on a terminal the command asks). The count and a
    /// wall-time estimate are printed first either way (docs/limits.md).
    #[arg(long)]
    pub yes: bool,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/tolerance")]
    pub out: PathBuf,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_JOBS)))]
    pub jobs: Option<u16>,
}

/// Options shared by the commands that write MCAP logs.
#[derive(Args, Debug, Clone)]
pub struct LogArgs {
    /// Rate of the logged samples in the MCAP files, Hz, at most the IMU rate [default: 10,
    /// or the IMU rate if slower].
    #[arg(long = "log-rate", value_name = "HZ", value_parser = positive_hz)]
    pub log_rate_hz: Option<f64>,
    /// Log the IMU increments at the full IMU rate (every sample; large files).
    #[arg(long = "imu-full-rate")]
    pub imu_full_rate: bool,
    /// Write no MCAP files.
    #[arg(long = "no-mcap")]
    pub no_mcap: bool,
    /// How the MCAP messages are encoded: protobuf, the one encoding written (json was
    /// retired, and asking for it is an error that says why). Logs written as JSON by
    /// earlier versions still read.
    #[arg(long = "mcap-encoding", value_name = "ENCODING", value_enum, default_value_t = Encoding::Protobuf)]
    pub mcap_encoding: Encoding,
}

/// `sinsrot run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scenario file (TOML), or the name of a shipped scenario: static, land, air.
    #[arg(value_name = "SCENARIO.toml")]
    pub scenario: String,
    /// Override a scenario key: `--set imu.gyro.bias_dph=[0.1,0.1,0.1]` (value as a TOML literal).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = key_value)]
    pub set: Vec<(String, String)>,
    /// Output directory (default: out/NAME, NAME being the scenario's name).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Also predict the errors with the analytic model: pred_ columns in the summaries, the
    /// prediction and its 1σ beside the simulated values in the table, an /analytic channel
    /// in the MCAP log.
    #[arg(long)]
    pub analytic: bool,
    #[command(flatten)]
    pub scheme: SchemeArgs,
    #[command(flatten)]
    pub log: LogArgs,
}

/// `--scheme` and `--scheme-file`: what commands one scenario's table instead of its schedule
/// (`run`, `tolerance`, `budget`; applied before `--set`).
#[derive(Args, Debug, Clone, Default)]
pub struct SchemeArgs {
    /// Command the table with a named scheme instead of its schedule (applied before --set).
    #[arg(long, value_name = "NAME", value_enum, conflicts_with = "scheme_file")]
    pub scheme: Option<SchemePreset>,
    /// Command the table with the `[[steps]]` of a scheme file (the keys of
    /// `[[turntable.steps]]`) instead of its schedule (applied before --set).
    #[arg(long = "scheme-file", value_name = "STEPS.toml")]
    pub scheme_file: Option<PathBuf>,
}

/// `sinsrot sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Shipped scenarios to sweep over: static, land, air (comma-separated).
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_enum)]
    pub motion: Vec<Shipped>,
    /// A scenario file to sweep instead of the shipped ones.
    #[arg(long, value_name = "FILE", conflicts_with = "motion")]
    pub scenario: Option<PathBuf>,
    /// Gyro grades: every gyro's constant bias, °/h (comma-separated, each in [0, 3600]).
    #[arg(long, value_name = "LIST", value_delimiter = ',', allow_negative_numbers = true, value_parser = gyro_dph)]
    pub gyro: Vec<f64>,
    /// A g-s tilt triple α,β,γ in degrees (repeatable; each |x| ≤ 10).
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true, value_parser = tilt_deg)]
    pub tilt: Vec<[f64; 3]>,
    /// An s-f tilt triple a,b,c in degrees (repeatable; each |x| ≤ 10).
    #[arg(long = "tilt-sf", value_name = "A,B,C", allow_hyphen_values = true, value_parser = tilt_deg)]
    pub tilt_sf: Vec<[f64; 3]>,
    /// Table rates, °/s (comma-separated; 0 = no rotation; each |x| ≤ 360).
    #[arg(long, value_name = "LIST", value_delimiter = ',', allow_negative_numbers = true, value_parser = rate_dps)]
    pub rate: Vec<f64>,
    /// Fidelity modes: equivalent, physical (comma-separated).
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_enum)]
    pub mode: Vec<FidelityMode>,
    /// Sensor placements: modified, traditional (comma-separated).
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_enum)]
    pub structure: Vec<Structure>,
    /// Named schemes commanding the table instead of its schedule (comma-separated); a
    /// `scheme` column of the summary says which.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        value_enum,
        conflicts_with = "scheme_file"
    )]
    pub scheme: Vec<SchemePreset>,
    /// Command every run's table with the `[[steps]]` of a scheme file instead of its schedule.
    #[arg(long = "scheme-file", value_name = "STEPS.toml")]
    pub scheme_file: Option<PathBuf>,
    /// Monte Carlo runs per combination (seeds SEED, SEED+1, …).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_RUNS_PER_COMBINATION)))]
    pub runs: u32,
    /// First random seed.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_JOBS)))]
    pub jobs: Option<u16>,
    /// Duration of every run, s.
    #[arg(long, value_name = "S", value_parser = positive_s)]
    pub duration: Option<f64>,
    /// IMU rate of every run, Hz.
    #[arg(long = "imu-rate", value_name = "HZ", value_parser = positive_hz)]
    pub imu_rate: Option<f64>,
    /// Override a scenario key in every run (value as a TOML literal).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = key_value)]
    pub set: Vec<(String, String)>,
    /// Vary any scenario key: `--vary turntable.rate_dps=3;6;9`, values as TOML literals
    /// separated by `;` (one inside a quoted string or brackets does not separate; quote the
    /// whole argument in the shell). Repeatable; Cartesian with the other lists, after the
    /// structures and before the seeds. Each key becomes a summary column named after it. A
    /// key that --set or a given list flag sets already is refused.
    #[arg(long = "vary", value_name = "KEY=V1;V2;…", value_parser = Axis::parse)]
    pub vary: Vec<Axis>,
    /// Skip runs whose results are already in the output directory.
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Start without asking even above 1,000 runs or 1,000 simulated run-hours (needed then
    /// when stdin is not a terminal; on a terminal the command asks). The count and a
    /// wall-time estimate are printed first either way (docs/limits.md).
    #[arg(long)]
    pub yes: bool,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/sweep")]
    pub out: PathBuf,
    /// Also predict every run's errors with the analytic model: pred_ columns in the summary
    /// rows, a "(predicted)" row in the table, an /analytic channel in each run's MCAP log.
    /// Monte Carlo runs of one combination share one prediction (it does not depend on the
    /// seed).
    #[arg(long)]
    pub analytic: bool,
    /// Which runs write an MCAP log: `first` (the first Monte Carlo seed of each
    /// combination: every combination can be plotted, and a 1000-seed sweep does not write
    /// a thousand logs), `all`, or `none` (as --no-mcap).
    #[arg(long, value_name = "WHICH", value_enum, default_value_t = Logs::First)]
    pub logs: Logs,
    #[command(flatten)]
    pub log: LogArgs,
}

/// Which runs of a sweep write an MCAP log (`sinsrot sweep --logs`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Logs {
    /// The runs of the first seed: one log per combination.
    First,
    /// Every run.
    All,
    /// None.
    None,
}

/// `sinsrot plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// MCAP logs or sweep directories (their runs/*.mcap).
    #[arg(value_name = "RUN.mcap|SWEEP_DIR", required = true)]
    pub inputs: Vec<PathBuf>,
    /// Directory for the SVG files.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// `sinsrot reproduce`.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Overwrite a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// Skip runs whose results are already in the output directory (after an interruption).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=i64::from(MAX_JOBS)))]
    pub jobs: Option<u16>,
    /// Duration of every run, s (the paper: 3600).
    #[arg(long, value_name = "S", value_parser = positive_s, default_value_t = 3600.0)]
    pub duration: f64,
    /// Predict every run with the analytic model too: "(predicted)" rows in table1.md, the
    /// prediction drawn in the figures.
    #[arg(long)]
    pub analytic: bool,
    /// How the runs' MCAP messages are encoded (see `sinsrot run --help`).
    #[arg(long = "mcap-encoding", value_name = "ENCODING", value_enum, default_value_t = Encoding::Protobuf)]
    pub mcap_encoding: Encoding,
}

/// `sinsrot import-motion`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// A gnss-ins-sim motion definition file.
    #[arg(value_name = "FILE.csv")]
    pub file: PathBuf,
}

fn number(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if !x.is_finite() {
        return Err(format!("`{s}` is not finite"));
    }
    Ok(x)
}

fn in_range(s: &str, lo: f64, hi: f64, what: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x < lo || x > hi {
        return Err(format!("{x} is outside [{lo}, {hi}] {what}"));
    }
    Ok(x)
}

fn gyro_dph(s: &str) -> Result<f64, String> {
    in_range(s, 0.0, 3600.0, "°/h (a gyro grade is a non-negative bias)")
}

fn rate_dps(s: &str) -> Result<f64, String> {
    in_range(s, -360.0, 360.0, "°/s")
}

fn positive(s: &str, unit: &str) -> Result<f64, String> {
    let x = number(s)?;
    if x <= 0.0 {
        return Err(format!("{x} is not allowed: expected a number > 0 {unit}"));
    }
    Ok(x)
}

fn positive_s(s: &str) -> Result<f64, String> {
    positive(s, "s")
}

fn positive_hz(s: &str) -> Result<f64, String> {
    positive(s, "Hz")
}

fn tilt_deg(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three angles A,B,C in degrees, got {} value(s)",
            parts.len()
        ));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = in_range(p, -10.0, 10.0, "° (each tilt angle)")?;
    }
    Ok(out)
}

fn key_value(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.trim().to_string())),
        _ => Err("expected KEY=VALUE, e.g. nav.mode=physical".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_accept_good_and_name_what_is_allowed() {
        assert_eq!(tilt_deg("1.2,1.3,1.5").unwrap(), [1.2, 1.3, 1.5]);
        assert!(tilt_deg("1.2,abc,1")
            .unwrap_err()
            .contains("`abc` is not a number"));
        assert!(tilt_deg("1,2").unwrap_err().contains("three angles"));
        assert!(tilt_deg("1,2,11").unwrap_err().contains("[-10, 10]"));
        assert!(gyro_dph("-1").unwrap_err().contains("[0, 3600]"));
        assert!(gyro_dph("nan").unwrap_err().contains("not finite"));
        assert_eq!(
            key_value("a.b=[1, 2]").unwrap(),
            ("a.b".into(), "[1, 2]".into())
        );
        assert!(key_value("novalue").is_err());
        // The word-valued flags list their words (from the core's enums).
        let e = Cli::try_parse_from(["sinsrot", "sweep", "--mode", "fast"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("equivalent, physical"), "{e}");
        let e = Cli::try_parse_from(["sinsrot", "sweep", "--structure", "sideways"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("modified, traditional"), "{e}");
        let e = Cli::try_parse_from(["sinsrot", "sweep", "--motion", "sea"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("static, land, air"), "{e}");
        assert!(positive_s("0").is_err());
        let a = Cli::try_parse_from([
            "sinsrot",
            "sweep",
            "--vary",
            "a.b=1;[2, 3]",
            "--vary",
            "c=x",
        ])
        .unwrap();
        let Command::Sweep(s) = a.command else {
            panic!("not a sweep")
        };
        assert_eq!(s.vary[0].key, "a.b");
        assert_eq!(s.vary[0].values, ["1", "[2, 3]"]);
        assert_eq!(s.vary[1].values, ["x"]);
        let e = Cli::try_parse_from(["sinsrot", "sweep", "--vary", "novalue"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("KEY=V1;V2"), "{e}");
    }
}
