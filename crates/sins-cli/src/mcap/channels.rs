//! The channels of a run's log: topics, their schemas (embedded from `schemas/`), the
//! encodings and the frame names the messages use.

use super::descriptor::descriptor_set;
use super::messages::{Analytic, Errors, ImuIncrements, Time, Turntable};
use sins_core::analytic::PredictionSample;
use sins_core::errors::N_QUANTITIES;

/// How the messages of a log are encoded. Both open in Foxglove and read back alike
/// ([`read_topics`](super::read_topics)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Encoding {
    /// Protobuf messages, each channel's schema a `google.protobuf.FileDescriptorSet`
    /// (Foxglove's own for its message types): the default, with half the JSON encoding's
    /// writing cost and a slightly smaller file (the README's speed section).
    #[default]
    Protobuf,
    /// JSON messages with JSON schemas.
    Json,
}

impl Encoding {
    /// The channels' schema encoding (MCAP's well-known name).
    pub fn schema_encoding(self) -> &'static str {
        match self {
            Encoding::Protobuf => PROTOBUF_ENCODING,
            Encoding::Json => SCHEMA_ENCODING,
        }
    }

    /// The channels' message encoding (MCAP's well-known name).
    pub fn message_encoding(self) -> &'static str {
        match self {
            Encoding::Protobuf => PROTOBUF_ENCODING,
            Encoding::Json => MESSAGE_ENCODING,
        }
    }

    /// The word of the `--mcap-encoding` flag.
    pub fn word(self) -> &'static str {
        match self {
            Encoding::Protobuf => "protobuf",
            Encoding::Json => "json",
        }
    }
}

/// Schema and message encoding of a protobuf log.
pub const PROTOBUF_ENCODING: &str = "protobuf";
/// Schema encoding of a JSON log.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of a JSON log.
pub const MESSAGE_ENCODING: &str = "json";

/// JSON schema of `/errors`.
pub const ERRORS_SCHEMA: &str = include_str!("../../schemas/Errors.json");
/// Foxglove's `foxglove.LocationFix` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const LOCATION_FIX_SCHEMA: &str = include_str!("../../schemas/LocationFix.json");
/// Foxglove's `foxglove.FrameTransform` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const FRAME_TRANSFORM_SCHEMA: &str = include_str!("../../schemas/FrameTransform.json");
/// JSON schema of `/tf`, `foxglove.FrameTransforms`: an array `transforms` of Foxglove's
/// `foxglove.FrameTransform` (the embedded one above, unchanged), as Foxglove's published
/// FrameTransforms schema is built, so the two cannot disagree on the element.
pub const FRAME_TRANSFORMS_SCHEMA: &str = concat!(
    r#"{"title":"foxglove.FrameTransforms","description":"An array of FrameTransform messages","type":"object","properties":{"transforms":{"type":"array","items":"#,
    include_str!("../../schemas/FrameTransform.json"),
    r#","description":"Array of transforms"}},"required":["transforms"]}"#
);
/// JSON schema of `/turntable`.
pub const TURNTABLE_SCHEMA: &str = include_str!("../../schemas/Turntable.json");
/// JSON schema of `/imu`.
pub const IMU_SCHEMA: &str = include_str!("../../schemas/ImuIncrements.json");
/// JSON schema of `/analytic`.
pub const ANALYTIC_SCHEMA: &str = include_str!("../../schemas/Analytic.json");
/// Foxglove's `foxglove.LocationFix` descriptor set, unchanged (MIT, see
/// `schemas/LICENSE-foxglove`).
pub const LOCATION_FIX_DESCRIPTOR: &[u8] = include_bytes!("../../schemas/LocationFix.bin");
/// Foxglove's `foxglove.FrameTransform` descriptor set, unchanged (MIT, see
/// `schemas/LICENSE-foxglove`).
pub const FRAME_TRANSFORM_DESCRIPTOR: &[u8] = include_bytes!("../../schemas/FrameTransform.bin");
/// Foxglove's `foxglove.FrameTransforms` descriptor set, unchanged (MIT, see
/// `schemas/LICENSE-foxglove`).
pub const FRAME_TRANSFORMS_DESCRIPTOR: &[u8] = include_bytes!("../../schemas/FrameTransforms.bin");

/// The protobuf schema (a serialized `FileDescriptorSet`) of the channels whose schema is
/// `schema_name`, one of those of [`TOPICS`] and [`ANALYTIC_TOPIC`]: Foxglove's published
/// descriptor set for its messages, for this project's the one built from the message's
/// field list. `None` for another name.
pub fn protobuf_schema(schema_name: &str) -> Option<Vec<u8>> {
    let keys = sins_core::errors::field_names();
    let ts = Time { sec: 0, nsec: 0 };
    // The values are not used: only the field lists.
    Some(match schema_name {
        "foxglove.LocationFix" => LOCATION_FIX_DESCRIPTOR.to_vec(),
        "foxglove.FrameTransform" => FRAME_TRANSFORM_DESCRIPTOR.to_vec(),
        "foxglove.FrameTransforms" => FRAME_TRANSFORMS_DESCRIPTOR.to_vec(),
        "sinsrot.Errors" => descriptor_set(
            schema_name,
            &Errors {
                timestamp: ts,
                keys: &keys,
                values: &[0.0; N_QUANTITIES],
            },
        ),
        "sinsrot.Turntable" => descriptor_set(
            schema_name,
            &Turntable {
                timestamp: ts,
                angle_deg: 0.0,
                rate_dps: 0.0,
                encoder_deg: 0.0,
                outer_angle_deg: 0.0,
                outer_rate_dps: 0.0,
                outer_encoder_deg: 0.0,
            },
        ),
        "sinsrot.ImuIncrements" => descriptor_set(
            schema_name,
            &ImuIncrements {
                timestamp: ts,
                delta_theta_rad: [0.0; 3],
                delta_v_mps: [0.0; 3],
            },
        ),
        "sinsrot.Analytic" => descriptor_set(
            schema_name,
            &Analytic {
                timestamp: ts,
                mean_keys: &keys,
                sigma_keys: &sins_core::analytic::sigma_field_names(),
                p: &PredictionSample {
                    t: 0.0,
                    mean: [0.0; N_QUANTITIES],
                    sigma: [0.0; N_QUANTITIES],
                },
            },
        ),
        _ => return None,
    })
}

/// The channel of the analytic prediction (topic, schema name, JSON schema), written after
/// the channels of [`TOPICS`] by a sink created with `analytic` set.
pub const ANALYTIC_TOPIC: (&str, &str, &str) = ("/analytic", "sinsrot.Analytic", ANALYTIC_SCHEMA);

/// Every channel the sink writes: (topic, schema name, JSON schema), in writing order.
pub const TOPICS: [(&str, &str, &str); 8] = [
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
    // Last, so that the other channels keep the ids they had before it existed.
    ("/tf", "foxglove.FrameTransforms", FRAME_TRANSFORMS_SCHEMA),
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
pub(super) const ERRORS: usize = 0;
pub(super) const TRUTH_FIX: usize = 1;
pub(super) const NAV_FIX: usize = 2;
pub(super) const TRUTH_POSE: usize = 3;
pub(super) const NAV_POSE: usize = 4;
pub(super) const TURNTABLE: usize = 5;
pub(super) const IMU: usize = 6;
pub(super) const TF: usize = 7;
