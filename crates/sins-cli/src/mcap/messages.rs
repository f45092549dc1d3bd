//! The messages: Foxglove's `LocationFix` and `FrameTransform` (with their `Vector3`,
//! `Quaternion` and timestamp) and this project's `Turntable`, `ImuIncrements`, `Errors` and
//! `Analytic`.
//!
//! Each message lists its fields once, in [`Message::fields`]: name, protobuf field number,
//! type and value. That one list is walked by the JSON writer ([`encode_json`]), the
//! protobuf writer ([`encode_protobuf`]) and, for this project's messages, the builder of the
//! protobuf descriptor (`descriptor`), so the two encodings cannot name a field differently.
//! Foxglove's messages use Foxglove's field numbers, which a test checks against Foxglove's
//! published descriptors.

use super::channels::FIX_FRAME_ID;
use super::wire::{
    finish_len_delimited, put_tag, put_varint, put_varint_u32, start_len_delimited, I64, LEN,
    VARINT,
};
use serde_json::ser::{CompactFormatter, Formatter};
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

/// A timestamp: Foxglove's `time` in JSON (`sec`, `nsec`), `google.protobuf.Timestamp` in
/// protobuf (`seconds`, `nanos`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

/// Full name of the protobuf timestamp message.
pub(super) const TIMESTAMP_TYPE: &str = "google.protobuf.Timestamp";
/// Full name of Foxglove's vector message.
const VECTOR3_TYPE: &str = "foxglove.Vector3";
/// Full name of Foxglove's quaternion message.
const QUATERNION_TYPE: &str = "foxglove.Quaternion";
/// Full name of Foxglove's transform message.
const FRAME_TRANSFORM_TYPE: &str = "foxglove.FrameTransform";

/// What a message's field list is written to: one method per kind of field, each given the
/// field's name (the JSON key), its protobuf field number and its value.
pub(super) trait FieldSink {
    /// A timestamp (a nested message).
    fn time(&mut self, name: &str, number: u32, t: Time);
    /// A double with proto3's implicit presence: protobuf leaves out +0.0, JSON a value that
    /// is not finite.
    fn double(&mut self, name: &str, number: u32, x: f64);
    /// A double declared `optional` (explicit presence): protobuf writes it even when 0.
    fn optional_double(&mut self, name: &str, number: u32, x: f64);
    /// A repeated double, packed in protobuf, an array in JSON.
    fn doubles(&mut self, name: &str, number: u32, xs: &[f64]);
    /// A string.
    fn string(&mut self, name: &str, number: u32, s: &str);
    /// An enum value.
    fn enumeration(&mut self, name: &str, number: u32, v: i32);
    /// A nested message of type `type_name`, whose fields `body` writes.
    fn message<F: Fn(&mut Self)>(&mut self, name: &str, number: u32, type_name: &str, body: F);
    /// A repeated nested message of type `type_name`: `n` elements, `body(s, i)` writing
    /// the fields of element `i`.
    fn messages<F: Fn(&mut Self, usize)>(
        &mut self,
        name: &str,
        number: u32,
        type_name: &str,
        n: usize,
        body: F,
    );
}

/// A message of a channel.
pub(super) trait Message {
    /// Writes every field, in declaration order.
    fn fields<S: FieldSink>(&self, s: &mut S);
}

/// A Foxglove `Vector3`.
#[derive(Clone, Copy, Debug)]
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

impl Vector3 {
    /// As the field `name` = `number` of the enclosing message.
    fn field<S: FieldSink>(&self, s: &mut S, name: &str, number: u32) {
        s.message(name, number, VECTOR3_TYPE, |s| {
            s.double("x", 1, self.x);
            s.double("y", 2, self.y);
            s.double("z", 3, self.z);
        });
    }
}

/// A Foxglove `Quaternion`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Quaternion {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) z: f64,
    pub(super) w: f64,
}

/// `foxglove.LocationFix`.
pub(super) struct LocationFix {
    pub(super) timestamp: Time,
    pub(super) frame_id: &'static str,
    pub(super) latitude: f64,
    pub(super) longitude: f64,
    pub(super) altitude: f64,
    pub(super) position_covariance: [f64; 9],
    pub(super) position_covariance_type: i32,
    pub(super) heading: f64,
    pub(super) velocity: Vector3,
}

