//! Single-axis inertial sensor error models (gyros and accelerometers).
//!
//! A [`SensorModel`] turns the true increment along its sensitive axis over one IMU interval
//! of fixed length dt into the measured increment:
//!
//! ỹ_k = (1 + k_sf)·y_k + b_k·dt + N·√dt·n_k,   b_k = b₀ + b_on + m_k + w_k,
//!
//! with y_k the true increment (rad for gyros, m/s for accelerometers), k_sf the scale-factor
//! error, b₀ the constant bias, b_on the turn-on bias (drawn once, N(0, σ_on²)), m_k a
//! first-order Gauss-Markov bias, w_k a bias random walk, N the white-noise density and n_k
//! independent N(0, 1) draws. The processes are propagated exactly in discrete time:
//!
//! - Gauss-Markov: m₀ ~ N(0, σ²) (stationary start), m_{k+1} = φ m_k + σ√(1 − φ²)·n_k,
//!   φ = exp(−dt/τ). This is the exact sampling of the continuous process at the interval
//!   starts, whatever dt/τ.
//! - Random walk: w₀ = 0, w_{k+1} = w_k + q·√dt·n_k (q = `bias_rw`).
//!
//! The bias of an interval is its value at the start of the interval, times dt, not the
//! exact integral ∫ b dt over the interval. Per interval the difference is a zero-mean term
//! of rms σ·dt·√(2dt/(3τ)) (Gauss-Markov) or q·dt^{3/2}/√3 (random walk), nearly independent
//! between intervals; summed over a time T ≫ τ it is, relative to ∫₀ᵀ m dt, of rms
//! dt/(√3·τ) (and dt/T for the random walk): O(dt/τ), negligible at IMU rates. In exchange
//! the bias sequence is exactly the sampled continuous process.
//!
//! Misalignment is not applied here: the IMU assembly projects the true rate or specific force
//! onto the tilted axis returned by [`sensitive_axis`] and passes the projection in.
//!
//! # Random streams
//! Each term of each sensor draws from its own [`Stream`], named by
//! [`stream_id`]`(sensor_index, purpose)` with the `STREAM_*` purposes below. Switching one
//! term on or off therefore leaves every other term's realisation bit-identical.

use crate::model::math::{exp, sqrt};
use crate::model::rng::{stream_id, Stream};

/// Error parameters of one single-axis sensor, SI units.
///
/// For a gyro the measured quantity is an angle increment (rad) of an angular rate (rad/s);
/// for an accelerometer a velocity increment (m/s) of a specific force (m/s²). "unit" below
/// is rad/s for gyros and m/s² for accelerometers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SensorErrors {
    /// Constant bias, unit.
    pub bias: f64,
    /// 1σ of the turn-on bias, drawn once per run, unit.
    pub turn_on_sigma: f64,
    /// Stationary 1σ of the first-order Gauss-Markov bias, unit.
    pub markov_sigma: f64,
    /// Correlation time τ of the Gauss-Markov bias, s (ignored when `markov_sigma` is 0).
    pub markov_tau_s: f64,
    /// White-noise density: angle random walk (rad/√s) or velocity random walk (m/s/√s).
    pub white_density: f64,
    /// Bias random walk (rate random walk for gyros): unit/√s.
    pub bias_rw: f64,
    /// Scale-factor error, dimensionless (1 ppm = 1e-6).
    pub scale_factor: f64,
    /// Misalignment of the sensitive axis, rad: tilt towards the next axis and towards the
    /// one after it in x→y→z→x order (for the x sensor: towards y, towards z).
    pub misalignment: [f64; 2],
}

/// Error parameters of the six sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImuErrors {
    /// x, y, z gyros; unit rad/s.
    pub gyro: [SensorErrors; 3],
    /// x, y, z accelerometers; unit m/s².
    pub accel: [SensorErrors; 3],
}

impl ImuErrors {
    /// The deterministic part of these errors: the random ones (turn-on bias, Gauss-Markov,
    /// white noise, bias random walk) set to zero.
    pub fn deterministic(&self) -> ImuErrors {
        let mut d = *self;
        for s in d.gyro.iter_mut().chain(d.accel.iter_mut()) {
            s.turn_on_sigma = 0.0;
            s.markov_sigma = 0.0;
            s.white_density = 0.0;
            s.bias_rw = 0.0;
        }
        d
    }
}

