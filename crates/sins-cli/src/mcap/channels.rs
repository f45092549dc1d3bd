//! The channels of a run's log: topics, their schemas (embedded from `schemas/`), the
//! encodings and the frame names the messages use.

/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";

/// JSON schema of `/errors`.
pub const ERRORS_SCHEMA: &str = include_str!("../../schemas/Errors.json");
/// Foxglove's `foxglove.LocationFix` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const LOCATION_FIX_SCHEMA: &str = include_str!("../../schemas/LocationFix.json");
/// Foxglove's `foxglove.FrameTransform` schema, unchanged (MIT, see `schemas/LICENSE-foxglove`).
pub const FRAME_TRANSFORM_SCHEMA: &str = include_str!("../../schemas/FrameTransform.json");
/// JSON schema of `/turntable`.
pub const TURNTABLE_SCHEMA: &str = include_str!("../../schemas/Turntable.json");
/// JSON schema of `/imu`.
pub const IMU_SCHEMA: &str = include_str!("../../schemas/ImuIncrements.json");
/// JSON schema of `/analytic`.
pub const ANALYTIC_SCHEMA: &str = include_str!("../../schemas/Analytic.json");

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

// Indexes into `TOPICS` (and the writer's channel ids), in its order.
pub(super) const ERRORS: usize = 0;
pub(super) const TRUTH_FIX: usize = 1;
pub(super) const NAV_FIX: usize = 2;
pub(super) const TRUTH_POSE: usize = 3;
pub(super) const NAV_POSE: usize = 4;
pub(super) const TURNTABLE: usize = 5;
pub(super) const IMU: usize = 6;
