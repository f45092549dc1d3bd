//! The IMU on the turntable: what each single-axis sensor measures.
//!
//! Each sensor has a sensitive axis in the frame of the layer it sits on: g for the rotating
//! layer, f for the fixed layer (the z gyro and z accelerometer in the `modified` structure).
//! Its true input over an IMU interval is the increment of its layer's motion along that
//! (misaligned) axis:
//!
//! - rotating layer: Δθ^g = ∫ C_b^g(θ(t)) ω_ib^b dt + C_s^g [0, 0, Δθ_table]ᵀ (the table's own
//!   turn, which leaks into x and y through the g-s tilt) and Δv^g = ∫ C_b^g(θ(t)) f^b dt;
//! - fixed layer: Δθ^f = C_b^f Δθ^b, Δv^f = C_b^f Δv^b.
//!
//! Where the rotating accelerometers sit is [`TiltedSensors`]: with `all` (the default) on g
//! like the gyros; with `gyros` on the untilted rotating layer s, so that they sense
//! Δv^s = ∫ C_b^s(θ(t)) f^b dt, C_s^b = C_r^b R_z(θ), and the g-s tilt moves the gyros alone.
//! (No table-rate term there: a specific force has none.)
//!
//! The sensors sit at the centre of rotation (no lever arm). The integrals over the turning
//! C_b^g use the exact body increment and Simpson's rule for the part that turns during the
//! interval: ∫ C ω dt = C_m Δθ^b + (T/6)[(C₀ − C_m) ω₀ + (C₁ − C_m) ω₁], exact when the
//! table stands still and O(T⁵) otherwise.
//!
//! Two outputs, one per fidelity mode:
//! - [`TurntableImu::sense`] (physical): the raw measurements of the six sensors and the
//!   encoder readings, for the navigation computer to rebuild increments from.
//! - [`TurntableImu::equivalent_body_increments`] (equivalent, the paper's model): the ideal
//!   body increments plus each sensor's error carried into b through the true geometry,
//!   C_g^b for the rotating layer (averaged exactly over the interval; C_s^b for rotating
//!   accelerometers with `tilted_sensors = "gyros"`) and C_f^b for the fixed layer — eq. (7)
//!   and (10) with exact matrices. A sensor's error is its output minus the
//!   true increment along its nominal axis, computed from what it physically senses, so the
//!   scale-factor and axis errors act on the turntable rate too (50 ppm of 6°/s is 1.1°/h on
//!   a rotating z gyro of the traditional structure); what the equivalent mode leaves out is
//!   only the geometric effect of the tilts on the true signal.

use crate::model::frames::{LinearMap, Rot, Vec3, B, F, G, R, S};
use crate::model::math::{gauss_legendre_4, Near};
use crate::sensors::sensor::{sensitive_axis, ImuErrors, ImuModel, SensorErrors};
use crate::table::gimbal::{Angle, ChainMatrices};
use crate::table::scheme::AxisProfile;
use crate::table::turntable::{
    Encoder, GeometryMatrices, Structure, TiltedSensors, TurntableConfig,
};
use crate::truth::TruthInterval;
use nalgebra::Vector3;

/// What the navigation computer reads of the table at one instant: both encoders, rad (the
/// outer one zero on a single-axis table).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TableReading {
    /// The inner (single-axis: the only) axis's encoder reading, rad.
    pub inner_rad: f64,
    /// The outer axis's encoder reading, rad.
    pub outer_rad: f64,
}

/// The six measurements of one interval and the encoder readings at its ends.
#[derive(Clone, Copy, Debug, Default)]
pub struct RawImu {
    /// Gyro outputs x, y, z: angle increments along each sensor's own axis, rad.
    pub gyro: [f64; 3],
    /// Accelerometer outputs x, y, z: velocity increments, m/s.
    pub accel: [f64; 3],
    /// Encoder reading at the start and the end of the interval, rad.
    pub encoder: [f64; 2],
    /// The outer axis's encoder reading at the start and the end of the interval, rad (zero
    /// on a single-axis table).
    pub encoder_outer: [f64; 2],
}

/// The last two (t, θ) a function of time gave, for an instant asked for again (an
/// interval's start is the previous interval's end): a hit needs the same bits of t, and
/// returns the value that t gave (NaN times: none yet).
#[derive(Clone, Copy, Debug)]
struct LastTwo([(f64, f64); 2]);

impl LastTwo {
    fn new() -> Self {
        Self([(f64::NAN, 0.0); 2])
    }

    /// θ(t), from the two remembered or else by `f`, which is then remembered.
    #[inline]
    fn get_or(&mut self, t: f64, f: impl FnOnce(f64) -> f64) -> f64 {
        if cfg!(feature = "reference-math") {
            // The plain formula at every instant (the memo saves 5% of an equivalent run).
            return f(t);
        }
        for &(ta, theta) in &self.0 {
            if ta.to_bits() == t.to_bits() {
                return theta;
            }
        }
        let theta = f(t);
        self.0 = [self.0[1], (t, theta)];
        theta
    }
}

/// True layer-frame increments of one interval. The rotating accelerometers' increment is
/// `dv_g` when they sit on g (`tilted_sensors = "all"`), `dv_s` when on s (`"gyros"`); the
/// other one stays zero, as do `dtheta_f` and `dv_f` in the traditional structure (no sensor
/// on f).
#[derive(Clone, Copy, Debug)]
struct LayerIncrements {
    dtheta_g: Vec3<G>,
    dv_g: Vec3<G>,
    dv_s: Vec3<S>,
    dtheta_f: Vec3<F>,
    dv_f: Vec3<F>,
}

/// The sensors, where they sit, and the true turntable.
#[derive(Clone, Debug)]
pub struct TurntableImu {
    structure: Structure,
    tilted: TiltedSensors,
    geo: GeometryMatrices,
    c_b_f: Rot<B, F>,
    spin_g: Vec3<G>,
    motion: AxisProfile,
    commanded: AxisProfile,
    encoder: Encoder,
    sensors: ImuModel,
    /// Sensitive axis of each gyro, then each accelerometer, in its layer's frame.
    axes: [Vector3<f64>; 6],
    /// Whether every sensor axis is exactly its layer's axis (skips the projections).
    aligned: bool,
    /// Whether any gyro / any accelerometer has an error that depends on its input.
    input_dependent: [bool; 2],
    /// The last two table angles and their (sin, cos): an interval's start is the previous
    /// interval's end.
    trig: [(f64, f64, f64); 2],
    /// The last two instants asked for through [`Self::angle_at`] and the table angle there,
    /// (t, θ) (NaN: none yet): an interval's start is the previous interval's end, and the
    /// encoder reading and the equivalent mode's matrices want the ends' angles again.
    angles: LastTwo,
    /// The table angle's sine and cosine, tracked from interval to interval.
    near: Near,
    /// Whether the commanded motion of each axis, [inner, outer], is the true one (no rate
    /// error): the commanded turn of an interval is then the true turn to the bit, and the
    /// rate error it leaves in the gyros exactly zero, so it is not evaluated.
    commanded_exact: [bool; 2],
    /// Scratch for the breakpoints of an interval that spans a segment boundary (taken and
    /// put back, so that no interval allocates).
    cuts: [alloc::vec::Vec<f64>; 2],
    /// dt/6, the Simpson rule's end weight (divided once, not per interval).
    dt_6: f64,
    /// The outer gimbal of a dual-axis table.
    dual: Option<DualTable>,
}

