//! Self-alignment at a fixed, known position (issue #24): the INS finds the attitude of the
//! frame that carries its sensors from the sensors themselves, still or turning.
//!
//! **Not yet wired into the run** (issue #24): no scenario keys, no `sinsrot align`, no
//! Python; the later wiring feeds this module the increments of the navigated frame and
//! turns its result into the body attitude. Model and matrices: `docs/alignment.md`.
//!
//! | idea | file |
//! |---|---|
//! | the settings and their check | `config` |
//! | analytic and inertial-frame (i0) coarse alignment | `coarse` |
//! | the strapdown the fine alignment corrects | `strapdown` |
//! | the 12-state filter: model, interval transition, Joseph update | `kalman` |
//! | the streaming aligner (coarse → fine, feedback, 1 Hz history) | `aligner` |
//! | closed forms and the linear error analysis | `analysis` |
//! | small rotation helpers | `geom` |
//!
//! The aligner does not know the turntable: it aligns the frame its increments are in (g in
//! the physical mode, b in the equivalent mode), named by the type parameter `Sen`.
#![cfg_attr(not(test), allow(dead_code, unused_imports))]

mod aligner;
mod analysis;
mod coarse;
mod config;
mod geom;
mod kalman;
mod strapdown;
#[cfg(test)]
mod tests;

pub(crate) use aligner::{
    AlignError, AlignRecord, AlignSink, Aligner, AlignmentResult, NoSink, Stage, FILTER_INTERVAL_S,
    HISTORY_INTERVAL_S,
};
pub(crate) use analysis::{
    coarse_closed_form, initial_error, phi_of, AnalysisRecord, FineAnalysis, TruthNoise,
};
pub(crate) use config::{AlignConfigError, AlignmentConfig, CoarseMethod, Feedback, Method};
pub(crate) use kalman::M12;
