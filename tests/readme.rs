//! The commands README.md, scenarios/README.md and every `docs/*.md` show, run with the binary
//! of this build and compared with the output they show, byte for byte.
//!
//! A shown command is a line `$ sinsrot …` inside a fenced block; its output is the block's
//! lines after it up to the next `$ ` line or the end of the block. A shown line that is
//! exactly `…` stands for any number of printed lines: the shown lines before it must be the
//! first lines printed, those after it the last (at most one `…` per output). Each command
//! runs in its own fresh scratch directory, so `--out` paths and default output directories
//! of different commands do not collide; stdout and stderr go to one file, so the comparison
//! sees them interleaved as a terminal shows them. A command shown on several pages (the
//! README's short form of a docs page's full output) runs once.
//!
//! Nothing shown goes unchecked without a mark the test reads. A fenced block whose info
//! string is `console` holds output that depends on the machine (timings of `$ cargo bench`,
//! `$ bash scripts/…`): its `$ ` lines are not run, and a `$ sinsrot` line may not stand in
//! one. Anywhere else a `$ ` line must be a `$ sinsrot` command, and a block line that starts
//! `sinsrot ` without the `$ ` is refused: a command shown must be run. A command too long for
//! the suite is shown in a short form instead (`--set duration_s=600`, `--duration 600`).
//!
//! Files a command reads come from the repository or from the README itself: a relative path
//! that names a file of the repository (`scenarios/land.toml`) is copied to the same path in
//! the scratch directory, and a bare `NAME.toml` is the text of a ```toml block earlier in the
//! same README whose preceding prose names it in backticks (`` `rec.toml` ``). The shown
//! output decides the exit status: a single line `sinsrot: …` is an error example (bad
//! input, which the project answers with status 2), anything else must exit 0.
//!
//! The lines whose numbers depend on the machine's speed, the announcement of big work
//! (`sinsrot: sweep: 2 runs, …, about 3 s of wall time …`) and the plain progress lines
//! (`sins_cli::work::is_timing_line`), are left out of what is compared.

use std::path::{Path, PathBuf};

use sinsrot_workspace::{scratch_dir, sinsrot_bin};

/// A command shown in a README with the output shown under it.
struct Shown {
    /// The README, relative to the repository root.
    file: &'static str,
    /// 1-based line of the `$ ` line.
    line: usize,
    /// The command line after `$ `.
    command: String,
    /// The lines shown after the command.
    output: Vec<String>,
    /// The ```toml blocks named before this command in the same README: (name, text).
    files: Vec<(String, String)>,
}