/// The outer gimbal's part of the IMU: the chain's matrices, the axis's true and commanded
/// motion, its encoder.
#[derive(Clone, Debug)]
struct DualTable {
    chain: ChainMatrices,
    /// C_f^b and C_g^s of the true geometry (for the single-axis matrices at a still outer
    /// angle).
    c_f_b: Rot<F, B>,
    c_g_s: Rot<G, crate::model::frames::S>,
    /// The outer angle `geo` was built for (NaN: not yet).
    geo_outer: f64,
    motion: AxisProfile,
    commanded: AxisProfile,
    encoder: Encoder,
}

impl TurntableImu {
    /// The IMU for this turntable and these sensor errors, interval `dt_s`, run seed `seed`.
    pub fn new(table: &TurntableConfig, errors: &ImuErrors, dt_s: f64, seed: u64) -> Self {
        let g = &table.geometry;
        let mut axes = [Vector3::zeros(); 6];
        for k in 0..3 {
            axes[k] = Vector3::from(sensitive_axis(k, errors.gyro[k].misalignment));
            axes[k + 3] = Vector3::from(sensitive_axis(k, errors.accel[k].misalignment));
        }
        let aligned = errors
            .gyro
            .iter()
            .chain(errors.accel.iter())
            .all(|e| e.misalignment == [0.0, 0.0]);
        let dependent = |e: &[SensorErrors; 3]| {
            e.iter()
                .any(|s| s.scale_factor != 0.0 || s.misalignment != [0.0, 0.0])
        };
        let [motion, outer_motion] = table.axis_profiles(true);
        let [commanded, outer_commanded] = table.axis_profiles(false);
        // A dual-axis table carries every sensor on the inner gimbal, on g.
        let dual = table.is_dual().then(|| DualTable {
            chain: ChainMatrices::new(g, table.outer_axis, &table.outer),
            c_f_b: g.c_f_b(),
            c_g_s: g.c_g_s(),
            geo_outer: f64::NAN,
            motion: outer_motion,
            commanded: outer_commanded,
            encoder: table.outer.encoder,
        });
        let (structure, tilted) = match dual {
            Some(_) => (Structure::Traditional, TiltedSensors::All),
            None => (table.structure, table.tilted_sensors),
        };
        let commanded_exact = [
            commanded == motion,
            dual.as_ref().is_none_or(|d| d.commanded == d.motion),
        ];
        Self {
            trig: [(f64::NAN, 0.0, 0.0); 2],
            angles: LastTwo::new(),
            near: Near::new(),
            commanded_exact,
            cuts: Default::default(),
            input_dependent: [dependent(&errors.gyro), dependent(&errors.accel)],
            structure,
            tilted,
            dual,
            geo: g.matrices(),
            c_b_f: g.c_f_b().transpose(),
            spin_g: g.spin_axis_g(),
            motion,
            commanded,
            encoder: table.encoder,
            sensors: ImuModel::new(errors, dt_s, seed),
            axes,
            aligned,
            dt_6: dt_s / 6.0,
        }
    }

    /// The same sensors, their random streams and error states where they are, on the
    /// table `table` with its clock at zero: what a self-alignment hands to the navigation
    /// after it (`sim::align`), the table returned to its zero to start its scheme.
    pub(crate) fn on_table(self, table: &TurntableConfig, errors: &ImuErrors, dt_s: f64) -> Self {
        let sensors = self.sensors;
        // The throwaway model's seed is irrelevant: its streams are replaced at once.
        let mut next = Self::new(table, errors, dt_s, 0);
        next.sensors = sensors;
        next
    }

    /// True table angle at `t`, rad.
    #[inline]
    pub fn table_angle(&self, t: f64) -> f64 {
        self.motion.angle(t)
    }

    /// True table rate at `t`, rad/s.
    #[inline]
    pub fn table_rate(&self, t: f64) -> f64 {
        self.motion.rate(t)
    }

    /// Encoder reading at `t`, rad.
    #[inline]
    pub fn encoder_angle(&self, t: f64) -> f64 {
        self.encoder.read(self.motion.angle(t))
    }

    /// True outer-axis angle at `t`, rad (zero on a single-axis table).
    #[inline]
    pub fn outer_angle(&self, t: f64) -> f64 {
        self.dual.as_ref().map_or(0.0, |d| d.motion.angle(t))
    }

    /// True outer-axis rate at `t`, rad/s (zero on a single-axis table).
    #[inline]
    pub fn outer_rate(&self, t: f64) -> f64 {
        self.dual.as_ref().map_or(0.0, |d| d.motion.rate(t))
    }

    /// Outer-axis encoder reading at `t`, rad (zero on a single-axis table).
    #[inline]
    pub fn outer_encoder_angle(&self, t: f64) -> f64 {
        self.dual
            .as_ref()
            .map_or(0.0, |d| d.encoder.read(d.motion.angle(t)))
    }

    /// Both encoders' readings at `t`, rad.
    #[inline]
    pub fn readings(&self, t: f64) -> TableReading {
        TableReading {
            inner_rad: self.encoder_angle(t),
            outer_rad: self.outer_encoder_angle(t),
        }
    }

    /// The true C_g^b at `t` (both axes).
    pub fn true_c_g_b(&self, t: f64) -> Rot<G, B> {
        match &self.dual {
            Some(d) => d.chain.c_g_b(d.motion.angle(t), self.motion.angle(t)),
            None => self.geo.c_g_b(self.motion.angle(t)),
        }
    }

    /// Dual-axis table whose outer gimbal stands still over [t0, t1]: makes `geo` the
    /// single-axis matrices of the chain at that outer angle (rebuilt only when the angle
    /// changes) and returns true, so that the single-axis code, exact for this carrier, does
    /// the interval. False while the outer axis moves (and on a single-axis table).
    #[inline]
    fn outer_still(&mut self, t0: f64, t1: f64) -> bool {
        // The single-axis answer inline, the dual-axis work out of line.
        self.dual.is_some() && self.outer_still_dual(t0, t1)
    }

