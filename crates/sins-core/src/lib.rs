//! # sins-core — the rotation-modulated SINS simulation engine
//!
//! sins-core simulates a strapdown inertial navigation system whose IMU turns on a turntable
//! (a rotation-modulated INS), with the turntable's frames not quite coincident, and reports
//! the navigation error against truth. It follows Zhang, Lai, Liu and Lü, "Analysis of
//! un-coincide coordinate error in single-axis rotating fiber optic SINS" (Trans. NUAA, 2011).
//!
//! ## The chain, one module per idea
//! Data flows one way, one IMU interval at a time, with memory independent of duration:
//!
//! | step | module |
//! |---|---|
//! | the vehicle's commanded motion | [`trajectory`] |
//! | truth: attitude, velocity, position and exact body increments Δθ, Δv | [`truth`] |
//! | the Earth: WGS-84 radii, normal gravity, Earth and transport rates | [`earth`] |
//! | what the table is commanded to do: schemes, presets, each axis's motion, cycle integrals | [`scheme`] |
//! | the turntable: schedule, rate error, tilts (eq. 6, 10), encoder | [`turntable`] |
//! | each single-axis sensor's errors | [`sensor`] (noise from [`rng`]) |
//! | what each sensor on its layer measures; the equivalent-mode body increments | [`imu`] |
//! | the navigation computer: encoder + assumed geometry → navigated-frame increments | [`navcomputer`] |
//! | strapdown update in ENU | [`mechanization`] |
//! | errors against truth and their running statistics | [`errors`] |
//! | one run downstream of the truth, its samples and sinks, the one clock | [`sim`] |
//! | the paper's equivalent-error equations (2)-(12) | [`equivalent`] |
//! | the prediction beside the run: linear error model, covariance, static closed form (eq. 13) | [`analytic`] |
//! | the drivers: runs and predictions stepped in lockstep over one truth | [`lockstep`] |
//! | the words of the word-valued settings (mode, structure, schedule, …) | [`words`] |
//! | TOML scenarios, presets, overrides, the shipped scenarios (with `std`) | `scenario` |
//! | the limits a run and a sweep are held to (with `std`) | `limits` |
//! | sweeps: the parameter lists, their expansion into runs and twins, run ids (with `std`) | `sweep` |
//! | the summary row of a run (with `std`) | `row` |
//! | sweep runs to summary rows, predictions shared by Monte Carlo runs (with `std`) | `batch` |
//! | beside the chain: a local ENU tangent plane at a fixed origin (the poses of a run's log) | [`local_enu`] |
//! | beside the chain: gnss-ins-sim's command controller (importing its motion definitions) | [`motion_def`] |
//!
//! *Where does the turntable rate get into the x gyro?* In [`imu`]: a rotating-layer sensor
//! feels its layer's rate ω_ig^g = C_b^g ω_ib^b + C_s^g [0, 0, θ̇]ᵀ, and with a g-s tilt the
//! second term has x and y components ([`turntable::Geometry::spin_axis_g`]).
//!
//! ## Frames and conventions
//! Frames are types ([`frames`]): `Rot<G, S>` is C_g^s and only takes a `Vec3<G>`. The
//! navigation frame n is East-North-Up; the body b is right-forward-up; the turntable adds
//! f (fixed layer), r (bearing), s (rotating layer) and g (sensor frame). Attitude is reported
//! as roll, pitch and heading (clockwise from north), see [`attitude`]. Everything inside is SI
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

pub(crate) mod align;
pub mod analytic;
pub mod attitude;
#[cfg(feature = "std")]
pub mod batch;
pub mod budget;
#[cfg(feature = "std")]
pub mod compare;
pub mod cycle;
pub mod earth;
pub mod equivalent;
pub mod errors;
pub mod frames;
pub mod gimbal;
pub mod imu;
#[cfg(feature = "std")]
pub mod limits;
pub mod local_enu;
pub mod lockstep;
pub mod math;
pub mod mechanization;
pub mod motion_def;
pub mod nav;
pub mod navcomputer;
pub mod rng;
#[cfg(feature = "std")]
pub mod row;
#[cfg(feature = "std")]
pub mod scenario;
pub mod scheme;
pub mod sensor;
pub mod sim;
#[cfg(feature = "std")]
pub mod sweep;
pub mod tolerance;
pub mod trajectory;
pub mod truth;
pub mod turntable;
pub mod words;
