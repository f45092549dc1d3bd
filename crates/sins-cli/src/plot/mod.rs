//! Figures of error histories: hand-written SVG 1.1 (no plotting crate) like the paper's
//! Figs. 3-6: roll, pitch and heading error, latitude and longitude error in two stacked
//! panels, and the horizontal position error in metres, several runs overlaid with a legend.
//! A run with an analytic prediction (`/analytic`, from `--analytic`) also gets, in its
//! colour, the predicted mean as a dashed line and the mean ± 1σ envelope as thin dotted
//! lines on every panel, with a legend entry "label (predicted)".
//!
//! One idea per file: `data` (the series and their checks), `layout` (which figures, their
//! sizes and line styles), `axes` (ticks and their labels), `lines` (breaking and decimating
//! a series), `svg` (escaping and attributes), `panel` (one plot area), `figure` (one SVG
//! document with its legend).
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

mod axes;
mod data;
mod figure;
mod layout;
mod lines;
mod panel;
mod pareto;
mod svg;
#[cfg(test)]
mod tests;

pub use data::{PredictedSeries, Series};
pub use layout::FIGURE_FILES;
pub use pareto::{pareto_svg, Bar};

use crate::error::CliError;
use crate::output::write_atomic;
use std::fs;
use std::path::{Path, PathBuf};

/// Writes the error-history figures of `series` into `out_dir` (created if missing) and
/// returns the paths written, in the order of [`FIGURE_FILES`].
///
/// Every series must have samples and the columns `roll_err_deg`, `pitch_err_deg`,
/// `heading_err_deg`, `lat_err_deg`, `lon_err_deg` and `horiz_err_m` (the last may instead be
/// derived from `north_err_m` and `east_err_m`), each as long as `time_s`; otherwise a usage
/// error names the run and what is missing, and nothing is written. Each file is written to
/// `<name>.tmp` and renamed, so a reader never sees half a figure.
pub fn write_figures(series: &[Series], out_dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    // Check and render everything before touching the disk: an error leaves no partial set.
    let svgs = figure::render_figures(series)?;
    fs::create_dir_all(out_dir).map_err(|e| CliError::write(out_dir, &e))?;
    let mut written = Vec::with_capacity(svgs.len());
    for (name, svg) in svgs {
        let path = out_dir.join(name);
        write_atomic(&path, svg.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}