    /// [`Self::outer_still`] on a dual-axis table.
    #[inline(never)]
    fn outer_still_dual(&mut self, t0: f64, t1: f64) -> bool {
        let Some(d) = self.dual.as_mut() else {
            return false;
        };
        if !d.motion.is_uniform_on(t0, t1) {
            return false;
        }
        let (theta_o, rate, accel) = d.motion.state(0.5 * (t0 + t1));
        if !(rate == 0.0 && accel == 0.0) {
            return false;
        }
        if theta_o != d.geo_outer {
            self.geo = GeometryMatrices::with_carrier(d.chain.carrier_b(theta_o), d.c_f_b, d.c_g_s);
            d.geo_outer = theta_o;
        }
        true
    }

    /// Dual-axis table: the times in [t0, t1] that bound the stretches on which both axes
    /// turn at constant rates (t0, the breakpoints of either axis in order, t1), into
    /// `scratch[0]` (`scratch[1]` is overwritten too).
    fn dual_cuts<'a>(
        &self,
        d: &DualTable,
        t0: f64,
        t1: f64,
        scratch: &'a mut [alloc::vec::Vec<f64>; 2],
    ) -> &'a [f64] {
        let [cuts, other] = scratch;
        self.motion.breakpoints(t0, t1, cuts);
        d.motion.breakpoints(t0, t1, other);
        cuts.extend_from_slice(other);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        cuts.insert(0, t0);
        cuts.push(t1);
        cuts
    }

    /// Dual-axis table: the true increments of g over the interval ending at `iv.end.t`,
    /// (Δθ^g, Δv^g). The body part by the Simpson rule on the turning C_b^g, as on a single
    /// axis; the table part exactly, stretch by stretch: C_s^g e_z Δθ_i + ∫ C_o^g u dθ_o,
    /// the outer axis's direction in g averaged over θ_i on each stretch.
    /// `ends` are (outer, inner) at the interval's start and end ([`Self::dual_ends`]).
    fn dual_increments(
        &self,
        d: &DualTable,
        iv: &TruthInterval,
        [(o0, i0), (o1, i1)]: [(Angle, Angle); 2],
        scratch: &mut [alloc::vec::Vec<f64>; 2],
    ) -> (Vec3<G>, Vec3<G>) {
        let t1 = iv.end.t;
        let t0 = iv.t_start;
        let tm = 0.5 * (t0 + t1);
        let at = |t: f64| {
            (
                Angle::new(d.motion.angle(t)),
                Angle::new(self.motion.angle(t)),
            )
        };
        // Both axes at the middle, angles with rates and accelerations (one search each).
        let (theta_om, _, accel_om) = d.motion.state(tm);
        let (theta_im, rate_im, accel_im) = self.motion.state(tm);
        let (om, im) = (Angle::new(theta_om), Angle::new(theta_im));
        let c0 = d.chain.c_g_b_sc(o0.sc, i0.sc).transpose().matrix();
        let cm = d.chain.c_g_b_sc(om.sc, im.sc).transpose().matrix();
        let c1 = d.chain.c_g_b_sc(o1.sc, i1.sc).transpose().matrix();
        let w = self.dt_6;
        let [w0, _, w1] = iv.omega_ib_b;
        let [f0, _, f1] = iv.f_b;
        let body = cm * iv.delta_theta_b.raw() + ((c0 - cm) * w0.raw() + (c1 - cm) * w1.raw()) * w;
        let dv = cm * iv.delta_v_b.raw() + ((c0 - cm) * f0.raw() + (c1 - cm) * f1.raw()) * w;
        let mut table = d.chain.spin_axis_g() * (i1.rad - i0.rad);
        if o1.rad != o0.rad {
            let whole = [t0, t1];
            let cuts: &[f64] =
                if self.motion.is_uniform_on(t0, t1) && d.motion.is_uniform_on(t0, t1) {
                    &whole
                } else {
                    self.dual_cuts(d, t0, t1, scratch)
                };
            let mut a = (o0, i0);
            for pair in cuts.windows(2) {
                let (ta, tb) = (pair[0], pair[1]);
                // The last cut is t1 itself.
                let b = if tb.to_bits() == t1.to_bits() {
                    (o1, i1)
                } else {
                    at(tb)
                };
                if b.0.rad != a.0.rad {
                    let m = 0.5 * (ta + tb);
                    // A stretch that is the whole interval has its middle at tm.
                    let ((_, rate_i, accel_i), accel_o) = if m.to_bits() == tm.to_bits() {
                        ((theta_im, rate_im, accel_im), accel_om)
                    } else {
                        (self.motion.state(m), d.motion.accel(m))
                    };
                    let inner_still = rate_i == 0.0 && accel_i == 0.0;
                    if inner_still || (accel_i == 0.0 && accel_o == 0.0) {
                        // Exact: the outer axis stands in g, or both angles move linearly.
                        table += d.chain.outer_axis_g_mean(a.1, b.1) * (b.0.rad - a.0.rad);
                    } else {
                        // Both turn and one accelerates: ∫ C_o^g u θ̇_o dt by Gauss-Legendre.
                        for (t, w) in gauss_legendre_4(ta, tb) {
                            let sc = crate::model::math::sin_cos(self.motion.angle(t));
                            table += d.chain.outer_axis_g(sc) * (d.motion.rate(t) * w);
                        }
                    }
                }
                a = b;
            }
        }
        (Vec3::from_raw(body) + table, Vec3::from_raw(dv))
    }

    /// Dual-axis table: ∫ C_g^b dt / T over [t0, t1], exact stretch by stretch.
    /// `ends` as for [`Self::dual_increments`].
    fn dual_mean_c_g_b(
        &self,
        d: &DualTable,
        t0: f64,
        t1: f64,
        ends: [(Angle, Angle); 2],
        scratch: &mut [alloc::vec::Vec<f64>; 2],
    ) -> LinearMap<G, B> {
        let at = |t: f64| {
            (
                Angle::new(d.motion.angle(t)),
                Angle::new(self.motion.angle(t)),
            )
        };
        let uniform = self.motion.is_uniform_on(t0, t1) && d.motion.is_uniform_on(t0, t1);
        let m = 0.5 * (t0 + t1);
        if uniform && self.motion.accel(m) == 0.0 && d.motion.accel(m) == 0.0 {
            // The common case: one stretch, both angles linear (no allocation).
            let [a, b] = ends;
            return d.chain.c_g_b_mean(a.0, b.0, a.1, b.1);
        }
        let cuts = self.dual_cuts(d, t0, t1, scratch);
        let mut acc = nalgebra::Matrix3::zeros();
        let mut a = ends[0];
        for pair in cuts.windows(2) {
            let (ta, tb) = (pair[0], pair[1]);
            let b = if tb.to_bits() == t1.to_bits() {
                ends[1]
            } else {
                at(tb)
            };
            let m = 0.5 * (ta + tb);
            if self.motion.accel(m) == 0.0 && d.motion.accel(m) == 0.0 {
                acc += d.chain.c_g_b_mean(a.0, b.0, a.1, b.1).matrix() * (tb - ta);
            } else {
                // An accelerating stretch: Gauss-Legendre on the point values.
                for (t, w) in gauss_legendre_4(ta, tb) {
                    acc += d
                        .chain
                        .c_g_b(d.motion.angle(t), self.motion.angle(t))
                        .matrix()
                        * w;
                }
            }
            a = b;
        }
        LinearMap::from_matrix(acc / (t1 - t0))
    }

    /// The true table angle at `t`, rad, [`Self::table_angle`] remembered for the next call:
    /// θ(t) is a function of t alone (the profile's locate hint changes no result), so an
    /// instant asked for again (the same bits) gets the same bits back.
    #[inline]
    fn angle_at(&mut self, t: f64) -> f64 {
        let motion = &self.motion;
        self.angles.get_or(t, |t| motion.angle(t))
    }

    /// Dual-axis table: (outer, inner) with their sines and cosines at `t0` and `t1` (the outer
    /// angle not remembered as the inner one is, nor the start taken from the previous
    /// interval's end: only dual-axis tables ask, none of the README's presets).
    fn dual_ends(&mut self, t0: f64, t1: f64) -> [(Angle, Angle); 2] {
        [t0, t1].map(|t| {
            (
                Angle::new(self.outer_angle(t)),
                Angle::new(self.angle_at(t)),
            )
        })
    }

    /// (sin θ, cos θ) of a table angle, tracked by [`Near`] and remembered for the next
    /// interval (whose start is this one's end).
    #[inline]
    fn sin_cos(&mut self, theta: f64) -> (f64, f64) {
        for &(t, s, c) in &self.trig {
            if t == theta {
                return (s, c);
            }
        }
        let (s, c) = self.near.sin_cos(theta);
        self.trig = [self.trig[1], (theta, s, c)];
        (s, c)
    }

    /// The true increments of the two layers over the interval ending at `iv.end.t`; the
    /// angular ones only if `gyro`, the velocity ones only if `accel` (zero otherwise).
    #[inline(never)]
    fn layer_increments(&mut self, iv: &TruthInterval, gyro: bool, accel: bool) -> LayerIncrements {
        self.layer_increments_inline(iv, gyro, accel)
    }

    /// [`Self::layer_increments`] inline (the physical mode's `sense`, every sample).
    #[inline(always)]
    fn layer_increments_inline(
        &mut self,
        iv: &TruthInterval,
        gyro: bool,
        accel: bool,
    ) -> LayerIncrements {
        let t1 = iv.end.t;
        let t0 = iv.t_start;
        let mut li = LayerIncrements {
            dtheta_g: Vec3::zeros(),
            dv_g: Vec3::zeros(),
            dv_s: Vec3::zeros(),
            dtheta_f: Vec3::zeros(),
            dv_f: Vec3::zeros(),
        };
        // Only the modified structure has sensors on f (its z pair).
        let on_f = self.structure == Structure::Modified;
        if gyro && accel && on_f {
            (li.dtheta_f, li.dv_f) = self.geo.c_b_f2(iv.delta_theta_b, iv.delta_v_b);
        } else if gyro && on_f {
            li.dtheta_f = self.c_b_f * iv.delta_theta_b;
        } else if accel && on_f {
            li.dv_f = self.c_b_f * iv.delta_v_b;
        }
        if !(gyro || accel) {
            return li;
        }
        let still = self.outer_still(t0, t1);
        if self.dual.is_some() && !still {
            let ends = self.dual_ends(t0, t1);
            let d = self.dual.as_ref().expect("a dual-axis table");
            let mut scratch = core::mem::take(&mut self.cuts);
            let (dtheta_g, dv_g) = self.dual_increments(d, iv, ends, &mut scratch);
            self.cuts = scratch;
            li.dtheta_g = dtheta_g;
            li.dv_g = dv_g;
            return li;
        }
        let accel_on_s = self.tilted == TiltedSensors::Gyros;
        let th0 = self.angle_at(t0);
        let th1 = self.angle_at(t1);
        let both_on_g = gyro && accel && !accel_on_s;
        if th0 == th1 {
            let sc0 = self.sin_cos(th0);
            if both_on_g {
                (li.dtheta_g, li.dv_g) =
                    self.geo.c_b_g_sum2([(sc0, iv.delta_theta_b, iv.delta_v_b)]);
                return li;
            }
            if gyro {
                li.dtheta_g = self.geo.c_b_g_sum([(sc0, iv.delta_theta_b)]);
            }
            if accel && accel_on_s {
                li.dv_s = self.geo.c_b_s_sum([(sc0, iv.delta_v_b)]);
            } else if accel {
                li.dv_g = self.geo.c_b_g_sum([(sc0, iv.delta_v_b)]);
            }
        } else {
            let thm = self.motion.angle(0.5 * (t0 + t1));
            let sc0 = self.sin_cos(th0);
            let sc1 = self.sin_cos(th1);
            let scm = self.near.sin_cos(thm);
            // Simpson's rule C_m Δ + (T/6)[(C₀ − C_m) x₀ + (C₁ − C_m) x₁], regrouped as
            // C₀ (T/6)x₀ + C₁ (T/6)x₁ + C_m (Δ − (T/6)(x₀ + x₁)) for `c_b_g_sum`.
            let w = self.dt_6;
            let simpson = |delta: Vec3<B>, [x0, _, x1]: [Vec3<B>; 3]| {
                let (u0, u1) = (x0 * w, x1 * w);
                [(sc0, u0), (sc1, u1), (scm, delta - u0 - u1)]
            };
            if both_on_g {
                let [w0, _, w1] = iv.omega_ib_b;
                let [f0, _, f1] = iv.f_b;
                let (dtheta_g, dv_g) = self.geo.c_b_g_simpson2(
                    [sc0, sc1, scm],
                    w,
                    [iv.delta_theta_b, w0, w1],
                    [iv.delta_v_b, f0, f1],
                );
                li.dtheta_g = dtheta_g + self.spin_g * (th1 - th0);
                li.dv_g = dv_g;
                return li;
            }
            if gyro {
                let terms = simpson(iv.delta_theta_b, iv.omega_ib_b);
                li.dtheta_g = self.geo.c_b_g_sum(terms) + self.spin_g * (th1 - th0);
            }
            if accel && accel_on_s {
                li.dv_s = self.geo.c_b_s_sum(simpson(iv.delta_v_b, iv.f_b));
            } else if accel {
                li.dv_g = self.geo.c_b_g_sum(simpson(iv.delta_v_b, iv.f_b));
            }
        }
        li
    }

    /// Whether sensor axis `k` (0..2) sits on the rotating layer.
    #[inline]
    fn on_rotating_layer(&self, k: usize) -> bool {
        k < 2 || self.structure == Structure::Traditional
    }

    /// The true inputs along each sensor's nominal axis and its (misaligned) sensitive axis.
    #[inline(always)]
    fn inputs(&self, li: &LayerIncrements) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3]) {
        let mut nominal_g = [0.0; 3];
        let mut nominal_a = [0.0; 3];
        let mut along_g = [0.0; 3];
        let mut along_a = [0.0; 3];
        for k in 0..3 {
            let (w, v) = if self.on_rotating_layer(k) {
                let v = match self.tilted {
                    TiltedSensors::All => li.dv_g.raw(),
                    TiltedSensors::Gyros => li.dv_s.raw(),
                };
                (li.dtheta_g.raw(), v)
            } else {
                (li.dtheta_f.raw(), li.dv_f.raw())
            };
            nominal_g[k] = w[k];
            nominal_a[k] = v[k];
            if self.aligned {
                along_g[k] = w[k];
                along_a[k] = v[k];
            } else {
                along_g[k] = self.axes[k].dot(&w);
                along_a[k] = self.axes[k + 3].dot(&v);
            }
        }
        (nominal_g, nominal_a, along_g, along_a)
    }

    /// Physical mode: the six sensors' outputs and the encoder readings.
    pub fn sense(&mut self, iv: &TruthInterval) -> RawImu {
        let li = self.layer_increments_inline(iv, true, true);
        let (_, _, along_g, along_a) = self.inputs(&li);
        let (gyro, accel) = self.sensors.measure(along_g, along_a);
        let [r0, r1] = self.interval_readings(iv);
        RawImu {
            gyro,
            accel,
            encoder: [r0.inner_rad, r1.inner_rad],
            encoder_outer: [r0.outer_rad, r1.outer_rad],
        }
    }

    /// The encoder readings at the start and the end of `iv`: [`Self::readings`] at both
    /// (read again at the start, the previous interval's end: remembering them saved 0.7% of
    /// a physical run's instructions, under issue #23's 3%).
    #[inline]
    fn interval_readings(&mut self, iv: &TruthInterval) -> [TableReading; 2] {
        [self.readings_at(iv.t_start), self.readings_at(iv.end.t)]
    }

    /// [`Self::readings`] with the inner angle through [`Self::angle_at`] (the interval's
    /// increments have just asked for it).
    #[inline]
    fn readings_at(&mut self, t: f64) -> TableReading {
        let theta = self.angle_at(t);
        TableReading {
            inner_rad: self.encoder.read(theta),
            outer_rad: self.outer_encoder_angle(t),
        }
    }

    /// What error-free sensors would output over the interval ending at `iv.end.t` (each
    /// along its layer's nominal axis) with this table's encoder readings, and the true
    /// increments of the sensor frame g they come from, (Δθ^g, Δv^g). The difference between
    /// what a navigation computer rebuilds from the first and the second is the error of its
    /// assumed geometry alone (the analytic model's geometric drive). Touches no sensor
    /// state, so it may be called beside [`Self::equivalent_errors`] on the same interval.
    pub fn ideal_sense(&mut self, iv: &TruthInterval) -> (RawImu, Vec3<G>, Vec3<G>) {
        let li = self.layer_increments(iv, true, true);
        let (nominal_g, nominal_a, _, _) = self.inputs(&li);
        let [r0, r1] = self.interval_readings(iv);
        let raw = RawImu {
            gyro: nominal_g,
            accel: nominal_a,
            encoder: [r0.inner_rad, r1.inner_rad],
            encoder_outer: [r0.outer_rad, r1.outer_rad],
        };
        // With the accelerometers on s (`tilted_sensors = "gyros"`), g's true Δv is C_s^g Δv^s.
        let dv_g = match self.tilted {
            TiltedSensors::All => li.dv_g,
            TiltedSensors::Gyros => self.geo.c_g_s.transpose() * li.dv_s,
        };
        (raw, li.dtheta_g, dv_g)
    }

    /// ∫ C_g^b dt / T over [t0, t1], split where the table rate changes inside it.
    fn mean_c_g_b(&mut self, t0: f64, t1: f64, th0: f64, th1: f64) -> LinearMap<G, B> {
        LinearMap::from_matrix(self.mean_turning(
            t0,
            t1,
            th0,
            th1,
            |g, a, sa, b, sb| g.c_g_b_mean_sc(a, sa, b, sb).matrix(),
            |g, a, b| g.c_g_b_mean(a, b).matrix(),
            |g, th| g.c_g_b(th).matrix(),
        ))
    }

    /// ∫ C_s^b dt / T over [t0, t1], as [`Self::mean_c_g_b`] (for accelerometers on s).
    fn mean_c_s_b(&mut self, t0: f64, t1: f64, th0: f64, th1: f64) -> LinearMap<S, B> {
        LinearMap::from_matrix(self.mean_turning(
            t0,
            t1,
            th0,
            th1,
            |g, a, sa, b, sb| g.c_s_b_mean_sc(a, sa, b, sb).matrix(),
            |g, a, b| g.c_s_b_mean(a, b).matrix(),
            |g, th| g.c_s_b(th).matrix(),
        ))
    }

    /// The interval mean of a matrix that turns with the table: `linear` (from the angles and
    /// their cached sines and cosines) where the rate is constant over [t0, t1], else the
    /// time-weighted mean of `piece` over the stretches between the rate's breakpoints, and
    /// on a stretch where the table accelerates the 4-point Gauss-Legendre rule on `point`.
    #[allow(clippy::too_many_arguments)]
    fn mean_turning(
        &mut self,
        t0: f64,
        t1: f64,
        th0: f64,
        th1: f64,
        linear: impl Fn(&GeometryMatrices, f64, (f64, f64), f64, (f64, f64)) -> nalgebra::Matrix3<f64>,
        piece: impl Fn(&GeometryMatrices, f64, f64) -> nalgebra::Matrix3<f64>,
        point: impl Fn(&GeometryMatrices, f64) -> nalgebra::Matrix3<f64>,
    ) -> nalgebra::Matrix3<f64> {
        if self.motion.is_uniform_on(t0, t1) && self.motion.accel(0.5 * (t0 + t1)) == 0.0 {
            let (sc0, sc1) = (self.sin_cos(th0), self.sin_cos(th1));
            return linear(&self.geo, th0, sc0, th1, sc1);
        }
        let mut cuts = core::mem::take(&mut self.cuts[0]);
        self.motion.breakpoints(t0, t1, &mut cuts);
        cuts.push(t1);
        let mut acc = nalgebra::Matrix3::zeros();
        let (mut ta, mut tha) = (t0, th0);
        for &tb in &cuts {
            let thb = self.motion.angle(tb);
            if self.motion.accel(0.5 * (ta + tb)) == 0.0 {
                acc += piece(&self.geo, tha, thb) * (tb - ta);
            } else {
                for (t, w) in gauss_legendre_4(ta, tb) {
                    acc += point(&self.geo, self.motion.angle(t)) * w;
                }
            }
            (ta, tha) = (tb, thb);
        }
        self.cuts[0] = cuts;
        acc / (t1 - t0)
    }

    /// Each sensor's error over the interval (its output − the true increment along its
    /// nominal axis) and where those errors point in b, for the equivalent mode and the
    /// analytic model.
    fn equivalent_parts(&mut self, iv: &TruthInterval) -> EquivalentParts {
        // A sensor without scale-factor or axis error adds the same error whatever it senses,
        // so its input need not be computed.
        let li = self.layer_increments(iv, self.input_dependent[0], self.input_dependent[1]);
        let (nom_g, nom_a, along_g, along_a) = self.inputs(&li);
        // Each sensor's error = its output − the true increment along its nominal axis.
        let (out_g, out_a) = self.sensors.measure(along_g, along_a);
        let mut p = EquivalentParts {
            gyro_rot: Vector3::zeros(),
            accel_rot: Vector3::zeros(),
            gyro_fix: Vector3::zeros(),
            accel_fix: Vector3::zeros(),
            c_mean: LinearMap::identity(),
            c_mean_s: None,
            turn_err_b: None,
            outer_turn_err_b: Vec3::zeros(),
            nominal: [0.0; 6],
            along: [0.0; 6],
        };
        for k in 0..3 {
            let (dg, da) = (out_g[k] - nom_g[k], out_a[k] - nom_a[k]);
            (p.nominal[k], p.nominal[k + 3]) = (nom_g[k], nom_a[k]);
            (p.along[k], p.along[k + 3]) = (along_g[k], along_a[k]);
            if self.on_rotating_layer(k) {
                p.gyro_rot[k] = dg;
                p.accel_rot[k] = da;
            } else {
                p.gyro_fix[k] = dg;
                p.accel_fix[k] = da;
            }
        }
        let t1 = iv.end.t;
        let t0 = iv.t_start;
        let th0 = self.angle_at(t0);
        let th1 = self.angle_at(t1);
        let turn_err = |c: &AxisProfile, a0: f64, a1: f64| (a1 - a0) - (c.angle(t1) - c.angle(t0));
        let still = self.outer_still(t0, t1);
        if self.dual.is_some() && !still {
            let ends = self.dual_ends(t0, t1);
            let d = self.dual.as_ref().expect("a dual-axis table");
            let mut scratch = core::mem::take(&mut self.cuts);
            p.c_mean = self.dual_mean_c_g_b(d, t0, t1, ends, &mut scratch);
            self.cuts = scratch;
            // As on one axis, the computer removes each axis's commanded turn, so each rate
            // error stays along its axis: the inner one at the mid-interval outer angle.
            let [inner_exact, outer_exact] = self.commanded_exact;
            let inner_err = if inner_exact {
                0.0
            } else {
                turn_err(&self.commanded, th0, th1)
            };
            let outer_err = if outer_exact {
                0.0
            } else {
                turn_err(&d.commanded, d.motion.angle(t0), d.motion.angle(t1))
            };
            if inner_err != 0.0 || outer_err != 0.0 {
                let spin_b = d.chain.spin_axis_b(d.motion.angle(0.5 * (t0 + t1)));
                let outer_b = d.chain.outer_axis_b() * outer_err;
                p.turn_err_b = Some(spin_b * inner_err + outer_b);
                p.outer_turn_err_b = outer_b;
            }
            return p;
        }
        p.c_mean = self.mean_c_g_b(t0, t1, th0, th1);
        if self.tilted == TiltedSensors::Gyros {
            p.c_mean_s = Some(self.mean_c_s_b(t0, t1, th0, th1));
        }
        if self.structure == Structure::Traditional && !self.commanded_exact[0] {
            // Eq. (2): the computer removes the commanded table turn from the rotating z gyro,
            // so the rate error δΩ stays in it, along the spin axis.
            let e = turn_err(&self.commanded, th0, th1);
            if e != 0.0 {
                p.turn_err_b = Some(self.spin_b() * e);
            }
        }
        p
    }

    /// Equivalent mode: ideal body increments plus the sensor errors carried into b through
    /// the true geometry. Returns (Δθ^b, Δv^b) as the navigation computer receives them.
    pub fn equivalent_body_increments(&mut self, iv: &TruthInterval) -> (Vec3<B>, Vec3<B>) {
        let p = self.equivalent_parts(iv);
        self.body_increments(iv, &p)
    }

    /// The body increments of `iv` with the errors of `p` added.
    #[inline]
    fn body_increments(&self, iv: &TruthInterval, p: &EquivalentParts) -> (Vec3<B>, Vec3<B>) {
        let c_f_b = self.geo.c_f_b;
        let mut dtheta = iv.delta_theta_b
            + p.c_mean * Vec3::<G>::from_raw(p.gyro_rot)
            + c_f_b * Vec3::<F>::from_raw(p.gyro_fix);
        let dv = iv.delta_v_b + p.accel_rot_b() + c_f_b * Vec3::<F>::from_raw(p.accel_fix);
        if let Some(e) = p.turn_err_b {
            dtheta += e;
        }
        (dtheta, dv)
    }

    /// The equivalent body increments of [`Self::equivalent_body_increments`] (the same
    /// values), with where the sensors' axes point in b over the interval and each sensor's
    /// own error. A self-alignment in the equivalent mode keeps its bias states along the
    /// sensors with them.
    pub(crate) fn equivalent_body_increments_on_axes(
        &mut self,
        iv: &TruthInterval,
    ) -> IncrementsOnAxes {
        let p = self.equivalent_parts(iv);
        let (gyro_axes_b, accel_axes_b) = self.sensor_axes_b(&p);
        let (dtheta_b, dv_b) = self.body_increments(iv, &p);
        IncrementsOnAxes {
            dtheta_b,
            dv_b,
            gyro_axes_b,
            accel_axes_b,
            gyro_errors: p.gyro_rot + p.gyro_fix,
            accel_errors: p.accel_rot + p.accel_fix,
        }
    }

    /// Where each sensor's axis points in b over the interval of `p` (column k of each map:
    /// the interval's mean C̄_g^b e_k, or C̄_s^b e_k for a rotating accelerometer on s, on the
    /// rotating layer, and C_f^b e_k on the fixed one), gyros' then accelerometers'.
    fn sensor_axes_b(
        &self,
        p: &EquivalentParts,
    ) -> (nalgebra::Matrix3<f64>, nalgebra::Matrix3<f64>) {
        let c_f_b = self.geo.c_f_b.matrix();
        let mut gyro = p.c_mean.matrix();
        let mut accel = p.c_mean_s.map_or(gyro, |c| c.matrix());
        for k in 0..3 {
            if !self.on_rotating_layer(k) {
                gyro.set_column(k, &c_f_b.column(k));
                accel.set_column(k, &c_f_b.column(k));
            }
        }
        (gyro, accel)
    }

    /// The spin axis in b, C_r^b e_z.
    fn spin_b(&self) -> Vec3<B> {
        self.geo.c_r_b * Vec3::<R>::new(0.0, 0.0, 1.0)
    }

    /// The errors the equivalent mode adds to the body increments of this interval, and the
    /// interval's mean maps from the sensors' axes to b: column k is the direction in b of
    /// sensor axis k, C̄_g^b e_k on the rotating layer (averaged over the interval; C̄_s^b e_k
    /// for a rotating accelerometer on s) and C_f^b e_k on the fixed one, one map for the
    /// gyros and one for the accelerometers. The analytic model uses the errors for its
    /// deterministic drive and the maps to carry random errors into b.
    pub fn equivalent_errors(&mut self, iv: &TruthInterval) -> EquivalentDrive {
        let p = self.equivalent_parts(iv);
        let c_f_b = self.geo.c_f_b;
        let mut dtheta =
            p.c_mean * Vec3::<G>::from_raw(p.gyro_rot) + c_f_b * Vec3::<F>::from_raw(p.gyro_fix);
        let dv = p.accel_rot_b() + c_f_b * Vec3::<F>::from_raw(p.accel_fix);
        let table_b = p.turn_err_b.unwrap_or_else(Vec3::zeros);
        dtheta += table_b;
        let (sensor_to_b, accel_to_b) = self.sensor_axes_b(&p);
        let e = |a: Vector3<f64>, b: Vector3<f64>| a + b;
        let (eg, ea) = (e(p.gyro_rot, p.gyro_fix), e(p.accel_rot, p.accel_fix));
        EquivalentDrive {
            dtheta_b: dtheta,
            dv_b: dv,
            sensor_to_b,
            accel_to_b,
            sensor_errors: [eg.x, eg.y, eg.z, ea.x, ea.y, ea.z],
            c_mean_g_b: p.c_mean,
            table_b,
            table_outer_b: p.outer_turn_err_b,
            nominal: p.nominal,
            along: p.along,
        }
    }
}