impl Message for LocationFix {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        // Foxglove's field numbers (LocationFix.proto), in its declaration order.
        s.time("timestamp", 6, self.timestamp);
        s.string("frame_id", 7, self.frame_id);
        s.double("latitude", 1, self.latitude);
        s.double("longitude", 2, self.longitude);
        s.double("altitude", 3, self.altitude);
        s.doubles("position_covariance", 4, &self.position_covariance);
        s.enumeration("position_covariance_type", 5, self.position_covariance_type);
        s.optional_double("heading", 10, self.heading);
        self.velocity.field(s, "velocity", 11);
    }
}

/// `foxglove.FrameTransform`.
pub(super) struct FrameTransform {
    pub(super) timestamp: Time,
    pub(super) parent_frame_id: &'static str,
    pub(super) child_frame_id: &'static str,
    pub(super) translation: Vector3,
    pub(super) rotation: Quaternion,
}

impl Message for FrameTransform {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        s.time("timestamp", 1, self.timestamp);
        s.string("parent_frame_id", 2, self.parent_frame_id);
        s.string("child_frame_id", 3, self.child_frame_id);
        self.translation.field(s, "translation", 4);
        let q = self.rotation;
        s.message("rotation", 5, QUATERNION_TYPE, |s| {
            s.double("x", 1, q.x);
            s.double("y", 2, q.y);
            s.double("z", 3, q.z);
            s.double("w", 4, q.w);
        });
    }
}

/// `foxglove.FrameTransforms`: several transforms of one instant in one message (`/tf`).
pub(super) struct FrameTransforms<'a> {
    pub(super) transforms: &'a [FrameTransform],
}

impl Message for FrameTransforms<'_> {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        let ts = self.transforms;
        s.messages("transforms", 1, FRAME_TRANSFORM_TYPE, ts.len(), |s, i| {
            ts[i].fields(s)
        });
    }
}

/// `sinsrot.Turntable`.
pub(super) struct Turntable {
    pub(super) timestamp: Time,
    pub(super) angle_deg: f64,
    pub(super) rate_dps: f64,
    pub(super) encoder_deg: f64,
    pub(super) outer_angle_deg: f64,
    pub(super) outer_rate_dps: f64,
    pub(super) outer_encoder_deg: f64,
}

impl Message for Turntable {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        s.time("timestamp", 1, self.timestamp);
        s.double("angle_deg", 2, self.angle_deg);
        s.double("rate_dps", 3, self.rate_dps);
        s.double("encoder_deg", 4, self.encoder_deg);
        s.double("outer_angle_deg", 5, self.outer_angle_deg);
        s.double("outer_rate_dps", 6, self.outer_rate_dps);
        s.double("outer_encoder_deg", 7, self.outer_encoder_deg);
    }
}

/// `sinsrot.ImuIncrements`.
pub(super) struct ImuIncrements {
    pub(super) timestamp: Time,
    pub(super) delta_theta_rad: [f64; 3],
    pub(super) delta_v_mps: [f64; 3],
}

impl Message for ImuIncrements {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        s.time("timestamp", 1, self.timestamp);
        s.doubles("delta_theta_rad", 2, &self.delta_theta_rad);
        s.doubles("delta_v_mps", 3, &self.delta_v_mps);
    }
}

/// `sinsrot.Errors`: one double per quantity, named by `keys`
/// ([`sins_core::errors::field_names`]), numbered from 2 in their order.
pub(super) struct Errors<'a> {
    pub(super) timestamp: Time,
    pub(super) keys: &'a [String],
    pub(super) values: &'a [f64; N_QUANTITIES],
}

impl Message for Errors<'_> {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        s.time("timestamp", 1, self.timestamp);
        for ((k, v), number) in self.keys.iter().zip(self.values).zip(2..) {
            s.double(k, number, *v);
        }
    }
}

