//! Writing results: files that appear whole, the output directory rule, CSV and JSON summary
//! tables.
//!
//! Every file the CLI writes (summaries, the Table-1 report, figures, MCAP logs) goes through
//! [`AtomicFile`]: it is written under a temporary name in the same directory and renamed
//! once complete, so that a file under its final name is always a complete one, and a write
//! that fails or is interrupted leaves nothing behind.

use crate::error::CliError;
use serde_json::{Map, Value};
use sins_core::row::{Cell, Row};
use std::fs;
use std::io::Write;
use std::path::Path;

pub use sins_mcap::{tmp_path, AtomicFile, WritebackFile, WRITEBACK_BYTES};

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
    /// Refuse a non-empty directory.
    Refuse,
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
        if non_empty && existing == Existing::Refuse {
            return Err(CliError::usage(format!(
                "--out `{}`: directory is not empty; allowed: an empty or new directory, or --force to overwrite, or --resume to continue a sweep",
                dir.display()
            )));
        }
    }
    fs::create_dir_all(dir).map_err(|e| CliError::write(dir, &e))
}

/// A row as a JSON object (keys in row order).
pub fn row_json(row: &[(String, Cell)]) -> Value {
    let mut m = Map::new();
    for (k, c) in row {
        let v = match c {
            Cell::Text(s) => Value::String(s.clone()),
            Cell::Integer(i) => Value::from(*i),
            // JSON has no NaN or infinity: such a statistic is written as null.
            Cell::Number(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        };
        m.insert(k.clone(), v);
    }
    Value::Object(m)
}

/// A row back from its JSON object (for `--resume`), given the column order.
pub fn row_from_json(v: &Value) -> Option<Row> {
    let m = v.as_object()?;
    let mut row = Vec::with_capacity(m.len());
    for (k, x) in m {
        let c = match x {
            Value::String(s) => Cell::Text(s.clone()),
            Value::Number(n) if k == "seed" => Cell::Integer(n.as_u64()?),
            Value::Number(n) => Cell::Number(n.as_f64()?),
            Value::Null => Cell::Number(f64::NAN),
            _ => return None,
        };
        row.push((k.clone(), c));
    }
    Some(Row::from(row))
}

/// CSV text of rows that share their columns (the first row's keys are the header), one
/// record per line ending in `\n`. A field is quoted only where CSV needs it (a comma, a
/// quote, a line break `\n` or `\r`); numbers are written as [`Cell::to_csv`] writes them.
pub fn csv(rows: &[Row]) -> String {
    // Rows of unequal length are written as they are, as before (`flexible`): the header
    // comes from the first row only.
    let mut w = ::csv::WriterBuilder::new()
        .flexible(true)
        .from_writer(Vec::new());
    if let Some(first) = rows.first() {
        // Writing into a Vec cannot fail, and flexible records are never refused.
        let _ = w.write_record(first.iter().map(|(k, _)| k.as_str()));
    }
    for row in rows {
        for (_, c) in row.iter() {
            let _ = match c {
                Cell::Text(s) => w.write_field(s),
                number => w.write_field(number.to_csv()),
            };
        }
        let _ = w.write_record(None::<&[u8]>);
    }
    // into_inner only flushes into the Vec; the fields were UTF-8 and CSV adds only ASCII.
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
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

/// Pretty JSON text with a trailing newline.
pub fn json_text(v: &Value) -> String {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|_| "null".into());
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(cells: &[(&str, Cell)]) -> Row {
        Row::from(
            cells
                .iter()
                .map(|(k, c)| (k.to_string(), c.clone()))
                .collect::<Vec<_>>(),
        )
    }

    #[test]
    fn csv_of_ordinary_rows_is_plain_comma_separated_text() {
        let rows = [
            row(&[
                ("run_id", Cell::Text("static-g0.1".into())),
                ("seed", Cell::Integer(7)),
                ("max_heading_err_deg", Cell::Number(0.2021)),
            ]),
            row(&[
                ("run_id", Cell::Text("land".into())),
                ("seed", Cell::Integer(0)),
                ("max_heading_err_deg", Cell::Number(f64::NAN)),
            ]),
        ];
        assert_eq!(
            csv(&rows),
            "run_id,seed,max_heading_err_deg\nstatic-g0.1,7,0.2021\nland,0,NaN\n"
        );
        assert_eq!(csv(&[]), "");
    }

    #[test]
    fn csv_quotes_what_csv_needs_quoted_and_reads_back() {
        let texts = [
            "a,b",
            "say \"hi\"",
            "two\nlines",
            "carriage\rreturn",
            "plain",
        ];
        let rows: Vec<Row> = texts
            .iter()
            .map(|t| {
                row(&[
                    ("label", Cell::Text(t.to_string())),
                    ("x", Cell::Number(1.5)),
                ])
            })
            .collect();
        let text = csv(&rows);
        assert!(text.contains("\"carriage\rreturn\",1.5\n"), "{text:?}");
        assert!(text.contains("\"say \"\"hi\"\"\",1.5\n"), "{text:?}");
        assert!(text.contains("\nplain,1.5\n"), "{text:?}");
        let mut r = ::csv::Reader::from_reader(text.as_bytes());
        let back: Vec<String> = r
            .records()
            .map(|rec| rec.expect("a record")[0].to_string())
            .collect();
        assert_eq!(back, texts);
    }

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
