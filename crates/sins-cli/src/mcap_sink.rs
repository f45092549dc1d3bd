//! The MCAP log of one run, viewable in Foxglove, and a reader for it.
//!
//! [`McapSink`] is a [`SampleSink`]: every logged instant becomes one JSON message (schema
//! encoding `jsonschema`) on each of these channels, in zstd-compressed chunks:
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/errors` | `sinsrot.Errors` | every error quantity, `<name>_err_<unit>` (Plot panel) |
//! | `/truth/fix`, `/nav/fix` | `foxglove.LocationFix` | true and navigated track (Map panel) |
//! | `/truth/pose`, `/nav/pose` | `foxglove.FrameTransform` | attitude and local position (3D panel) |
//! | `/turntable` | `sinsrot.Turntable` | table angle, rate and encoder reading |
//! | `/imu` | `sinsrot.ImuIncrements` | the Δθ, Δv the mechanization used |
//! | `/analytic` | `sinsrot.Analytic` | with `--analytic` only: the predicted mean error and 1σ of every quantity |
//!
//! `/analytic` has one message per logged instant, with the same log time and `timestamp`
//! as `/errors`: `<name>_err_<unit>` (mean) and `<name>_err_<unit>_sigma` (1σ). JSON has no
//! NaN, and Foxglove's JSON-schema reader takes only one type per field, so a value that is
//! not finite is left out of the message (the schema requires only `timestamp`).
//! Log and publish times are the simulation time in nanoseconds, and every message's
//! `timestamp` is the same instant, so the file's timeline is the run's.
//! Two metadata records describe the run: `scenario` (`toml`, `name`) and `sinsrot`
//! (`version`, `imu_full_rate`).
//!
//! The file is written as `<path>.tmp` and renamed to `<path>` only by [`McapSink::finish`],
//! so a run that fails or is interrupted never leaves a file that looks complete.

use crate::error::CliError;
use mcap::records::{op, MessageHeader, Metadata, Record};
use mcap::sans_io::{LinearReadEvent, LinearReaderOptions};
use mcap::{Compression, McapError, WriteOptions, Writer};
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;
use sins_core::analytic::{PredictionSample, PredictionSink};
use sins_core::attitude::{angle_diff, Euler};
use sins_core::earth::{EarthState, Position};
use sins_core::errors::N_QUANTITIES;
use sins_core::frames::{Vec3, N};
use sins_core::sim::{Sample, SampleSink};
use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";

/// JSON schema of `/errors`.
pub const ERRORS_SCHEMA: &str = include_str!("../schemas/Errors.json");
/// Foxglove's `foxglove.LocationFix` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const LOCATION_FIX_SCHEMA: &str = include_str!("../schemas/LocationFix.json");
/// Foxglove's `foxglove.FrameTransform` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const FRAME_TRANSFORM_SCHEMA: &str = include_str!("../schemas/FrameTransform.json");
/// JSON schema of `/turntable`.
pub const TURNTABLE_SCHEMA: &str = include_str!("../schemas/Turntable.json");
/// JSON schema of `/imu`.
pub const IMU_SCHEMA: &str = include_str!("../schemas/ImuIncrements.json");
/// JSON schema of `/analytic`.
pub const ANALYTIC_SCHEMA: &str = include_str!("../schemas/Analytic.json");

/// The channel of the analytic prediction (topic, schema name, schema text), written after
/// the channels of [`TOPICS`] by a sink created with `analytic` set.
pub const ANALYTIC_TOPIC: (&str, &str, &str) = ("/analytic", "sinsrot.Analytic", ANALYTIC_SCHEMA);

/// Every channel the sink writes: (topic, schema name, schema text), in writing order.
pub const TOPICS: [(&str, &str, &str); 7] = [
    ("/errors", "sinsrot.Errors", ERRORS_SCHEMA),
    ("/truth/fix", "foxglove.LocationFix", LOCATION_FIX_SCHEMA),
    ("/nav/fix", "foxglove.LocationFix", LOCATION_FIX_SCHEMA),
    (
        "/truth/pose",
        "foxglove.FrameTransform",
        FRAME_TRANSFORM_SCHEMA,
    ),
    (
        "/nav/pose",
        "foxglove.FrameTransform",
        FRAME_TRANSFORM_SCHEMA,
    ),
    ("/turntable", "sinsrot.Turntable", TURNTABLE_SCHEMA),
    ("/imu", "sinsrot.ImuIncrements", IMU_SCHEMA),
];

/// `frame_id` of the LocationFix messages (latitude and longitude are WGS-84 geodetic).
pub const FIX_FRAME_ID: &str = "wgs84";
/// Parent frame of the poses: East-North-Up with its origin at the run's true start position.
pub const ENU_FRAME_ID: &str = "enu";
/// Child frame of `/truth/pose`.
pub const TRUTH_BODY_FRAME_ID: &str = "truth_body";
/// Child frame of `/nav/pose`.
pub const NAV_BODY_FRAME_ID: &str = "nav_body";

const TO_DEG: f64 = 180.0 / std::f64::consts::PI;
const NS_PER_S: u64 = 1_000_000_000;

// Indexes into `McapSink::channels`, in the order of `TOPICS`.
const ERRORS: usize = 0;
const TRUTH_FIX: usize = 1;
const NAV_FIX: usize = 2;
const TRUTH_POSE: usize = 3;
const NAV_POSE: usize = 4;
const TURNTABLE: usize = 5;
const IMU: usize = 6;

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
struct Time {
    sec: u32,
    nsec: u32,
}

impl Time {
    /// From the log time, so that `timestamp` and log time agree to the nanosecond.
    fn from_ns(ns: u64) -> Self {
        Self {
            // u32 seconds last 136 years of simulated time; saturate rather than wrap.
            sec: u32::try_from(ns / NS_PER_S).unwrap_or(u32::MAX),
            nsec: (ns % NS_PER_S) as u32,
        }
    }
}

#[derive(Clone, Copy, Debug, Serialize)]
struct Vector3 {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Clone, Copy, Debug, Serialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

/// `foxglove.LocationFix`.
#[derive(Serialize)]
struct LocationFix {
    timestamp: Time,
    frame_id: &'static str,
    latitude: f64,
    longitude: f64,
    altitude: f64,
    position_covariance: [f64; 9],
    position_covariance_type: u8,
    heading: f64,
    velocity: Vector3,
}

/// `foxglove.FrameTransform`.
#[derive(Serialize)]
struct FrameTransform {
    timestamp: Time,
    parent_frame_id: &'static str,
    child_frame_id: &'static str,
    translation: Vector3,
    rotation: Quaternion,
}

/// `sinsrot.Turntable`.
#[derive(Serialize)]
struct Turntable {
    timestamp: Time,
    angle_deg: f64,
    rate_dps: f64,
    encoder_deg: f64,
}

/// `sinsrot.ImuIncrements`.
#[derive(Serialize)]
struct ImuIncrements {
    timestamp: Time,
    delta_theta_rad: [f64; 3],
    delta_v_mps: [f64; 3],
}

/// `sinsrot.Errors`: the field names are only known from `QUANTITIES`, so it is a map; a
/// value that is not finite is left out (JSON has no NaN).
struct Errors<'a> {
    timestamp: Time,
    keys: &'a [String],
    values: &'a [f64; N_QUANTITIES],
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
struct Analytic<'a> {
    timestamp: Time,
    mean_keys: &'a [String],
    sigma_keys: &'a [String],
    p: &'a PredictionSample,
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

/// The origin of the `enu` frame: the true position of the first sample and the Earth radii
/// there, for the local tangent-plane approximation.
#[derive(Clone, Copy, Debug)]
struct EnuOrigin {
    pos: Position,
    /// R_M + h₀, m.
    r_mh: f64,
    /// (R_N + h₀) cos L₀, m.
    lon_radius: f64,
}

impl EnuOrigin {
    fn new(pos: &Position) -> Self {
        // Only the radii are used, which do not depend on the velocity.
        let e = EarthState::new(pos, &Vec3::<N>::zeros());
        Self {
            pos: *pos,
            r_mh: e.r_mh,
            lon_radius: e.r_nh * e.cos_lat,
        }
    }

    /// East, north, up of `p` from the origin, m: δλ·(R_N + h₀) cos L₀, δL·(R_M + h₀), δh.
    /// Good to a few metres per 10 km, which is what a 3D view of the run needs.
    fn enu(&self, p: &Position) -> Vector3 {
        Vector3 {
            x: angle_diff(p.lon, self.pos.lon) * self.lon_radius,
            y: (p.lat - self.pos.lat) * self.r_mh,
            z: p.height - self.pos.height,
        }
    }
}

/// C_b^n of `euler` as a quaternion (x, y, z, w), with the sign that is nearest `prev`:
/// q and −q are the same attitude, and a sign flip between samples would make viewers that
/// interpolate take the long way round.
fn attitude_quat(euler: &Euler, prev: Option<Quaternion>) -> Quaternion {
    let q = euler.to_c_b_n().to_quat().q;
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

fn location_fix(ts: Time, euler: &Euler, v_n: &Vec3<N>, pos: &Position) -> LocationFix {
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

/// Where a run's MCAP file is being written.
///
/// Create it with [`McapSink::create`], pass it to `sins_core::sim::run` as the sink, then
/// call [`McapSink::finish`]. Memory stays bounded whatever the run length: messages stream
/// into 1 MiB chunks that are compressed and written out as they fill (only one small index
/// entry per chunk is kept until the end).
///
/// Every call to `sample` writes one message on every channel, `/imu` included; how often
/// it is called is the caller's choice (the log rate, or every IMU interval when the user
/// asked for full-rate IMU increments, recorded in the `sinsrot` metadata).
pub struct McapSink {
    /// `None` once finished (or handed back to be discarded).
    writer: Option<Writer<BufWriter<File>>>,
    /// The final name, used in error messages.
    path: PathBuf,
    /// Where the file is written until it is complete.
    tmp_path: PathBuf,
    /// Channel ids in the order of `TOPICS`.
    channels: [u16; TOPICS.len()],
    /// `/errors` field names, built once (also the mean fields of `/analytic`).
    error_keys: Vec<String>,
    /// The `/analytic` channel id, if the sink was created with `analytic`.
    analytic: Option<u16>,
    /// `/analytic` 1σ field names, `<name>_err_<unit>_sigma`.
    sigma_keys: Vec<String>,
    /// Number of predicted samples written (their sequence number).
    predictions: u32,
    /// The first write error; later samples are ignored and `finish` returns it.
    error: Option<CliError>,
    /// Number of samples written (the messages' sequence number).
    samples: u32,
    origin: Option<EnuOrigin>,
    last_truth_q: Option<Quaternion>,
    last_nav_q: Option<Quaternion>,
    /// Reusable serialization buffer.
    buf: Vec<u8>,
    /// Set once the file has its final name: then Drop must not remove anything.
    completed: bool,
}

/// A writer failure as a CLI error naming the output file.
fn write_error(path: &Path, e: McapError) -> CliError {
    match e {
        McapError::Io(io) => CliError::write(path, &io),
        other => CliError::failure(format!("cannot write `{}`: {other}", path.display())),
    }
}

/// `<path>.tmp`: in the same directory, so that the final rename does not cross filesystems.
fn temp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
}

/// The channel ids of a new file: those of [`TOPICS`], and `/analytic` if asked for.
type Channels = ([u16; TOPICS.len()], Option<u16>);

/// Writes the header, schemas, channels and metadata.
fn open_writer(
    file: File,
    scenario_toml: &str,
    run_name: &str,
    imu_full_rate: bool,
    analytic: bool,
) -> Result<(Writer<BufWriter<File>>, Channels), McapError> {
    let options = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .library(format!(
            "sinsrot/{} {}",
            env!("CARGO_PKG_VERSION"),
            mcap::LIBRARY_IDENTIFIER
        ))
        // The CLI runs many runs in parallel and a 10 Hz log is small: one compressor thread
        // per file, not one per CPU per file.
        .compression_threads(0)
        // Level 1: the logs are small and regular; the default level spent more time in the
        // compressor than the whole simulation.
        .compression_level(1);
    let mut w = options.create(BufWriter::new(file))?;
    let mut channels = [0u16; TOPICS.len()];
    for (id, (topic, schema_name, schema)) in channels.iter_mut().zip(TOPICS.iter()) {
        // add_schema returns the existing id for a schema already added (the fixes and poses).
        let schema_id = w.add_schema(schema_name, SCHEMA_ENCODING, schema.as_bytes())?;
        *id = w.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())?;
    }
    // After the others, so that a file without it is what it was before `--analytic` existed.
    let analytic = if analytic {
        let (topic, schema_name, schema) = ANALYTIC_TOPIC;
        let schema_id = w.add_schema(schema_name, SCHEMA_ENCODING, schema.as_bytes())?;
        Some(w.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())?)
    } else {
        None
    };
    w.write_metadata(&Metadata {
        name: "scenario".into(),
        metadata: BTreeMap::from([
            ("toml".to_string(), scenario_toml.to_string()),
            ("name".to_string(), run_name.to_string()),
        ]),
    })?;
    w.write_metadata(&Metadata {
        name: "sinsrot".into(),
        metadata: BTreeMap::from([
            ("version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            ("imu_full_rate".to_string(), imu_full_rate.to_string()),
        ]),
    })?;
    Ok((w, (channels, analytic)))
}

impl McapSink {
    /// Starts the MCAP file of a run at `path` (written as `<path>.tmp` until
    /// [`finish`](Self::finish)), recording the scenario text and run name as metadata.
    /// `imu_full_rate` says that the caller will call `sample` at every IMU interval
    /// rather than at the log rate; it is recorded in the `sinsrot` metadata. `analytic`
    /// adds the `/analytic` channel, which the sink's [`PredictionSink`] side writes.
    pub fn create(
        path: &Path,
        scenario_toml: &str,
        run_name: &str,
        imu_full_rate: bool,
        analytic: bool,
    ) -> Result<McapSink, CliError> {
        let tmp_path = temp_path(path);
        let file = File::create(&tmp_path).map_err(|e| CliError::write(path, &e))?;
        let opened = open_writer(file, scenario_toml, run_name, imu_full_rate, analytic);
        let (writer, (channels, analytic)) = match opened {
            Ok(x) => x,
            Err(e) => {
                // Best effort: the error being reported matters more than a failed cleanup.
                let _ = fs::remove_file(&tmp_path);
                return Err(write_error(path, e));
            }
        };
        Ok(McapSink {
            writer: Some(writer),
            path: path.to_path_buf(),
            tmp_path,
            channels,
            error_keys: sins_core::errors::field_names(),
            analytic,
            sigma_keys: sins_core::analytic::sigma_field_names(),
            predictions: 0,
            error: None,
            samples: 0,
            origin: None,
            last_truth_q: None,
            last_nav_q: None,
            buf: Vec::with_capacity(1024),
            completed: false,
        })
    }

    /// Completes the file and gives it its final name. Returns the first error met while
    /// writing, if any; after an error the temporary file is removed and no file is left.
    pub fn finish(mut self) -> Result<(), CliError> {
        if let Some(e) = self.error.take() {
            return Err(e); // Drop removes the temporary file.
        }
        let Some(mut w) = self.writer.take() else {
            return Err(CliError::failure(format!(
                "cannot write `{}`: the MCAP writer is gone",
                self.path.display()
            )));
        };
        if let Err(e) = w.finish() {
            // into_inner, so that the writer's Drop does not try to finish again.
            drop(w.into_inner());
            return Err(write_error(&self.path, e));
        }
        let file = w
            .into_inner()
            .into_inner()
            .map_err(|e| CliError::write(&self.path, e.error()))?;
        // On disk before the rename, so that a file with the final name is a complete one.
        file.sync_all()
            .map_err(|e| CliError::write(&self.path, &e))?;
        drop(file);
        fs::rename(&self.tmp_path, &self.path).map_err(|e| {
            CliError::failure(format!(
                "cannot rename `{}` to `{}`: {e}",
                self.tmp_path.display(),
                self.path.display()
            ))
        })?;
        self.completed = true;
        Ok(())
    }

    /// Keeps the first error; from then on samples are ignored.
    fn fail(&mut self, e: CliError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Serializes `msg` and writes it on channel `ch` (of [`TOPICS`]) at `ns`.
    fn put<T: Serialize>(&mut self, ch: usize, ns: u64, msg: &T) -> Result<(), CliError> {
        let header = MessageHeader {
            channel_id: self.channels[ch],
            sequence: self.samples,
            log_time: ns,
            publish_time: ns,
        };
        self.put_on(TOPICS[ch].0, header, msg)
    }

    /// Serializes `msg` and writes it with `header` (`topic` names it in errors).
    fn put_on<T: Serialize>(
        &mut self,
        topic: &str,
        header: MessageHeader,
        msg: &T,
    ) -> Result<(), CliError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, msg).map_err(|e| {
            CliError::failure(format!(
                "cannot write `{}`: encoding a {topic} message: {e}",
                self.path.display(),
            ))
        })?;
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        w.write_to_known_channel(&header, &self.buf)
            .map_err(|e| write_error(&self.path, e))
    }

    /// Writes every channel's message for one sample.
    fn write_sample(&mut self, s: &Sample) -> Result<(), CliError> {
        let ns = sim_time_ns(s.truth.t);
        let ts = Time::from_ns(ns);
        let origin = *self
            .origin
            .get_or_insert_with(|| EnuOrigin::new(&s.truth.pos));

        let keys = std::mem::take(&mut self.error_keys);
        let r = self.put(
            ERRORS,
            ns,
            &Errors {
                timestamp: ts,
                keys: &keys,
                values: &s.errors.values,
            },
        );
        self.error_keys = keys;
        r?;

        let t = &s.truth;
        self.put(TRUTH_FIX, ns, &location_fix(ts, &t.euler, &t.v_n, &t.pos))?;
        self.put(
            NAV_FIX,
            ns,
            &location_fix(ts, &s.nav_euler, &s.nav_v_n, &s.nav_pos),
        )?;

        let q = attitude_quat(&t.euler, self.last_truth_q);
        self.last_truth_q = Some(q);
        self.put(
            TRUTH_POSE,
            ns,
            &FrameTransform {
                timestamp: ts,
                parent_frame_id: ENU_FRAME_ID,
                child_frame_id: TRUTH_BODY_FRAME_ID,
                translation: origin.enu(&t.pos),
                rotation: q,
            },
        )?;
        let q = attitude_quat(&s.nav_euler, self.last_nav_q);
        self.last_nav_q = Some(q);
        self.put(
            NAV_POSE,
            ns,
            &FrameTransform {
                timestamp: ts,
                parent_frame_id: ENU_FRAME_ID,
                child_frame_id: NAV_BODY_FRAME_ID,
                translation: origin.enu(&s.nav_pos),
                rotation: q,
            },
        )?;

        self.put(
            TURNTABLE,
            ns,
            &Turntable {
                timestamp: ts,
                angle_deg: s.table_angle_rad * TO_DEG,
                rate_dps: s.table_rate_rps * TO_DEG,
                encoder_deg: s.encoder_rad * TO_DEG,
            },
        )?;
        self.put(
            IMU,
            ns,
            &ImuIncrements {
                timestamp: ts,
                delta_theta_rad: s.delta_theta,
                delta_v_mps: s.delta_v,
            },
        )?;
        self.samples = self.samples.wrapping_add(1);
        Ok(())
    }
}

impl SampleSink for McapSink {
    fn sample(&mut self, s: &Sample) {
        // `sample` cannot fail: keep the first error for `finish`.
        if self.error.is_some() || self.writer.is_none() {
            return;
        }
        if let Err(e) = self.write_sample(s) {
            self.fail(e);
        }
    }
}

impl McapSink {
    /// Writes one `/analytic` message.
    fn write_prediction(&mut self, p: &PredictionSample) -> Result<(), CliError> {
        let Some(channel_id) = self.analytic else {
            return Err(CliError::failure(format!(
                "cannot write `{}`: a predicted sample for a log created without the /analytic channel",
                self.path.display()
            )));
        };
        let ns = sim_time_ns(p.t);
        let header = MessageHeader {
            channel_id,
            sequence: self.predictions,
            log_time: ns,
            publish_time: ns,
        };
        let (means, sigmas) = (
            std::mem::take(&mut self.error_keys),
            std::mem::take(&mut self.sigma_keys),
        );
        let r = self.put_on(
            ANALYTIC_TOPIC.0,
            header,
            &Analytic {
                timestamp: Time::from_ns(ns),
                mean_keys: &means,
                sigma_keys: &sigmas,
                p,
            },
        );
        (self.error_keys, self.sigma_keys) = (means, sigmas);
        r?;
        self.predictions = self.predictions.wrapping_add(1);
        Ok(())
    }
}

impl PredictionSink for McapSink {
    /// Writes the predicted sample on `/analytic` (called right after the run's sample of
    /// the same instant).
    fn prediction(&mut self, p: &PredictionSample) {
        if self.error.is_some() || self.writer.is_none() {
            return;
        }
        if let Err(e) = self.write_prediction(p) {
            self.fail(e);
        }
    }
}

impl Drop for McapSink {
    /// An unfinished sink leaves no file: the temporary file is removed.
    fn drop(&mut self) {
        if let Some(w) = self.writer.take() {
            // into_inner, not drop: the mcap Writer's Drop would complete the file.
            drop(w.into_inner());
        }
        if !self.completed {
            // Nothing to report from a destructor; a leftover `.tmp` is harmless.
            let _ = fs::remove_file(&self.tmp_path);
        }
    }
}

/// The bytes of a file, or a usage error naming it.
fn read_mcap(path: &Path) -> Result<Vec<u8>, CliError> {
    fs::read(path).map_err(|e| CliError::read(path, &e))
}

fn invalid(name: &str, e: McapError) -> CliError {
    CliError::usage(format!("`{name}` is not a complete MCAP file: {e}"))
}

/// Every message of an MCAP file written by [`McapSink`]: topic → (log time in seconds,
/// message) in log-time order. The file is read whole. A file that is not MCAP, is
/// incomplete, or has a message that is not JSON is a usage error naming it.
pub fn read_topics(
    path: &Path,
) -> Result<BTreeMap<String, Vec<(f64, serde_json::Value)>>, CliError> {
    read_topics_bytes(&read_mcap(path)?, &path.display().to_string())
}

/// [`read_topics`] over the bytes of an MCAP file; `name` names the input in every error.
/// Arbitrary bytes give an error, never a panic.
///
/// The messages are linked to their channels with the checks of mcap's `MessageStream`
/// (a schema or channel redefined differently, a channel of an unknown schema, a message
/// of an unknown channel are errors); the summary after the data end record is not
/// re-checked.
pub fn read_topics_bytes(
    bytes: &[u8],
    name: &str,
) -> Result<BTreeMap<String, Vec<(f64, serde_json::Value)>>, CliError> {
    check_chunk_framing(bytes, name)?;
    let mut channels = mcap::read::ChannelAccumulator::default();
    let mut past_data_end = false;
    let mut out: BTreeMap<String, Vec<(u64, serde_json::Value)>> = BTreeMap::new();
    for_each_record(bytes, name, true, |opcode, body| {
        if past_data_end {
            return Ok(());
        }
        let parse = || mcap::parse_record(opcode, body).map_err(|e| invalid(name, e));
        match opcode {
            // A chunk may not hold a data end record (MCAP specification).
            op::DATA_END => past_data_end = true,
            op::SCHEMA => {
                if let Record::Schema { header, data } = parse()? {
                    channels
                        .add_schema_from_slice(header, &data)
                        .map_err(|e| invalid(name, e))?;
                }
            }
            op::CHANNEL => {
                if let Record::Channel(c) = parse()? {
                    channels.add_channel(c).map_err(|e| invalid(name, e))?;
                }
            }
            op::MESSAGE => {
                if let Record::Message { header, data } = parse()? {
                    let channel = channels.get(header.channel_id).ok_or_else(|| {
                        invalid(
                            name,
                            McapError::UnknownChannel(header.sequence, header.channel_id),
                        )
                    })?;
                    let topic = &channel.topic;
                    if channel.message_encoding != MESSAGE_ENCODING {
                        return Err(CliError::usage(format!(
                            "`{name}`: topic `{topic}` has message encoding `{}`, expected \
                             `{MESSAGE_ENCODING}`",
                            channel.message_encoding
                        )));
                    }
                    let v: serde_json::Value = serde_json::from_slice(&data).map_err(|e| {
                        CliError::usage(format!(
                            "`{name}`: a message on `{topic}` is not JSON: {e}"
                        ))
                    })?;
                    out.entry(topic.clone())
                        .or_default()
                        .push((header.log_time, v));
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    Ok(out
        .into_iter()
        .map(|(topic, mut msgs)| {
            // The sink writes in time order; a stable sort keeps that and orders other files.
            msgs.sort_by_key(|(t, _)| *t);
            let msgs = msgs
                .into_iter()
                .map(|(ns, v)| (ns as f64 * 1e-9, v))
                .collect();
            (topic, msgs)
        })
        .collect())
}

/// The metadata records of an MCAP file: name → key → value (a later record with the same
/// name replaces an earlier one). A file that is not MCAP is a usage error naming it.
pub fn read_metadata(path: &Path) -> Result<BTreeMap<String, BTreeMap<String, String>>, CliError> {
    read_metadata_bytes(&read_mcap(path)?, &path.display().to_string())
}

/// [`read_metadata`] over the bytes of an MCAP file; `name` names the input in every error.
/// Arbitrary bytes give an error, never a panic.
pub fn read_metadata_bytes(
    bytes: &[u8],
    name: &str,
) -> Result<BTreeMap<String, BTreeMap<String, String>>, CliError> {
    let mut out = BTreeMap::new();
    for_each_record(bytes, name, false, |opcode, body| {
        if opcode == op::METADATA {
            if let Record::Metadata(m) =
                mcap::parse_record(opcode, body).map_err(|e| invalid(name, e))?
            {
                out.insert(m.name, m.metadata);
            }
        }
        Ok(())
    })?;
    Ok(out)
}

/// Calls `f(opcode, body)` on every record of an MCAP file in file order, the records inside
/// the chunks in place of the chunks if `flatten`; a usage error naming `name` if the file
/// does not begin with the MCAP magic or its framing is broken (a record runs past the end
/// of the file, the end magic is missing, ...).
///
/// This drives mcap's sans-io reader rather than its `MessageStream` and `LinearReader`
/// because those cannot be given arbitrary bytes: `MessageStream` sets no bound on the
/// length that a record inside a compressed chunk declares, and allocates that length
/// before decompressing (a few corrupt bytes ask for exabytes), and both parse every record,
/// where `parse_record` panics on an attachment shorter than its header. Here every record
/// is bounded by the file's length, as mcap's `LinearReader` bounds them (the records of a
/// sinsrot file, schemas and small JSON messages, are each far shorter than the file), and
/// the callers parse only the records they read.
fn for_each_record(
    bytes: &[u8],
    name: &str,
    flatten: bool,
    mut f: impl FnMut(u8, &[u8]) -> Result<(), CliError>,
) -> Result<(), CliError> {
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(CliError::usage(format!("`{name}` is not an MCAP file")));
    }
    let options = LinearReaderOptions::default()
        .with_record_length_limit(bytes.len())
        .with_emit_chunks(!flatten);
    let mut reader = mcap::sans_io::LinearReader::new_with_options(options);
    let mut rest = bytes;
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| invalid(name, e))? {
            LinearReadEvent::ReadRequest(need) => {
                // Zero bytes at the end of the file tell the reader it has ended.
                let n = need.min(rest.len());
                reader.insert(n).copy_from_slice(&rest[..n]);
                reader.notify_read(n);
                rest = &rest[n..];
            }
            LinearReadEvent::Record { opcode, data } => f(opcode, data)?,
        }
    }
    Ok(())
}

/// A usage error naming `name` if a record inside an uncompressed chunk runs past the end of
/// its chunk. mcap's sans-io reader, flattening a chunk, subtracts each such record's length
/// from what is left of the chunk unchecked (an overflow on a corrupt file), so this is
/// checked first, on the chunks whole.
fn check_chunk_framing(bytes: &[u8], name: &str) -> Result<(), CliError> {
    // Each record: opcode (1 byte), length (u64 LE), body.
    const OPCODE_LEN: usize = 9;
    for_each_record(bytes, name, false, |opcode, body| {
        if opcode != op::CHUNK {
            return Ok(());
        }
        let data = match mcap::parse_record(opcode, body).map_err(|e| invalid(name, e))? {
            Record::Chunk { header, data } if header.compression.is_empty() => data,
            _ => return Ok(()),
        };
        let mut rest: &[u8] = &data;
        while !rest.is_empty() {
            let len = rest
                .get(1..OPCODE_LEN)
                .and_then(|b| <[u8; 8]>::try_from(b).ok())
                .map(u64::from_le_bytes)
                .filter(|&len| len <= (rest.len() - OPCODE_LEN) as u64);
            let Some(len) = len else {
                return Err(CliError::usage(format!(
                    "`{name}` is not a complete MCAP file: a record runs past the end of its \
                     uncompressed chunk"
                )));
            };
            rest = &rest[OPCODE_LEN + len as usize..];
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;
    use sins_core::errors::QUANTITIES;
    use sins_core::scenario::Scenario;
    use sins_core::sim::{log_decimation, run, SimConfig};

    const SCENARIO: &str = "duration_s = 20\n[turntable]\nschedule = \"continuous\"\n";
    const LOG_RATE_HZ: f64 = 10.0;
    /// The reference copy of Foxglove's schemas in the development environment only.
    const FOXGLOVE_REFERENCE: &str = "/work/shared/foxglove-schemas";

    fn config() -> SimConfig {
        Scenario::from_toml_str(SCENARIO)
            .expect("test scenario parses")
            .to_sim_config()
    }

    /// Samples `run` delivers: the start, every `decim` intervals, and the end if it is not
    /// already one of those.
    fn expected_samples(cfg: &SimConfig) -> usize {
        let n = cfg.steps();
        let d = log_decimation(cfg.imu.rate_hz, LOG_RATE_HZ);
        1 + (n / d) as usize + usize::from(!n.is_multiple_of(d))
    }

    /// Runs the test scenario into `path`, returning the samples the sink was given.
    fn write_run(path: &Path) -> Vec<Sample> {
        let cfg = config();
        let mut sink = McapSink::create(path, SCENARIO, &cfg.name, false, false).expect("create");
        let mut samples = Vec::new();
        {
            let mut tee = |s: &Sample| {
                sink.sample(s);
                samples.push(*s);
            };
            run(&cfg, LOG_RATE_HZ, &mut tee);
        }
        sink.finish().expect("finish");
        samples
    }

    /// Checks `v` against the JSON-schema subset our schemas use: type, properties,
    /// required, items, minItems/maxItems, minimum/maximum, const, oneOf.
    fn validate(v: &Value, schema: &Value, at: &str) -> Result<(), String> {
        let s = schema
            .as_object()
            .ok_or(format!("{at}: schema is not an object"))?;
        if let Some(ty) = s.get("type").and_then(Value::as_str) {
            let ok = match ty {
                "object" => v.is_object(),
                "array" => v.is_array(),
                "string" => v.is_string(),
                "number" => v.is_number(),
                "integer" => v.is_i64() || v.is_u64(),
                "boolean" => v.is_boolean(),
                other => return Err(format!("{at}: unsupported schema type `{other}`")),
            };
            if !ok {
                return Err(format!("{at}: {v} is not of type {ty}"));
            }
        }
        if let Some(c) = s.get("const") {
            if v != c {
                return Err(format!("{at}: {v} != const {c}"));
            }
        }
        if let Some(alts) = s.get("oneOf").and_then(Value::as_array) {
            let n = alts.iter().filter(|a| validate(v, a, at).is_ok()).count();
            if n != 1 {
                return Err(format!("{at}: {v} matches {n} of oneOf"));
            }
        }
        if let Some(x) = v.as_f64() {
            if let Some(min) = s.get("minimum").and_then(Value::as_f64) {
                if x < min {
                    return Err(format!("{at}: {x} < minimum {min}"));
                }
            }
            if let Some(max) = s.get("maximum").and_then(Value::as_f64) {
                if x > max {
                    return Err(format!("{at}: {x} > maximum {max}"));
                }
            }
        }
        if let Some(obj) = v.as_object() {
            if let Some(req) = s.get("required").and_then(Value::as_array) {
                for r in req {
                    let r = r.as_str().ok_or(format!("{at}: bad required entry"))?;
                    if !obj.contains_key(r) {
                        return Err(format!("{at}: missing required `{r}`"));
                    }
                }
            }
            let props = s.get("properties").and_then(Value::as_object);
            for (k, x) in obj {
                // Every field we write must be declared: an undeclared one is a typo.
                let p = props
                    .and_then(|p| p.get(k))
                    .ok_or(format!("{at}: field `{k}` not in the schema"))?;
                validate(x, p, &format!("{at}.{k}"))?;
            }
        }
        if let Some(arr) = v.as_array() {
            let len = arr.len() as u64;
            if let Some(min) = s.get("minItems").and_then(Value::as_u64) {
                if len < min {
                    return Err(format!("{at}: {len} items < minItems {min}"));
                }
            }
            if let Some(max) = s.get("maxItems").and_then(Value::as_u64) {
                if len > max {
                    return Err(format!("{at}: {len} items > maxItems {max}"));
                }
            }
            if let Some(items) = s.get("items") {
                for (i, x) in arr.iter().enumerate() {
                    validate(x, items, &format!("{at}[{i}]"))?;
                }
            }
        }
        Ok(())
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    fn num(v: &Value, key: &str) -> f64 {
        v[key]
            .as_f64()
            .unwrap_or_else(|| panic!("`{key}` not a number in {v}"))
    }

    #[test]
    fn a_real_run_round_trips() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("run.mcap");
        let samples = write_run(&path);
        let cfg = config();

        // Complete file under its final name, no temporary left.
        assert!(path.is_file());
        assert!(!temp_path(&path).exists());
        let n = expected_samples(&cfg);
        assert_eq!(samples.len(), n);
        assert_eq!(n, 201, "20 s at 10 Hz, plus t = 0");

        // Channels: schema names and encodings, from the summary section.
        let bytes = fs::read(&path).expect("read back");
        let summary = mcap::Summary::read(&bytes)
            .expect("summary parses")
            .expect("has a summary");
        let mut schemas: BTreeMap<String, Value> = BTreeMap::new();
        for (topic, name, text) in TOPICS {
            let ch = summary
                .channels
                .values()
                .find(|c| c.topic == topic)
                .unwrap_or_else(|| panic!("no channel {topic}"));
            assert_eq!(ch.message_encoding, "json", "{topic}");
            let sc = ch.schema.as_ref().expect("channel has a schema");
            assert_eq!(sc.name, name, "{topic}");
            assert_eq!(sc.encoding, "jsonschema", "{topic}");
            assert_eq!(&sc.data[..], text.as_bytes(), "{topic}");
            schemas.insert(
                topic.into(),
                serde_json::from_slice(&sc.data).expect("json"),
            );
        }
        assert_eq!(summary.channels.len(), TOPICS.len());
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, (n * TOPICS.len()) as u64);
        assert!(stats.chunk_count >= 1);
        assert!(summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd"));

        // Raw headers: publish time = log time = the sample's time in ns, sequence = sample.
        let mut per_topic: BTreeMap<String, Vec<(u64, u64, u32)>> = BTreeMap::new();
        for m in mcap::MessageStream::new(&bytes).expect("stream") {
            let m = m.expect("message");
            per_topic.entry(m.channel.topic.clone()).or_default().push((
                m.log_time,
                m.publish_time,
                m.sequence,
            ));
        }
        for (topic, hs) in &per_topic {
            for (i, &(log, publish, seq)) in hs.iter().enumerate() {
                assert_eq!(log, publish, "{topic}");
                assert_eq!(log, sim_time_ns(samples[i].truth.t), "{topic}");
                assert_eq!(seq as usize, i, "{topic}");
            }
        }

        let topics = read_topics(&path).expect("read_topics");
        assert_eq!(topics.len(), TOPICS.len());
        let origin = EnuOrigin::new(&samples[0].truth.pos);
        for (topic, msgs) in &topics {
            assert_eq!(msgs.len(), n, "{topic}");
            let schema = &schemas[topic];
            let mut last = -1.0;
            for (i, (t, v)) in msgs.iter().enumerate() {
                assert!(*t > last, "{topic}: times increase");
                last = *t;
                validate(v, schema, topic).unwrap_or_else(|e| panic!("{e}\n{v}"));
                let ts = &v["timestamp"];
                let ns = ts["sec"].as_u64().expect("sec") * NS_PER_S
                    + ts["nsec"].as_u64().expect("nsec");
                assert_eq!(ns, sim_time_ns(samples[i].truth.t), "{topic} timestamp");
                assert_eq!(*t, ns as f64 * 1e-9, "{topic} log time");
            }
        }

        // Contents against the samples the sink was given.
        for (i, s) in samples.iter().enumerate() {
            let e = &topics["/errors"][i].1;
            for (k, (q, u)) in QUANTITIES.iter().enumerate() {
                let got = num(e, &format!("{q}_err_{u}"));
                assert!(close(got, s.errors.values[k], 1e-15), "{q} at {i}");
            }
            for (topic, pos, euler) in [
                ("/truth/fix", s.truth.pos, s.truth.euler),
                ("/nav/fix", s.nav_pos, s.nav_euler),
            ] {
                let f = &topics[topic][i].1;
                assert_eq!(f["frame_id"], "wgs84");
                assert!(close(num(f, "latitude"), pos.lat * TO_DEG, 1e-15));
                assert!(close(num(f, "longitude"), pos.lon * TO_DEG, 1e-15));
                assert!(close(num(f, "altitude"), pos.height, 1e-15));
                let h = num(f, "heading");
                assert!((0.0..2.0 * std::f64::consts::PI).contains(&h));
                assert!(angle_diff(h, euler.heading).abs() < 1e-12);
                assert_eq!(f["position_covariance"], Value::from(vec![0.0; 9]));
                assert_eq!(f["position_covariance_type"], 0);
            }
            assert!(close(
                num(&topics["/truth/fix"][i].1["velocity"], "x"),
                s.truth.v_n.x(),
                1e-15
            ));
            for (topic, child, pos, euler) in [
                ("/truth/pose", "truth_body", s.truth.pos, s.truth.euler),
                ("/nav/pose", "nav_body", s.nav_pos, s.nav_euler),
            ] {
                let p = &topics[topic][i].1;
                assert_eq!(p["parent_frame_id"], "enu");
                assert_eq!(p["child_frame_id"], child);
                let tr = &p["translation"];
                let want = origin.enu(&pos);
                assert!((num(tr, "x") - want.x).abs() < 1e-9, "{topic} east");
                assert!((num(tr, "y") - want.y).abs() < 1e-9, "{topic} north");
                assert!((num(tr, "z") - want.z).abs() < 1e-9, "{topic} up");
                // The quaternion is C_b^n: it takes body axes into ENU.
                let r = &p["rotation"];
                let q = [num(r, "x"), num(r, "y"), num(r, "z"), num(r, "w")];
                assert_rotates_like(q, &euler, topic);
            }
            let tt = &topics["/turntable"][i].1;
            assert!(close(
                num(tt, "angle_deg"),
                s.table_angle_rad * TO_DEG,
                1e-15
            ));
            assert!(close(num(tt, "rate_dps"), s.table_rate_rps * TO_DEG, 1e-15));
            assert!(close(num(tt, "encoder_deg"), s.encoder_rad * TO_DEG, 1e-15));
            let imu = &topics["/imu"][i].1;
            for k in 0..3 {
                assert!(close(
                    imu["delta_theta_rad"][k].as_f64().expect("number"),
                    s.delta_theta[k],
                    1e-15
                ));
                assert!(close(
                    imu["delta_v_mps"][k].as_f64().expect("number"),
                    s.delta_v[k],
                    1e-15
                ));
            }
        }

        // The scenario's start: 20° N, pose at the origin of `enu`; the table turns.
        let first = &topics["/truth/fix"][0];
        assert_eq!(first.0, 0.0);
        assert!((num(&first.1, "latitude") - 20.0).abs() < 1e-12);
        let tr0 = &topics["/truth/pose"][0].1["translation"];
        assert_eq!(
            (num(tr0, "x"), num(tr0, "y"), num(tr0, "z")),
            (0.0, 0.0, 0.0)
        );
        assert!(num(&topics["/turntable"][n - 1].1, "rate_dps").abs() > 0.0);

        let md = read_metadata(&path).expect("read_metadata");
        assert_eq!(md["scenario"]["toml"], SCENARIO);
        assert_eq!(md["scenario"]["name"], cfg.name);
        assert_eq!(md["sinsrot"]["version"], env!("CARGO_PKG_VERSION"));
        assert_eq!(md["sinsrot"]["imu_full_rate"], "false");
        assert_eq!(md.len(), 2);
    }

    /// A predicted sample with every value distinct, so that a field written under the
    /// wrong name shows.
    fn synthetic_prediction(t: f64, i: usize) -> PredictionSample {
        let mut mean = [0.0; N_QUANTITIES];
        let mut sigma = [0.0; N_QUANTITIES];
        for k in 0..N_QUANTITIES {
            mean[k] = (i * 100 + k) as f64 * 1.25e-3 - 0.1;
            sigma[k] = (i * 100 + k) as f64 * 0.5e-3 + 1e-9;
        }
        PredictionSample { t, mean, sigma }
    }

    #[test]
    fn an_analytic_run_has_the_prediction_beside_the_errors() {
        use sins_core::analytic::run_with_prediction;
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("analytic.mcap");
        let cfg = config();
        let mut sink = McapSink::create(&path, SCENARIO, &cfg.name, false, true).expect("create");
        // The run through the sink; the predicted samples replaced by synthetic ones (the
        // predictor may give zeros), with NaN and ∞ in one of them, which must be left out.
        let mut times = Vec::new();
        let mut given = Vec::new();
        {
            let sink = std::cell::RefCell::new(&mut sink);
            let mut run_side = |s: &Sample| {
                times.push(s.truth.t);
                sink.borrow_mut().sample(s);
            };
            let mut pred_side = |p: &PredictionSample| {
                let mut q = synthetic_prediction(p.t, given.len());
                if given.len() == 3 {
                    q.mean[2] = f64::NAN;
                    q.sigma[8] = f64::INFINITY;
                }
                given.push(q);
                sink.borrow_mut().prediction(&q);
            };
            run_with_prediction(&cfg, LOG_RATE_HZ, &mut run_side, &mut pred_side, &|| false)
                .expect("runs");
        }
        sink.finish().expect("finish");
        let n = expected_samples(&cfg);
        assert_eq!((times.len(), given.len()), (n, n));

        // The channel, its schema, after the others.
        let bytes = fs::read(&path).expect("read back");
        let summary = mcap::Summary::read(&bytes)
            .expect("summary")
            .expect("has one");
        assert_eq!(summary.channels.len(), TOPICS.len() + 1);
        let ch = summary
            .channels
            .values()
            .find(|c| c.topic == "/analytic")
            .expect("an /analytic channel");
        let sc = ch.schema.as_ref().expect("schema");
        assert_eq!(
            (
                sc.name.as_str(),
                sc.encoding.as_str(),
                ch.message_encoding.as_str()
            ),
            ("sinsrot.Analytic", "jsonschema", "json")
        );
        assert_eq!(&sc.data[..], ANALYTIC_SCHEMA.as_bytes());
        assert!(summary
            .channels
            .values()
            .all(|c| c.topic == "/analytic" || c.id < ch.id));
        let schema: Value = serde_json::from_str(ANALYTIC_SCHEMA).expect("json");

        // Same instants as /errors (log time and timestamp); every value as given.
        let topics = read_topics(&path).expect("read_topics");
        let errors = &topics["/errors"];
        let analytic = &topics["/analytic"];
        assert_eq!(analytic.len(), n);
        for (i, ((t, v), (te, e))) in analytic.iter().zip(errors).enumerate() {
            assert_eq!(t, te, "log time at {i}");
            assert_eq!(v["timestamp"], e["timestamp"], "timestamp at {i}");
            assert_eq!(*t, sim_time_ns(times[i]) as f64 * 1e-9);
            validate(v, &schema, "/analytic").unwrap_or_else(|e| panic!("{e}\n{v}"));
            for (k, (q, u)) in QUANTITIES.iter().enumerate() {
                for (key, x) in [
                    (format!("{q}_err_{u}"), given[i].mean[k]),
                    (format!("{q}_err_{u}_sigma"), given[i].sigma[k]),
                ] {
                    if x.is_finite() {
                        assert_eq!(num(v, &key).to_bits(), x.to_bits(), "{key} at {i}");
                    } else {
                        assert!(v.get(&key).is_none(), "{key} at {i} is left out: {v}");
                    }
                }
            }
        }
        assert_eq!(
            analytic[3].1.as_object().expect("object").len(),
            1 + 2 * N_QUANTITIES - 2
        );
        // Sequence numbers count the predicted samples.
        let seqs: Vec<u32> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .map(|m| m.expect("message"))
            .filter(|m| m.channel.topic == "/analytic")
            .map(|m| m.sequence)
            .collect();
        assert_eq!(seqs, (0..n as u32).collect::<Vec<_>>());
    }

    #[test]
    fn a_prediction_for_a_log_without_the_channel_is_an_error_and_leaves_no_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("plain.mcap");
        let mut sink = McapSink::create(&path, SCENARIO, "p", false, false).expect("create");
        sink.prediction(&synthetic_prediction(0.0, 0));
        let e = sink.finish().expect_err("refused");
        assert!(
            e.message.contains("/analytic") && e.message.contains("plain.mcap"),
            "{}",
            e.message
        );
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
    }

    #[test]
    fn the_analytic_schema_has_a_mean_and_a_sigma_per_quantity_in_types_foxglove_reads() {
        let v: Value = serde_json::from_str(ANALYTIC_SCHEMA).expect("json");
        assert_eq!(v["title"], ANALYTIC_TOPIC.1);
        let props = v["properties"].as_object().expect("properties");
        let mut want = vec!["timestamp".to_string()];
        want.extend(QUANTITIES.iter().map(|(q, u)| format!("{q}_err_{u}")));
        want.extend(QUANTITIES.iter().map(|(q, u)| format!("{q}_err_{u}_sigma")));
        let got: Vec<&String> = props.keys().collect();
        let mut sorted_want = want.clone();
        sorted_want.sort();
        let mut sorted_got: Vec<String> = got.into_iter().cloned().collect();
        sorted_got.sort();
        assert_eq!(sorted_got, sorted_want);
        // Foxglove's JSON-schema reader takes a single type name per field (a list such as
        // ["number", "null"] makes it reject the channel): NaN is left out instead.
        for k in &want[1..] {
            assert_eq!(props[k]["type"], "number", "{k}");
        }
        for k in &want[1 + N_QUANTITIES..] {
            assert_eq!(props[k]["minimum"], 0, "{k}");
        }
        assert_eq!(v["required"], serde_json::json!(["timestamp"]));
        assert_eq!(
            props["timestamp"],
            serde_json::from_str::<Value>(ERRORS_SCHEMA).expect("json")["properties"]["timestamp"]
        );
    }

    /// v rotated by the unit quaternion q = (x, y, z, w), written out so that the test does
    /// not share the code it checks.
    fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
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
    fn assert_rotates_like(q: [f64; 4], euler: &Euler, what: &str) {
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((n - 1.0).abs() < 1e-12, "{what}: unit quaternion");
        let c = euler.to_c_b_n().m;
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
    fn the_enu_offsets_follow_the_tangent_plane() {
        let d = std::f64::consts::PI / 180.0;
        let p0 = Position {
            lat: 20.0 * d,
            lon: 110.0 * d,
            height: 500.0,
        };
        let o = EnuOrigin::new(&p0);
        let e = EarthState::new(&p0, &Vec3::<N>::zeros());
        let p = Position {
            lat: p0.lat + 1e-5,
            lon: p0.lon - 2e-5,
            height: 510.0,
        };
        let v = o.enu(&p);
        assert!((v.x - (-2e-5 * e.r_nh * e.cos_lat)).abs() < 1e-9);
        assert!((v.y - 1e-5 * e.r_mh).abs() < 1e-9);
        assert_eq!(v.z, 10.0);
        // ~1.1 m per 1e-5 rad of latitude near 20°: the radii are the Earth's, not degrees.
        assert!((v.y - 63.8).abs() < 1.0, "{}", v.y);
        // Across the antimeridian the east offset stays small.
        let o = EnuOrigin::new(&Position {
            lon: std::f64::consts::PI - 1e-6,
            ..p0
        });
        let w = o.enu(&Position {
            lon: -std::f64::consts::PI + 1e-6,
            ..p0
        });
        assert!(w.x > 0.0 && w.x < 20.0, "{}", w.x);
    }

    #[test]
    fn dropping_an_unfinished_sink_leaves_no_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("partial.mcap");
        let cfg = config();
        {
            let mut sink =
                McapSink::create(&path, SCENARIO, &cfg.name, true, false).expect("create");
            assert!(
                temp_path(&path).is_file(),
                "written under the temporary name"
            );
            assert!(!path.exists(), "the final name only once finished");
            run(&cfg, LOG_RATE_HZ, &mut sink);
        }
        assert!(!temp_path(&path).exists());
        assert!(!path.exists());
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
    }

    #[test]
    fn the_first_error_is_returned_by_finish_and_no_file_is_left() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("failed.mcap");
        let cfg = config();
        let mut sink = McapSink::create(&path, SCENARIO, &cfg.name, false, false).expect("create");
        sink.fail(CliError::failure("first"));
        sink.fail(CliError::failure("second"));
        run(&cfg, LOG_RATE_HZ, &mut sink);
        assert_eq!(sink.samples, 0, "samples after an error are ignored");
        let e = sink.finish().expect_err("the kept error");
        assert_eq!(e.message, "first");
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
    }

    #[test]
    fn create_in_a_missing_directory_fails_naming_the_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("no/such/dir/run.mcap");
        let e = match McapSink::create(&path, SCENARIO, "x", false, false) {
            Ok(_) => panic!("created in a missing directory"),
            Err(e) => e,
        };
        assert_eq!(e.code, crate::error::EXIT_FAILURE);
        assert!(e.message.contains("run.mcap"), "{}", e.message);
    }

    #[test]
    fn reading_what_is_not_mcap_is_a_usage_error_naming_the_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let text = dir.path().join("notes.txt");
        fs::write(&text, "duration_s = 20\n").expect("write");
        let missing = dir.path().join("missing.mcap");
        // An unfinished file: the temporary one of a live sink.
        let partial = dir.path().join("partial.mcap");
        let mut sink = McapSink::create(&partial, SCENARIO, "p", false, false).expect("create");
        run(&config(), LOG_RATE_HZ, &mut sink);
        let tmp = temp_path(&partial);
        // Flush what is written so far so that the file has content to reject.
        if let Some(w) = sink.writer.as_mut() {
            w.flush().expect("flush");
        }
        for p in [&text, &missing, &tmp] {
            for e in [
                read_topics(p).map(|_| ()).expect_err("topics"),
                read_metadata(p).map(|_| ()).expect_err("metadata"),
            ] {
                assert_eq!(e.code, crate::error::EXIT_USAGE, "{}", e.message);
                assert!(
                    e.message.contains(&p.display().to_string()),
                    "{}",
                    e.message
                );
            }
        }
        drop(sink);
    }

    #[test]
    fn the_embedded_schemas_are_json_and_named_as_their_channels() {
        for (topic, name, text) in TOPICS.into_iter().chain([ANALYTIC_TOPIC]) {
            let v: Value = serde_json::from_str(text).unwrap_or_else(|e| panic!("{topic}: {e}"));
            assert_eq!(v["title"], name, "{topic}");
            assert_eq!(v["type"], "object", "{topic}");
            assert!(v["required"]
                .as_array()
                .expect("required")
                .contains(&Value::from("timestamp")));
        }
    }

    #[test]
    fn the_errors_schema_has_one_number_per_quantity_and_requires_only_the_time() {
        let v: Value = serde_json::from_str(ERRORS_SCHEMA).expect("json");
        let props = v["properties"].as_object().expect("properties");
        let mut want: Vec<String> = QUANTITIES
            .iter()
            .map(|(q, u)| format!("{q}_err_{u}"))
            .collect();
        for k in &want {
            assert_eq!(props[k]["type"], "number", "{k}");
        }
        want.insert(0, "timestamp".into());
        let keys: Vec<&String> = props.keys().collect();
        let mut sorted = want.clone();
        sorted.sort();
        let mut got: Vec<String> = keys.into_iter().cloned().collect();
        got.sort();
        assert_eq!(got, sorted);
        let req: Vec<String> = v["required"]
            .as_array()
            .expect("required")
            .iter()
            .map(|x| x.as_str().expect("string").to_string())
            .collect();
        // A value that is not finite is left out of a message (JSON has no NaN).
        assert_eq!(req, ["timestamp"]);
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
    fn the_foxglove_schemas_are_unchanged() {
        let dir = Path::new(FOXGLOVE_REFERENCE);
        if !dir.is_dir() {
            eprintln!("skipped: no reference schemas at {FOXGLOVE_REFERENCE}");
            return;
        }
        for (file, embedded) in [
            ("LocationFix.json", LOCATION_FIX_SCHEMA),
            ("FrameTransform.json", FRAME_TRANSFORM_SCHEMA),
        ] {
            let reference = fs::read(dir.join(file)).expect("reference schema");
            assert!(
                reference == embedded.as_bytes(),
                "{file} differs from upstream"
            );
        }
        let license = fs::read(dir.join("LICENSE")).expect("reference licence");
        let ours = include_bytes!("../schemas/LICENSE-foxglove");
        assert!(license == ours, "LICENSE-foxglove differs from upstream");
    }

    #[test]
    fn a_sink_can_move_to_a_worker_thread() {
        // Sweeps run in parallel: each run's sink must be Send.
        fn send<T: Send>() {}
        send::<McapSink>();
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
