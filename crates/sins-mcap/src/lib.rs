//! The MCAP log of one sinsrot run, viewable in Foxglove, and a reader for it.
//!
//! [`McapSink`] is a [`SampleSink`](sins_core::SampleSink): every logged instant becomes
//! one protobuf message on each of these channels, in zstd-compressed chunks. Each channel's
//! schema is a serialized `google.protobuf.FileDescriptorSet` compiled from the `.proto` files
//! under this crate's `proto/` (Foxglove's, copied from foxglove-sdk, and this project's
//! `sinsrot/*.proto`), which are the only definition of the log's messages:
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/errors` | `sinsrot.Errors` | every error quantity, `<name>_err_<unit>` (Plot panel) |
//! | `/truth/fix`, `/nav/fix` | `foxglove.LocationFix` | true and navigated track (Map panel) |
//! | `/truth/pose`, `/nav/pose` | `foxglove.FrameTransform` | attitude and local position (3D panel) |
//! | `/turntable` | `sinsrot.Turntable` | table angle, rate and encoder reading of every axis (`outer_*`: a dual-axis table's outer axis) |
//! | `/imu` | `sinsrot.ImuIncrements` | the Δθ, Δv the mechanization used |
//! | `/tf` | `foxglove.FrameTransforms` | the table's frames under `truth_body`: `table_fixed` (C_f^b), `table_rotating` (C_r^f·R_z(θ)), `imu` (C_g^s), true geometry and angle (3D panel) |
//! | `/analytic` | `sinsrot.Analytic` | with `analytic` only: the predicted mean error and 1σ of every quantity |
//!
//! Every channel has a message at every logged instant except `/truth/fix`, `/nav/fix` and
//! `/tf`, which have one at the first instant of each second and at the last
//! (`channels::ONCE_A_SECOND`; `docs/mcap.md` says why).
//! `/analytic` has one message per logged instant, with the same log time and `timestamp`
//! as `/errors`: `<name>_err_<unit>` (mean) and `<name>_err_<unit>_sigma` (1σ). A value that
//! is not finite is written as it is.
//! Log and publish times are the simulation time in nanoseconds, and every message's
//! `timestamp` is the same instant, so the file's timeline is the run's.
//! The poses are in the tangent plane at the run's true start ([`sins_core::LocalEnu`]).
//! Two metadata records describe the run: `scenario` (`toml`, `name`) and `sinsrot`
//! (`version`, `imu_full_rate`).
//!
//! The file is written through an [`AtomicFile`]: under `<path>.tmp`, renamed to `<path>`
//! only by [`McapSink::finish`], so a run that fails or is interrupted never leaves a file
//! that looks complete. The simulation thread only hands the samples over; a writer thread
//! of the sink's own encodes them (see [`McapSink`]).
//!
//! One idea per file: `proto` (the generated message types and the descriptor sets),
//! `channels` (topics, schemas, frame names), `messages` (a sample's values as messages),
//! `table_frames` (the turntable's chain of frames on `/tf`), `container` (the MCAP records,
//! chunks and indexes), `writer` ([`McapSink`]), `reader` ([`read_topics`], [`read_log`],
//! [`read_metadata`] and their in-memory forms [`topics_from_bytes`], [`log_from_bytes`],
//! [`metadata_from_bytes`]), `atomic` (files that appear whole), `error` ([`Error`]).

#![warn(missing_docs)]

mod atomic;
#[doc(hidden)]
pub mod bench_support;
mod channels;
mod container;
mod error;
mod messages;
pub mod proto;
mod reader;
mod table_frames;
mod writer;

#[cfg(test)]
mod test_support;
#[cfg(test)]
mod tests;

pub use atomic::{tmp_path, AtomicFile, WritebackFile, WRITEBACK_BYTES};
pub use channels::{
    protobuf_schema, ANALYTIC_TOPIC, ENU_FRAME_ID, FIX_FRAME_ID, IMU_FRAME_ID, NAV_BODY_FRAME_ID,
    PROTOBUF_ENCODING, TABLE_FIXED_FRAME_ID, TABLE_OUTER_FRAME_ID, TABLE_ROTATING_FRAME_ID, TOPICS,
    TRUTH_BODY_FRAME_ID,
};
pub use error::{Error, ErrorKind};
pub use messages::sim_time_ns;
pub use reader::{
    log_from_bytes, log_of_topics, metadata_from_bytes, read_log, read_metadata, read_topics,
    read_topics_of, topics_from_bytes, MetadataRecords, TopicLog, Topics,
};
pub use writer::McapSink;
