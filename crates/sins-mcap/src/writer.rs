//! [`McapSink`]: a run's samples (and predictions) into an MCAP file, streaming, encoded and
//! compressed off the simulation thread.

use crate::atomic::{AtomicFile, WritebackFile};
use crate::channels::{
    once_a_second_due, protobuf_schema, SlowMark, ANALYTIC_TOPIC, ENU_FRAME_ID, ERRORS, IMU,
    NAV_BODY_FRAME_ID, NAV_FIX, NAV_POSE, PROTOBUF_ENCODING, TF, TOPICS, TRUTH_BODY_FRAME_ID,
    TRUTH_FIX, TRUTH_POSE, TURNTABLE,
};
use crate::container::{Container, Options};
use crate::error::Error;
use crate::messages::{
    analytic, attitude_quat, errors, set_imu, set_location_fix, sim_time_ns, timestamp, turntable,
    vector3,
};
use crate::proto::foxglove::{FrameTransform, FrameTransforms, LocationFix, Quaternion};
use crate::proto::sinsrot::ImuIncrements;
use crate::table_frames::TableFrames;
use prost::Message;
use sins_core::analytic::{PredictionSample, PredictionSink};
use sins_core::LocalEnu;
use sins_core::TurntableConfig;
use sins_core::{Sample, SampleSink};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TryRecvError};
use std::sync::Arc;
use std::thread::JoinHandle;

/// What the file is written to.
type Out = BufWriter<WritebackFile>;

/// What the simulation thread hands the writer thread: the plain values of one instant.
#[derive(Clone, Copy, Debug)]
enum Item {
    /// A sample: one message on every channel of [`TOPICS`].
    Sample(Sample),
    /// A prediction: one message on `/analytic`.
    Prediction(PredictionSample),
}

/// Instants per batch: one channel operation per 25 s of a 10 Hz log, and 256 samples
/// (about 100 kB) are little memory.
const BATCH: usize = 256;

/// Full batches that may wait for the writer thread before the simulation blocks: memory
/// stays bounded when writing is slower than simulating.
const QUEUED_BATCHES: usize = 4;

/// Where a run's MCAP file is being written.
///
/// Create it with [`McapSink::create`], pass it to `sins_core::run` as the sink,
/// then call [`McapSink::finish`]. The simulation thread only copies each sample (a few
/// hundred bytes of plain values) into a batch and hands full batches to a bounded channel;
/// a writer thread of the sink's own encodes the messages (prost, straight into the chunk
/// being filled) and a compressor thread of its container compresses and writes the 1 MiB
/// chunks. The file's bytes depend only on the samples, in their order. Memory stays
/// bounded whatever the run length.
///
/// Every call to `sample` writes one message on every channel, `/imu` included; how often
/// it is called is the caller's choice (the log rate, or every IMU interval when the user
/// asked for full-rate IMU increments, recorded in the `sinsrot` metadata).
pub struct McapSink {
    /// The final name, used in error messages.
    path: PathBuf,
    /// The file under its temporary name; `None` once renamed. Dropped uncommitted (after an
    /// error, or when the sink is dropped unfinished), it removes the temporary file.
    target: Option<AtomicFile>,
    /// The instants not yet handed over.
    batch: Vec<Item>,
    /// To the writer thread; `None` once it has stopped (an error there, kept for `finish`).
    to_writer: Option<SyncSender<Vec<Item>>>,
    /// Emptied batches coming back, for reuse.
    spare: Receiver<Vec<Item>>,
    /// Set when the sink is dropped unfinished: the writer thread stops without completing
    /// the file.
    abort: Arc<AtomicBool>,
    writer: Option<JoinHandle<Result<Out, Error>>>,
    /// Whether the file has the `/analytic` channel.
    analytic: bool,
    /// The first error of the simulation side; later samples are ignored and `finish`
    /// returns it.
    error: Option<Error>,
    /// Number of samples handed over.
    samples: u32,
}

/// A writer failure as an error naming the output file.
fn write_error(path: &Path, e: std::io::Error) -> Error {
    Error::write(path, &e)
}

