//! The commands of `sinsrot`, one room each: [`dispatch`] hands a parsed command to its
//! function.

pub mod align;
pub mod budget;
pub mod compare_schemes;
pub mod import_motion;
mod plot;
pub mod reproduce;
mod run;
pub mod sweep;
pub mod tolerance;

use crate::args::Command;
use crate::error::CliError;
use crate::output;

/// Runs a parsed command; returns the exit status.
pub fn dispatch(c: &Command) -> Result<i32, CliError> {
    match c {
        Command::Run(a) => run::run_cmd(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Plot(a) => plot::plot_cmd(a),
        Command::Reproduce(a) => reproduce::reproduce_cmd(a),
        Command::ImportMotion(a) => {
            output::print(&import_motion::import_motion(&a.file)?)?;
            Ok(0)
        }
        Command::Tolerance(a) => tolerance::tolerance(a),
        Command::Budget(a) => budget::budget(a),
        Command::CompareSchemes(a) => compare_schemes::compare_schemes(a),
        Command::Align(a) => align::align_cmd(a),
    }
}