/// The sensor errors of one interval by layer, the interval's mean C_g^b (and mean C_s^b for
/// rotating accelerometers on s) and the table-turn error left in the rotating gyros
/// (traditional structure and dual-axis tables), rad in b.
struct EquivalentParts {
    gyro_rot: Vector3<f64>,
    accel_rot: Vector3<f64>,
    gyro_fix: Vector3<f64>,
    accel_fix: Vector3<f64>,
    c_mean: LinearMap<G, B>,
    /// `Some` exactly when the rotating accelerometers sit on s (`tilted_sensors = "gyros"`).
    c_mean_s: Option<LinearMap<S, B>>,
    turn_err_b: Option<Vec3<B>>,
    /// The outer axis's part of `turn_err_b` (zero on a single-axis table).
    outer_turn_err_b: Vec3<B>,
    /// True increment along each sensor's nominal axis, gyros then accelerometers.
    nominal: [f64; 6],
    /// True increment along each sensor's (misaligned) sensitive axis.
    along: [f64; 6],
}

impl EquivalentParts {
    /// The rotating accelerometers' errors carried into b: through C̄_g^b when they sit on g,
    /// through C̄_s^b when on s.
    fn accel_rot_b(&self) -> Vec3<B> {
        match self.c_mean_s {
            None => self.c_mean * Vec3::<G>::from_raw(self.accel_rot),
            Some(c) => c * Vec3::<S>::from_raw(self.accel_rot),
        }
    }
}