/// zstd level of the chunks: −3, one of zstd's fast (negative) levels. Measured by
/// `cargo bench --bench mcap` on the 1 h static log (18.6 MB of message records, figures in
/// `docs/mcap.md`): level 1 takes 1.4 times its CPU for a 6% smaller file, level 3 4.6
/// times; −5 saves another tenth of the CPU for a 5% larger file. The file stays well under
/// 16 MB per run-hour.
const ZSTD_LEVEL: i32 = -3;

/// A chunk is closed at 1 MiB of records (the `mcap` crate's default): large enough for
/// zstd, small enough that the last chunk, which nothing overlaps, is compressed in a few
/// milliseconds.
const CHUNK_BYTES: usize = 1 << 20;

/// The channel ids of a new file: those of [`TOPICS`], and `/analytic` if asked for.
type Channels = ([u16; TOPICS.len()], Option<u16>);

/// Writes the header, schemas, channels and metadata.
fn open_writer(
    file: File,
    scenario_toml: &str,
    run_name: &str,
    imu_full_rate: bool,
    analytic: bool,
) -> std::io::Result<(Container<Out>, Channels)> {
    let mut w = Container::new(
        BufWriter::new(WritebackFile::new(file)),
        &format!("sinsrot/{}", env!("CARGO_PKG_VERSION")),
        Options {
            level: ZSTD_LEVEL,
            chunk_bytes: CHUNK_BYTES,
        },
    )?;
    // Schema ids from 1 (0 means none), one per schema name; channel ids from 0.
    let mut schema_ids: Vec<&str> = Vec::new();
    let mut next_channel = 0u16;
    let mut add = |w: &mut Container<Out>,
                   (topic, schema_name): (&str, &'static str)|
     -> std::io::Result<u16> {
        let schema_id = match schema_ids.iter().position(|n| *n == schema_name) {
            Some(i) => i as u16 + 1,
            None => {
                schema_ids.push(schema_name);
                let id = schema_ids.len() as u16;
                // Every channel's schema name has a descriptor set (a test checks).
                let data = protobuf_schema(schema_name).unwrap_or_default();
                w.schema(id, schema_name, PROTOBUF_ENCODING, data)?;
                id
            }
        };
        let id = next_channel;
        next_channel += 1;
        w.channel(id, schema_id, topic, PROTOBUF_ENCODING)?;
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

/// The writer thread's state: the container and what the messages of one sample need from
/// the samples before (the origin of the poses, the last quaternions), and the messages
/// that hold strings or lists, reused from sample to sample.
struct Encoder {
    w: Container<Out>,
    channels: [u16; TOPICS.len()],
    analytic: Option<u16>,
    /// Samples and predictions encoded (their sequence numbers).
    samples: u32,
    predictions: u32,
    /// The tangent plane of the poses, at the first sample's true position.
    origin: Option<LocalEnu>,
    last_truth_q: Option<Quaternion>,
    last_nav_q: Option<Quaternion>,
    /// The table's chain of frames (`/tf`), of the true geometry.
    table: TableFrames,
    /// The last sample that carried the once-a-second channels
    /// ([`crate::channels::ONCE_A_SECOND`]).
    last_slow: Option<SlowMark>,
    /// The last sample and its sequence number if it did not carry them: written by
    /// `finish`, so that the tracks and frames end where the run ends.
    tail: Option<(u32, Sample)>,
    truth_fix: LocationFix,
    nav_fix: LocationFix,
    truth_pose: FrameTransform,
    nav_pose: FrameTransform,
    tf: FrameTransforms,
    imu: ImuIncrements,
}

impl Encoder {
    fn new(w: Container<Out>, (channels, analytic): Channels, table: &TurntableConfig) -> Encoder {
        let pose = |child: &str| FrameTransform {
            parent_frame_id: ENU_FRAME_ID.to_string(),
            child_frame_id: child.to_string(),
            ..FrameTransform::default()
        };
        Encoder {
            w,
            channels,
            analytic,
            samples: 0,
            predictions: 0,
            origin: None,
            last_truth_q: None,
            last_nav_q: None,
            table: TableFrames::new(table),
            last_slow: None,
            tail: None,
            truth_fix: LocationFix::default(),
            nav_fix: LocationFix::default(),
            truth_pose: pose(TRUTH_BODY_FRAME_ID),
            nav_pose: pose(NAV_BODY_FRAME_ID),
            tf: FrameTransforms::default(),
            imu: ImuIncrements::default(),
        }
    }

    /// Encodes `msg` into the file's current chunk on channel `id`.
    fn put(
        w: &mut Container<Out>,
        id: u16,
        seq: u32,
        ns: u64,
        msg: &impl Message,
    ) -> std::io::Result<()> {
        // Log = publish time. Encoding into a Vec cannot fail (it grows).
        w.message_with(id, seq, ns, ns, |buf| msg.encode_raw(buf))
    }

    /// Writes every channel's message for one sample; those of the once-a-second channels
    /// only if it is due ([`once_a_second_due`]), else it is kept as the possible last.
    fn sample(&mut self, s: &Sample) -> std::io::Result<()> {
        let ns = sim_time_ns(s.truth.t);
        let ts = timestamp(ns);
        let (seq, ch) = (self.samples, self.channels);
        let origin = *self
            .origin
            .get_or_insert_with(|| LocalEnu::new(&s.truth.pos));
        let slow = once_a_second_due(ns, s.table_angle_rad, s.outer_angle_rad, self.last_slow);
        let w = &mut self.w;
        Self::put(w, ch[ERRORS], seq, ns, &errors(ts, &s.errors.values))?;
        if slow {
            self.fixes(seq, ns, s)?;
        }
        let w = &mut self.w;
        let t = &s.truth;
        let q = attitude_quat(&t.euler, self.last_truth_q);
        self.last_truth_q = Some(q);
        let p = &mut self.truth_pose;
        (p.timestamp, p.translation, p.rotation) =
            (Some(ts), Some(vector3(origin.enu_m(&t.pos))), Some(q));
        Self::put(w, ch[TRUTH_POSE], seq, ns, p)?;
        let q = attitude_quat(&s.nav_euler, self.last_nav_q);
        self.last_nav_q = Some(q);
        let p = &mut self.nav_pose;
        (p.timestamp, p.translation, p.rotation) =
            (Some(ts), Some(vector3(origin.enu_m(&s.nav_pos))), Some(q));
        Self::put(w, ch[NAV_POSE], seq, ns, p)?;

        Self::put(w, ch[TURNTABLE], seq, ns, &turntable(ts, s))?;
        set_imu(&mut self.imu, ts, s);
        Self::put(w, ch[IMU], seq, ns, &self.imu)?;
        if slow {
            self.frames(seq, ns, s)?;
            self.last_slow = Some(SlowMark {
                ns,
                inner_rad: s.table_angle_rad,
                outer_rad: s.outer_angle_rad,
            });
            self.tail = None;
        } else {
            self.tail = Some((seq, *s));
        }
        self.samples = self.samples.wrapping_add(1);
        Ok(())
    }

    /// Writes `/truth/fix` and `/nav/fix` of sample `s`.
    fn fixes(&mut self, seq: u32, ns: u64, s: &Sample) -> std::io::Result<()> {
        let (ts, ch, w) = (timestamp(ns), self.channels, &mut self.w);
        let t = &s.truth;
        set_location_fix(&mut self.truth_fix, ts, &t.euler, &t.v_n, &t.pos);
        Self::put(w, ch[TRUTH_FIX], seq, ns, &self.truth_fix)?;
        set_location_fix(&mut self.nav_fix, ts, &s.nav_euler, &s.nav_v_n, &s.nav_pos);
        Self::put(w, ch[NAV_FIX], seq, ns, &self.nav_fix)
    }

    /// Writes `/tf` of sample `s`.
    fn frames(&mut self, seq: u32, ns: u64, s: &Sample) -> std::io::Result<()> {
        self.table.transforms_into(
            timestamp(ns),
            s.table_angle_rad,
            s.outer_angle_rad,
            &mut self.tf,
        );
        Self::put(&mut self.w, self.channels[TF], seq, ns, &self.tf)
    }

    /// Writes the once-a-second channels of the run's last sample if it did not carry
    /// them (after its `/analytic` message, at the same log time).
    fn finish_tail(&mut self) -> std::io::Result<()> {
        if let Some((seq, s)) = self.tail.take() {
            let ns = sim_time_ns(s.truth.t);
            self.fixes(seq, ns, &s)?;
            self.frames(seq, ns, &s)?;
        }
        Ok(())
    }

    /// Writes one `/analytic` message (the sink checks that the channel exists).
    fn prediction(&mut self, p: &PredictionSample) -> std::io::Result<()> {
        let Some(id) = self.analytic else {
            return Ok(());
        };
        let ns = sim_time_ns(p.t);
        Self::put(
            &mut self.w,
            id,
            self.predictions,
            ns,
            &analytic(timestamp(ns), p),
        )?;
        self.predictions = self.predictions.wrapping_add(1);
        Ok(())
    }
}

/// The writer thread: encodes every batch in order, handing the emptied ones back, until
/// the sink closes the channel; then completes the file, unless `abort` was set (the sink
/// dropped unfinished). The first error ends it, and `finish` reports it.
fn write_batches(
    mut enc: Encoder,
    batches: Receiver<Vec<Item>>,
    spare: SyncSender<Vec<Item>>,
    abort: Arc<AtomicBool>,
    path: PathBuf,
) -> Result<Out, Error> {
    while let Ok(mut batch) = batches.recv() {
        if abort.load(Ordering::Acquire) {
            break;
        }
        for item in &batch {
            match item {
                Item::Sample(s) => enc.sample(s),
                Item::Prediction(p) => enc.prediction(p),
            }
            .map_err(|e| write_error(&path, e))?;
        }
        batch.clear();
        // The sink may have enough spares: then this one is simply dropped.
        let _ = spare.try_send(batch);
    }
    if abort.load(Ordering::Acquire) {
        return Err(Error::failure(format!(
            "`{}` was not completed: its run stopped",
            path.display()
        )));
    }
    enc.finish_tail().map_err(|e| write_error(&path, e))?;
    enc.w.finish().map_err(|e| write_error(&path, e))
}

impl McapSink {
    /// Starts the MCAP file of a run at `path` (written as `<path>.tmp` until
    /// [`finish`](Self::finish)), recording the scenario text and run name as metadata.
    /// `imu_full_rate` says that the caller will call `sample` at every IMU interval
    /// rather than at the log rate; it is recorded in the `sinsrot` metadata. `analytic`
    /// adds the `/analytic` channel, which the sink's [`PredictionSink`] side writes.
    /// `table` is the run's TRUE turntable (`SimConfig::turntable`), whose geometry and, on
    /// a dual-axis table, outer gimbal give the frames `/tf` shows.
    pub fn create(
        path: &Path,
        scenario_toml: &str,
        run_name: &str,
        imu_full_rate: bool,
        analytic: bool,
        table: &TurntableConfig,
    ) -> Result<McapSink, Error> {
        let (target, file) = AtomicFile::create(path)?;
        // On an error `target` is dropped here, and with it the temporary file.
        let (w, channels) = open_writer(file, scenario_toml, run_name, imu_full_rate, analytic)
            .map_err(|e| write_error(path, e))?;
        let enc = Encoder::new(w, channels, table);
        let (to_writer, batches) = sync_channel(QUEUED_BATCHES);
        let (give_back, spare) = sync_channel(QUEUED_BATCHES + 1);
        let abort = Arc::new(AtomicBool::new(false));
        let (thread_abort, thread_path) = (abort.clone(), path.to_path_buf());
        let writer = std::thread::Builder::new()
            .name("mcap-writer".into())
            .spawn(move || write_batches(enc, batches, give_back, thread_abort, thread_path))
            .map_err(|e| write_error(path, e))?;
        Ok(McapSink {
            path: path.to_path_buf(),
            target: Some(target),
            batch: Vec::with_capacity(BATCH),
            to_writer: Some(to_writer),
            spare,
            abort,
            writer: Some(writer),
            analytic,
            error: None,
            samples: 0,
        })
    }

    /// Completes the file and gives it its final name. Returns the first error met while
    /// writing, on either thread; after an error the temporary file is removed and no file
    /// is left.
    pub fn finish(mut self) -> Result<(), Error> {
        self.hand_over();
        if let Some(e) = self.error.take() {
            return Err(e); // Drop removes the temporary file.
        }
        // Closing the channel tells the writer thread that the run is complete.
        self.to_writer = None;
        let gone = || {
            Error::failure(format!(
                "cannot write `{}`: the MCAP writer is gone",
                self.path.display()
            ))
        };
        let (Some(writer), Some(target)) = (self.writer.take(), self.target.take()) else {
            return Err(gone());
        };
        let out = writer.join().map_err(|_| {
            Error::failure(format!(
                "cannot write `{}`: the MCAP writer thread panicked",
                self.path.display()
            ))
        })??;
        let file = out
            .into_inner()
            .map_err(|e| Error::write(&self.path, e.error()))?
            .into_file();
        target.commit(file)
    }

    /// Keeps the first error; from then on samples are ignored.
    fn fail(&mut self, e: Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Queues `item`, handing the batch over once full.
    fn push(&mut self, item: Item) {
        self.batch.push(item);
        if self.batch.len() >= BATCH {
            self.hand_over();
        }
    }

    /// Hands the queued instants to the writer thread (waiting while it is
    /// [`QUEUED_BATCHES`] behind). If it has stopped, its error waits for `finish`.
    fn hand_over(&mut self) {
        if self.batch.is_empty() {
            return;
        }
        let next = match self.spare.try_recv() {
            Ok(v) => v,
            Err(TryRecvError::Empty | TryRecvError::Disconnected) => Vec::with_capacity(BATCH),
        };
        let full = std::mem::replace(&mut self.batch, next);
        if let Some(tx) = &self.to_writer {
            if tx.send(full).is_err() {
                // The writer thread ended on an error: `finish` joins it and returns that.
                self.to_writer = None;
            }
        }
    }
}

impl SampleSink for McapSink {
    fn sample(&mut self, s: &Sample) {
        // `sample` cannot fail: keep the first error for `finish`.
        if self.error.is_some() || self.to_writer.is_none() {
            return;
        }
        self.samples = self.samples.wrapping_add(1);
        self.push(Item::Sample(*s));
    }
}

impl PredictionSink for McapSink {
    /// Writes the predicted sample on `/analytic` (called right after the run's sample of
    /// the same instant).
    fn prediction(&mut self, p: &PredictionSample) {
        if self.error.is_some() || self.to_writer.is_none() {
            return;
        }
        if !self.analytic {
            let e = Error::failure(format!(
                "cannot write `{}`: a predicted sample for a log created without the /analytic channel",
                self.path.display()
            ));
            self.fail(e);
            return;
        }
        self.push(Item::Prediction(*p));
    }
}

impl Drop for McapSink {
    /// An unfinished sink leaves no file: the writer thread is told to stop without
    /// completing the file and joined, then `target`, dropped uncommitted after this,
    /// removes the temporary file.
    fn drop(&mut self) {
        self.abort.store(true, Ordering::Release);
        self.to_writer = None;
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{config, LOG_RATE_HZ, SCENARIO};
    use crate::{read_metadata, read_topics, tmp_path};
    use sins_core::run;
    use std::fs;

    #[test]
    fn the_first_error_is_returned_by_finish_and_no_file_is_left() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("failed.mcap");
        let cfg = config();
        let mut sink = McapSink::create(&path, SCENARIO, &cfg.name, false, false, &cfg.turntable)
            .expect("create");
        sink.fail(Error::failure("first"));
        sink.fail(Error::failure("second"));
        run(&cfg, LOG_RATE_HZ, &mut sink).expect("no self-alignment to fail");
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
        let mut sink = McapSink::create(&partial, SCENARIO, "p", false, false, &config().turntable)
            .expect("create");
        run(&config(), LOG_RATE_HZ, &mut sink).expect("no self-alignment to fail");
        let tmp = tmp_path(&partial);
        for p in [&text, &missing, &tmp] {
            for e in [
                read_topics(p).map(|_| ()).expect_err("topics"),
                read_metadata(p).map(|_| ()).expect_err("metadata"),
            ] {
                assert_eq!(e.kind, crate::ErrorKind::Usage, "{}", e.message);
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