fn repo_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The last backtick span of `prose` that is a bare file name ending in `.toml` (no path,
/// no spaces): the name the text gives the ```toml block after it.
fn named_toml(prose: &str) -> Option<String> {
    prose
        .split('`')
        .skip(1)
        .step_by(2)
        .filter(|s| s.ends_with(".toml") && s.len() > 5 && !s.contains(['/', ' ', '\\', '\n']))
        .last()
        .map(str::to_owned)
}

/// Every `$ sinsrot` command of `file` with its shown output and the named files before it;
/// panics, naming the line, on a command shown in a way this test would not run (module doc).
fn shown_commands(file: &'static str, text: &str) -> Vec<Shown> {
    let mut shown: Vec<Shown> = Vec::new();
    let mut files: Vec<(String, String)> = Vec::new();
    // The prose since the last fence, to name the next ```toml block.
    let mut prose = String::new();
    // Inside a block: its info string and, for a toml block, its name and text.
    let mut block: Option<(String, Option<String>, String)> = None;
    // Whether the last `$ ` line of the open block was a checked command (its output follows).
    let mut collecting = false;
    for (i, line) in text.lines().enumerate() {
        let number = i + 1;
        if let Some(info) = line.strip_prefix("```") {
            match block.take() {
                None => {
                    let info = info.trim().to_owned();
                    let name = if info == "toml" {
                        named_toml(&prose)
                    } else {
                        None
                    };
                    block = Some((info, name, String::new()));
                }
                Some((_, name, body)) => {
                    if let Some(name) = name {
                        // A later block of the same name replaces the earlier one.
                        files.retain(|(n, _)| *n != name);
                        files.push((name, body));
                    }
                    prose.clear();
                }
            }
            collecting = false;
            continue;
        }
        let Some((_, _, body)) = block.as_mut() else {
            prose.push_str(line);
            prose.push('\n');
            continue;
        };
        body.push_str(line);
        body.push('\n');
        let console = block.as_ref().is_some_and(|(info, _, _)| info == "console");
        if line.starts_with("sinsrot ") {
            panic!(
                "{file}:{number}: a sinsrot command without `$ ` and its output; show it as \
                 `$ {line}` with what it prints, so that the suite runs it"
            );
        }
        if let Some(command) = line.strip_prefix("$ ") {
            let sinsrot = command.starts_with("sinsrot ");
            assert!(
                !(console && sinsrot),
                "{file}:{number}: `$ {command}` in a ```console block, whose commands are not \
                 run; show it in a ```text block"
            );
            assert!(
                console || sinsrot,
                "{file}:{number}: `$ {command}` is not a sinsrot command; output that depends on \
                 the machine goes in a ```console block"
            );
            collecting = sinsrot;
            if collecting {
                shown.push(Shown {
                    file,
                    line: number,
                    command: command.to_owned(),
                    output: Vec::new(),
                    files: files.clone(),
                });
            }
        } else if collecting {
            shown
                .last_mut()
                .expect("collecting follows a command")
                .output
                .push(line.to_owned());
        }
    }
    assert!(block.is_none(), "{file}: a fenced block is not closed");
    shown
}

/// Splits a command line as a POSIX shell would for words and quotes alone: blanks separate
/// words, '…' is literal, "…" takes `\"`, `\\`, `\$` and `` \` `` as escapes, a backslash
/// outside quotes escapes the next character. The README shows no pipes, redirections,
/// variables or globs; one of those unquoted is an error here rather than a silent misreading.
fn split_words(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word = String::new();
    // A word has begun (`''` is an empty word, which a blank-only check would lose).
    let mut started = false;
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' => {
                if started {
                    words.push(std::mem::take(&mut word));
                    started = false;
                }
            }
            '\'' => {
                started = true;
                loop {
                    match chars.next() {
                        Some('\'') => break,
                        Some(c) => word.push(c),
                        None => return Err("unterminated '…'".into()),
                    }
                }
            }
            '"' => {
                started = true;
                loop {
                    match chars.next() {
                        Some('"') => break,
                        Some('\\') => match chars.next() {
                            Some(c @ ('"' | '\\' | '$' | '`')) => word.push(c),
                            Some(c) => {
                                word.push('\\');
                                word.push(c);
                            }
                            None => return Err("unterminated \"…\"".into()),
                        },
                        Some(c @ ('$' | '`')) => {
                            return Err(format!("unsupported {c} inside \"…\""));
                        }
                        Some(c) => word.push(c),
                        None => return Err("unterminated \"…\"".into()),
                    }
                }
            }
            '\\' => {
                started = true;
                match chars.next() {
                    Some(c) => word.push(c),
                    None => return Err("a trailing backslash".into()),
                }
            }
            '|' | '&' | ';' | '<' | '>' | '$' | '`' | '*' | '?' | '(' | ')' | '#' | '~' => {
                return Err(format!("unquoted {c:?}: not a plain command line"));
            }
            c => {
                started = true;
                word.push(c);
            }
        }
    }
    if started {
        words.push(word);
    }
    Ok(words)
}

