//! A sample's values as the log's messages (the prost types generated from `proto/`):
//! Foxglove's `LocationFix` and `FrameTransform` and this project's `Turntable`,
//! `ImuIncrements`, `Errors` and `Analytic`.
//!
//! The messages that hold strings or lists are updated in place, so that a log of a
//! quarter of a million messages allocates for its first sample only.

use crate::channels::FIX_FRAME_ID;
use crate::proto::foxglove::{LocationFix, Quaternion, Vector3};
use crate::proto::sinsrot::{Analytic, Errors, ImuIncrements, Turntable};
use prost_types::Timestamp;
use sins_core::analytic::PredictionSample;
use sins_core::frames::{Vec3, N};
use sins_core::Euler;
use sins_core::Position;
use sins_core::Sample;
use sins_core::N_QUANTITIES;

/// Degrees per radian.
pub(crate) const TO_DEG: f64 = 180.0 / std::f64::consts::PI;
/// Nanoseconds per second.
pub(crate) const NS_PER_S: u64 = 1_000_000_000;

/// Simulation time in nanoseconds: the MCAP log time of the sample at `t` seconds.
/// Negative and NaN times map to 0 and times beyond u64 saturate (neither occurs in a run).
pub fn sim_time_ns(t: f64) -> u64 {
    if t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// The `google.protobuf.Timestamp` of log time `ns`, so that `timestamp` and log time agree
/// to the nanosecond.
pub(crate) fn timestamp(ns: u64) -> Timestamp {
    Timestamp {
        // u64 nanoseconds are at most 1.8e10 s: an i64 holds them.
        seconds: (ns / NS_PER_S) as i64,
        nanos: (ns % NS_PER_S) as i32,
    }
}

/// `/errors` of values `v` (in the order of [`sins_core::QUANTITIES`]).
pub(crate) fn errors(ts: Timestamp, v: &[f64; N_QUANTITIES]) -> Errors {
    Errors {
        timestamp: Some(ts),
        roll_err_deg: v[0],
        pitch_err_deg: v[1],
        heading_err_deg: v[2],
        lat_err_deg: v[3],
        lon_err_deg: v[4],
        north_err_m: v[5],
        east_err_m: v[6],
        up_err_m: v[7],
        horiz_err_m: v[8],
        vel_east_err_mps: v[9],
        vel_north_err_mps: v[10],
        vel_up_err_mps: v[11],
    }
}

/// `/analytic` of the prediction `p`.
pub(crate) fn analytic(ts: Timestamp, p: &PredictionSample) -> Analytic {
    Analytic {
        timestamp: Some(ts),
        roll_err_deg: p.mean[0],
        pitch_err_deg: p.mean[1],
        heading_err_deg: p.mean[2],
        lat_err_deg: p.mean[3],
        lon_err_deg: p.mean[4],
        north_err_m: p.mean[5],
        east_err_m: p.mean[6],
        up_err_m: p.mean[7],
        horiz_err_m: p.mean[8],
        vel_east_err_mps: p.mean[9],
        vel_north_err_mps: p.mean[10],
        vel_up_err_mps: p.mean[11],
        roll_err_deg_sigma: p.sigma[0],
        pitch_err_deg_sigma: p.sigma[1],
        heading_err_deg_sigma: p.sigma[2],
        lat_err_deg_sigma: p.sigma[3],
        lon_err_deg_sigma: p.sigma[4],
        north_err_m_sigma: p.sigma[5],
        east_err_m_sigma: p.sigma[6],
        up_err_m_sigma: p.sigma[7],
        horiz_err_m_sigma: p.sigma[8],
        vel_east_err_mps_sigma: p.sigma[9],
        vel_north_err_mps_sigma: p.sigma[10],
        vel_up_err_mps_sigma: p.sigma[11],
    }
}

/// `/turntable` of sample `s`, in degrees.
pub(crate) fn turntable(ts: Timestamp, s: &Sample) -> Turntable {
    Turntable {
        timestamp: Some(ts),
        angle_deg: s.table_angle_rad * TO_DEG,
        rate_dps: s.table_rate_rps * TO_DEG,
        encoder_deg: s.encoder_rad * TO_DEG,
        outer_angle_deg: s.outer_angle_rad * TO_DEG,
        outer_rate_dps: s.outer_rate_rps * TO_DEG,
        outer_encoder_deg: s.outer_encoder_rad * TO_DEG,
    }
}

/// Makes `m` the `/imu` message of sample `s`, reusing its lists.
pub(crate) fn set_imu(m: &mut ImuIncrements, ts: Timestamp, s: &Sample) {
    m.timestamp = Some(ts);
    m.delta_theta_rad.clear();
    m.delta_theta_rad.extend_from_slice(&s.delta_theta);
    m.delta_v_mps.clear();
    m.delta_v_mps.extend_from_slice(&s.delta_v);
}

/// Makes `f` the `LocationFix` of a state (attitude, velocity, position), reusing its frame
/// id. The position covariance is left out (empty, type UNKNOWN, as Foxglove's schema
/// allows): a simulation has none to report, and nine zeros were half the message.
pub(crate) fn set_location_fix(
    f: &mut LocationFix,
    ts: Timestamp,
    euler: &Euler,
    v_n: &Vec3<N>,
    pos: &Position,
) {
    if f.frame_id != FIX_FRAME_ID {
        f.frame_id = FIX_FRAME_ID.to_string();
    }
    f.timestamp = Some(ts);
    f.latitude = pos.lat * TO_DEG;
    f.longitude = pos.lon * TO_DEG;
    f.altitude = pos.height;
    f.position_covariance.clear();
    f.position_covariance_type = 0; // UNKNOWN
                                    // The schema's heading is in radians, clockwise from north: our convention.
    f.heading = Some(euler.normalized().heading);
    f.velocity = Some(Vector3 {
        x: v_n.x(),
        y: v_n.y(),
        z: v_n.z(),
    });
}

/// A vector as Foxglove's `Vector3`.
pub(crate) fn vector3([x, y, z]: [f64; 3]) -> Vector3 {
    Vector3 { x, y, z }
}

/// C_b^n of `euler` as a quaternion (x, y, z, w), with the sign that is nearest `prev`:
/// q and −q are the same attitude, and a sign flip between samples would make viewers that
/// interpolate take the long way round.
pub(crate) fn attitude_quat(euler: &Euler, prev: Option<Quaternion>) -> Quaternion {
    let q = euler.to_c_b_n().to_quat().quaternion();
    let c = &q.as_ref().coords; // nalgebra stores (i, j, k, w)
    let out = Quaternion {
        x: c[0],
        y: c[1],
        z: c[2],
        w: c[3],
    };
    nearest_sign(out, prev)
}

/// `q` or −q (the same rotation), whichever is nearer `prev`: a sign flip between samples
/// would make viewers that interpolate take the long way round.
pub(crate) fn nearest_sign(q: Quaternion, prev: Option<Quaternion>) -> Quaternion {
    match prev {
        Some(p) if p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w < 0.0 => Quaternion {
            x: -q.x,
            y: -q.y,
            z: -q.z,
            w: -q.w,
        },
        _ => q,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{assert_rotates_like, rotate};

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
        let mut f = LocationFix::default();
        set_location_fix(&mut f, timestamp(0), &euler, &v, &pos);
        assert!((f.latitude + 33.5).abs() < 1e-12);
        assert!((f.longitude - 151.25).abs() < 1e-12);
        assert_eq!(f.altitude, 12.0);
        let heading = f.heading.expect("a heading");
        assert!((heading - 230.0 * d).abs() < 1e-12, "{heading}");
        let v = f.velocity.expect("a velocity");
        assert_eq!((v.x, v.y, v.z), (1.0, 2.0, 3.0));
        assert_eq!(f.frame_id, "wgs84");
        // No covariance to report: left out, of type UNKNOWN (0).
        assert!(f.position_covariance.is_empty());
        assert_eq!(f.position_covariance_type, 0);
    }

    #[test]
    fn times_convert_to_the_nanosecond() {
        assert_eq!(sim_time_ns(0.0), 0);
        assert_eq!(sim_time_ns(-1.0), 0);
        assert_eq!(sim_time_ns(f64::NAN), 0);
        assert_eq!(sim_time_ns(0.1), 100_000_000);
        assert_eq!(sim_time_ns(20.0), 20 * NS_PER_S);
        assert_eq!(
            timestamp(sim_time_ns(3.25)),
            Timestamp {
                seconds: 3,
                nanos: 250_000_000
            }
        );
        let ts = timestamp(3_600 * NS_PER_S + 1);
        assert_eq!((ts.seconds, ts.nanos), (3_600, 1));
    }
}