impl SensorErrors {
    /// Checks that the parameters describe a sensor: every value finite, the σ's, density
    /// and random-walk coefficient ≥ 0, τ > 0 when the Gauss-Markov term is on (τ = ∞ is
    /// rejected too; use `turn_on_sigma` for a random constant), and scale factor > −1.
    /// On failure returns the offending field's name.
    pub fn validate(&self) -> Result<(), &'static str> {
        let finite = [
            (self.bias, "bias"),
            (self.scale_factor, "scale_factor"),
            (self.misalignment[0], "misalignment"),
            (self.misalignment[1], "misalignment"),
        ];
        for (v, name) in finite {
            if !v.is_finite() {
                return Err(name);
            }
        }
        let non_negative = [
            (self.turn_on_sigma, "turn_on_sigma"),
            (self.markov_sigma, "markov_sigma"),
            (self.white_density, "white_density"),
            (self.bias_rw, "bias_rw"),
        ];
        for (v, name) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(name);
            }
        }
        if self.markov_sigma != 0.0 && !(self.markov_tau_s.is_finite() && self.markov_tau_s > 0.0) {
            return Err("markov_tau_s");
        }
        if self.scale_factor <= -1.0 {
            return Err("scale_factor");
        }
        Ok(())
    }
}

impl ImuErrors {
    /// `SensorErrors::validate` for all six sensors; on failure returns the sensor index
    /// (0..=2 gyros x, y, z, 3..=5 accelerometers x, y, z) and the field name.
    pub fn validate(&self) -> Result<(), (usize, &'static str)> {
        for (i, e) in self.gyro.iter().chain(self.accel.iter()).enumerate() {
            e.validate().map_err(|f| (i, f))?;
        }
        Ok(())
    }
}

/// Stream purpose (low word of [`stream_id`]) of the turn-on bias draw.
pub const STREAM_TURN_ON: u32 = 0;
/// Stream purpose of the white measurement noise.
pub const STREAM_WHITE: u32 = 1;
/// Stream purpose of the Gauss-Markov bias: its stationary start, then its driving noise.
pub const STREAM_MARKOV: u32 = 2;
/// Stream purpose of the bias random walk's driving noise.
pub const STREAM_RANDOM_WALK: u32 = 3;

/// Unit sensitive axis of sensor `axis` (0 = x, 1 = y, 2 = z; taken modulo 3) in its layer's
/// frame: e_k + m₀·e_{k+1} + m₁·e_{k+2} (indices mod 3), normalised, for the misalignment
/// `[m₀, m₁]` in rad of [`SensorErrors::misalignment`]. For small angles the axis is tilted
/// by m₀ towards the next axis and m₁ towards the one after it.
pub fn sensitive_axis(axis: usize, misalignment: [f64; 2]) -> [f64; 3] {
    let k = axis % 3;
    let [m0, m1] = misalignment;
    let inv = 1.0 / sqrt(1.0 + m0 * m0 + m1 * m1);
    let mut v = [0.0; 3];
    v[k] = inv;
    v[(k + 1) % 3] = m0 * inv;
    v[(k + 2) % 3] = m1 * inv;
    v
}

/// The error process of one single-axis sensor over fixed intervals dt. Gyro: increments in
/// rad, biases in rad/s; accelerometer: increments in m/s, biases in m/s². See the module
/// documentation for the model.
///
/// Everything is precomputed at construction; [`SensorModel::measure`] allocates nothing,
/// draws random numbers only for terms that are on, and costs one multiply-add for a sensor
/// without stochastic terms.
#[derive(Clone, Debug)]
pub struct SensorModel {
    /// 1 + scale-factor error.
    scale: f64,
    /// (constant + turn-on bias)·dt, increment unit; −0.0 when zero, because x + (−0.0) is
    /// x bit for bit for every x (including −0.0), so an ideal sensor returns its input
    /// exactly.
    bias_dt: f64,
    /// Constant + turn-on bias, unit.
    #[cfg(test)]
    bias_fixed: f64,
    /// Turn-on bias drawn at construction, unit.
    #[cfg(test)]
    turn_on: f64,
    /// dt, s.
    dt: f64,
    /// Whether any stochastic term (Gauss-Markov, random walk, white noise) is on.
    noisy: bool,
    /// Gauss-Markov: on/off, value m_k (unit), φ, σ√(1 − φ²), its stream.
    gm_on: bool,
    gm: f64,
    gm_phi: f64,
    gm_drive: f64,
    gm_stream: Stream,
    /// Random walk: on/off, value w_k (unit), q√dt, its stream.
    rw_on: bool,
    rw: f64,
    rw_drive: f64,
    rw_stream: Stream,
    /// White noise: on/off, N√dt (increment unit), its stream.
    white_on: bool,
    white_sd: f64,
    white_stream: Stream,
}

