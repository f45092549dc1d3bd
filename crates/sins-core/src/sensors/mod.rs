//! The sensors: each single-axis sensor's errors ([`sensor`]), what each sensor on its layer
//! measures ([`imu`]) and the paper's equivalent-error equations ([`equivalent`]). It stands
//! on the truth and the table floors.

pub mod equivalent;
pub mod imu;
pub mod sensor;

#[cfg(test)]
mod tests;
