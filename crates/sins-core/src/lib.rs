//! placeholder
#![cfg_attr(not(feature = "std"), no_std)]
extern crate alloc;

pub mod attitude;
pub mod earth;
pub mod frames;
pub mod imu;
pub mod math;
pub mod mechanization;
pub mod navcomputer;
pub mod sensor;
pub mod trajectory;
pub mod truth;
pub mod turntable;
pub mod nav;
pub mod sim;
pub mod rng;
pub mod equivalent;
pub mod errors;
#[cfg(feature = "std")]
pub mod scenario;
