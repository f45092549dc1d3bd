//! Writing results: files that appear whole, the output directory rule, standard output;
//! the CSV and JSON summary tables are [`tables`]'s.
//!
//! Every file the CLI writes (summaries, the Table-1 report, figures, MCAP logs) goes through
//! [`AtomicFile`]: it is written under a temporary name in the same directory and renamed
//! once complete, so that a file under its final name is always a complete one, and a write
//! that fails or is interrupted leaves nothing behind.

use crate::error::CliError;
use std::fs;
use std::io::Write;
use std::path::Path;

pub use sins_mcap::{tmp_path, AtomicFile, WritebackFile, WRITEBACK_BYTES};

pub mod tables;
pub use tables::{aligned, csv, json_text, row_from_json, row_json};

/// Writes `bytes` to `path` through an [`AtomicFile`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let (guard, mut file) = AtomicFile::create(path)?;
    file.write_all(bytes)
        .map_err(|e| CliError::write(path, &e))?;
    Ok(guard.commit(file)?)
}

/// How an existing output directory is treated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// Refuse a non-empty directory (a command with `--force` only).
    Refuse,
    /// Refuse it, and say that `--resume` continues it (sweep, reproduce).
    RefuseResumable,
    /// Write into it anyway (`--force`).
    Overwrite,
    /// Keep what is there and add to it (`--resume`).
    Resume,
}

/// Creates `dir` (and parents); a non-empty directory is refused unless `existing` says so.
pub fn prepare_dir(dir: &Path, existing: Existing) -> Result<(), CliError> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(CliError::usage(format!(
                "--out `{}`: exists and is not a directory",
                dir.display()
            )));
        }
        let non_empty = fs::read_dir(dir)
            .map_err(|e| CliError::read(dir, &e))?
            .next()
            .is_some();
        let resume = match existing {
            Existing::Refuse => Some(""),
            Existing::RefuseResumable => Some(", or --resume to continue it"),
            Existing::Overwrite | Existing::Resume => None,
        };
        if let (true, Some(resume)) = (non_empty, resume) {
            return Err(CliError::usage(format!(
                "--out `{}`: directory is not empty; allowed: an empty or new directory, or --force to overwrite{resume}",
                dir.display()
            )));
        }
    }
    fs::create_dir_all(dir).map_err(|e| CliError::write(dir, &e))
}

/// Writes `text` to standard output. A closed pipe (`sinsrot run … | head`) is the reader's
/// choice to stop reading, not a failure: the rest is dropped quietly, as a Unix tool does, and
/// the command's files are written all the same. (Rust's `print!` panics there instead.) Any
/// other write error is a failure (exit status 1).
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::failure(format!(
            "cannot write to standard output: {e}"
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atomic_write_leaves_the_whole_file_or_nothing() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("summary.csv");
        write_atomic(&path, b"a,b\n").expect("written");
        assert_eq!(fs::read(&path).expect("read"), b"a,b\n");
        write_atomic(&path, b"c\n").expect("replaced");
        assert_eq!(fs::read(&path).expect("read"), b"c\n");
        assert!(!tmp_path(&path).exists());
        // Into a missing directory: an error naming the file, nothing left.
        let missing = dir.path().join("no/such/summary.csv");
        let e = write_atomic(&missing, b"x").expect_err("no directory");
        assert_eq!(e.code, crate::error::EXIT_FAILURE);
        assert!(e.message.contains("summary.csv"), "{}", e.message);
        // Dropped before the commit: the temporary file goes.
        let other = dir.path().join("fig.svg");
        {
            let (guard, mut file) = AtomicFile::create(&other).expect("created");
            file.write_all(b"<svg").expect("written");
            assert!(tmp_path(&other).is_file());
            assert_eq!(guard.path(), other);
        }
        assert!(!tmp_path(&other).exists() && !other.exists());
        // A rename that fails (the final name is a non-empty directory) cleans up too.
        let blocked = dir.path().join("blocked");
        fs::create_dir_all(blocked.join("inside")).expect("dir");
        let e = write_atomic(&blocked, b"x").expect_err("cannot replace a directory");
        assert!(e.message.contains("cannot rename"), "{}", e.message);
        assert!(!tmp_path(&blocked).exists());
        let mut names: Vec<String> = fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["blocked", "summary.csv"]);
    }
}