/// A unified-diff-like listing of `shown` (the README's lines, the first at README line
/// `first_line`) against `actual`, with two lines of context around each change.
fn diff(file: &str, first_line: usize, shown: &[String], actual: &[String]) -> String {
    // Longest common subsequence by dynamic programming: the outputs are tens of lines.
    let (n, m) = (shown.len(), actual.len());
    let mut lcs = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[i][j] = if shown[i] == actual[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    // The edit script: (' ' | '-' | '+', README index of the line or of the next shown line, text).
    let mut ops: Vec<(char, usize, &str)> = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < n || j < m {
        if i < n && j < m && shown[i] == actual[j] {
            ops.push((' ', i, &shown[i]));
            i += 1;
            j += 1;
        } else if i < n && (j == m || lcs[i + 1][j] >= lcs[i][j + 1]) {
            // A changed line reads as `-` shown then `+` printed, as diff -u lists it.
            ops.push(('-', i, &shown[i]));
            i += 1;
        } else {
            ops.push(('+', i, &actual[j]));
            j += 1;
        }
    }
    const CONTEXT: usize = 2;
    let changed: Vec<usize> = (0..ops.len()).filter(|&k| ops[k].0 != ' ').collect();
    let mut out = String::new();
    let mut k = 0;
    while k < changed.len() {
        // Merge changes whose context windows touch into one hunk.
        let start = changed[k].saturating_sub(CONTEXT);
        let mut end = changed[k];
        while k + 1 < changed.len() && changed[k + 1] <= end + 2 * CONTEXT + 1 {
            k += 1;
            end = changed[k];
        }
        let end = (end + CONTEXT).min(ops.len() - 1);
        out.push_str(&format!("@@ {file}:{} @@\n", first_line + ops[start].1));
        for &(tag, _, text) in &ops[start..=end] {
            out.push_str(&format!("{tag}{text}\n"));
        }
        k += 1;
    }
    out
}

/// The line that stands for any number of printed lines.
const ELISION: &str = "…";

/// Whether `printed` is what `shown` shows: equal line for line, or, with one `…` line,
/// starting with the shown lines before it and ending with those after it (none of the
/// printed lines counted twice). `Err` for more than one `…`, which this test does not read.
fn output_matches(shown: &[String], printed: &[String]) -> Result<bool, String> {
    let cuts: Vec<usize> = (0..shown.len()).filter(|&i| shown[i] == ELISION).collect();
    match cuts[..] {
        [] => Ok(shown == printed),
        [cut] => {
            let (head, tail) = (&shown[..cut], &shown[cut + 1..]);
            Ok(head.len() + tail.len() <= printed.len()
                && printed.starts_with(head)
                && printed.ends_with(tail))
        }
        _ => Err(format!(
            "{} lines `{ELISION}` in one output; at most one stands for the lines left out",
            cuts.len()
        )),
    }
}

/// What one run of a command printed: (exit status, stdout and stderr interleaved, the
/// directory it ran in).
type Printed = (i32, String, PathBuf);

/// Runs `shown` in a fresh scratch directory with the files it names.
fn run_shown(shown: &Shown, args: &[String]) -> Result<Printed, String> {
    let at = format!("{}:{}", shown.file, shown.line);
    let stem = shown.file.trim_end_matches(".md").replace('/', "-");
    let dir = scratch_dir(&format!("readme-{stem}-{}", shown.line));
    for arg in &args[1..] {
        // `--flag=PATH` names a file as well as `--flag PATH`.
        let path = arg.rsplit_once('=').map_or(arg.as_str(), |(_, p)| p);
        if let Some((_, text)) = shown.files.iter().find(|(name, _)| name == path) {
            std::fs::write(dir.join(path), text).expect("write a README file");
        } else if Path::new(path).is_relative() && repo_root().join(path).is_file() {
            let to = dir.join(path);
            std::fs::create_dir_all(to.parent().expect("a file's directory")).expect("mkdir");
            std::fs::copy(repo_root().join(path), to).expect("copy a repository file");
        } else if path.ends_with(".toml") {
            return Err(format!(
                "{at}: `{path}` is neither a file of the repository nor a ```toml block \
                 that the text before it in {} names in backticks",
                shown.file
            ));
        }
    }
    // One file for both streams: each write lands at the shared end, in the order made.
    let log: PathBuf = dir.with_extension("log");
    let sink = std::fs::File::create(&log).expect("create the output file");
    let status = std::process::Command::new(sinsrot_bin())
        .args(&args[1..])
        .current_dir(&dir)
        .stdin(std::process::Stdio::null())
        .stdout(sink.try_clone().expect("clone the output file"))
        .stderr(sink)
        .status()
        .expect("run sinsrot");
    let printed = std::fs::read_to_string(&log).expect("read the output file");
    // Without the lines that depend on the machine's speed (see the module doc).
    let printed: String = printed
        .split_inclusive('\n')
        .filter(|l| !sins_cli::work::is_timing_line(l.trim_end_matches('\n')))
        .collect();
    Ok((status.code().unwrap_or(-1), printed, dir))
}

/// The runs made so far, by command line and the text of the README files it names: a
/// command shown twice (the README's short form, a page's full output) runs once.
type Runs = std::collections::HashMap<(String, Vec<(String, String)>), Printed>;

/// Runs one shown command (or takes its earlier run from `runs`); `Err` describes how it
/// differs from what the page shows.
fn check(shown: &Shown, runs: &mut Runs) -> Result<(), String> {
    let at = format!("{}:{}", shown.file, shown.line);
    let args = split_words(&shown.command).map_err(|e| format!("{at}: {e}"))?;
    // Only the named files the command reads make it a different run.
    let named: Vec<(String, String)> = shown
        .files
        .iter()
        .filter(|(name, _)| {
            args.iter()
                .any(|a| a == name || a.ends_with(&format!("={name}")))
        })
        .cloned()
        .collect();
    let key = (shown.command.clone(), named);
    let (code, printed, dir) = match runs.get(&key) {
        Some(done) => done.clone(),
        None => {
            let done = run_shown(shown, &args)?;
            runs.insert(key, done.clone());
            done
        }
    };

    let mut problems = Vec::new();
    let error_example = shown.output.len() == 1 && shown.output[0].starts_with("sinsrot: ");
    let expected_code = if error_example { 2 } else { 0 };
    if code != expected_code {
        problems.push(format!(
            "exit status {code}, expected {expected_code} ({})",
            if error_example {
                "the README shows an error line"
            } else {
                "the README shows a successful run"
            }
        ));
    }
    let mut expected = shown.output.join("\n");
    // `expected` is the unelided output; with a `…` only `output_matches` decides.
    if !shown.output.is_empty() {
        expected.push('\n');
    }
    let actual: Vec<String> = printed.lines().map(str::to_owned).collect();
    // Lines end in `\n` alone, the last one included, as the shown block implies.
    let line_ends_agree = printed.is_empty() || printed.ends_with('\n') && !printed.contains('\r');
    let elided = shown.output.iter().any(|l| l == ELISION);
    let agrees = output_matches(&shown.output, &actual).map_err(|e| format!("{at}: {e}"))?;
    if !agrees || !line_ends_agree || (!elided && printed != expected) {
        let listing = if agrees {
            // Same lines, different line ends (a missing final newline, a `\r`).
            format!("the lines agree, the line ends do not: printed {printed:?}\n")
        } else if elided {
            // The shown lines against the printed lines they stand for: the head against the
            // first lines, `…`, the tail against the last lines.
            let cut = shown
                .output
                .iter()
                .position(|l| l == ELISION)
                .expect("elided");
            let tail = shown.output.len() - cut - 1;
            let mut stood_for: Vec<String> = actual.iter().take(cut).cloned().collect();
            stood_for.push(ELISION.to_owned());
            stood_for.extend(
                actual
                    .iter()
                    .skip(actual.len().saturating_sub(tail).max(cut))
                    .cloned(),
            );
            format!(
                "printed {} lines; the shown head and tail against the printed ones:\n{}",
                actual.len(),
                diff(shown.file, shown.line + 1, &shown.output, &stood_for)
            )
        } else {
            diff(shown.file, shown.line + 1, &shown.output, &actual)
        };
        problems.push(format!(
            "the output differs (- shown in the README, + printed):\n--- {}\n+++ sinsrot \
             (in {})\n{listing}",
            shown.file,
            dir.display()
        ));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{at}: $ {}\n{}",
            shown.command,
            problems.join("\n")
        ))
    }
}

