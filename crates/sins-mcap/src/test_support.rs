//! Helpers shared by the MCAP tests: the test run, number comparisons and an independent
//! quaternion rotation.

use crate::McapSink;
use serde_json::Value;
use sins_core::analytic::PredictionSample;
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_core::Euler;
use sins_core::N_QUANTITIES;
use sins_core::{log_decimation, Sample, SampleSink, SimConfig};
use std::path::Path;

/// The test run: 20 s of continuous rotation.
pub(crate) const SCENARIO: &str = "duration_s = 20\n[turntable]\nschedule = \"continuous\"\n";
/// Its log rate, Hz.
pub(crate) const LOG_RATE_HZ: f64 = 10.0;

/// The test run's configuration.
pub(crate) fn config() -> SimConfig {
    Scenario::from_toml_str(SCENARIO)
        .expect("test scenario parses")
        .to_sim_config()
}

/// Samples `run` delivers: the start, every `decim` intervals, and the end if it is not
/// already one of those.
pub(crate) fn expected_samples(cfg: &SimConfig) -> usize {
    let n = cfg.steps();
    let d = log_decimation(cfg.imu.rate_hz, LOG_RATE_HZ);
    1 + (n / d) as usize + usize::from(!n.is_multiple_of(d))
}

/// Runs the test scenario into `path`, returning the samples the sink was given.
pub(crate) fn write_run(path: &Path) -> Vec<Sample> {
    write_run_of(path, SCENARIO, &config())
}

/// Runs `cfg` (made from `toml`, which the log keeps as metadata) into `path`, returning the
/// samples the sink was given.
pub(crate) fn write_run_of(path: &Path, toml: &str, cfg: &SimConfig) -> Vec<Sample> {
    let mut sink =
        McapSink::create(path, toml, &cfg.name, false, false, &cfg.turntable).expect("create");
    let mut samples = Vec::new();
    {
        let mut tee = |s: &Sample| {
            sink.sample(s);
            samples.push(*s);
        };
        run(cfg, LOG_RATE_HZ, &mut tee).expect("no self-alignment to fail");
    }
    sink.finish().expect("finish");
    samples
}

/// The descriptor of message `name` of the log, from its channel's descriptor set.
pub(crate) fn message_descriptor(name: &str) -> prost_reflect::MessageDescriptor {
    let set = crate::protobuf_schema(name).unwrap_or_else(|| panic!("no schema {name}"));
    prost_reflect::DescriptorPool::decode(set)
        .expect("a FileDescriptorSet")
        .get_message_by_name(name)
        .unwrap_or_else(|| panic!("{name} not in its own descriptor set"))
}

/// (name, number) of every field of message `name`, in declaration order.
pub(crate) fn proto_fields(name: &str) -> Vec<(String, u32)> {
    message_descriptor(name)
        .fields()
        .map(|f| (f.name().to_string(), f.number()))
        .collect()
}

/// Every key of the decoded message `v` is a field of message `name`, and every nested
/// object one of the field's message (the shape a JSON schema check gave before).
pub(crate) fn assert_fields_of(v: &Value, name: &str, at: &str) {
    fn check(v: &Value, d: &prost_reflect::MessageDescriptor, at: &str) {
        let Value::Object(m) = v else {
            panic!("{at}: not an object: {v}");
        };
        if d.full_name() == "google.protobuf.Timestamp" {
            assert_eq!(m.keys().collect::<Vec<_>>(), ["sec", "nsec"], "{at}");
            return;
        }
        for (k, x) in m {
            let f = d
                .get_field_by_name(k)
                .unwrap_or_else(|| panic!("{at}: `{k}` is not a field of {}", d.full_name()));
            if let Some(inner) = f.kind().as_message() {
                match x {
                    Value::Array(xs) => xs.iter().for_each(|x| check(x, inner, at)),
                    _ => check(x, inner, at),
                }
            }
        }
    }
    check(v, &message_descriptor(name), at);
}