/// One interval's equivalent body increments with the sensors' axes in b (see
/// [`TurntableImu::equivalent_body_increments_on_axes`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct IncrementsOnAxes {
    /// Δθ^b, rad, as the navigation computer receives it.
    pub dtheta_b: Vec3<B>,
    /// Δv^b, m/s.
    pub dv_b: Vec3<B>,
    /// Column k: gyro k's axis in b, the interval's mean (as [`EquivalentDrive::sensor_to_b`]).
    pub gyro_axes_b: nalgebra::Matrix3<f64>,
    /// Column k: accelerometer k's axis in b (as [`EquivalentDrive::accel_to_b`]).
    pub accel_axes_b: nalgebra::Matrix3<f64>,
    /// Each gyro's own error over the interval along its axis, rad.
    pub gyro_errors: Vector3<f64>,
    /// Each accelerometer's own error over the interval along its axis, m/s.
    pub accel_errors: Vector3<f64>,
}

/// What the equivalent mode adds to one interval's body increments (see
/// [`TurntableImu::equivalent_errors`]).
#[derive(Clone, Copy, Debug)]
pub struct EquivalentDrive {
    /// Angle-increment error in b, rad.
    pub dtheta_b: Vec3<B>,
    /// Velocity-increment error in b, m/s.
    pub dv_b: Vec3<B>,
    /// Mean map from gyro axis k (column k; g or f by the gyro's layer) to b over the
    /// interval, dimensionless.
    pub sensor_to_b: nalgebra::Matrix3<f64>,
    /// The same for accelerometer axis k (g, s or f by where it sits): equal to
    /// `sensor_to_b` unless `tilted_sensors = "gyros"` puts the rotating ones on s.
    pub accel_to_b: nalgebra::Matrix3<f64>,
    /// Each sensor's own error over the interval (output − true increment along its nominal
    /// axis): gyros x, y, z (rad), then accelerometers x, y, z (m/s).
    pub sensor_errors: [f64; 6],
    /// The true C_g^b averaged over the interval (a linear map, not a rotation),
    /// dimensionless.
    pub c_mean_g_b: LinearMap<G, B>,
    /// The table-rate error's part of `dtheta_b` (the commanded turn the computer removes
    /// from a rotating z gyro, traditional structure), rad; zero otherwise.
    pub table_b: Vec3<B>,
    /// The outer axis's part of `table_b` on a dual-axis table (its rate error, which the
    /// computer's removal of the commanded outer turn leaves along the outer axis), rad;
    /// zero on a single-axis table. The inner part is `table_b − table_outer_b`.
    pub table_outer_b: Vec3<B>,
    /// The true increment along each sensor's nominal axis over the interval, gyros x, y, z
    /// (rad) then accelerometers (m/s): the error budget splits each sensor's error into its
    /// terms with it. Zero for a triple none of whose sensors has a scale-factor or axis
    /// error (the inputs are then not computed).
    pub nominal: [f64; 6],
    /// The same along each sensor's misaligned sensitive axis.
    pub along: [f64; 6],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::attitude::{rot_z, Euler};
    use crate::model::earth::Position;
    use crate::model::math::{sinc, DEG, UG};
    use crate::table::turntable::{Geometry, Schedule};
    use crate::truth::trajectory::{StartState, Trajectory};
    use crate::truth::TruthGenerator;
    use nalgebra::Matrix3;