/// Checks every shown command of `files` (all of them, then one failure listing each
/// mismatch); `at_least` is how many they show together today.
fn check_files(files: &[&'static str], at_least: usize) {
    let mut shown = Vec::new();
    for &file in files {
        let text = std::fs::read_to_string(repo_root().join(file)).expect("read the page");
        shown.extend(shown_commands(file, &text));
    }
    // A parser that finds nothing would pass every page: the files show this many today.
    assert!(
        shown.len() >= at_least,
        "{files:?}: found {} `$ sinsrot` commands in fenced blocks, expected at least {at_least}",
        shown.len()
    );
    let mut runs = Runs::new();
    let failures: Vec<String> = shown
        .iter()
        .filter_map(|s| check(s, &mut runs).err())
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} commands shown in {files:?} do not print what they show (re-run them with \
         target/release/sinsrot and paste the real output):\n\n{}",
        failures.len(),
        shown.len(),
        failures.join("\n")
    );
}

/// Every `docs/*.md`, by name, leaked so that a `Shown` can hold it like a literal.
fn docs_pages() -> Vec<&'static str> {
    let mut pages: Vec<&'static str> = std::fs::read_dir(repo_root().join("docs"))
        .expect("read docs/")
        .map(|e| {
            e.expect("a docs/ entry")
                .file_name()
                .into_string()
                .expect("UTF-8 name")
        })
        .filter(|n| n.ends_with(".md"))
        .map(|n| &*Box::leak(format!("docs/{n}").into_boxed_str()))
        .collect();
    pages.sort_unstable();
    pages
}

