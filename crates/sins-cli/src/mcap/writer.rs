//! [`McapSink`]: a run's samples (and predictions) into an MCAP file, streaming.

use super::channels::{
    protobuf_schema, Encoding, ANALYTIC_TOPIC, ENU_FRAME_ID, ERRORS, IMU, NAV_BODY_FRAME_ID,
    NAV_FIX, NAV_POSE, TF, TOPICS, TRUTH_BODY_FRAME_ID, TRUTH_FIX, TRUTH_POSE, TURNTABLE,
};
use super::container::{Container, Options};
use super::messages::{
    attitude_quat, encode_json, encode_protobuf, location_fix, sim_time_ns, Analytic, Errors,
    FrameTransform, FrameTransforms, ImuIncrements, Message, Quaternion, Time, TimeBody, Turntable,
    Vector3, TO_DEG,
};
use super::table_frames::TableFrames;
use crate::error::CliError;
use crate::output::{AtomicFile, WritebackFile};
use sins_core::analytic::{PredictionSample, PredictionSink};
use sins_core::local_enu::LocalEnu;
use sins_core::sim::{Sample, SampleSink};
use sins_core::turntable::TurntableConfig;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Where a run's MCAP file is being written.
///
/// Create it with [`McapSink::create`], pass it to `sins_core::lockstep::run` as the sink, then
/// call [`McapSink::finish`]. Memory stays bounded whatever the run length: messages stream
/// into 1 MiB chunks that a thread of the sink's own compresses and writes out as they fill
/// (at most three chunks in memory; only one small index entry per chunk is kept until the
/// end). Each message is encoded in place into its chunk: no allocation per message.
///
/// Every call to `sample` writes one message on every channel, `/imu` included; how often
/// it is called is the caller's choice (the log rate, or every IMU interval when the user
/// asked for full-rate IMU increments, recorded in the `sinsrot` metadata).
pub struct McapSink {
    /// `None` once finished (or handed back to be discarded).
    writer: Option<Container<BufWriter<WritebackFile>>>,
    /// The final name, used in error messages.
    path: PathBuf,
    /// The file under its temporary name; `None` once renamed. Dropped uncommitted (after an
    /// error, or when the sink is dropped unfinished), it removes the temporary file.
    target: Option<AtomicFile>,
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
    /// The tangent plane of the poses, at the first sample's true position.
    origin: Option<LocalEnu>,
    last_truth_q: Option<Quaternion>,
    last_nav_q: Option<Quaternion>,
    /// The table's chain of frames (`/tf`), of the true geometry.
    table: TableFrames,
    /// Reusable list of the `/tf` transforms of one sample.
    tf: Vec<FrameTransform>,
    /// How the messages are encoded.
    encoding: Encoding,
    /// The last protobuf Timestamp, encoded (every message of a sample has the same).
    time: TimeBody,
}

/// A writer failure as a CLI error naming the output file.
fn write_error(path: &Path, e: std::io::Error) -> CliError {
    CliError::write(path, &e)
}

/// A message's header: its channel, sequence number and time (log = publish time).
#[derive(Clone, Copy)]
struct MessageHeader {
    channel_id: u16,
    sequence: u32,
    log_time: u64,
}

/// The channel ids of a new file: those of [`TOPICS`], and `/analytic` if asked for.
type Channels = ([u16; TOPICS.len()], Option<u16>);

/// The schema of the channels of `schema_name` in `encoding`.
fn schema_data(schema_name: &str, json_schema: &str, encoding: Encoding) -> Vec<u8> {
    match encoding {
        Encoding::Json => json_schema.as_bytes().to_vec(),
        // Every channel's schema name has a descriptor set (a test checks).
        Encoding::Protobuf => protobuf_schema(schema_name).unwrap_or_default(),
    }
}

/// zstd level of the chunks. Level 1 one-shot (measured on a 1 h log, 29 MB of records):
/// 380 MB/s to 8.6 MB; level 3 is 2.5 times slower for a 1% larger file, and the negative
/// (fast) levels trade 5-20% more file for less time that the compressor thread hides anyway.
const ZSTD_LEVEL: i32 = 1;

/// A chunk is closed at 1 MiB of records (the `mcap` crate's default): large enough for
/// zstd, small enough that the last chunk, which nothing overlaps, is compressed in a few
/// milliseconds.
const CHUNK_BYTES: usize = 1 << 20;

