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
use sins_core::attitude::Euler;
use sins_core::earth::Position;
use sins_core::errors::N_QUANTITIES;
use sins_core::frames::{Vec3, N};
use sins_core::sim::Sample;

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

/// `/errors` of values `v` (in the order of [`sins_core::errors::QUANTITIES`]).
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
    use super::super::channels::LOCATION_FIX_SCHEMA;
    use super::super::schema_check::validate;
    use super::super::test_support::{assert_rotates_like, rotate};
    use super::*;
    use serde_json::Value;
    use sins_core::errors::QUANTITIES;

    fn json<M: Message>(m: &M) -> Value {
        let mut buf = Vec::new();
        encode_json(&mut buf, m);
        serde_json::from_slice(&buf).expect("valid JSON")
    }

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
        let schema: Value = serde_json::from_str(LOCATION_FIX_SCHEMA).expect("json");
        validate(&json(&f), &schema, "fix").expect("valid LocationFix");
    }

    #[test]
    fn an_error_that_is_not_finite_is_left_out_of_its_json_message() {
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
        let v = json(&e);
        let m = v.as_object().expect("an object");
        assert_eq!(m.len(), 1 + N_QUANTITIES - 2);
        assert!(!m.contains_key("heading_err_deg") && !m.contains_key("up_err_m"));
        assert_eq!(m["roll_err_deg"], 0.5);
        assert_eq!(m["timestamp"]["sec"], 1);
        assert_eq!(m["timestamp"]["nsec"], 500_000_000);
    }

    #[test]
    fn json_is_what_serde_json_writes_for_the_same_values() {
        // The hand-written JSON writer against serde_json's own serialization of the same
        // object (serde_json::json! builds it independently), byte for byte: the files keep
        // the form earlier versions wrote with serde.
        let f = FrameTransform {
            timestamp: Time { sec: 3, nsec: 7 },
            parent_frame_id: "enu",
            child_frame_id: "nav_body",
            translation: Vector3::from([-0.0, 1e-300, 12345.678]),
            rotation: Quaternion {
                x: 0.1,
                y: -0.2,
                z: 1.0 / 3.0,
                w: 0.9,
            },
        };
        let want = serde_json::json!({
            "timestamp": {"sec": 3, "nsec": 7},
            "parent_frame_id": "enu",
            "child_frame_id": "nav_body",
            "translation": {"x": -0.0, "y": 1e-300, "z": 12345.678},
            "rotation": {"x": 0.1, "y": -0.2, "z": 1.0 / 3.0, "w": 0.9},
        });
        let mut buf = Vec::new();
        encode_json(&mut buf, &f);
        assert_eq!(
            String::from_utf8(buf).expect("utf-8"),
            serde_json::to_string(&want).expect("serializes")
        );
        let imu = ImuIncrements {
            timestamp: Time { sec: 0, nsec: 0 },
            delta_theta_rad: [f64::NAN, 2.5, -1e-17],
            delta_v_mps: [0.0; 3],
        };
        let mut buf = Vec::new();
        encode_json(&mut buf, &imu);
        let want = serde_json::json!({
            "timestamp": {"sec": 0, "nsec": 0},
            "delta_theta_rad": [f64::NAN, 2.5, -1e-17],
            "delta_v_mps": [0.0, 0.0, 0.0],
        });
        assert_eq!(
            String::from_utf8(buf).expect("utf-8"),
            serde_json::to_string(&want).expect("serializes")
        );
    }

    #[test]
    fn protobuf_leaves_out_positive_zeros_and_keeps_negative_ones() {
        let t = Turntable {
            timestamp: Time { sec: 0, nsec: 0 },
            angle_deg: 0.0,
            rate_dps: -0.0,
            encoder_deg: f64::NAN,
            outer_angle_deg: 0.0,
            outer_rate_dps: 0.0,
            outer_encoder_deg: 0.0,
        };
        let mut buf = Vec::new();
        encode_protobuf(&mut buf, &t, &mut TimeBody::default());
        // timestamp: field 1, empty message; rate_dps: field 3 fixed64 −0.0; encoder_deg:
        // field 4 fixed64 NaN; angle_deg (+0.0) not written.
        let mut want = vec![0x0a, 0x00, 0x19];
        want.extend_from_slice(&(-0.0f64).to_le_bytes());
        want.push(0x21);
        want.extend_from_slice(&f64::NAN.to_le_bytes());
        assert_eq!(buf, want);
    }

    #[test]
    fn a_reused_timestamp_encodes_as_a_fresh_one() {
        let mut shared = TimeBody::default();
        for ns in [
            0,
            100_000_000,
            100_000_000,
            3_600 * NS_PER_S,
            3_600 * NS_PER_S + 1,
            0,
        ] {
            let t = Turntable {
                timestamp: Time::from_ns(ns),
                angle_deg: 1.5,
                rate_dps: 6.0,
                encoder_deg: 1.5,
                outer_angle_deg: 0.0,
                outer_rate_dps: 0.0,
                outer_encoder_deg: 0.0,
            };
            let (mut reused, mut fresh) = (Vec::new(), Vec::new());
            encode_protobuf(&mut reused, &t, &mut shared);
            encode_protobuf(&mut fresh, &t, &mut TimeBody::default());
            assert_eq!(reused, fresh, "{ns} ns");
        }
        // 3600 s + 1 ns: seconds 3600 (varint 0x90 0x1c) and nanos 1.
        let mut b = Vec::new();
        let mut tb = TimeBody::default();
        b.extend_from_slice(tb.body(Time::from_ns(3_600 * NS_PER_S + 1)));
        assert_eq!(b, [0x08, 0x90, 0x1c, 0x10, 0x01]);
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
