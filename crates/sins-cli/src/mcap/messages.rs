//! The messages, as they are serialized to JSON: Foxglove's `time`, `LocationFix` and
//! `FrameTransform`, and this project's `Turntable`, `ImuIncrements`, `Errors` and `Analytic`.

use super::channels::FIX_FRAME_ID;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use sins_core::analytic::PredictionSample;
use sins_core::attitude::Euler;
use sins_core::earth::Position;
use sins_core::errors::N_QUANTITIES;
use sins_core::frames::{Vec3, N};

/// Degrees per radian.
pub(super) const TO_DEG: f64 = 180.0 / std::f64::consts::PI;
/// Nanoseconds per second.
pub(super) const NS_PER_S: u64 = 1_000_000_000;

/// Simulation time in nanoseconds: the MCAP log time of the sample at `t` seconds.
/// Negative and NaN times map to 0 and times beyond u64 saturate (neither occurs in a run).
pub fn sim_time_ns(t: f64) -> u64 {
    if t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// A Foxglove `time`: seconds and nanoseconds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub(super) struct Time {
    pub(super) sec: u32,
    pub(super) nsec: u32,
}

impl Time {
    /// From the log time, so that `timestamp` and log time agree to the nanosecond.
    pub(super) fn from_ns(ns: u64) -> Self {
        Self {
            // u32 seconds last 136 years of simulated time; saturate rather than wrap.
            sec: u32::try_from(ns / NS_PER_S).unwrap_or(u32::MAX),
            nsec: (ns % NS_PER_S) as u32,
        }
    }
}

/// A Foxglove `Vector3`.
#[derive(Clone, Copy, Debug, Serialize)]
pub(super) struct Vector3 {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
}

impl From<[f64; 3]> for Vector3 {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Self { x, y, z }
    }
}

/// A Foxglove `Quaternion`.
#[derive(Clone, Copy, Debug, Serialize)]
pub(super) struct Quaternion {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) w: f64,
}

/// `foxglove.LocationFix`.
#[derive(Serialize)]
pub(super) struct LocationFix {
    pub(super) timestamp: Time,
    pub(super) frame_id: &'static str,
    pub(super) latitude: f64,
    pub(super) longitude: f64,
    pub(super) altitude: f64,
    pub(super) position_covariance: [f64; 9],
    pub(super) position_covariance_type: u8,
    pub(super) heading: f64,
    pub(super) velocity: Vector3,
}

/// `foxglove.FrameTransform`.
#[derive(Serialize)]
pub(super) struct FrameTransform {
    pub(super) timestamp: Time,
    pub(super) parent_frame_id: &'static str,
    pub(super) child_frame_id: &'static str,
    pub(super) translation: Vector3,
    pub(super) rotation: Quaternion,
}

/// `sinsrot.Turntable`.
#[derive(Serialize)]
pub(super) struct Turntable {
    pub(super) timestamp: Time,
    pub(super) angle_deg: f64,
    pub(super) rate_dps: f64,
    pub(super) encoder_deg: f64,
}

/// `sinsrot.ImuIncrements`.
#[derive(Serialize)]
pub(super) struct ImuIncrements {
    pub(super) timestamp: Time,
    pub(super) delta_theta_rad: [f64; 3],
    pub(super) delta_v_mps: [f64; 3],
}

/// `sinsrot.Errors`: the field names are only known from `QUANTITIES`, so it is a map; a
/// value that is not finite is left out (JSON has no NaN).
pub(super) struct Errors<'a> {
    pub(super) timestamp: Time,
    pub(super) keys: &'a [String],
    pub(super) values: &'a [f64; N_QUANTITIES],
}

impl Serialize for Errors<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(1 + N_QUANTITIES))?;
        m.serialize_entry("timestamp", &self.timestamp)?;
        for (k, v) in self.keys.iter().zip(self.values.iter()) {
            // As in `/analytic`: a diverged run's NaN is left out, not written as null.
            if v.is_finite() {
                m.serialize_entry(k, v)?;
            }
        }
        m.end()
    }
}

/// `sinsrot.Analytic`: the predicted mean and 1σ of every quantity; a value that is not
/// finite is left out (JSON has no NaN).
pub(super) struct Analytic<'a> {
    pub(super) timestamp: Time,
    pub(super) mean_keys: &'a [String],
    pub(super) sigma_keys: &'a [String],
    pub(super) p: &'a PredictionSample,
}

impl Serialize for Analytic<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("timestamp", &self.timestamp)?;
        for (keys, values) in [
            (self.mean_keys, &self.p.mean),
            (self.sigma_keys, &self.p.sigma),
        ] {
            for (k, v) in keys.iter().zip(values.iter()) {
                if v.is_finite() {
                    m.serialize_entry(k, v)?;
                }
            }
        }
        m.end()
    }
}

/// C_b^n of `euler` as a quaternion (x, y, z, w), with the sign that is nearest `prev`:
/// q and −q are the same attitude, and a sign flip between samples would make viewers that
/// interpolate take the long way round.
pub(super) fn attitude_quat(euler: &Euler, prev: Option<Quaternion>) -> Quaternion {
    let q = euler.to_c_b_n().to_quat().quaternion();
    let c = &q.as_ref().coords; // nalgebra stores (i, j, k, w)
    let mut out = Quaternion {
        x: c[0],
        y: c[1],
        z: c[2],
        w: c[3],
    };
    if let Some(p) = prev {
        if p.x * out.x + p.y * out.y + p.z * out.z + p.w * out.w < 0.0 {
            out = Quaternion {
                x: -out.x,
                y: -out.y,
                z: -out.z,
                w: -out.w,
            };
        }
    }
    out
}

