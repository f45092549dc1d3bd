//! Big work announced before it starts (`sweep`, `budget --verify`, `tolerance`), and its
//! progress on stderr.
//!
//! Before the first run a command prints one line on stderr: the number of runs, the
//! simulated run-hours and an estimate of the wall time. The estimate comes from a
//! calibration: a short slice of one representative run (the first) is simulated and
//! timed, in slices of 10 s, then 4× longer, until one takes 50 ms of wall time or covers
//! the whole run; its wall seconds per simulated second, times the simulated seconds of all
//! runs, divided by the worker threads, is the estimate. (Runs that share a truth go in
//! lockstep and cost less, so it errs long.) Above [`MAX_RUNS_WITHOUT_YES`] runs or
//! [`MAX_RUN_HOURS_WITHOUT_YES`] run-hours the command needs `--yes` when stdin is not a
//! terminal, and asks on a terminal.

use crate::error::CliError;
use indicatif::{ProgressBar, ProgressStyle};
use sins_core::limits::{MAX_RUNS_WITHOUT_YES, MAX_RUN_HOURS_WITHOUT_YES, PROGRESS_INTERVAL_S};
use std::io::{BufRead, IsTerminal, Write};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The work a command is about to start.
#[derive(Clone, Debug, PartialEq)]
pub struct Work {
    /// The command, as the user typed it: "sweep", "budget --verify", "tolerance".
    pub what: &'static str,
    /// Runs (simulations or predicted passes, each over a whole run).
    pub runs: usize,
    /// Their simulated seconds, summed.
    pub run_s: f64,
    /// Wall seconds one thread takes per simulated second, from [`calibrate`].
    pub wall_per_sim_s: f64,
    /// The simulated seconds of the calibration's last slice.
    pub slice_s: f64,
    /// Worker threads.
    pub threads: usize,
}

impl Work {
    /// Simulated run-hours.
    pub fn run_hours(&self) -> f64 {
        self.run_s / 3600.0
    }
    /// The estimated wall time, s.
    pub fn estimate_s(&self) -> f64 {
        self.wall_per_sim_s * self.run_s / self.threads.min(self.runs).max(1) as f64
    }
    /// Whether the work is above the thresholds that need `--yes`.
    pub fn needs_yes(&self) -> bool {
        sins_core::limits::work_limit_passed(self.runs, self.run_s).is_some()
    }
    /// The announcement line (without the `sinsrot: ` prefix).
    pub fn line(&self) -> String {
        format!(
            "{}: {} runs, {} simulated run-hours, about {} of wall time on {} thread{} (estimated from a {} s slice of one run)",
            self.what,
            self.runs,
            hours_text(self.run_hours()),
            duration_text(self.estimate_s()),
            self.threads,
            if self.threads == 1 { "" } else { "s" },
            (self.slice_s * 1000.0).round() / 1000.0
        )
    }
}

/// Run-hours with a sensible number of decimals.
fn hours_text(h: f64) -> String {
    if h >= 100.0 {
        format!("{h:.0}")
    } else if h >= 1.0 {
        format!("{h:.1}")
    } else {
        format!("{h:.3}")
    }
}

/// A wall time: `12 s`, `3.4 min`, `5.2 h`, `3.1 days`.
pub fn duration_text(s: f64) -> String {
    if !s.is_finite() {
        "an unknown time".into()
    } else if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} days", s / 86_400.0)
    }
}

/// Whether `line` (as printed on stderr) is one of this module's lines, whose numbers depend
/// on the machine's speed: the announcement and the plain progress lines. (A test that
/// compares a command's whole output with the one a document shows leaves them out.)
pub fn is_timing_line(line: &str) -> bool {
    let Some(rest) = line.strip_prefix("sinsrot: ") else {
        return false;
    };
    ["sweep: ", "budget --verify: ", "tolerance: "]
        .iter()
        .filter_map(|w| rest.strip_prefix(w))
        .any(|r| {
            let count = r.split(' ').next().unwrap_or("");
            let numeric = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
            let announced = numeric(count) && r.contains(" runs, ") && r.contains("of wall time");
            let progress = count
                .split_once('/')
                .is_some_and(|(d, t)| numeric(d) && numeric(t))
                && r.contains(" runs done, ");
            announced || progress
        })
}

/// Wall seconds per simulated second of a representative run, and the simulated seconds of
/// the slice that measured it: `slice(s)` simulates the first `s` seconds of the run, in
/// slices of 10 s, then 4× longer, until one takes 50 ms of wall time or reaches
/// `duration_s` (so that the timing is not all start-up, yet the calibration stays short).
pub fn calibrate(duration_s: f64, slice: &dyn Fn(f64)) -> (f64, f64) {
    let mut s = duration_s.min(10.0);
    loop {
        let t = Instant::now();
        slice(s);
        let wall = t.elapsed().as_secs_f64();
        if wall >= 0.05 || s >= duration_s {
            return (wall / s.max(1e-9), s);
        }
        s = (s * 4.0).min(duration_s);
    }
}

/// The [`Work`] of `runs` whole runs of `cfg`, calibrated on a slice of `cfg` itself.
pub fn of_runs(
    what: &'static str,
    cfg: &sins_core::SimConfig,
    runs: usize,
    jobs: Option<u16>,
) -> Work {
    let (wall_per_sim_s, slice_s) = calibrate(cfg.duration_s, &|s| {
        let mut c = cfg.clone();
        c.duration_s = s;
        let mut sink = sins_core::NullSink;
        let mut group = [sins_core::Run {
            cfg: &c,
            sink: &mut sink,
            prediction: None,
        }];
        let _ = sins_core::run_group(&mut group, &[], 1.0, &crate::exec::interrupted);
    });
    Work {
        what,
        runs,
        run_s: runs as f64 * cfg.duration_s,
        wall_per_sim_s,
        slice_s,
        threads: jobs.map_or_else(rayon::current_num_threads, usize::from),
    }
}