/// `sinsrot.Analytic`: the predicted mean of every quantity (named as in `/errors`, numbered
/// from 2), then its 1σ (`<name>_sigma`, numbered on from there).
pub(super) struct Analytic<'a> {
    pub(super) timestamp: Time,
    pub(super) mean_keys: &'a [String],
    pub(super) sigma_keys: &'a [String],
    pub(super) p: &'a PredictionSample,
}

impl Message for Analytic<'_> {
    fn fields<S: FieldSink>(&self, s: &mut S) {
        s.time("timestamp", 1, self.timestamp);
        let means = self.mean_keys.iter().zip(&self.p.mean);
        let sigmas = self.sigma_keys.iter().zip(&self.p.sigma);
        for ((k, v), number) in means.chain(sigmas).zip(2..) {
            s.double(k, number, *v);
        }
    }
}

/// Appends the JSON object of `msg` to `buf`. A double that is not finite is left out of
/// its object (JSON has no NaN, and Foxglove's JSON-schema reader takes one type per field);
/// inside an array it is `null`, as serde_json writes it. Numbers are written by
/// serde_json's formatter: shortest round-trip form, so a file read back gives the same
/// doubles.
pub(super) fn encode_json<M: Message>(buf: &mut Vec<u8>, msg: &M) {
    buf.push(b'{');
    msg.fields(&mut JsonOut { buf, first: true });
    buf.push(b'}');
}

/// Appends the protobuf encoding of `msg` to `buf`, reusing the Timestamp encoded last
/// (`time`) when it is the same.
pub(super) fn encode_protobuf<M: Message>(buf: &mut Vec<u8>, msg: &M, time: &mut TimeBody) {
    msg.fields(&mut ProtoOut { buf, time });
}

/// The JSON writer: `"name":value` pairs, comma-separated.
struct JsonOut<'a> {
    buf: &'a mut Vec<u8>,
    /// No field written yet in the current object.
    first: bool,
}

// Writing into a Vec<u8> cannot fail: the formatter's io::Result is always Ok here.
impl JsonOut<'_> {
    fn key(&mut self, name: &str) {
        if !self.first {
            self.buf.push(b',');
        }
        self.first = false;
        // The names are identifiers (a test checks): nothing to escape.
        self.buf.push(b'"');
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.extend_from_slice(b"\":");
    }

    fn number(&mut self, x: f64) {
        if x.is_finite() {
            let _ = CompactFormatter.write_f64(self.buf, x);
        } else {
            self.buf.extend_from_slice(b"null");
        }
    }

    fn object(&mut self, body: impl FnOnce(&mut Self)) {
        self.buf.push(b'{');
        let outer = std::mem::replace(&mut self.first, true);
        body(self);
        self.first = outer;
        self.buf.push(b'}');
    }
}

impl FieldSink for JsonOut<'_> {
    fn time(&mut self, name: &str, _: u32, t: Time) {
        self.key(name);
        self.object(|o| {
            o.key("sec");
            let _ = CompactFormatter.write_u32(o.buf, t.sec);
            o.key("nsec");
            let _ = CompactFormatter.write_u32(o.buf, t.nsec);
        });
    }

    fn double(&mut self, name: &str, _: u32, x: f64) {
        if x.is_finite() {
            self.key(name);
            self.number(x);
        }
    }

    fn optional_double(&mut self, name: &str, number: u32, x: f64) {
        self.double(name, number, x);
    }

    fn doubles(&mut self, name: &str, _: u32, xs: &[f64]) {
        self.key(name);
        self.buf.push(b'[');
        for (i, &x) in xs.iter().enumerate() {
            if i > 0 {
                self.buf.push(b',');
            }
            self.number(x);
        }
        self.buf.push(b']');
    }

    fn string(&mut self, name: &str, _: u32, s: &str) {
        self.key(name);
        let _ = serde_json::to_writer(&mut *self.buf, s);
    }

    fn enumeration(&mut self, name: &str, _: u32, v: i32) {
        self.key(name);
        let _ = CompactFormatter.write_i32(self.buf, v);
    }

    fn message<F: Fn(&mut Self)>(&mut self, name: &str, _: u32, _: &str, body: F) {
        self.key(name);
        self.object(body);
    }

    fn messages<F: Fn(&mut Self, usize)>(
        &mut self,
        name: &str,
        _: u32,
        _: &str,
        n: usize,
        body: F,
    ) {
        self.key(name);
        self.buf.push(b'[');
        for i in 0..n {
            if i > 0 {
                self.buf.push(b',');
            }
            self.object(|o| body(o, i));
        }
        self.buf.push(b']');
    }
}