impl SensorModel {
    /// The sensor with errors `p` sampled every `dt_s` seconds (> 0), for run `seed`;
    /// `sensor_index` 0..=2 are the x, y, z gyros and 3..=5 the x, y, z accelerometers (it
    /// names the random streams, see [`crate::model::rng`]).
    ///
    /// Draws the turn-on bias and the Gauss-Markov start here. Parameters are expected to
    /// pass [`SensorErrors::validate`]; outside it the model stays finite where it can:
    /// τ ≤ 0 or NaN gives φ = 0 (an uncorrelated bias sequence of variance σ²), τ = ∞ a
    /// random constant; a dt ≤ 0 switches the √dt noise terms off.
    pub fn new(p: &SensorErrors, dt_s: f64, seed: u64, sensor_index: u32) -> Self {
        let stream = |purpose| Stream::new(seed, stream_id(sensor_index, purpose));
        let sqrt_dt = sqrt(dt_s.max(0.0));

        let turn_on = if p.turn_on_sigma != 0.0 {
            p.turn_on_sigma * stream(STREAM_TURN_ON).normal()
        } else {
            0.0
        };
        let mut bias_fixed = p.bias + turn_on;

        let mut gm_stream = stream(STREAM_MARKOV);
        let (mut gm_on, mut gm, mut gm_phi, mut gm_drive) = (false, 0.0, 0.0, 0.0);
        if p.markov_sigma != 0.0 {
            gm_phi = if p.markov_tau_s > 0.0 {
                exp(-dt_s / p.markov_tau_s)
            } else {
                0.0
            };
            // 1 − φ² loses ~1e-16/(2dt/τ) relative accuracy for dt ≪ τ: 1e-13 at dt/τ = 1e-3.
            gm_drive = p.markov_sigma * sqrt((1.0 - gm_phi * gm_phi).max(0.0));
            let m0 = p.markov_sigma * gm_stream.normal();
            if gm_drive == 0.0 {
                // φ = 1 (τ = ∞ or dt/τ below rounding): the process is a random constant.
                bias_fixed += m0;
            } else {
                gm_on = true;
                gm = m0;
            }
        }

        let rw_drive = p.bias_rw * sqrt_dt;
        let rw_on = rw_drive != 0.0;
        let white_sd = p.white_density * sqrt_dt;
        let white_on = white_sd != 0.0;

        let bias_dt = bias_fixed * dt_s;
        Self {
            scale: 1.0 + p.scale_factor,
            bias_dt: if bias_dt == 0.0 { -0.0 } else { bias_dt },
            #[cfg(test)]
            bias_fixed,
            #[cfg(test)]
            turn_on,
            dt: dt_s,
            noisy: gm_on || rw_on || white_on,
            gm_on,
            gm,
            gm_phi,
            gm_drive,
            gm_stream,
            rw_on,
            rw: 0.0,
            rw_drive,
            rw_stream: stream(STREAM_RANDOM_WALK),
            white_on,
            white_sd,
            white_stream: stream(STREAM_WHITE),
        }
    }

    /// The measured increment over the next interval for the true increment
    /// `true_increment` along the sensitive axis (rad or m/s):
    /// (1 + k_sf)·y + b·dt + N√dt·n, b taken at the start of the interval; then advances the
    /// bias processes by one interval.
    #[inline]
    #[cfg(test)]
    pub fn measure(&mut self, true_increment: f64) -> f64 {
        let y = self.deterministic(true_increment);
        if !self.noisy {
            return y;
        }
        self.add_noise(y)
    }

