//! The turntable: what it is commanded to do ([`scheme`]), how it turns and how its frames
//! stand ([`turntable`]), and the two-axis gimbal's matrices ([`gimbal`]). It stands on the
//! model floor.

pub mod gimbal;
pub mod scheme;
pub mod turntable;
