//! Self-alignment at a fixed, known position (issue #24): the INS finds the attitude of the
//! frame that carries its sensors from the sensors themselves, still or turning.
//!
//! A run with `nav.init = "self-align"` feeds this module the increments of the frame it
//! navigates and turns its result into the body attitude (`crate::sim::align`). Model and
//! matrices: `docs/alignment.md`.
//!
//! | idea | file |
//! |---|---|
//! | the settings and their check | `config` |
//! | analytic and inertial-frame (i0) coarse alignment | `coarse` |
//! | the strapdown the fine alignment corrects | `strapdown` |
//! | the 12-state filter: model, interval transition, Joseph update | `kalman` |
//! | the streaming aligner (coarse → fine, feedback, 1 Hz history) | `aligner` |
//! | closed forms and the linear error analysis | `analysis` |
//! | what an alignment reports: its history and its hand-over | `outcome` |
//! | small rotation helpers | `geom` |
//!
//! The aligner does not know the turntable: it aligns the frame its increments are in (g in
//! the physical mode, b in the equivalent mode), named by the type parameter `Sen`. Its bias
//! states are along the sensors' own axes, named `Est`: the same frame when the increments
//! are the sensors' (`Aligner::push`), or, for body increments from sensors on a turning
//! table, the sensor axes that the caller maps into `Sen` sample by sample
//! (`Aligner::push_on_table`), so that a bias constant along its sensor stays a constant
//! state while the table turns it in b.

mod aligner;
// The linear error analysis belongs to the predictor (issue #24's analytic side, not wired
// yet): until then only the tests run it, and the filter's parts that only it reads.
#[cfg_attr(not(test), allow(dead_code))]
mod analysis;
mod coarse;
mod config;
mod geom;
#[cfg_attr(not(test), allow(dead_code))]
mod kalman;
mod outcome;
mod strapdown;
#[cfg(test)]
mod tests;

pub use aligner::AlignError;
pub(crate) use aligner::{AlignRecord, Aligner, Stage};
#[cfg(test)]
pub(crate) use aligner::{
    AlignSink, AlignmentResult, NoSink, FILTER_INTERVAL_S, HISTORY_INTERVAL_S,
};
#[cfg(test)]
pub(crate) use analysis::coarse_closed_form;
pub(crate) use analysis::coarse_closed_form_n;
#[cfg(test)]
pub(crate) use analysis::{initial_error, phi_of, AnalysisRecord, FineAnalysis, TruthNoise};
pub(crate) use config::CoarseMethod;
pub use config::{AlignConfigError, AlignTable, AlignmentConfig, Feedback, Method, SelfAlignment};
pub(crate) use kalman::SensorAxes;
#[cfg(test)]
pub(crate) use kalman::M12;
pub use outcome::{AlignOutcome, AlignSample};