/// `a` and `b` are the same JSON value: the same keys in the same order, every number of
/// the same kind (integer or not) and every double with the same bits, but for the sign of
/// a zero (prost leaves −0.0 out as it does +0.0, so it reads back as 0).
pub(crate) fn assert_identical(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let (kx, ky): (Vec<&String>, Vec<&String>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{at}: keys");
            for (k, v) in x {
                assert_identical(v, &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: length");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_identical(v, w, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            assert_eq!(x.is_f64(), y.is_f64(), "{at}: {x} vs {y}");
            match (x.as_f64(), y.as_f64()) {
                (Some(p), Some(q)) if x.is_f64() && p == 0.0 => assert_eq!(q, 0.0, "{at}"),
                (Some(p), Some(q)) if x.is_f64() => assert_eq!(p.to_bits(), q.to_bits(), "{at}"),
                _ => assert_eq!(x, y, "{at}"),
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// `a` within `tol` of `b`, relative above 1 and absolute below.
pub(crate) fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// The number at `key` of a JSON object (a panic naming it otherwise).
pub(crate) fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` not a number in {v}"))
}

/// A predicted sample with every value distinct, so that a field written under the
/// wrong name shows.
pub(crate) fn synthetic_prediction(t: f64, i: usize) -> PredictionSample {
    let mut mean = [0.0; N_QUANTITIES];
    let mut sigma = [0.0; N_QUANTITIES];
    for k in 0..N_QUANTITIES {
        mean[k] = (i * 100 + k) as f64 * 1.25e-3 - 0.1;
        sigma[k] = (i * 100 + k) as f64 * 0.5e-3 + 1e-9;
    }
    PredictionSample { t, mean, sigma }
}

/// v rotated by the unit quaternion q = (x, y, z, w), written out so that the test does
/// not share the code it checks.
pub(crate) fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = q;
    // v' = v + 2w (u × v) + 2 u × (u × v), u = (x, y, z)
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v);
    let tt = cross(u, t);
    [
        v[0] + 2.0 * (w * t[0] + tt[0]),
        v[1] + 2.0 * (w * t[1] + tt[1]),
        v[2] + 2.0 * (w * t[2] + tt[2]),
    ]
}

/// `q` is a unit quaternion that takes each body axis to the column of C_b^n.
pub(crate) fn assert_rotates_like(q: [f64; 4], euler: &Euler, what: &str) {
    let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!((n - 1.0).abs() < 1e-12, "{what}: unit quaternion");
    let c = euler.to_c_b_n().matrix();
    for axis in 0..3 {
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let r = rotate(q, e);
        for k in 0..3 {
            assert!(
                (r[k] - c[(k, axis)]).abs() < 1e-12,
                "{what}: body axis {axis}"
            );
        }
    }
}

/// The indexes of the samples a log's channel `topic` has a message of, for samples with
/// `marks` (log time ns, inner and outer table angle rad; in order): every one, or on a
/// channel of [`ONCE_A_SECOND`](crate::channels::ONCE_A_SECOND) the first of each second,
/// any at which the table has turned more than 10° since the last, and the last.
pub(crate) fn carried(topic: &str, marks: &[(u64, f64, f64)]) -> Vec<usize> {
    use crate::channels::{once_a_second_due, SlowMark, ONCE_A_SECOND, TOPICS};
    let slow = ONCE_A_SECOND.iter().any(|&k| TOPICS[k].0 == topic);
    if !slow {
        return (0..marks.len()).collect();
    }
    let mut out = Vec::new();
    let mut last = None;
    for (i, &(ns, inner_rad, outer_rad)) in marks.iter().enumerate() {
        if once_a_second_due(ns, inner_rad, outer_rad, last) {
            out.push(i);
            last = Some(SlowMark {
                ns,
                inner_rad,
                outer_rad,
            });
        }
    }
    if let Some(end) = marks.len().checked_sub(1) {
        if out.last() != Some(&end) {
            out.push(end);
        }
    }
    out
}

/// The log times (ns) and table angles (rad) of `samples`, as [`carried`] takes them.
pub(crate) fn times_ns(samples: &[Sample]) -> Vec<(u64, f64, f64)> {
    samples
        .iter()
        .map(|s| {
            (
                crate::sim_time_ns(s.truth.t),
                s.table_angle_rad,
                s.outer_angle_rad,
            )
        })
        .collect()
}