    /// A modified-structure table turning at 6°/s with every angle of its geometry non-zero,
    /// the accelerometers biased (x, y on the rotating layer, z on the fixed one), the gyros
    /// ideal, and the 101st interval of a vehicle at rest.
    fn biased(tilted: TiltedSensors) -> (TurntableImu, TruthInterval, Geometry, [f64; 3]) {
        let geometry = Geometry {
            tilt_gs: [1.2 * DEG, 1.3 * DEG, 1.5 * DEG],
            tilt_sf: [0.5 * DEG, -0.3 * DEG, 0.2 * DEG],
            fixed_to_body: [0.05 * DEG, 0.1 * DEG, -0.2 * DEG],
        };
        let table = TurntableConfig {
            schedule: Schedule::Continuous {
                rate_rps: 6.0 * DEG,
            },
            tilted_sensors: tilted,
            geometry,
            ..TurntableConfig::default()
        };
        let bias = [100.0 * UG, -50.0 * UG, 10.0 * UG];
        let mut errors = ImuErrors::default();
        for (a, b) in errors.accel.iter_mut().zip(bias) {
            a.bias = b;
        }
        let dt = 0.02;
        let mut imu = TurntableImu::new(&table, &errors, dt, 0);
        let traj = Trajectory {
            start: StartState {
                position: Position {
                    lat: 20.0 * DEG,
                    lon: 110.0 * DEG,
                    height: 500.0,
                },
                attitude: Euler::new(0.0, 0.0, 0.0),
                speed_mps: 0.0,
            },
            segments: alloc::vec::Vec::new(),
        };
        let mut truth = TruthGenerator::new(&traj, dt);
        let mut iv = truth.next_interval();
        for _ in 0..100 {
            iv = truth.next_interval();
            // The imu is stepped as a run steps it (its sine cache follows the intervals).
            imu.equivalent_errors(&iv);
        }
        (imu, iv, geometry, bias)
    }

