//! The MCAP log of one run, viewable in Foxglove, and a reader for it.
//!
//! [`McapSink`] is a [`SampleSink`](sins_core::sim::SampleSink): every logged instant becomes one JSON message (schema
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
//! The poses are in the tangent plane at the run's true start ([`sins_core::local_enu`]).
//! Two metadata records describe the run: `scenario` (`toml`, `name`) and `sinsrot`
//! (`version`, `imu_full_rate`).
//!
//! The file is written through an [`AtomicFile`](crate::output::AtomicFile): under
//! `<path>.tmp`, renamed to `<path>` only by [`McapSink::finish`], so a run that fails or is
//! interrupted never leaves a file that looks complete.
//!
//! One idea per file: `channels` (topics, schemas, frame names), `messages` (the JSON of each
//! message), `writer` ([`McapSink`]), `reader` ([`read_topics`], [`read_metadata`] and their
//! in-memory forms [`topics_from_bytes`], [`metadata_from_bytes`]).

mod channels;
mod messages;
mod reader;
mod writer;

#[cfg(test)]
mod schema_check;
#[cfg(test)]
mod test_support;
#[cfg(test)]
mod tests;

pub use channels::{
    ANALYTIC_SCHEMA, ANALYTIC_TOPIC, ENU_FRAME_ID, ERRORS_SCHEMA, FIX_FRAME_ID,
    FRAME_TRANSFORM_SCHEMA, IMU_SCHEMA, LOCATION_FIX_SCHEMA, MESSAGE_ENCODING, NAV_BODY_FRAME_ID,
    SCHEMA_ENCODING, TOPICS, TRUTH_BODY_FRAME_ID, TURNTABLE_SCHEMA,
};
pub use messages::sim_time_ns;
pub use reader::{
    metadata_from_bytes, read_metadata, read_topics, topics_from_bytes, MetadataRecords, Topics,
};
pub use writer::McapSink;
