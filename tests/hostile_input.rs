//! Issue #26: no input may hang the tool or exhaust memory, and big work is announced.
//!
//! Every command that takes a file is given `/dev/zero`, `/dev/urandom`, a FIFO fed by an
//! endless writer and a 100 MB file of valid-looking text. Each must end with exit status 2
//! and one line naming the file, with a peak RSS of at most 64 MiB, measured by the
//! `peak-rss` tool (`wait4` in a small parent of its own). The time is bounded by a watchdog that kills the child
//! after [`TIMEOUT`] and fails the test (generous: the machine may be busy; the bounded
//! reader ends each of these reads within milliseconds).

#![cfg(unix)]

use sinsrot_workspace::{scratch_dir, sinsrot_bin};
use std::ffi::CString;
use std::io::Write;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The watchdog's limit: far above the few milliseconds a bounded read takes, so that a
/// busy machine does not fail the test, and far below "never ends".
const TIMEOUT: Duration = Duration::from_secs(20);
/// The most a command may hold at its peak, KiB (the 64 MiB).
const MAX_RSS_KIB: i64 = 64 * 1024;

/// What a finished child did.
struct Outcome {
    code: i32,
    stderr: String,
    max_rss_kib: i64,
    wall: Duration,
}

/// Runs sinsrot with `args` in `dir` (stdin empty, not a terminal; stderr to a file) under
/// the `peak-rss` tool, killed after `timeout`; its exit status, stderr and peak RSS. Not
/// measured from this process: a child inherits the test binary's peak across `exec`
/// (`tests/support/peak_rss.rs`), which grows with the other tests running beside it.
fn run_measured(dir: &Path, args: &[String], timeout: Duration) -> Outcome {
    let err_path = dir.join(format!("stderr-{}.txt", std::process::id()));
    let mut command = Command::new(env!("CARGO_BIN_EXE_peak-rss"));
    command
        .arg(sinsrot_bin())
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(std::fs::File::create(&err_path).expect("stderr file"));
    // A group of its own, so that the watchdog kills sinsrot with the tool.
    std::os::unix::process::CommandExt::process_group(&mut command, 0);
    let child = command.spawn().expect("run peak-rss");
    let pgid = child.id() as libc::pid_t;
    let done = Arc::new(AtomicBool::new(false));
    let killed = Arc::new(AtomicBool::new(false));
    {
        let (done, killed) = (done.clone(), killed.clone());
        std::thread::spawn(move || {
            let start = Instant::now();
            while start.elapsed() < timeout {
                if done.load(Ordering::SeqCst) {
                    return;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            if !done.load(Ordering::SeqCst) {
                killed.store(true, Ordering::SeqCst);
                // SAFETY: kill(2) on the group led by our child, which is not reaped until
                // wait_with_output below returns (so the id cannot have been reused).
                unsafe { libc::kill(-pgid, libc::SIGKILL) };
            }
        });
    }
    let start = Instant::now();
    let out = child.wait_with_output().expect("wait for peak-rss");
    done.store(true, Ordering::SeqCst);
    let wall = start.elapsed();
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    assert!(
        !killed.load(Ordering::SeqCst),
        "sinsrot {args:?} did not end within {TIMEOUT:?}; stderr: {stderr}"
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let (kib, code) = text.trim().split_once(' ').expect("peak-rss: `KIB STATUS`");
    Outcome {
        code: code.parse().expect("a status"),
        stderr,
        max_rss_kib: kib.parse().expect("a peak in KiB"),
        wall,
    }
}

/// A FIFO at `path` and a thread that writes `head` and then `body` over and over to it
/// until the reader closes it (or the test ends).
fn endless_fifo(path: &Path, head: &'static [u8], body: &'static [u8]) {
    let c = CString::new(path.as_os_str().as_bytes()).expect("path");
    // SAFETY: mkfifo with a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo");
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&path) else {
            return;
        };
        let chunk: Vec<u8> = body.iter().copied().cycle().take(64 * 1024).collect();
        if f.write_all(head).is_err() {
            return;
        }
        // Ends with EPIPE once the reader has closed its end (the test binary ignores
        // SIGPIPE, as every Rust program does).
        while f.write_all(&chunk).is_ok() {}
    });
}