/// Prints the announcement and, above the thresholds, refuses the work without `yes` when
/// stdin is not a terminal (exit 2, naming `--yes` and the thresholds, before the first
/// run), or asks on a terminal.
pub fn announce(work: &Work, yes: bool) -> Result<(), CliError> {
    eprintln!("sinsrot: {}", work.line());
    if !work.needs_yes() || yes {
        return Ok(());
    }
    let why = format!(
        "{} runs and {} simulated run-hours is above the limit of {MAX_RUNS_WITHOUT_YES} runs or {MAX_RUN_HOURS_WITHOUT_YES} simulated run-hours",
        work.runs,
        hours_text(work.run_hours())
    );
    if std::io::stdin().is_terminal() {
        eprint!("sinsrot: {why}; start it? [y/N] ");
        let _ = std::io::stderr().flush();
        let mut answer = String::new();
        let _ = std::io::stdin().lock().read_line(&mut answer);
        if matches!(answer.trim(), "y" | "Y" | "yes" | "Yes") {
            return Ok(());
        }
        return Err(CliError::usage(format!(
            "{}: not started (pass --yes to start it without asking)",
            work.what
        )));
    }
    Err(CliError::usage(format!(
        "--yes: {}: {why} that needs --yes when stdin is not a terminal; nothing was started (pass --yes to start it; see docs/limits.md)",
        work.what
    )))
}

/// The progress of a command's runs on stderr: indicatif's bar on a terminal, else one
/// plain line every [`PROGRESS_INTERVAL_S`] seconds (a bar redrawn in a log file is
/// unreadable, and indicatif draws nothing at all when stderr is not a terminal).
pub struct Progress {
    bar: Option<ProgressBar>,
    done: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Progress {
    /// Progress over `total` runs of `what`, `already` of them done.
    pub fn new(what: &'static str, total: u64, already: u64) -> Self {
        let done = Arc::new(AtomicU64::new(already));
        let stop = Arc::new(AtomicBool::new(false));
        if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar.inc(already);
            return Self {
                bar: Some(bar),
                done,
                stop,
                thread: None,
            };
        }
        let thread = {
            let (done, stop) = (done.clone(), stop.clone());
            std::thread::spawn(move || {
                let start = Instant::now();
                let tick = Duration::from_millis(100);
                let mut next = Duration::from_secs(PROGRESS_INTERVAL_S);
                while !stop.load(Ordering::SeqCst) {
                    std::thread::sleep(tick);
                    let elapsed = start.elapsed();
                    if elapsed < next {
                        continue;
                    }
                    next += Duration::from_secs(PROGRESS_INTERVAL_S);
                    let d = done.load(Ordering::SeqCst);
                    let new = d.saturating_sub(already);
                    let left = if new == 0 {
                        String::new()
                    } else {
                        let per = elapsed.as_secs_f64() / new as f64;
                        format!(
                            ", about {} left",
                            duration_text(per * total.saturating_sub(d) as f64)
                        )
                    };
                    eprintln!(
                        "sinsrot: {what}: {d}/{total} runs done, {} elapsed{left}",
                        duration_text(elapsed.as_secs_f64())
                    );
                }
            })
        };
        Self {
            bar: None,
            done,
            stop,
            thread: Some(thread),
        }
    }

    /// `n` more runs done.
    pub fn inc(&self, n: u64) {
        self.done.fetch_add(n, Ordering::SeqCst);
        if let Some(b) = &self.bar {
            b.inc(n);
        }
    }

    /// The runs done so far.
    pub fn done(&self) -> u64 {
        self.done.load(Ordering::SeqCst)
    }

    /// Removes the bar, or stops the lines.
    pub fn finish(mut self) {
        self.end();
    }

    fn end(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.end();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn work(runs: usize, hours: f64) -> Work {
        Work {
            what: "sweep",
            runs,
            run_s: hours * 3600.0,
            wall_per_sim_s: 1e-3,
            slice_s: 10.0,
            threads: 4,
        }
    }

    /// The thresholds are strict: 1,000 runs and 1,000 run-hours start without `--yes`;
    /// the estimate divides the work among the threads (1e-3 s per simulated s × 3.6e6 s /
    /// 4 threads = 900 s).
    #[test]
    fn thresholds_and_estimate() {
        assert!(!work(1000, 1000.0).needs_yes());
        assert!(work(1001, 1.0).needs_yes());
        assert!(work(10, 1000.5).needs_yes());
        assert!((work(1000, 1000.0).estimate_s() - 900.0).abs() < 1e-9);
        assert!(work(2, 1.0)
            .line()
            .contains("2 runs, 1.0 simulated run-hours"));
        assert_eq!(duration_text(30.0), "30 s");
        assert_eq!(duration_text(7200.0), "2.0 h");
        assert!(is_timing_line(&format!("sinsrot: {}", work(3, 1.0).line())));
        assert!(is_timing_line(
            "sinsrot: sweep: 12/6000 runs done, 10 s elapsed, about 1.2 h left"
        ));
        assert!(!is_timing_line("sinsrot: sweep: bad value"));
        assert!(!is_timing_line(
            "sweep: 2 runs, 1 simulated run-hours, about 1 s of wall time"
        ));
    }
}