pub(super) fn location_fix(ts: Time, euler: &Euler, v_n: &Vec3<N>, pos: &Position) -> LocationFix {
    LocationFix {
        timestamp: ts,
        frame_id: FIX_FRAME_ID,
        latitude: pos.lat * TO_DEG,
        longitude: pos.lon * TO_DEG,
        altitude: pos.height,
        position_covariance: [0.0; 9],
        // 0 = UNKNOWN: a simulation has no covariance to report.
        position_covariance_type: 0,
        // The schema's heading is in radians, clockwise from north: our convention.
        heading: euler.normalized().heading,
        velocity: Vector3 {
            x: v_n.x(),
            y: v_n.y(),
            z: v_n.z(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::super::channels::LOCATION_FIX_SCHEMA;
    use super::super::schema_check::validate;
    use super::super::test_support::{assert_rotates_like, rotate};
    use super::*;
    use serde_json::Value;
    use sins_core::errors::QUANTITIES;

    #[test]
    fn the_pose_quaternion_is_c_b_n_and_keeps_its_sign() {
        let d = std::f64::consts::PI / 180.0;
        let euler = Euler::new(10.0 * d, -20.0 * d, 230.0 * d);
        let q = attitude_quat(&euler, None);
        assert_rotates_like([q.x, q.y, q.z, q.w], &euler, "no previous");
        // Right wing down is a positive roll: the body x (right) axis gets a negative up.
        let e = Euler::new(10.0 * d, 0.0, 0.0);
        let qr = attitude_quat(&e, None);
        assert!(rotate([qr.x, qr.y, qr.z, qr.w], [1.0, 0.0, 0.0])[2] < 0.0);
        // The same attitude next to −q comes out as −q: no jump between samples.
        let neg = Quaternion {
            x: -q.x,
            y: -q.y,
            z: -q.z,
            w: -q.w,
        };
        let q2 = attitude_quat(&euler, Some(neg));
        assert!(q2.x * neg.x + q2.y * neg.y + q2.z * neg.z + q2.w * neg.w > 0.0);
        assert_rotates_like([q2.x, q2.y, q2.z, q2.w], &euler, "after -q");
    }

    #[test]
    fn a_location_fix_is_in_degrees_with_the_heading_in_radians() {
        let d = std::f64::consts::PI / 180.0;
        let pos = Position {
            lat: -33.5 * d,
            lon: 151.25 * d,
            height: 12.0,
        };
        // −130° is 230° clockwise from north: the schema wants [0, 2π) radians.
        let euler = Euler::new(1.0 * d, 2.0 * d, -130.0 * d);
        let v = Vec3::<N>::new(1.0, 2.0, 3.0);
        let f = location_fix(Time::from_ns(0), &euler, &v, &pos);
        assert!((f.latitude + 33.5).abs() < 1e-12);
        assert!((f.longitude - 151.25).abs() < 1e-12);
        assert_eq!(f.altitude, 12.0);
        assert!((f.heading - 230.0 * d).abs() < 1e-12, "{}", f.heading);
        assert_eq!((f.velocity.x, f.velocity.y, f.velocity.z), (1.0, 2.0, 3.0));
        let json = serde_json::to_value(&f).expect("serializes");
        let schema: Value = serde_json::from_str(LOCATION_FIX_SCHEMA).expect("json");
        validate(&json, &schema, "fix").expect("valid LocationFix");
    }

    #[test]
    fn an_error_that_is_not_finite_is_left_out_of_its_message() {
        let keys: Vec<String> = QUANTITIES
            .iter()
            .map(|(q, u)| format!("{q}_err_{u}"))
            .collect();
        let mut values = [0.5; N_QUANTITIES];
        values[2] = f64::NAN;
        values[7] = f64::NEG_INFINITY;
        let e = Errors {
            timestamp: Time::from_ns(1_500_000_000),
            keys: &keys,
            values: &values,
        };
        let v: Value = serde_json::to_value(&e).expect("serializes");
        let m = v.as_object().expect("an object");
        assert_eq!(m.len(), 1 + N_QUANTITIES - 2);
        assert!(!m.contains_key("heading_err_deg") && !m.contains_key("up_err_m"));
        assert_eq!(m["roll_err_deg"], 0.5);
        assert_eq!(m["timestamp"]["sec"], 1);
    }

    #[test]
    fn times_convert_to_the_nanosecond() {
        assert_eq!(sim_time_ns(0.0), 0);
        assert_eq!(sim_time_ns(-1.0), 0);
        assert_eq!(sim_time_ns(f64::NAN), 0);
        assert_eq!(sim_time_ns(0.1), 100_000_000);
        assert_eq!(sim_time_ns(20.0), 20 * NS_PER_S);
        assert_eq!(
            Time::from_ns(sim_time_ns(3.25)),
            Time {
                sec: 3,
                nsec: 250_000_000
            }
        );
    }
}