/// A file of `mb` × 10^6 bytes of `line` repeated.
fn big_file(path: &Path, head: &[u8], line: &[u8], mb: usize) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).expect("create"));
    f.write_all(head).expect("write");
    let block: Vec<u8> = line.iter().copied().cycle().take(1 << 20).collect();
    let mut left = mb * 1_000_000 - head.len();
    while left > 0 {
        let n = left.min(block.len());
        f.write_all(&block[..n]).expect("write");
        left -= n;
    }
    f.flush().expect("flush");
}

/// The kind of text a command reads, for its FIFO's and its big file's content.
#[derive(Clone, Copy)]
enum Text {
    Toml,
    Csv,
    Mcap,
}

impl Text {
    /// (first bytes, repeated line): what looks valid enough to be read on.
    fn content(self) -> (&'static [u8], &'static [u8]) {
        match self {
            Text::Toml => (
                b"name = \"hostile\"\n",
                b"# a comment line of a scenario file\n",
            ),
            Text::Csv => (b"ini lat (deg),ini lon (deg)\n", b"1,2,3,4,5,6,7\n"),
            Text::Mcap => (b"\x89MCAP0\r\n", b"\0\0\0\0\0\0\0\0"),
        }
    }
}

/// Every command that takes a file, with `{}` where the file goes, and what it reads.
fn commands() -> Vec<(Vec<&'static str>, Text)> {
    vec![
        (vec!["run", "{}", "--no-mcap", "--out", "o"], Text::Toml),
        (
            vec![
                "run",
                "static",
                "--scheme-file",
                "{}",
                "--no-mcap",
                "--out",
                "o",
            ],
            Text::Toml,
        ),
        (
            vec!["sweep", "--scenario", "{}", "--no-mcap", "--out", "o"],
            Text::Toml,
        ),
        (
            vec![
                "sweep",
                "--motion",
                "static",
                "--scheme-file",
                "{}",
                "--no-mcap",
                "--out",
                "o",
            ],
            Text::Toml,
        ),
        (
            vec![
                "tolerance",
                "{}",
                "--budget",
                "heading_err_deg=0.01",
                "--out",
                "o",
            ],
            Text::Toml,
        ),
        (
            vec![
                "tolerance",
                "static",
                "--set",
                "nav.mode=physical",
                "--scheme-file",
                "{}",
                "--budget",
                "heading_err_deg=0.01",
                "--out",
                "o",
            ],
            Text::Toml,
        ),
        (vec!["budget", "{}", "--out", "o"], Text::Toml),
        (
            vec!["budget", "static", "--scheme-file", "{}", "--out", "o"],
            Text::Toml,
        ),
        (
            vec!["compare-schemes", "--scheme-file", "{}", "--out", "o"],
            Text::Toml,
        ),
        (vec!["import-motion", "{}"], Text::Csv),
        (vec!["plot", "{}", "--out", "p"], Text::Mcap),
    ]
}

/// Checks one hostile read: exit 2, one line naming `file`, peak RSS within the limit.
fn check(o: &Outcome, what: &str, file: &Path) {
    assert_eq!(o.code, 2, "{what}: exit {} (stderr: {})", o.code, o.stderr);
    let lines: Vec<&str> = o
        .stderr
        .lines()
        .filter(|l| !l.starts_with("sinsrot: note: waiting") && !sins_cli::work::is_timing_line(l))
        .collect();
    assert_eq!(
        lines.len(),
        1,
        "{what}: expected one line, got {:?}",
        o.stderr
    );
    let name = file.file_name().unwrap().to_string_lossy();
    assert!(
        lines[0].contains(&*name),
        "{what}: the message does not name the file: {}",
        lines[0]
    );
    assert!(
        o.max_rss_kib <= MAX_RSS_KIB,
        "{what}: peak RSS {} KiB > {MAX_RSS_KIB} KiB",
        o.max_rss_kib
    );
}

fn with_file(args: &[&str], file: &Path) -> Vec<String> {
    args.iter()
        .map(|a| {
            if *a == "{}" {
                file.display().to_string()
            } else {
                (*a).to_string()
            }
        })
        .collect()
}