    /// The deterministic part of [`Self::measure`]: (1 + k_sf)·y + b·dt.
    #[inline(always)]
    fn deterministic(&self, true_increment: f64) -> f64 {
        self.scale * true_increment + self.bias_dt
    }

    /// The stochastic terms of [`Self::measure`], out of line so that the ideal and
    /// deterministic path stays a single multiply-add.
    #[inline(never)]
    #[cfg(test)]
    fn add_noise(&mut self, y: f64) -> f64 {
        self.noise_terms(y)
    }

    /// The body of [`Self::add_noise`], for [`ImuModel::measure`] to take inline.
    #[inline(always)]
    fn noise_terms(&mut self, mut y: f64) -> f64 {
        // Each draw first: the arithmetic after it is the same, and fewer values live across
        // the draw (whose buffer refill is a call) to be saved on the stack.
        if self.gm_on {
            let n = self.gm_stream.normal();
            y += self.gm * self.dt;
            self.gm = self.gm_phi * self.gm + self.gm_drive * n;
        }
        if self.rw_on {
            let n = self.rw_stream.normal();
            y += self.rw * self.dt;
            self.rw += self.rw_drive * n;
        }
        if self.white_on {
            y += self.white_sd * self.white_stream.normal();
        }
        y
    }

    /// The total bias b that the next [`Self::measure`] applies, unit (rad/s or m/s²):
    /// constant + turn-on + Gauss-Markov + random walk.
    #[inline]
    #[cfg(test)]
    pub fn bias_now(&self) -> f64 {
        self.bias_fixed + self.gm + self.rw
    }

    /// The turn-on bias drawn for this run, unit (rad/s or m/s²).
    #[inline]
    #[cfg(test)]
    pub fn turn_on_bias(&self) -> f64 {
        self.turn_on
    }
}

/// The six sensors of an IMU: gyros (increments in rad) and accelerometers (increments in
/// m/s), each with its own error process and random streams.
#[derive(Clone, Debug)]
pub struct ImuModel {
    /// x, y, z gyros (sensor indices 0, 1, 2).
    pub gyro: [SensorModel; 3],
    /// x, y, z accelerometers (sensor indices 3, 4, 5).
    pub accel: [SensorModel; 3],
}

impl ImuModel {
    /// The IMU with errors `e`, interval `dt_s` (s) and run seed `seed`.
    pub fn new(e: &ImuErrors, dt_s: f64, seed: u64) -> Self {
        let [g0, g1, g2] = &e.gyro;
        let [a0, a1, a2] = &e.accel;
        let s = |p, i| SensorModel::new(p, dt_s, seed, i);
        Self {
            gyro: [s(g0, 0), s(g1, 1), s(g2, 2)],
            accel: [s(a0, 3), s(a1, 4), s(a2, 5)],
        }
    }

    /// Measures one interval: `dtheta` are the true angle increments along the three gyros'
    /// sensitive axes (rad), `dv` the true velocity increments along the accelerometers'
    /// (m/s). Returns the measured (Δθ̃, Δṽ), each sensor's [`SensorModel::measure`].
    #[inline]
    pub fn measure(&mut self, dtheta: [f64; 3], dv: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let det = SensorModel::deterministic;
        let [g0, g1, g2] = &self.gyro;
        let [a0, a1, a2] = &self.accel;
        let mut y = [
            [det(g0, dtheta[0]), det(g1, dtheta[1]), det(g2, dtheta[2])],
            [det(a0, dv[0]), det(a1, dv[1]), det(a2, dv[2])],
        ];
        if self.gyro.iter().chain(&self.accel).any(|m| m.noisy) {
            self.add_noise(&mut y);
        }
        (y[0], y[1])
    }

