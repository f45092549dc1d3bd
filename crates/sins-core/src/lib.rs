//! # sins-core — the rotation-modulated SINS simulation engine
//!
//! sins-core simulates a strapdown inertial navigation system whose IMU turns on a turntable
//! (a rotation-modulated INS), with the turntable's frames not quite coincident, and reports
//! the navigation error against truth. It follows Zhang, Lai, Liu and Lü, "Analysis of
//! un-coincide coordinate error in single-axis rotating fiber optic SINS" (Trans. NUAA, 2011).
//!
//! ## The floors, one folder each
//! Data flows one way, one IMU interval at a time, with memory independent of duration. The
//! source folders are the floors of the chain, from the ground up; each imports only the floors
//! below it (a test, `tests/layering.rs`, holds them to that):
//!
//! | floor | folder | what it holds |
//! |---|---|---|
//! | 1 | `model/` | typed frames, maths and units, attitude, the Earth (WGS-84 radii, gravity, rates), random streams, the words of the word-valued settings, a local ENU plane |
//! | 2 | `truth/` | the vehicle's commanded motion, gnss-ins-sim's motion definitions, and truth: attitude, velocity, position and exact body increments Δθ, Δv |
//! | 2 | `table/` | the turntable: schemes and presets, each axis's motion, rate error, tilts (eq. 6, 10), encoder, the gimbal's matrices |
//! | 3 | `sensors/` | each single-axis sensor's errors, what each sensor on its layer measures, the paper's equivalent-error equations (2)-(12) |
//! | 3 | `limits.rs` | the limits a run and a sweep are held to (with `std`) |
//! | 4 | `nav/` | the navigation computer (encoder + assumed geometry → navigated-frame increments), the strapdown update in ENU, errors against truth and their statistics |
//! | 5 | `sim/` | one run downstream of the truth, its samples and sinks, the one clock; cycle integrals |
//! | 6 | `analytic/` | the prediction beside the run: linear error model, covariance, static closed form (eq. 13) |
//! | 6 | `scenario/` | TOML scenarios, presets, overrides, the shipped scenarios, a scenario's run id (with `std`) |
//! | 7 | `lockstep.rs` | the drivers: runs and predictions stepped in lockstep over one truth |
//! | 8 | `analysis/` | sweeps and their summary rows, the error budget, the calibration tolerances, the paper's comparison |
//!
//! *Where does the turntable rate get into the x gyro?* In `imu`: a rotating-layer sensor
//! feels its layer's rate ω_ig^g = C_b^g ω_ib^b + C_s^g [0, 0, θ̇]ᵀ, and with a g-s tilt the
//! second term has x and y components (`turntable::Geometry::spin_axis_g`).
//!
//! ## Frames and conventions
//! Frames are types ([`frames`]): `Rot<G, S>` is C_g^s and only takes a `Vec3<G>`. The
//! navigation frame n is East-North-Up; the body b is right-forward-up; the turntable adds
//! f (fixed layer), r (bearing), s (rotating layer) and g (sensor frame). Attitude is reported
//! as roll, pitch and heading (clockwise from north), see `attitude`. Everything inside is SI
//! (rad, m, s); human units (°, °/h, µg, ppm, arcsec) exist only in the scenario files and in
//! the reported statistics, whose names carry their unit (`max_heading_err_deg`).
//!
//! ## Two fidelity modes
//! - `equivalent` (the paper's model): body increments = ideal + each sensor's error carried
//!   into b through the true geometry, with exact matrices.
//! - `physical`: every sensor measures its own layer's true motion along its own axis, and the
//!   navigation computer rebuilds increments from the encoder angle and the *assumed*
//!   geometry, navigating the sensor frame as a real rotating INS does. This shows what an
//!   uncalibrated turntable costs.
//!
//! ## Features
//! `std` (default) adds the TOML scenario reader, sweeps and summary rows; `serde` (default)
//! derives Serialize and Deserialize; `clap` implements `clap::ValueEnum` on the word-valued
//! enums for command-line flags. Without default features the crate is `no_std` + `alloc`,
//! with nalgebra on `libm`.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]
extern crate alloc;

// The floors (the table above orders them from the ground up; each imports only the floors
// below it). They are private but for the modules a caller names; what a caller needs is
// re-exported below, so that the interior can change without
// breaking the library (`tests/public_api.rs` holds the public face to its snapshot).
mod analysis;
pub mod analytic;
#[cfg(feature = "std")]
pub mod limits;
mod lockstep;
mod model;
mod nav;
#[cfg(feature = "std")]
pub mod scenario;
mod sensors;
mod sim;
mod table;
mod truth;

// The analyses, each a module of its own: their names would clash at the root.
#[cfg(feature = "std")]
pub use analysis::{batch, compare, row, sweep};
pub use analysis::{budget, tolerance};
// Typed frames and vectors, and the paper's equivalent-error equations (functions of the
// geometry that the Python binding maps over arrays).
pub use model::frames;
pub use sensors::equivalent;

// Units and the Earth.
pub use model::attitude::{angle_diff, Euler};
pub use model::earth::{gravity, EarthState, Position, OMEGA_IE};
pub use model::local_enu::LocalEnu;
pub use model::math::{ARCSEC, DEG, DPH, UG};
// The vehicle's motion.
pub use truth::motion_def::{steps, Controller, SIM_RATE_HZ};
pub use truth::trajectory::{StartState, Trajectory};
// The table and its scheme.
pub use table::scheme::{
    orientation_cycle_s, preset, AxisProfile, GimbalAxis, OuterAxis, Scheme, SchemePreset, Step,
    MAX_TABLE_ACCEL_DPS2,
};
pub use table::turntable::{
    paper_tilt_matrix, AssumedGeometry, Geometry, GeometryMatrices, Schedule, Structure,
    TiltedSensors, TurntableConfig,
};
// The sensors and the navigation computer's settings.
pub use nav::errors::{field_names, quantity_index, Summary, N_QUANTITIES, QUANTITIES};
pub use nav::mechanization::DAMPING_OMEGA_RPS;
pub use nav::{FidelityMode, InitialErrors, Initialisation, NavConfig, VerticalChannel};
// The self-alignment (`nav.init = "self-align"`): its settings, its errors, its report.
pub use nav::align::{
    AlignConfigError, AlignError, AlignOutcome, AlignSample, AlignTable, AlignmentConfig,
    Feedback as AlignFeedback, Method as AlignMethod, SelfAlignment,
};
pub use sensors::sensor::ImuErrors;
pub use sim::align::align;
// One run: its configuration, its samples and their sinks, the cycle integrals.
pub use sim::cycle::{cycle_residue, CycleResidue};
pub use sim::{
    log_decimation, ImuConfig, Interrupted, NullSink, RunError, Sample, SampleSink, SimConfig,
};
// The entry points: runs and predictions over one truth.
pub use lockstep::{predict, run, run_group, run_until, run_with_prediction, Run};
