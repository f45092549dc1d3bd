//! The MCAP log of one run, viewable in Foxglove, and a reader for it.
//!
//! [`McapSink`] is a [`SampleSink`](sins_core::sim::SampleSink): every logged instant becomes
//! one message on each of these channels, in zstd-compressed chunks. The messages are
//! protobuf by default ([`Encoding::Protobuf`]: schema and message encoding `protobuf`, each
//! channel's schema a serialized `google.protobuf.FileDescriptorSet`, Foxglove's published
//! one for its message types) or JSON ([`Encoding::Json`]: schema encoding `jsonschema`,
//! message encoding `json`), with the same field names either way:
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/errors` | `sinsrot.Errors` | every error quantity, `<name>_err_<unit>` (Plot panel) |
//! | `/truth/fix`, `/nav/fix` | `foxglove.LocationFix` | true and navigated track (Map panel) |
//! | `/truth/pose`, `/nav/pose` | `foxglove.FrameTransform` | attitude and local position (3D panel) |
//! | `/turntable` | `sinsrot.Turntable` | table angle, rate and encoder reading of every axis (`outer_*`: a dual-axis table's outer axis) |
//! | `/imu` | `sinsrot.ImuIncrements` | the Δθ, Δv the mechanization used |
//! | `/tf` | `foxglove.FrameTransforms` | the table's frames under `truth_body`: `table_fixed` (C_f^b), `table_rotating` (C_r^f·R_z(θ)), `imu` (C_g^s), true geometry and angle (3D panel) |
//! | `/analytic` | `sinsrot.Analytic` | with `--analytic` only: the predicted mean error and 1σ of every quantity |
//!
//! `/analytic` has one message per logged instant, with the same log time and `timestamp`
//! as `/errors`: `<name>_err_<unit>` (mean) and `<name>_err_<unit>_sigma` (1σ). Protobuf
//! writes a value that is not finite as it is; JSON has no NaN, and Foxglove's JSON-schema
//! reader takes only one type per field, so there such a value is left out of the message
//! (the schema requires only `timestamp`). The timestamp is `google.protobuf.Timestamp` in
//! protobuf, Foxglove's `time` (`sec`, `nsec`) in JSON.
//! Log and publish times are the simulation time in nanoseconds, and every message's
//! `timestamp` is the same instant, so the file's timeline is the run's.
//! The poses are in the tangent plane at the run's true start ([`sins_core::local_enu`]).
//! Two metadata records describe the run: `scenario` (`toml`, `name`) and `sinsrot`
//! (`version`, `imu_full_rate`).
//!
//! The file is written through an [`AtomicFile`](crate::output::AtomicFile): under
//! `<path>.tmp`, renamed to `<path>` only by [`McapSink::finish`], so a run that fails or is
//! interrupted never leaves a file that looks complete.
//!
//! One idea per file: `channels` (topics, schemas, encodings, frame names), `messages` (each
//! message's one field list and its JSON and protobuf encodings), `wire` (the protobuf wire
//! format), `descriptor` (protobuf descriptor sets: built for this project's messages,
//! parsed to decode any), `table_frames` (the turntable's chain of frames on `/tf`), `writer` ([`McapSink`]), `reader` ([`read_topics`], [`read_log`],
//! [`read_metadata`] and their in-memory forms [`topics_from_bytes`], [`log_from_bytes`],
//! [`metadata_from_bytes`]).

mod channels;
mod container;
mod descriptor;
mod messages;
mod reader;
mod table_frames;
mod wire;
mod writer;

#[cfg(test)]
mod schema_check;
#[cfg(test)]
mod test_support;
#[cfg(test)]
mod tests;

pub use channels::{
    protobuf_schema, Encoding, ANALYTIC_SCHEMA, ANALYTIC_TOPIC, ENU_FRAME_ID, ERRORS_SCHEMA,
    FIX_FRAME_ID, FRAME_TRANSFORMS_DESCRIPTOR, FRAME_TRANSFORMS_SCHEMA, FRAME_TRANSFORM_DESCRIPTOR,
    FRAME_TRANSFORM_SCHEMA, IMU_FRAME_ID, IMU_SCHEMA, LOCATION_FIX_DESCRIPTOR, LOCATION_FIX_SCHEMA,
    MESSAGE_ENCODING, NAV_BODY_FRAME_ID, PROTOBUF_ENCODING, SCHEMA_ENCODING, TABLE_FIXED_FRAME_ID,
    TABLE_ROTATING_FRAME_ID, TOPICS, TRUTH_BODY_FRAME_ID, TURNTABLE_SCHEMA,
};
pub use messages::sim_time_ns;
pub use reader::{
    log_from_bytes, log_of_topics, metadata_from_bytes, read_log, read_metadata, read_topics,
    read_topics_of, topics_from_bytes, MetadataRecords, TopicLog, Topics,
};
pub use writer::McapSink;