    /// The stochastic terms of every noisy sensor in one call out of line: each sensor
    /// draws from its own streams, so the order of the sensors changes no number, and one
    /// call instead of one per sensor saves the calls' register saves and restores.
    #[inline(never)]
    fn add_noise(&mut self, y: &mut [[f64; 3]; 2]) {
        // Written out: as a loop, the test and the index arithmetic per sensor cost more
        // than the calls saved.
        let [g0, g1, g2] = &mut self.gyro;
        let [a0, a1, a2] = &mut self.accel;
        let [[y0, y1, y2], [y3, y4, y5]] = y;
        macro_rules! noise {
            ($m:ident, $y:ident) => {
                if $m.noisy {
                    *$y = $m.noise_terms(*$y);
                }
            };
        }
        noise!(g0, y0);
        noise!(g1, y1);
        noise!(g2, y2);
        noise!(a0, y3);
        noise!(a1, y4);
        noise!(a2, y5);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::sqrt;
    use alloc::vec::Vec;

    // Every statistical check uses k = 5 standard errors (false-alarm probability ≈ 6e-7
    // per check for a correct model); seeds are fixed, so runs are reproducible.
    const K: f64 = 5.0;

    fn only(f: impl FnOnce(&mut SensorErrors)) -> SensorErrors {
        let mut p = SensorErrors::default();
        f(&mut p);
        p
    }

    fn all_on() -> SensorErrors {
        SensorErrors {
            bias: 1e-6,
            turn_on_sigma: 2e-6,
            markov_sigma: 3e-6,
            markov_tau_s: 100.0,
            white_density: 4e-6,
            bias_rw: 5e-8,
            scale_factor: 1e-5,
            misalignment: [1e-4, -2e-4],
        }
    }

    #[test]
    fn ideal_sensor_returns_input_bit_for_bit() {
        let mut s = SensorModel::new(&SensorErrors::default(), 0.01, 1, 0);
        for x in [
            0.0,
            -0.0,
            1.0,
            -3.5e-7,
            1e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(s.measure(x).to_bits(), x.to_bits(), "{x}");
        }
        assert_eq!(s.bias_now(), 0.0);
        // The misalignment field does not act inside the sensor model.
        let mut s = SensorModel::new(&only(|p| p.misalignment = [0.1, 0.2]), 0.01, 1, 0);
        assert_eq!(s.measure(0.25), 0.25);
    }

    #[test]
    fn pure_scale_factor_is_exact() {
        let k = 3e-4;
        let mut s = SensorModel::new(&only(|p| p.scale_factor = k), 0.01, 1, 0);
        for x in [0.0, 1.0, -2.5, 1e-9, 123.456] {
            assert_eq!(s.measure(x).to_bits(), ((1.0 + k) * x).to_bits(), "{x}");
        }
    }

    #[test]
    fn constant_bias_adds_bias_times_dt() {
        let dt = 0.005;
        let mut s = SensorModel::new(&only(|p| p.bias = 2e-3), dt, 1, 4);
        for x in [0.0, 1.0, -0.5] {
            assert_eq!(s.measure(x), x + 2e-3 * dt);
        }
        assert_eq!(s.bias_now(), 2e-3);
    }

    #[test]
    fn sensitive_axes() {
        let (m0, m1) = (0.01, -0.02);
        let n = sqrt(1.0 + m0 * m0 + m1 * m1);
        let want = [
            [1.0 / n, m0 / n, m1 / n],
            [m1 / n, 1.0 / n, m0 / n],
            [m0 / n, m1 / n, 1.0 / n],
        ];
        for (k, w) in want.iter().enumerate() {
            let a = sensitive_axis(k, [m0, m1]);
            for i in 0..3 {
                assert!((a[i] - w[i]).abs() < 1e-16, "axis {k}: {a:?}");
            }
            let norm = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            assert!((norm - 1.0).abs() < 2e-16);
            assert_eq!(sensitive_axis(k + 3, [m0, m1]), a);
        }
        assert_eq!(sensitive_axis(1, [0.0, 0.0]), [0.0, 1.0, 0.0]);
    }

    #[test]
    fn same_seed_same_output_different_seed_different_output() {
        let run = |seed| {
            let mut s = SensorModel::new(&all_on(), 0.01, seed, 2);
            (0..2000)
                .map(|i| s.measure(1e-3 * i as f64).to_bits())
                .collect::<Vec<_>>()
        };
        let a = run(42);
        assert_eq!(a, run(42));
        assert_ne!(a, run(43));
        // Different sensor index, same seed: a different realisation.
        let mut s = SensorModel::new(&all_on(), 0.01, 42, 3);
        let b: Vec<u64> = (0..2000)
            .map(|i| s.measure(1e-3 * i as f64).to_bits())
            .collect();
        assert_ne!(a, b);
    }

    /// Switching terms on leaves the other terms' realisations bit-identical (own streams).
    #[test]
    fn terms_have_independent_streams() {
        let gm = only(|p| {
            p.markov_sigma = 1e-3;
            p.markov_tau_s = 5.0;
        });
        let more = SensorErrors {
            white_density: 1e-2,
            bias_rw: 1e-4,
            turn_on_sigma: 1e-3,
            ..gm
        };
        let mut a = SensorModel::new(&gm, 0.01, 9, 1);
        let mut b = SensorModel::new(&more, 0.01, 9, 1);
        let mut rw = SensorModel::new(&only(|p| p.bias_rw = 1e-4), 0.01, 9, 1);
        let on = SensorModel::new(&only(|p| p.turn_on_sigma = 1e-3), 0.01, 9, 1);
        assert_eq!(b.turn_on_bias(), on.turn_on_bias());
        for _ in 0..1000 {
            // b's GM part is bias_now − constant − RW; compare the processes directly.
            assert_eq!(a.gm.to_bits(), b.gm.to_bits());
            assert_eq!(rw.rw.to_bits(), b.rw.to_bits());
            a.measure(0.0);
            b.measure(0.0);
            rw.measure(0.0);
        }
    }

    /// First-order Gauss-Markov, observed as measure(0)/dt with every other term off.
    ///
    /// N = 2e6 samples at dt = 0.02 s, τ = 10 s (N·dt/τ = 4000 correlation times), φ = e^(−dt/τ).
    /// - mean: 0 ± k·σ√((1+φ)/((1−φ)N)) (variance of the mean of an AR(1) series);
    /// - variance about the known mean 0: σ² ± k·σ²√(2(1+φ²)/((1−φ²)N));
    /// - lag-L autocorrelation, L = τ/dt = 500: e⁻¹ ± k·√var(r_L), Bartlett's formula for
    ///   AR(1): var(r_L) ≈ (1/N)[(1+φ²)(1−φ^{2L})/(1−φ²) − 2Lφ^{2L}];
    /// - stationary start, over M = 20000 seeds: var(m₀) = σ² ± k·σ²√(2/M).
    #[test]
    fn gauss_markov_statistics() {
        let (dt, tau, sigma) = (0.02, 10.0, 3e-5);
        let n = 2_000_000usize;
        let lag = 500usize;
        let p = only(|p| {
            p.markov_sigma = sigma;
            p.markov_tau_s = tau;
        });
        let mut s = SensorModel::new(&p, dt, 2024, 0);
        let m: Vec<f64> = (0..n).map(|_| s.measure(0.0) / dt).collect();
        let nf = n as f64;
        let phi = exp(-dt / tau);
        let s2 = sigma * sigma;

        let mean = m.iter().sum::<f64>() / nf;
        let se_mean = sigma * sqrt((1.0 + phi) / ((1.0 - phi) * nf));
        assert!(mean.abs() < K * se_mean, "mean {mean} vs ±{se_mean}");

        let c0 = m.iter().map(|x| x * x).sum::<f64>() / nf;
        let se_var = s2 * sqrt(2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * nf));
        assert!((c0 - s2).abs() < K * se_var, "var {c0} vs {s2} ± {se_var}");

        // Standard estimator r_L = (Σ_{k<N−L} m_k m_{k+L} / N) / c₀; its bias factor
        // (N − L)/N shifts the mean by e⁻¹·L/N = 9e-5, under 1 % of the SE.
        let cl = m.iter().zip(&m[lag..]).map(|(a, b)| a * b).sum::<f64>() / nf;
        let r = cl / c0;
        let p2l = exp(-2.0 * lag as f64 * dt / tau);
        let var_r =
            ((1.0 + phi * phi) * (1.0 - p2l) / (1.0 - phi * phi) - 2.0 * lag as f64 * p2l) / nf;
        let want = exp(-1.0);
        assert!(
            (r - want).abs() < K * sqrt(var_r),
            "r_L {r} vs {want} ± {}",
            sqrt(var_r)
        );

        let seeds = 20_000u64;
        let v0 = (0..seeds)
            .map(|seed| {
                let b = SensorModel::new(&p, dt, seed, 0).bias_now();
                b * b
            })
            .sum::<f64>()
            / seeds as f64;
        let se0 = s2 * sqrt(2.0 / seeds as f64);
        assert!((v0 - s2).abs() < K * se0, "var m0 {v0} vs {s2} ± {se0}");
    }