#[test]
fn readme_commands_print_what_readme_shows() {
    check_files(&["README.md"], 11);
}

#[test]
fn scenarios_readme_commands_print_what_it_shows() {
    check_files(&["scenarios/README.md"], 11);
}

#[test]
fn docs_commands_print_what_the_pages_show() {
    let pages = docs_pages();
    assert!(pages.len() >= 8, "docs/ holds only {pages:?}");
    check_files(&pages, 11);
}

#[test]
fn words_split_like_a_shell() {
    assert_eq!(
        split_words("sinsrot sweep --vary 'imu.accel.bias_ug=[50,50,50];[500,500,500]' --out o")
            .unwrap(),
        [
            "sinsrot",
            "sweep",
            "--vary",
            "imu.accel.bias_ug=[50,50,50];[500,500,500]",
            "--out",
            "o"
        ]
    );
    assert_eq!(
        split_words(r#"a "b \"c\" d"  e\ f '' x"#).unwrap(),
        ["a", r#"b "c" d"#, "e f", "", "x"]
    );
    assert!(split_words("sinsrot run static | head").is_err());
    assert!(split_words("sinsrot run 'static").is_err());
    assert!(split_words("sinsrot run static > out.txt").is_err());
}

#[test]
fn blocks_commands_outputs_and_named_files_are_found() {
    let text = "\
Prose naming `--scheme-file STEPS.toml` and then `a.toml`:

```toml
x = 1
```

```toml
unnamed = true
```

```text
$ sinsrot run static --scheme-file a.toml
line one
$ sinsrot sweep --gyro -1
sinsrot: bad
```

```console
$ cargo bench
not sinsrot's
```
";
    let shown = shown_commands("T.md", text);
    assert_eq!(shown.len(), 2);
    assert_eq!(
        (shown[0].line, shown[0].command.as_str()),
        (12, "sinsrot run static --scheme-file a.toml")
    );
    assert_eq!(shown[0].output, ["line one"]);
    assert_eq!(
        shown[0].files,
        [("a.toml".to_owned(), "x = 1\n".to_owned())]
    );
    assert_eq!(shown[1].output, ["sinsrot: bad"]);
}

/// Whether `shown_commands` refuses `text` (it panics, naming the line).
fn refused(text: &str) -> bool {
    let text = text.to_owned();
    std::panic::catch_unwind(move || shown_commands("T.md", &text)).is_err()
}

#[test]
fn commands_the_test_would_not_run_are_refused() {
    // A command without `$ ` and output, in any block.
    assert!(refused("```sh\nsinsrot run static\n```\n"));
    // Another tool's command outside a ```console block.
    assert!(refused("```text\n$ cargo bench\nx\n```\n"));
    // A sinsrot command where the test would not run it.
    assert!(refused("```console\n$ sinsrot run static\nx\n```\n"));
    // What is allowed.
    assert!(!refused("```console\n$ bash scripts/speed.sh\nx\n```\n"));
    assert!(!refused(
        "```text\n$ sinsrot run static\n```\n`sinsrot run static` in prose\n"
    ));
}

#[test]
fn an_elided_output_matches_its_head_and_tail() {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let printed = s(&["a", "b", "c", "d", "e"]);
    let ok = |shown: &[&str]| output_matches(&s(shown), &printed).unwrap();
    assert!(ok(&["a", "b", "c", "d", "e"]));
    assert!(ok(&["a", "…", "e"]));
    assert!(ok(&["a", "b", "…"]));
    assert!(ok(&["…", "d", "e"]));
    assert!(ok(&["…"]));
    // `…` may stand for no line at all.
    assert!(ok(&["a", "b", "c", "…", "d", "e"]));
    // A changed head or tail, lines out of order, a printed line counted twice.
    assert!(!ok(&["a", "X", "…", "e"]));
    assert!(!ok(&["a", "…", "X"]));
    assert!(!ok(&["b", "…", "e"]));
    assert!(!ok(&["a", "b", "c", "d", "…", "d", "e"]));
    // Without `…` every line counts.
    assert!(!ok(&["a", "b", "c", "d"]));
    assert!(output_matches(&s(&["a", "…", "c", "…"]), &printed).is_err());
}

#[test]
fn a_stale_command_or_output_fails() {
    let shown = |command: &str, output: &[&str]| Shown {
        file: "T.md",
        line: 1,
        command: command.to_owned(),
        output: output.iter().map(|x| x.to_string()).collect(),
        files: Vec::new(),
    };
    let error = "sinsrot: invalid value '-1' for '--gyro <LIST>': -1 is outside [0, 3600] °/h \
                 (a gyro grade is a non-negative bias)";
    let mut runs = Runs::new();
    assert_eq!(
        check(&shown("sinsrot sweep --gyro -1", &[error]), &mut runs),
        Ok(())
    );
    // The same command with an output that is not the real one, in full or elided.
    let stale = check(
        &shown("sinsrot sweep --gyro -1", &["sinsrot: old text"]),
        &mut runs,
    );
    assert!(
        stale
            .as_ref()
            .is_err_and(|e| e.contains("-sinsrot: old text")),
        "{stale:?}"
    );
    assert!(check(
        &shown("sinsrot sweep --gyro -1", &["sinsrot: …"]),
        &mut runs
    )
    .is_err());
    // A stale command: a flag the binary no longer has fails on its exit status and output.
    let gone = check(&shown("sinsrot sweep --no-such-flag", &["…"]), &mut runs);
    assert!(
        gone.as_ref()
            .is_err_and(|e| e.contains("exit status 2, expected 0")),
        "{gone:?}"
    );
    // A real run, shown elided.
    let help = shown("sinsrot --version", &["…"]);
    assert_eq!(check(&help, &mut runs), Ok(()));
}

#[test]
fn the_diff_names_the_readme_line() {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let d = diff(
        "R.md",
        10,
        &s(&["a", "b", "c", "d", "e", "f"]),
        &s(&["a", "b", "c", "X", "e", "f"]),
    );
    assert_eq!(d, "@@ R.md:11 @@\n b\n c\n-d\n+X\n e\n f\n");
}