    /// With `tilted_sensors = "gyros"` a rotating accelerometer sits on s, so the equivalent
    /// mode carries its error through the interval mean of C_s^b = C_f^b C_r^f R_z(θ), without
    /// the g-s tilt: for a constant bias b_k on rotating axis k over an interval [t₀, t₁] in
    /// which θ goes linearly from θ₀ to θ₁,
    ///
    /// δv^b = C_f^b C_r^f R̄ (b_x T, b_y T, 0) + C_f^b (0, 0, b_z T),
    ///
    /// R̄ = R_z(θ_m) with its x-y block scaled by sinc((θ₁ − θ₀)/2), θ_m the mid angle (the
    /// exact mean of R_z). The bias reaches the error exactly (the sensor adds b·T to an input
    /// it need not compute, having no input-dependent error). Tolerance: the code takes R̄ by
    /// the chord, (sin θ₁ − sin θ₀)/Δ, which costs ε/Δ relative (Δ = 0.12° = 2.1e-3 rad:
    /// 1.1e-13), and the matrix products a few ε more; 1e-11 of |b|·T bounds both a hundred
    /// times over. The same bias through C̄_g^b (the tilt on every sensor) is off by about the
    /// 1.2-1.5° tilt, 2% of |b|·T, so the test tells the two apart.
    #[test]
    fn a_rotating_accelerometer_on_s_is_carried_through_c_s_b() {
        let (mut imu, iv, geometry, bias) = biased(TiltedSensors::Gyros);
        let dt = 0.02;
        let drive = imu.equivalent_errors(&iv);
        let (t1, omega) = (iv.end.t, 6.0 * DEG);
        let (th0, th1) = (omega * (t1 - dt), omega * t1);
        let k = sinc(0.5 * (th1 - th0));
        let mut r_mean = rot_z(0.5 * (th0 + th1));
        for i in 0..2 {
            for j in 0..2 {
                r_mean[(i, j)] *= k;
            }
        }
        let c_r_b = geometry.c_f_b().matrix() * geometry.c_r_f().matrix();
        let c_s_b_mean: Matrix3<f64> = c_r_b * r_mean;
        let rot = Vector3::new(bias[0] * dt, bias[1] * dt, 0.0);
        let fix = Vector3::new(0.0, 0.0, bias[2] * dt);
        let want = c_s_b_mean * rot + geometry.c_f_b().matrix() * fix;
        let scale = Vector3::from(bias).norm() * dt;
        let got = drive.dv_b.raw();
        assert!(
            (got - want).norm() < 1e-11 * scale,
            "δv^b {got:?}, expected {want:?}"
        );
        // The rotating columns of the accelerometers' map are C̄_s^b's, the fixed one C_f^b's;
        // the gyros' map keeps C̄_g^b.
        let tol = 1e-11;
        for c in 0..2 {
            let d = drive.accel_to_b.column(c) - c_s_b_mean.column(c);
            assert!(d.norm() < tol, "column {c}: {d:?}");
            let d = drive.sensor_to_b.column(c) - drive.c_mean_g_b.matrix().column(c);
            assert!(d.norm() == 0.0, "gyro column {c}: {d:?}");
        }
        assert_eq!(
            drive.accel_to_b.column(2),
            geometry.c_f_b().matrix().column(2)
        );
        // Through C̄_g^b instead, the error would be off by the tilt.
        let through_g = drive.c_mean_g_b.matrix() * rot + geometry.c_f_b().matrix() * fix;
        assert!((through_g - want).norm() > 0.01 * scale);
        // And with the tilt on every sensor it is.
        let (mut imu, iv, _, _) = biased(TiltedSensors::All);
        let drive = imu.equivalent_errors(&iv);
        let all = drive.dv_b.raw();
        assert!(
            (all - through_g).norm() < 1e-11 * scale,
            "{all:?} {through_g:?}"
        );
        assert_eq!(drive.accel_to_b, drive.sensor_to_b);
    }
}
