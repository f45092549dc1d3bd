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

/// Largest turn of a table axis between two `/tf` messages, rad (10°). Foxglove interpolates
/// a transform between messages along the shorter way, so a table turning more than 180°
/// between them would be drawn turning backwards. With this bound, two messages are at most
/// 10° plus one logged sample's turn apart, so the drawn rotation is the true one whenever
/// the log itself samples the table finer than 170° a sample. At the shipped 6 °/s the table
/// turns 6° a second, and the rule adds no message.
pub(crate) const MAX_TURN_BETWEEN_FRAMES_RAD: f64 = 10.0 * core::f64::consts::PI / 180.0;

/// The last sample that carried the channels of [`ONCE_A_SECOND`]: its log time (ns) and
/// the table's inner and outer angles (rad).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SlowMark {
    pub(crate) ns: u64,
    pub(crate) inner_rad: f64,
    pub(crate) outer_rad: f64,
}

/// Whether the sample at log time `ns` with table angles `inner_rad`, `outer_rad` carries
/// the channels of [`ONCE_A_SECOND`], when the last one that did is `last` (`None`: none
/// yet): the first sample, the first of each new second, and any sample at which a table
/// axis has turned more than [`MAX_TURN_BETWEEN_FRAMES_RAD`] since the last. (The run's last
/// sample carries them too; the writer sees that at `finish`.)
pub(crate) fn once_a_second_due(
    ns: u64,
    inner_rad: f64,
    outer_rad: f64,
    last: Option<SlowMark>,
) -> bool {
    last.is_none_or(|l| {
        ns / SLOW_PERIOD_NS > l.ns / SLOW_PERIOD_NS
            || (inner_rad - l.inner_rad).abs() > MAX_TURN_BETWEEN_FRAMES_RAD
            || (outer_rad - l.outer_rad).abs() > MAX_TURN_BETWEEN_FRAMES_RAD
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The samples (10 Hz) at which the frames go out, for a table turning `step_rad` a
    /// sample; checks that two messages are never more than 10° plus one step apart.
    fn due_samples(step_rad: f64, n: u64) -> Vec<u64> {
        let mut last: Option<SlowMark> = None;
        let mut due = Vec::new();
        for k in 0..n {
            let (ns, inner_rad) = (k * 100_000_000, k as f64 * step_rad);
            if once_a_second_due(ns, inner_rad, 0.0, last) {
                if let Some(l) = last {
                    assert!(inner_rad - l.inner_rad <= MAX_TURN_BETWEEN_FRAMES_RAD + step_rad);
                }
                due.push(k);
                last = Some(SlowMark {
                    ns,
                    inner_rad,
                    outer_rad: 0.0,
                });
            }
        }
        due
    }

    /// A table turning at 90 °/s logged at 10 Hz turns 9° a sample: the frames go out at
    /// every second sample (18° > 10° since the last); a still table only at each new
    /// second.
    #[test]
    fn frames_are_due_within_ten_degrees_of_turn() {
        assert_eq!(due_samples(9f64.to_radians(), 10), [0, 2, 4, 6, 8]);
        assert_eq!(due_samples(0.0, 25), [0, 10, 20]);
    }
}
