//! What a self-alignment reports: its 1 Hz history ([`AlignSample`]) and the state it hands
//! over ([`AlignOutcome`]). They live here, on the navigation floor, because a run's
//! [`crate::nav::errors::Summary`] carries the outcome of the alignment it ran, so that the
//! summary row reads it there instead of aligning again; `crate::sim::align` fills them.

/// One second of the alignment as a run reports it (SI: rad, rad/s, m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignSample {
    /// Time since the alignment began, s.
    pub t_s: f64,
    /// Whether the Kalman fine stage is running (false: coarse).
    pub fine: bool,
    /// φ (E, N, U) of the frame the computer aligns (g in the physical mode, b in the
    /// equivalent mode) against its truth, C_n^{n′} = I − [φ×], rad; NaN while the inertial
    /// coarse method has no attitude yet.
    pub phi_rad: [f64; 3],
    /// φ of the body attitude the computer would hand over now (its aligned frame through
    /// the encoders and the assumed geometry), rad.
    pub body_phi_rad: [f64; 3],
    /// The filter's 1σ of φ, rad (`None` in the coarse stage).
    pub sigma_rad: Option<[f64; 3]>,
    /// The gyro bias estimate along each gyro's own axis (the sensor frame), rad/s.
    pub gyro_bias_estimate_rps: [f64; 3],
    /// The accelerometer bias estimate along each accelerometer's axis, m/s².
    pub accel_bias_estimate_mps2: [f64; 3],
}

/// What a self-alignment hands to the navigation, for reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignOutcome {
    /// The alignment's duration, s (whole IMU intervals).
    pub duration_s: f64,
    /// The state at the hand-over.
    pub last: AlignSample,
    /// 1σ of the bias estimates per sensor axis, rad/s and m/s².
    pub gyro_bias_sigma_rps: [f64; 3],
    /// See `gyro_bias_sigma_rps`.
    pub accel_bias_sigma_mps2: [f64; 3],
    /// Each sensor's mean error over the alignment along its own axis (what its bias is as
    /// the aligner sees it), rad/s and m/s²: in the equivalent mode the sensors' own errors,
    /// in the physical mode on a still table the errors of the g increments; `None` where
    /// neither is at hand (the physical mode on a turning table).
    pub true_bias: Option<([f64; 3], [f64; 3])>,
    /// The coarse closed form φ (E, N, U) of those mean errors at the true attitude, rad, for
    /// a still table: φ_E = −∇_N/g, φ_N = ∇_E/g, φ_U = −ε_E/(ω cos L) + tan L·∇_E/g.
    pub closed_form_rad: Option<[f64; 3]>,
    /// The body heading error handed over (navigated − true, clockwise), rad.
    pub heading_err_rad: f64,
}