/// Devices are refused by type, before anything is read: the message says what they are,
/// names the limit, and the command holds nothing.
#[test]
fn devices_are_refused_by_every_command() {
    let d = scratch_dir("hostile_devices");
    for dev in ["/dev/zero", "/dev/urandom"] {
        for (args, _) in commands() {
            let a = with_file(&args, Path::new(dev));
            let o = run_measured(&d, &a, TIMEOUT);
            let what = format!("sinsrot {}", a.join(" "));
            check(&o, &what, Path::new(dev));
            assert!(
                o.stderr.contains("a character device"),
                "{what}: {}",
                o.stderr
            );
            assert!(
                o.stderr.contains("MAX_"),
                "{what}: no limit named: {}",
                o.stderr
            );
        }
    }
}

/// A FIFO fed forever ends the read once it passes the cap of its kind (4 MiB for text,
/// 32 MiB for an MCAP log from a pipe), with the limit and `--max-input-mib` named.
#[test]
fn an_endless_fifo_is_cut_at_the_cap_by_every_command() {
    let d = scratch_dir("hostile_fifo");
    for (k, (args, text)) in commands().into_iter().enumerate() {
        let fifo = d.join(format!("endless-{k}"));
        let (head, body) = text.content();
        endless_fifo(&fifo, head, body);
        let a = with_file(&args, &fifo);
        let o = run_measured(&d, &a, TIMEOUT);
        let what = format!("sinsrot {} ({:?})", a.join(" "), o.wall);
        check(&o, &what, &fifo);
        assert!(o.stderr.contains("--max-input-mib"), "{what}: {}", o.stderr);
        assert!(
            o.stderr.contains("more than the limit of"),
            "{what}: {}",
            o.stderr
        );
    }
}

/// A 100 MB regular file of valid-looking text is refused by its length (an MCAP command
/// by its first bytes, which are not the MCAP magic), without being read.
#[test]
fn a_100_mb_file_is_refused_by_every_command() {
    let d = scratch_dir("hostile_big");
    let toml = d.join("big.toml");
    let (h, l) = Text::Toml.content();
    big_file(&toml, h, l, 100);
    let csv = d.join("big.csv");
    let (h, l) = Text::Csv.content();
    big_file(&csv, h, l, 100);
    for (args, text) in commands() {
        let file = match text {
            Text::Csv => &csv,
            _ => &toml,
        };
        let a = with_file(&args, file);
        let o = run_measured(&d, &a, TIMEOUT);
        let what = format!("sinsrot {} ({:?})", a.join(" "), o.wall);
        check(&o, &what, file);
    }
    let _ = std::fs::remove_file(&toml);
    let _ = std::fs::remove_file(&csv);
}

/// `sweep --resume` reads back its row files: one replaced by a device, an endless FIFO or
/// a 100 MB file is refused the same way.
#[test]
fn resume_rows_are_read_bounded() {
    let d = scratch_dir("hostile_resume");
    let sweep = [
        "sweep",
        "--motion",
        "static",
        "--gyro",
        "0.1",
        "--duration",
        "2",
        "--no-mcap",
        "--out",
        "s",
    ];
    let a: Vec<String> = sweep.iter().map(|s| s.to_string()).collect();
    let o = run_measured(&d, &a, TIMEOUT);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let runs = d.join("s/runs");
    let row: PathBuf = std::fs::read_dir(&runs)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "json"))
        .expect("a row file");
    let mut resume = a.clone();
    resume.push("--resume".into());
    for case in ["zero", "fifo", "big"] {
        let _ = std::fs::remove_file(&row);
        match case {
            "zero" => std::os::unix::fs::symlink("/dev/zero", &row).unwrap(),
            "fifo" => endless_fifo(&row, b"{", b" "),
            _ => big_file(&row, b"{", b" ", 100),
        }
        let o = run_measured(&d, &resume, TIMEOUT);
        check(&o, &format!("sweep --resume with a {case} row"), &row);
    }
    let _ = std::fs::remove_file(&row);
}