    /// Limits of τ: τ = ∞ is a random constant, τ → 0 (φ = 0) an uncorrelated sequence.
    #[test]
    fn gauss_markov_limits() {
        let p = only(|p| {
            p.markov_sigma = 1.0;
            p.markov_tau_s = f64::INFINITY;
        });
        let mut s = SensorModel::new(&p, 0.01, 5, 0);
        let b = s.bias_now();
        assert!(b != 0.0);
        for _ in 0..100 {
            assert_eq!(s.measure(0.0), b * 0.01);
        }
        let p = only(|p| {
            p.markov_sigma = 1.0;
            p.markov_tau_s = 0.0;
        });
        let mut s = SensorModel::new(&p, 0.01, 5, 0);
        let v: Vec<f64> = (0..1000).map(|_| s.measure(0.0)).collect();
        assert!(v.iter().all(|x| x.is_finite()) && v[0] != v[1]);
    }

    /// White noise: increments with known mean 0 have variance N²dt, SE = N²dt·√(2/N_s).
    #[test]
    fn white_noise_variance() {
        let (dt, nd) = (0.01, 2e-4);
        let n = 1_000_000usize;
        let mut s = SensorModel::new(&only(|p| p.white_density = nd), dt, 77, 5);
        let v = (0..n)
            .map(|_| {
                let y = s.measure(0.0);
                y * y
            })
            .sum::<f64>()
            / n as f64;
        let want = nd * nd * dt;
        let se = want * sqrt(2.0 / n as f64);
        assert!((v - want).abs() < K * se, "{v} vs {want} ± {se}");
    }