/// The protobuf writer. Scalars with implicit presence equal to their default are left
/// out, as proto3 prescribes; a double counts as default only when its bits are all zero,
/// so −0.0 is written and reads back as −0.0.
struct ProtoOut<'a> {
    buf: &'a mut Vec<u8>,
    time: &'a mut TimeBody,
}

/// The encoded body of the last `google.protobuf.Timestamp` (at most two one-byte tags and
/// two five-byte varints). Every message of a sample carries the same time, the `/tf`
/// message three or four times over: a log encodes a dozen timestamps per sample and this
/// encodes one.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct TimeBody {
    time: Option<Time>,
    bytes: [u8; 12],
    len: usize,
}

impl TimeBody {
    /// The body of `t`'s Timestamp: `seconds` (field 1) and `nanos` (field 2), each left
    /// out when zero.
    fn body(&mut self, t: Time) -> &[u8] {
        if self.time != Some(t) {
            let mut n = 0;
            for (field, v) in [(1u8, t.sec), (2, t.nsec)] {
                if v != 0 {
                    self.bytes[n] = (field << 3) | VARINT;
                    n += 1 + put_varint_u32(&mut self.bytes[n + 1..], v);
                }
            }
            (self.time, self.len) = (Some(t), n);
        }
        &self.bytes[..self.len]
    }
}

impl FieldSink for ProtoOut<'_> {
    fn time(&mut self, _: &str, number: u32, t: Time) {
        let body = self.time.body(t);
        put_tag(self.buf, number, LEN);
        self.buf.push(body.len() as u8);
        self.buf.extend_from_slice(body);
    }

    fn double(&mut self, name: &str, number: u32, x: f64) {
        if x.to_bits() != 0 {
            self.optional_double(name, number, x);
        }
    }

    fn optional_double(&mut self, _: &str, number: u32, x: f64) {
        put_tag(self.buf, number, I64);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    fn doubles(&mut self, _: &str, number: u32, xs: &[f64]) {
        if xs.is_empty() {
            return;
        }
        put_tag(self.buf, number, LEN);
        put_varint(self.buf, 8 * xs.len() as u64);
        for x in xs {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
    }

    fn string(&mut self, _: &str, number: u32, s: &str) {
        if s.is_empty() {
            return;
        }
        put_tag(self.buf, number, LEN);
        put_varint(self.buf, s.len() as u64);
        self.buf.extend_from_slice(s.as_bytes());
    }

    fn enumeration(&mut self, _: &str, number: u32, v: i32) {
        if v != 0 {
            put_tag(self.buf, number, VARINT);
            // Negative enum values are sign-extended to ten bytes, as for int32.
            put_varint(self.buf, i64::from(v) as u64);
        }
    }

    fn message<F: Fn(&mut Self)>(&mut self, _: &str, number: u32, _: &str, body: F) {
        let at = start_len_delimited(self.buf, number);
        body(self);
        finish_len_delimited(self.buf, at);
    }

    fn messages<F: Fn(&mut Self, usize)>(
        &mut self,
        _: &str,
        number: u32,
        _: &str,
        n: usize,
        body: F,
    ) {
        // Repeated messages are never packed: one length-delimited record per element.
        for i in 0..n {
            let at = start_len_delimited(self.buf, number);
            body(self, i);
            finish_len_delimited(self.buf, at);
        }
    }
}

/// C_b^n of `euler` as a quaternion (x, y, z, w), with the sign that is nearest `prev`:
/// q and −q are the same attitude, and a sign flip between samples would make viewers that
/// interpolate take the long way round.
pub(super) fn attitude_quat(euler: &Euler, prev: Option<Quaternion>) -> Quaternion {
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
pub(super) fn nearest_sign(q: Quaternion, prev: Option<Quaternion>) -> Quaternion {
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
