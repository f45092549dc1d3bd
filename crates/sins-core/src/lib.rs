//! placeholder
#![cfg_attr(not(feature = "std"), no_std)]
extern crate alloc;

pub mod attitude;
pub mod earth;
pub mod frames;
pub mod math;
pub mod sensor;
pub mod trajectory;
pub mod turntable;
pub mod nav;
pub mod sim;
pub mod rng;
pub mod equivalent;
#[cfg(feature = "std")]
pub mod scenario;