    /// Random walk: after n steps w_n ~ N(0, q²·n·dt). Over M independent seeds the sample
    /// variance about the known mean 0 has SE q²n·dt·√(2/M), the mean SE q√(n·dt/M). Checked
    /// at n/2 and n to see the linear growth; w_n is the bias that the next measure applies.
    #[test]
    fn random_walk_variance() {
        let (dt, q) = (0.01, 1e-5);
        let (steps, seeds) = (1000usize, 4000u64);
        let p = only(|p| p.bias_rw = q);
        let (mut s_half, mut s_full, mut sum) = (0.0, 0.0, 0.0);
        for seed in 0..seeds {
            let mut s = SensorModel::new(&p, dt, seed, 1);
            for k in 0..steps {
                if k == steps / 2 {
                    let w = s.bias_now();
                    s_half += w * w;
                }
                s.measure(0.0);
            }
            // The next measurement applies w_n, consistent with bias_now.
            let w = s.bias_now();
            assert!((s.clone().measure(0.0) - w * dt).abs() <= 1e-16 * w.abs() * dt);
            s_full += w * w;
            sum += w;
        }
        let m = seeds as f64;
        for (acc, n) in [(s_half, steps / 2), (s_full, steps)] {
            let want = q * q * n as f64 * dt;
            let se = want * sqrt(2.0 / m);
            let got = acc / m;
            assert!((got - want).abs() < K * se, "n={n}: {got} vs {want} ± {se}");
        }
        let se_mean = q * sqrt(steps as f64 * dt / m);
        assert!((sum / m).abs() < K * se_mean);
    }

