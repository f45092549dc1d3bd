//! `--resume`: the finished runs of an interrupted sweep are read back from their row files,
//! and refused when they were made with other settings than this sweep's.

use super::text;
use crate::error::CliError;
use crate::output::row_from_json;
use serde_json::Value;
use sins_core::row::{varied_columns, Row};
use sins_core::sweep::RunSpec;
use std::path::Path;

/// Refuses to resume into rows made with the other `--analytic` setting: the table would mix
/// rows with and without the `pred_` columns.
pub(super) fn check_resumed_rows(
    done: &[Option<Row>],
    analytic: bool,
    runs_dir: &Path,
) -> Result<(), CliError> {
    if let Some(row) = done
        .iter()
        .flatten()
        .find(|r| r.has_prediction() != analytic)
    {
        let id = text(row, "run_id");
        let (was, now) = if analytic {
            ("without", "drop --analytic to resume them")
        } else {
            ("with", "add --analytic to resume them")
        };
        return Err(CliError::usage(format!(
            "--analytic: the finished runs in `{}` (e.g. {id}) were made {was} --analytic; {now}, or start over with --force",
            runs_dir.display()
        )));
    }
    Ok(())
}

/// Refuses to resume into rows made with other varied keys (`--vary`): the rows would not
/// have the same columns. (A different value list gives other runs, which are simply run.)
pub(super) fn check_resumed_vary(
    done: &[Option<Row>],
    runs: &[RunSpec],
    runs_dir: &Path,
) -> Result<(), CliError> {
    let Some(first) = runs.first() else {
        return Ok(());
    };
    let want = sins_core::row::varied_cells(&first.scenario, &first.varied);
    let want: Vec<&str> = want.iter().map(|(k, _)| k.as_str()).collect();
    if let Some(row) = done.iter().flatten().find(|r| varied_columns(r) != want) {
        let list = |k: &[&str]| {
            if k.is_empty() {
                "no key".to_string()
            } else {
                k.join(", ")
            }
        };
        return Err(CliError::usage(format!(
            "--vary: the finished runs in `{}` (e.g. {}) were made varying {}, this sweep varies {}; resume with the same --vary keys, or start over with --force",
            runs_dir.display(),
            text(row, "run_id"),
            list(&varied_columns(row)),
            list(&want)
        )));
    }
    Ok(())
}

/// A finished run's row, if its row file is there and readable (an unreadable one is rerun).
pub(super) fn finished_row(path: &Path) -> Result<Option<Row>, CliError> {
    if !path.exists() {
        return Ok(None);
    }
    let text =
        sins_core::limits::read_bounded_to_string(path, sins_core::limits::InputKind::ResumeRow)?;
    Ok(serde_json::from_str::<Value>(&text)
        .ok()
        .as_ref()
        .and_then(row_from_json))
}
