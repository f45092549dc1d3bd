//! The ground floor: typed frames and vectors, the maths and units, attitude, the Earth,
//! the random streams and the words of the word-valued settings. It imports nothing of the
//! crate; everything above stands on it.

pub mod attitude;
pub mod earth;
pub mod frames;
pub mod local_enu;
pub mod math;
pub mod rng;
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
pub(crate) mod simd;
pub mod words;
