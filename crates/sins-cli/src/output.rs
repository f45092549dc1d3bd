//! Writing results: atomic files, the output directory rule, CSV and JSON summary tables.

use crate::error::CliError;
use serde_json::{Map, Value};
use sins_core::row::{Cell, Row};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename, so
/// that a file under its final name is always complete.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let tmp = tmp_path(path);
    let mut f = fs::File::create(&tmp).map_err(|e| CliError::write(&tmp, &e))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(|e| CliError::write(&tmp, &e))?;
    drop(f);
    fs::rename(&tmp, path).map_err(|e| CliError::write(path, &e))
}

/// `<path>.tmp`.
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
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

/// CSV text of rows that share their columns (the first row's keys are the header).
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::new();
    if let Some(first) = rows.first() {
        let header: Vec<&str> = first.iter().map(|(k, _)| k.as_str()).collect();
        out.push_str(&header.join(","));
        out.push('\n');
    }
    for row in rows {
        let cells: Vec<String> = row.iter().map(|(_, c)| c.to_csv()).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Pretty JSON text with a trailing newline.
pub fn json_text(v: &Value) -> String {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|_| "null".into());
    s.push('\n');
    s
}