/// Writes the header, schemas, channels and metadata.
fn open_writer(
    file: File,
    scenario_toml: &str,
    run_name: &str,
    imu_full_rate: bool,
    analytic: bool,
    encoding: Encoding,
) -> std::io::Result<(Container<BufWriter<WritebackFile>>, Channels)> {
    let mut w = Container::new(
        BufWriter::new(WritebackFile::new(file)),
        &format!("sinsrot/{}", env!("CARGO_PKG_VERSION")),
        Options {
            level: ZSTD_LEVEL,
            chunk_bytes: CHUNK_BYTES,
        },
    )?;
    let (schema_encoding, message_encoding) =
        (encoding.schema_encoding(), encoding.message_encoding());
    // Schema ids from 1 (0 means none), one per schema name; channel ids from 0.
    let mut schema_ids: Vec<&str> = Vec::new();
    let mut next_channel = 0u16;
    let mut add = |w: &mut Container<BufWriter<WritebackFile>>,
                   (topic, schema_name, schema): (&str, &'static str, &str)|
     -> std::io::Result<u16> {
        let schema_id = match schema_ids.iter().position(|n| *n == schema_name) {
            Some(i) => i as u16 + 1,
            None => {
                schema_ids.push(schema_name);
                let id = schema_ids.len() as u16;
                w.schema(
                    id,
                    schema_name,
                    schema_encoding,
                    &schema_data(schema_name, schema, encoding),
                )?;
                id
            }
        };
        let id = next_channel;
        next_channel += 1;
        w.channel(id, schema_id, topic, message_encoding)?;
        Ok(id)
    };
    let mut channels = [0u16; TOPICS.len()];
    for (id, t) in channels.iter_mut().zip(TOPICS) {
        *id = add(&mut w, t)?;
    }
    // After the others, so that a file without it is what it was before `--analytic` existed.
    let analytic = if analytic {
        Some(add(&mut w, ANALYTIC_TOPIC)?)
    } else {
        None
    };
    w.metadata(
        "scenario",
        &BTreeMap::from([
            ("toml".to_string(), scenario_toml.to_string()),
            ("name".to_string(), run_name.to_string()),
        ]),
    )?;
    w.metadata(
        "sinsrot",
        &BTreeMap::from([
            ("version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            ("imu_full_rate".to_string(), imu_full_rate.to_string()),
        ]),
    )?;
    Ok((w, (channels, analytic)))
}

impl McapSink {
    /// Starts the MCAP file of a run at `path` (written as `<path>.tmp` until
    /// [`finish`](Self::finish)), recording the scenario text and run name as metadata.
    /// `imu_full_rate` says that the caller will call `sample` at every IMU interval
    /// rather than at the log rate; it is recorded in the `sinsrot` metadata. `analytic`
    /// adds the `/analytic` channel, which the sink's [`PredictionSink`] side writes.
    /// `encoding` is how the messages are encoded. `table` is the run's TRUE turntable
    /// (`SimConfig::turntable`), whose geometry and, on a dual-axis table, outer gimbal give
    /// the frames `/tf` shows.
    pub fn create(
        path: &Path,
        scenario_toml: &str,
        run_name: &str,
        imu_full_rate: bool,
        analytic: bool,
        encoding: Encoding,
        table: &TurntableConfig,
    ) -> Result<McapSink, CliError> {
        let (target, file) = AtomicFile::create(path)?;
        // On an error `target` is dropped here, and with it the temporary file.
        let (writer, (channels, analytic)) = open_writer(
            file,
            scenario_toml,
            run_name,
            imu_full_rate,
            analytic,
            encoding,
        )
        .map_err(|e| write_error(path, e))?;
        Ok(McapSink {
            writer: Some(writer),
            path: path.to_path_buf(),
            target: Some(target),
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
            table: TableFrames::new(table),
            tf: Vec::new(),
            encoding,
            time: TimeBody::default(),
        })
    }

    /// Completes the file and gives it its final name. Returns the first error met while
    /// writing, if any; after an error the temporary file is removed and no file is left.
    pub fn finish(mut self) -> Result<(), CliError> {
        if let Some(e) = self.error.take() {
            return Err(e); // Drop removes the temporary file.
        }
        let (Some(w), Some(target)) = (self.writer.take(), self.target.take()) else {
            return Err(CliError::failure(format!(
                "cannot write `{}`: the MCAP writer is gone",
                self.path.display()
            )));
        };
        let file = w
            .finish()
            .map_err(|e| write_error(&self.path, e))?
            .into_inner()
            .map_err(|e| CliError::write(&self.path, e.error()))?
            .into_file();
        target.commit(file)
    }

    /// Keeps the first error; from then on samples are ignored.
    fn fail(&mut self, e: CliError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Encodes `msg` and writes it on channel `ch` (of [`TOPICS`]) at `ns`.
    fn put<M: Message>(&mut self, ch: usize, ns: u64, msg: &M) -> Result<(), CliError> {
        let header = MessageHeader {
            channel_id: self.channels[ch],
            sequence: self.samples,
            log_time: ns,
        };
        self.put_on(header, msg)
    }

    /// Encodes `msg` into the file's current chunk with `header`.
    fn put_on<M: Message>(&mut self, header: MessageHeader, msg: &M) -> Result<(), CliError> {
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        let (encoding, time) = (self.encoding, &mut self.time);
        w.message_with(
            header.channel_id,
            header.sequence,
            header.log_time,
            header.log_time,
            |buf| match encoding {
                Encoding::Protobuf => encode_protobuf(buf, msg, time),
                Encoding::Json => encode_json(buf, msg),
            },
        )
        .map_err(|e| write_error(&self.path, e))
    }

    /// Writes every channel's message for one sample.
    fn write_sample(&mut self, s: &Sample) -> Result<(), CliError> {
        let ns = sim_time_ns(s.truth.t);
        let ts = Time::from_ns(ns);
        let origin = *self
            .origin
            .get_or_insert_with(|| LocalEnu::new(&s.truth.pos));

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
                translation: Vector3::from(origin.enu_m(&t.pos)),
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
                translation: Vector3::from(origin.enu_m(&s.nav_pos)),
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
                outer_angle_deg: s.outer_angle_rad * TO_DEG,
                outer_rate_dps: s.outer_rate_rps * TO_DEG,
                outer_encoder_deg: s.outer_encoder_rad * TO_DEG,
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
        let mut tf = std::mem::take(&mut self.tf);
        self.table
            .transforms_into(ts, s.table_angle_rad, s.outer_angle_rad, &mut tf);
        let r = self.put(TF, ns, &FrameTransforms { transforms: &tf });
        self.tf = tf;
        r?;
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
        };
        let (means, sigmas) = (
            std::mem::take(&mut self.error_keys),
            std::mem::take(&mut self.sigma_keys),
        );
        let r = self.put_on(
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
    /// An unfinished sink leaves no file: the writer is closed without completing the file
    /// (its compressor thread stopped first), then `target`, dropped uncommitted after this,
    /// removes the temporary file.
    fn drop(&mut self) {
        drop(self.writer.take());
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{config, LOG_RATE_HZ, SCENARIO};
    use super::super::{read_metadata, read_topics};
    use super::*;
    use crate::output::tmp_path;
    use sins_core::lockstep::run;
    use std::fs;

    #[test]
    fn the_first_error_is_returned_by_finish_and_no_file_is_left() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("failed.mcap");
        let cfg = config();
        let mut sink = McapSink::create(
            &path,
            SCENARIO,
            &cfg.name,
            false,
            false,
            Encoding::Protobuf,
            &cfg.turntable,
        )
        .expect("create");
        sink.fail(CliError::failure("first"));
        sink.fail(CliError::failure("second"));
        run(&cfg, LOG_RATE_HZ, &mut sink);
        assert_eq!(sink.samples, 0, "samples after an error are ignored");
        let e = sink.finish().expect_err("the kept error");
        assert_eq!(e.message, "first");
        assert_eq!(fs::read_dir(dir.path()).expect("dir").count(), 0);
    }

    #[test]
    fn reading_what_is_not_mcap_is_a_usage_error_naming_the_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let text = dir.path().join("notes.txt");
        fs::write(&text, "duration_s = 20\n").expect("write");
        let missing = dir.path().join("missing.mcap");
        // An unfinished file: the temporary one of a live sink.
        let partial = dir.path().join("partial.mcap");
        let mut sink = McapSink::create(
            &partial,
            SCENARIO,
            "p",
            false,
            false,
            Encoding::Protobuf,
            &config().turntable,
        )
        .expect("create");
        run(&config(), LOG_RATE_HZ, &mut sink);
        let tmp = tmp_path(&partial);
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
}
