//! The analyses over runs and predictions: sweeps and their summary rows, the error budget,
//! the calibration tolerances and the paper's comparison. It is the top floor of the core:
//! it drives the runs through [`crate::lockstep`] and reads scenarios.

#[cfg(feature = "std")]
pub mod batch;
pub mod budget;
#[cfg(feature = "std")]
pub mod compare;
#[cfg(feature = "std")]
pub mod row;
#[cfg(feature = "std")]
pub mod sweep;
pub mod tolerance;