    /// Turn-on bias over M seeds: mean 0 ± k·σ/√M, variance σ² ± k·σ²√(2/M); fixed for a
    /// given seed and constant through the run.
    #[test]
    fn turn_on_bias_statistics() {
        let sigma = 1e-4;
        let p = only(|p| p.turn_on_sigma = sigma);
        let seeds = 20_000u64;
        let draws: Vec<f64> = (0..seeds)
            .map(|seed| SensorModel::new(&p, 0.01, seed, 3).turn_on_bias())
            .collect();
        let m = seeds as f64;
        let mean = draws.iter().sum::<f64>() / m;
        let var = draws.iter().map(|x| x * x).sum::<f64>() / m;
        assert!(mean.abs() < K * sigma / sqrt(m), "mean {mean}");
        let s2 = sigma * sigma;
        assert!((var - s2).abs() < K * s2 * sqrt(2.0 / m), "var {var}");

        let mut s = SensorModel::new(&p, 0.01, 17, 3);
        let b = s.turn_on_bias();
        assert_eq!(SensorModel::new(&p, 0.01, 17, 3).turn_on_bias(), b);
        assert_eq!(s.bias_now(), b);
        for _ in 0..10 {
            assert_eq!(s.measure(0.0), b * 0.01);
        }
    }

    /// All 6 sensors × 4 purposes give mutually uncorrelated normal streams (276 pairs):
    /// for independent N(0,1) series of length N the sample correlation Σxy/N has SE 1/√N.
    /// Then the same at the measurement level: six white-noise sensors of one IMU.
    #[test]
    fn sensor_streams_are_uncorrelated() {
        let n = 50_000usize;
        let series: Vec<Vec<f64>> = (0..6u32)
            .flat_map(|sensor| (0..4u32).map(move |purpose| (sensor, purpose)))
            .map(|(sensor, purpose)| {
                let mut s = Stream::new(31, stream_id(sensor, purpose));
                (0..n).map(|_| s.normal()).collect()
            })
            .collect();
        let bound = K / sqrt(n as f64);
        for a in 0..series.len() {
            for b in a + 1..series.len() {
                let r = series[a]
                    .iter()
                    .zip(&series[b])
                    .map(|(x, y)| x * y)
                    .sum::<f64>()
                    / n as f64;
                assert!(r.abs() < bound, "streams {a}, {b}: {r}");
            }
        }

        let nd = 1e-3;
        let e = SensorErrors {
            white_density: nd,
            ..SensorErrors::default()
        };
        let mut imu = ImuModel::new(
            &ImuErrors {
                gyro: [e; 3],
                accel: [e; 3],
            },
            0.01,
            31,
        );
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let (g, a) = imu.measure([0.0; 3], [0.0; 3]);
            out.push([g[0], g[1], g[2], a[0], a[1], a[2]]);
        }
        let var = nd * nd * 0.01;
        for a in 0..6 {
            for b in a + 1..6 {
                let r = out.iter().map(|v| v[a] * v[b]).sum::<f64>() / (n as f64 * var);
                assert!(r.abs() < bound, "sensors {a}, {b}: {r}");
            }
        }
    }

    #[test]
    fn imu_model_uses_sensor_indices() {
        let e = all_on();
        let imu = ImuModel::new(
            &ImuErrors {
                gyro: [e; 3],
                accel: [e; 3],
            },
            0.01,
            8,
        );
        for (i, s) in imu.gyro.iter().chain(imu.accel.iter()).enumerate() {
            let own = SensorModel::new(&e, 0.01, 8, i as u32);
            assert_eq!(s.turn_on_bias(), own.turn_on_bias());
            assert_eq!(s.bias_now(), own.bias_now());
        }
    }

    #[test]
    fn validation() {
        assert_eq!(all_on().validate(), Ok(()));
        assert_eq!(SensorErrors::default().validate(), Ok(()));
        assert_eq!(
            only(|p| p.markov_sigma = 1.0).validate(),
            Err("markov_tau_s")
        );
        assert_eq!(
            only(|p| p.white_density = -1.0).validate(),
            Err("white_density")
        );
        assert_eq!(only(|p| p.bias = f64::NAN).validate(), Err("bias"));
        assert_eq!(
            only(|p| p.scale_factor = -1.0).validate(),
            Err("scale_factor")
        );
        let mut imu = ImuErrors::default();
        imu.accel[1].bias_rw = f64::INFINITY;
        assert_eq!(imu.validate(), Err((4, "bias_rw")));
    }
}