/// A scenario through process substitution is read like the file: the same summary.
#[test]
fn a_scenario_through_process_substitution_gives_the_files_summary() {
    let d = scratch_dir("hostile_pipe");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/static.toml");
    let bin = sinsrot_bin();
    let run = |from: &str, out: &str| {
        let script = format!(
            "exec '{}' run {from} --set duration_s=120 --no-mcap --out {out}",
            bin.display()
        );
        let o = Command::new("bash")
            .args(["-c", &script])
            .current_dir(&d)
            .stdin(Stdio::null())
            .output()
            .expect("bash");
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read_to_string(d.join(out).join("summary.csv")).expect("summary.csv")
    };
    let file = run(&format!("'{}'", scenario.display()), "file");
    let piped = run(&format!("<(cat '{}')", scenario.display()), "pipe");
    // The run's id and label (the first two columns) come from the file's stem: `static`
    // for the file, the pipe's descriptor number for `<(…)`; every other column is the same.
    let numbers = |csv: &str| -> Vec<String> {
        csv.lines()
            .map(|l| l.split(',').skip(2).collect::<Vec<_>>().join(","))
            .collect()
    };
    assert_eq!(numbers(&file), numbers(&piped));
    assert!(file.lines().count() >= 2);
}

/// The 2,000-value sweep announces its runs and an estimate and, without `--yes` and
/// without a terminal, stops before the first run with exit 2; with `--yes` it runs and
/// prints plain progress lines to a stderr that is not a terminal.
#[test]
fn a_big_sweep_is_announced_and_needs_yes() {
    let d = scratch_dir("hostile_big_sweep");
    let gyro: Vec<String> = (1..=2000)
        .map(|i| format!("{}", i as f64 / 1000.0))
        .collect();
    let gyro = gyro.join(",");
    let mut args: Vec<String> = ["sweep", "--gyro", &gyro, "--tilt", "1,2,3", "--no-mcap"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    args.extend(["--out".into(), "no".into()]);
    let o = run_measured(&d, &args, Duration::from_secs(120));
    assert_eq!(o.code, 2, "{}", o.stderr);
    // 2,000 grades × the 3 shipped motions × 1 tilt = 6,000 runs of 1 h each.
    assert!(
        o.stderr
            .contains("sweep: 6000 runs, 6000 simulated run-hours, about "),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("of wall time"), "{}", o.stderr);
    assert!(
        o.stderr.contains("--yes") && o.stderr.contains("1000 runs"),
        "{}",
        o.stderr
    );
    assert!(
        !d.join("no").exists(),
        "the refused sweep made its output directory"
    );

    // With --yes it runs (30 s runs: quick, yet long enough in all for a progress line
    // after 5 s) and reports progress in plain lines.
    let mut yes = args.clone();
    yes.truncate(yes.len() - 2);
    yes.extend(
        ["--duration", "30", "--jobs", "1", "--yes", "--out", "yes"]
            .iter()
            .map(|s| s.to_string()),
    );
    let err = d.join("yes-stderr.txt");
    let mut child = Command::new(sinsrot_bin())
        .args(&yes)
        .current_dir(&d)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let progress = loop {
        let text = std::fs::read_to_string(&err).unwrap_or_default();
        if let Some(l) = text.lines().find(|l| l.contains(" runs done, ")) {
            break Some(l.to_string());
        }
        if child.try_wait().unwrap().is_some() || start.elapsed() > Duration::from_secs(300) {
            break None;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let _ = child.kill();
    let _ = child.wait();
    let text = std::fs::read_to_string(&err).unwrap_or_default();
    // 6,000 runs × 30 s = 50 run-hours.
    assert!(
        text.contains("sweep: 6000 runs, 50.0 simulated run-hours"),
        "{text}"
    );
    let line = progress.unwrap_or_else(|| panic!("no progress line: {text}"));
    // `sinsrot: sweep: D/6000 runs done, …` with D > 0: runs were done.
    let done: u64 = line
        .trim_start_matches("sinsrot: sweep: ")
        .split('/')
        .next()
        .and_then(|d| d.parse().ok())
        .unwrap_or_else(|| panic!("not a progress line: {line}"));
    assert!(line.contains("/6000 runs done"), "{line}");
    assert!(done > 0, "{line}");
    assert!(!text.contains('\r'), "a bar was drawn to a file: {text:?}");
}
