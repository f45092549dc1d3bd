//! The channels of a run's log: topics, their schemas (the descriptor sets compiled from
//! `proto/`) and the frame names the messages use.

use crate::proto;

/// Schema and message encoding of every channel (MCAP's well-known name).
pub const PROTOBUF_ENCODING: &str = "protobuf";

/// The protobuf schema (a serialized `FileDescriptorSet`) of the channels whose schema is
/// `schema_name`, one of those of [`TOPICS`] and [`ANALYTIC_TOPIC`]; `None` for another name.
pub fn protobuf_schema(schema_name: &str) -> Option<&'static [u8]> {
    Some(match schema_name {
        "foxglove.LocationFix" => proto::LOCATION_FIX_FDS,
        "foxglove.FrameTransform" => proto::FRAME_TRANSFORM_FDS,
        "foxglove.FrameTransforms" => proto::FRAME_TRANSFORMS_FDS,
        "sinsrot.Errors" => proto::ERRORS_FDS,
        "sinsrot.Turntable" => proto::TURNTABLE_FDS,
        "sinsrot.ImuIncrements" => proto::IMU_INCREMENTS_FDS,
        "sinsrot.Analytic" => proto::ANALYTIC_FDS,
        _ => return None,
    })
}

/// The channel of the analytic prediction (topic, schema name), written after the channels
/// of [`TOPICS`] by a sink created with `analytic` set.
pub const ANALYTIC_TOPIC: (&str, &str) = ("/analytic", "sinsrot.Analytic");

/// Every channel the sink writes: (topic, schema name), in writing order.
pub const TOPICS: [(&str, &str); 8] = [
    ("/errors", "sinsrot.Errors"),
    ("/truth/fix", "foxglove.LocationFix"),
    ("/nav/fix", "foxglove.LocationFix"),
    ("/truth/pose", "foxglove.FrameTransform"),
    ("/nav/pose", "foxglove.FrameTransform"),
    ("/turntable", "sinsrot.Turntable"),
    ("/imu", "sinsrot.ImuIncrements"),
    // Last, so that the other channels keep the ids they had before it existed.
    ("/tf", "foxglove.FrameTransforms"),
];

/// `frame_id` of the LocationFix messages (latitude and longitude are WGS-84 geodetic).
pub const FIX_FRAME_ID: &str = "wgs84";
/// Parent frame of the poses: East-North-Up with its origin at the run's true start position.
pub const ENU_FRAME_ID: &str = "enu";
/// Child frame of `/truth/pose`.
pub const TRUTH_BODY_FRAME_ID: &str = "truth_body";
/// Child frame of `/nav/pose`.
pub const NAV_BODY_FRAME_ID: &str = "nav_body";
/// `child_frame_id` of the table's fixed layer f (parent: the truth's body frame).
pub const TABLE_FIXED_FRAME_ID: &str = "table_fixed";
/// `child_frame_id` of a dual-axis table's outer gimbal o (parent: the fixed layer).
pub const TABLE_OUTER_FRAME_ID: &str = "table_outer";
/// `child_frame_id` of the table's rotating layer s (parent: the fixed layer, or the outer
/// gimbal on a dual-axis table).
pub const TABLE_ROTATING_FRAME_ID: &str = "table_rotating";
/// `child_frame_id` of the sensor frame g (parent: the rotating layer).
pub const IMU_FRAME_ID: &str = "imu";

// Indexes into `TOPICS` (and the writer's channel ids), in its order.
pub(crate) const ERRORS: usize = 0;
pub(crate) const TRUTH_FIX: usize = 1;
pub(crate) const NAV_FIX: usize = 2;
pub(crate) const TRUTH_POSE: usize = 3;
pub(crate) const NAV_POSE: usize = 4;
pub(crate) const TURNTABLE: usize = 5;
pub(crate) const IMU: usize = 6;
pub(crate) const TF: usize = 7;

/// Channels written at most once a second (at the first sample of each second of simulation
/// time, and at the run's last sample) rather than at every logged sample: the tracks of the
/// Map panel (`/truth/fix`, `/nav/fix`) and the table's frames (`/tf`). Why a user does not
/// miss them is in `docs/mcap.md`; every other channel has every sample.
// The writer's `fixes` and `frames` are these channels; the tests read the list.
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) const ONCE_A_SECOND: [usize; 3] = [TRUTH_FIX, NAV_FIX, TF];

/// Period of the channels of [`ONCE_A_SECOND`], ns.
pub(crate) const SLOW_PERIOD_NS: u64 = 1_000_000_000;

/// Whether the sample at log time `ns` carries the channels of [`ONCE_A_SECOND`], when the
/// last one that did was at `last` (`None`: none yet): the first sample, and the first of
/// each new second. (The run's last sample carries them too; the writer sees that at
/// `finish`.)
pub(crate) fn once_a_second_due(ns: u64, last: Option<u64>) -> bool {
    last.is_none_or(|l| ns / SLOW_PERIOD_NS > l / SLOW_PERIOD_NS)
}
