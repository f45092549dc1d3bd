//! The navigation computer's side of the turntable (physical mode): from the six sensor
//! outputs, the encoder angle and the ASSUMED geometry to increments of the navigated frame,
//! and from the navigated attitude back to the body attitude.
//!
//! Like a real rotating INS it navigates the sensor frame g of the rotating layer with its own
//! increments, and reports the body attitude as C_b^n = C_g^n · C_b^g(θ̂), θ̂ the encoder
//! reading less the encoder offset the computer assumes (none when uncalibrated).
//! This avoids the trap of rotating each interval's increments into b with one angle, which
//! turns the Earth rate by Ω·T/2 about z — an unmodulated error of ~0.015°/h at 6°/s, 50 Hz.
//!
//! Traditional structure: all three gyros and accelerometers are on the rotating layer, so
//! their outputs are the g increments. Modified structure: x and y are in g but z is on the
//! fixed layer, so the computer rebuilds the g-frame z increment from the assumed geometry:
//!
//! ω^g = Ĉ_f^g(θ) ω^f + ĉ θ̇,  with Ĉ_f^g(θ) = Ĉ_s^g R_z(−θ) Ĉ_f^r and ĉ = Ĉ_s^g e_z,
//!
//! x and y of which are measured by the rotating gyros and e_zᵀ ω^f by the fixed z gyro: a
//! 3×3 linear system for ω^f, whose solution gives the g-frame z component. With nominal
//! geometry this is simply Δθ^g_z = Δθ^f_z + Δθ̂_table. The same holds for the accelerometers
//! without the table-rate term. The matrices are evaluated at the mid-interval encoder angle;
//! they multiply only the small tilt-coupled terms, so the error of that is second order in
//! the tilt and in Ω·T.
//!
//! Accelerometers on the untilted rotating layer (`tilted_sensors = "gyros"`): then the
//! rotating accelerometers measure along s, not along the navigated g, and the two differ by
//! the g-s tilt, C_s^g. Which layer frame each triad is mounted in is part of the design,
//! like the structure, so the computer knows it; how far s is from g it takes from its
//! assumed geometry, Ĉ_s^g. It navigates g (the gyros' frame, in which the attitude is
//! integrated), so it turns the accelerometer increments into g:
//!
//! - traditional structure: Δv^g = Ĉ_s^g Δv^s, all three outputs being along s;
//! - modified structure: x and y are along s and z along f, so the rebuild above is done
//!   for s instead of g — solve [(Ĉ_f^s)_x; (Ĉ_f^s)_y; e_zᵀ] v^f = [a_x, a_y, a_z] with
//!   Ĉ_f^s(θ) = R_z(−θ) Ĉ_f^r, complete Δv^s with its z row (Ĉ_f^s)_z v^f — and then
//!   Δv^g = Ĉ_s^g Δv^s (= Ĉ_f^g v^f).
//!
//! Ĉ_s^g does not turn with the table (s and g turn together), so this rotation has no
//! mid-interval trap: it is exact for any Ω·T. A computer that assumes coincident frames
//! (`nominal`) takes s for g, Ĉ_s^g = I, and passes the outputs through as with `all`; an
//! uncalibrated computer thereby ignores the tilt between its gyro and accelerometer triads.
//! With a zero g-s tilt, s is g and the two placements give the same numbers.

use crate::model::attitude::{Euler, EulerNear};
use crate::model::frames::{Quat, Rot, Vec3, B, G, N};
use crate::model::math::{sin_cos, Near};
use crate::sensors::imu::{RawImu, TableReading};
use crate::table::gimbal::ChainMatrices;
use crate::table::turntable::{
    Geometry, GeometryMatrices, Structure, TiltedSensors, TurntableConfig,
};
use nalgebra::{Matrix3, Vector3};

/// Rebuilds navigated-frame increments for the physical mode.
#[derive(Clone, Debug)]
pub struct NavComputer {
    structure: Structure,
    /// Where the rotating accelerometers sit (g, or s).
    tilted: TiltedSensors,
    geo: GeometryMatrices,
    /// Assumed C_s^g: from the rotating accelerometers' frame s to g (used with `gyros`).
    c_s_g: Matrix3<f64>,
    /// Assumed spin axis in g, ĉ = Ĉ_s^g e_z.
    spin_g: Vector3<f64>,
    nominal: bool,
    /// The encoder offset the computer subtracts from each reading, rad.
    encoder_offset_rad: f64,
    /// Dual-axis table: the chain the computer assumes and the outer encoder offset it
    /// subtracts, rad. Every sensor then sits on the inner gimbal, so the outputs are the
    /// g increments and only the reported attitude needs the table.
    dual: Option<(ChainMatrices, f64)>,
    /// An outer angle (reading less offset, rad) and its (sin, cos), kept by
    /// [`Self::track_outer`]: a step scheme's outer axis stands still most of the time, so
    /// the attitude of every evaluated sample would otherwise take the same sine again.
    outer_trig: (f64, (f64, f64)),
    /// An inner table angle (reading less offset, rad) and its (sin, cos), kept by
    /// [`Self::track_inner`] from `inner_near`: the reported attitude of every evaluated
    /// sample needs them, and the angle moves by a small step per interval.
    inner_trig: (f64, (f64, f64)),
    inner_near: Near,
}

impl NavComputer {
    /// A computer that assumes `assumed` geometry for a table of `structure` and takes the
    /// encoder reading for the table angle (no offset), every rotating sensor on g.
    pub fn new(structure: Structure, assumed: &Geometry) -> Self {
        let geo = assumed.matrices();
        Self {
            structure,
            tilted: TiltedSensors::All,
            c_s_g: geo.c_g_s.matrix().transpose(),
            geo,
            spin_g: assumed.spin_axis_g().raw(),
            nominal: *assumed == Geometry::nominal(),
            encoder_offset_rad: 0.0,
            dual: None,
            outer_trig: (f64::NAN, (0.0, 0.0)),
            inner_trig: (f64::NAN, (0.0, 0.0)),
            inner_near: Near::new(),
        }
    }

    /// The computer of a turntable's configuration: its structure, the geometry it assumes
    /// and the encoder offset it assumes ([`TurntableConfig::assumed_encoder_offset_rad`]).
    pub fn for_table(table: &TurntableConfig) -> Self {
        let assumed = table.assumed_geometry();
        let dual = table.assumed_outer().map(|o| {
            (
                ChainMatrices::new(&assumed, table.outer_axis, &o),
                o.encoder.bias_rad,
            )
        });
        if dual.is_some() {
            return Self {
                encoder_offset_rad: table.assumed_encoder_offset_rad(),
                dual,
                ..Self::new(Structure::Traditional, &assumed)
            };
        }
        Self {
            encoder_offset_rad: table.assumed_encoder_offset_rad(),
            tilted: table.tilted_sensors,
            ..Self::new(table.structure, &assumed)
        }
    }

    /// Whether the rotating accelerometers measure along s, to be turned into g.
    #[inline]
    fn accel_on_s(&self) -> bool {
        self.tilted == TiltedSensors::Gyros && !self.nominal
    }

    /// The table angle the computer takes from an encoder reading, rad: the reading less the
    /// offset it assumes.
    #[inline]
    pub fn table_angle(&self, reading: f64) -> f64 {
        reading - self.encoder_offset_rad
    }

    /// The assumed C_g^b at encoder readings `reading`.
    #[inline]
    pub fn c_g_b(&self, reading: TableReading) -> Rot<G, B> {
        let inner = self.table_angle(reading.inner_rad);
        let inner_sc = match self.inner_trig {
            (a, sc) if a == inner => sc,
            _ => sin_cos(inner),
        };
        match &self.dual {
            Some((chain, offset)) => {
                let outer = reading.outer_rad - offset;
                // The kept sine is sin_cos of the same angle, so the product is the same.
                let sc = match self.outer_trig {
                    (a, sc) if a == outer => sc,
                    _ => sin_cos(outer),
                };
                chain.c_g_b_sc(sc, inner_sc)
            }
            None => self.geo.c_g_b_sc(inner_sc.0, inner_sc.1),
        }
    }

    /// Keeps the (sin, cos) of the outer angle of a dual-axis table's encoder reading
    /// `outer_rad` for [`Self::c_g_b`] (which computes it for any other reading); nothing on a
    /// single-axis table. A run calls it with each interval's closing reading.
    #[inline]
    pub fn track_outer(&mut self, outer_rad: f64) {
        if let Some((_, offset)) = &self.dual {
            let outer = outer_rad - offset;
            if outer != self.outer_trig.0 {
                self.outer_trig = (outer, sin_cos(outer));
            }
        }
    }

    /// Keeps the (sin, cos) of the inner table angle of encoder reading `inner_rad` for
    /// [`Self::c_g_b`] (which computes it afresh for any other reading), from a
    /// [`Near`] that follows the readings: within 2 ulp of the library's, so a C_g^b
    /// at a tracked reading is within a few ulp of a fresh one. A run calls it with each
    /// interval's closing reading, before the attitude of that instant is asked for.
    #[inline]
    pub fn track_inner(&mut self, inner_rad: f64) {
        let inner = self.table_angle(inner_rad);
        if inner != self.inner_trig.0 {
            self.inner_trig = (inner, self.inner_near.sin_cos(inner));
        }
    }

    /// Body attitude from the navigated g-frame attitude and the encoder readings.
    #[inline]
    #[cfg(test)]
    pub fn body_attitude(&self, q_g_n: &Quat<G, N>, reading: TableReading) -> Rot<B, N> {
        q_g_n.to_rot() * self.c_g_b(reading).transpose()
    }

    /// The Euler angles of [`Self::body_attitude`] by `angles` ([`EulerNear`]: a fresh one
    /// gives [`Euler::from_c_b_n`]'s bits), computing only the five entries of the product
    /// that the angles read, each the bits of that entry of the full product (a run
    /// evaluates its errors at every IMU sample, and needs no more of the matrix there).
    #[inline]
    pub(crate) fn body_euler(
        &self,
        q_g_n: &Quat<G, N>,
        reading: TableReading,
        angles: &mut EulerNear,
    ) -> Euler {
        let c_g_n = q_g_n.to_rot();
        let c_g_b = self.c_g_b(reading);
        angles.euler_from_c_b_n_entries(|i, j| c_g_n.mul_transpose_entry(&c_g_b, i, j))
    }

    /// The navigated g-frame attitude that corresponds to body attitude `c_b_n` at encoder
    /// readings `reading` (the `body` initialisation).
    pub fn sensor_attitude(&self, c_b_n: &Rot<B, N>, reading: TableReading) -> Quat<G, N> {
        (*c_b_n * self.c_g_b(reading)).to_quat()
    }

    /// The linear map from the sensors' own errors (x, y on the rotating layer; z on its
    /// layer) to the errors of the increments [`Self::increments`] rebuilds, at encoder angle
    /// reading `reading`: the identity for the traditional structure and for nominal
    /// geometry; for the modified structure with tilts the z row is ĉ_z^T M⁻¹ (the rebuilt z
    /// increment is (Ĉ_f^g)_z · ω^f with ω^f = M⁻¹[x, y, z_f]). The same map serves the gyros
    /// and, when they sit on g, the accelerometers (the table-rate term is not a sensor
    /// error); see [`Self::accel_error_map`].
    pub fn error_map(&self, reading: f64) -> Matrix3<f64> {
        if self.structure == Structure::Traditional || self.nominal {
            return Matrix3::identity();
        }
        let (c_f_g, m) = self.rebuild_matrices(self.table_angle(reading));
        let Some(m_inv) = m.try_inverse() else {
            return Matrix3::identity();
        };
        let mut k = Matrix3::identity();
        k.set_row(2, &(c_f_g.row(2) * m_inv));
        k
    }

    /// The map from the accelerometers' own errors to the errors of the g-frame velocity
    /// increments [`Self::increments`] rebuilds, at encoder reading `reading`: the gyros' map
    /// ([`Self::error_map`]) when the rotating accelerometers sit on g or the computer
    /// assumes coincident frames; with them on s, Ĉ_s^g (traditional) or Ĉ_s^g K_s (modified,
    /// K_s the identity with z row (Ĉ_f^s)_z M_s⁻¹, M_s = [(Ĉ_f^s)_x; (Ĉ_f^s)_y; e_zᵀ]).
    pub fn accel_error_map(&self, reading: f64) -> Matrix3<f64> {
        if !self.accel_on_s() {
            return self.error_map(reading);
        }
        if self.structure == Structure::Traditional {
            return self.c_s_g;
        }
        let (c_f_s, m) = self.rebuild_matrices_s(self.table_angle(reading));
        let Some(m_inv) = m.try_inverse() else {
            return self.c_s_g;
        };
        let mut k = Matrix3::identity();
        k.set_row(2, &(c_f_s.row(2) * m_inv));
        self.c_s_g * k
    }

    /// Ĉ_f^s(θ) and the matrix M_s whose rows are its x and y rows and e_zᵀ, at table angle
    /// `theta` (offset already removed): [`Self::rebuild_matrices`] for accelerometers on s.
    fn rebuild_matrices_s(&self, theta: f64) -> (Matrix3<f64>, Matrix3<f64>) {
        let c_f_s: Matrix3<f64> =
            self.geo.c_s_b(theta).matrix().transpose() * self.geo.c_f_b.matrix();
        (c_f_s, measured_rows(&c_f_s))
    }

    /// Ĉ_f^g(θ) and the matrix M whose rows are its x and y rows and e_zᵀ, at table angle
    /// `theta` (offset already removed).
    fn rebuild_matrices(&self, theta: f64) -> (Matrix3<f64>, Matrix3<f64>) {
        // Ĉ_f^g(θ) = Ĉ_b^g(θ) Ĉ_f^b.
        let c_f_g: Matrix3<f64> =
            self.geo.c_g_b(theta).matrix().transpose() * self.geo.c_f_b.matrix();
        (c_f_g, measured_rows(&c_f_g))
    }

    /// Increments of the navigated g frame: (Δθ^g, Δv^g).
    pub fn increments(&self, raw: &RawImu) -> (Vec3<G>, Vec3<G>) {
        let [g0, g1, g2] = raw.gyro;
        let [a0, a1, a2] = raw.accel;
        if self.structure == Structure::Traditional {
            if self.accel_on_s() {
                let v_g = self.c_s_g * Vector3::new(a0, a1, a2);
                return (Vec3::new(g0, g1, g2), Vec3::from_raw(v_g));
            }
            return (Vec3::new(g0, g1, g2), Vec3::new(a0, a1, a2));
        }
        let dtable = raw.encoder[1] - raw.encoder[0];
        if self.nominal {
            return (Vec3::new(g0, g1, g2 + dtable), Vec3::new(a0, a1, a2));
        }
        // The table increment does not depend on the offset; the angle does.
        let thm = self.table_angle(0.5 * (raw.encoder[0] + raw.encoder[1]));
        let (c_f_g, m) = self.rebuild_matrices(thm);
        let Some(m_inv) = m.try_inverse() else {
            // Unreachable for tilts within the validated ±10°: M is then near a rotation.
            return (Vec3::new(g0, g1, g2 + dtable), Vec3::new(a0, a1, a2));
        };
        let rhs_w = Vector3::new(g0 - self.spin_g.x * dtable, g1 - self.spin_g.y * dtable, g2);
        let w_f = m_inv * rhs_w;
        let gz = c_f_g.row(2).dot(&w_f.transpose()) + self.spin_g.z * dtable;
        if self.accel_on_s() {
            return (
                Vec3::new(g0, g1, gz),
                self.accel_increment_s(thm, [a0, a1, a2]),
            );
        }
        let v_f = m_inv * Vector3::new(a0, a1, a2);
        let az = c_f_g.row(2).dot(&v_f.transpose());
        (Vec3::new(g0, g1, gz), Vec3::new(a0, a1, az))
    }

    /// Modified structure, accelerometers x and y on s and z on f: Δv^g = Ĉ_s^g Δv^s with
    /// Δv^s rebuilt as the module documentation says, at mid-interval table angle `thm`.
    fn accel_increment_s(&self, thm: f64, a: [f64; 3]) -> Vec3<G> {
        let (c_f_s, m) = self.rebuild_matrices_s(thm);
        let v_s = match m.try_inverse() {
            Some(m_inv) => {
                let v_f = m_inv * Vector3::from(a);
                Vector3::new(a[0], a[1], c_f_s.row(2).dot(&v_f.transpose()))
            }
            // Unreachable for tilts within the validated ±10°, as for the gyros.
            None => Vector3::from(a),
        };
        Vec3::from_raw(self.c_s_g * v_s)
    }
}

/// The matrix of what the modified structure's three sensors measure of a fixed-layer vector
/// w^f: the x and y rows of `c_f_x` (the rotating sensors' axes in f) over e_zᵀ (the fixed z
/// sensor).
fn measured_rows(c_f_x: &Matrix3<f64>) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    m.set_row(0, &c_f_x.row(0));
    m.set_row(1, &c_f_x.row(1));
    m[(2, 2)] = 1.0;
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sensor frame starts at C_g^n = C_b^n C_g^b(θ̂), not at the body attitude (the
    /// frame rules of `model::frames`).
    #[test]
    fn the_sensor_frame_starts_at_the_sensor_attitude() {
        use crate::model::attitude::Euler;
        use crate::model::earth::Position;
        use crate::model::frames::{Vec3, G};
        use crate::nav::mechanization::NavState;
        let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
        let comp = NavComputer::new(Structure::Modified, &Geometry::nominal());
        let pos = Position {
            lat: 0.5,
            lon: 0.0,
            height: 0.0,
        };
        let reading = TableReading {
            inner_rad: 0.3,
            outer_rad: 0.0,
        };
        let _ = NavState::<G> {
            q_x_n: comp.sensor_attitude(&c_b_n, reading),
            v_n: Vec3::zeros(),
            pos,
        };
    }
    use crate::model::math::DEG;
    use crate::table::turntable::Schedule;

    /// The paper's g-s tilts with the s-f and f-b angles non-zero too, so that every matrix
    /// of the chain is off the identity.
    fn every_angle_tilted() -> Geometry {
        Geometry {
            tilt_gs: [1.2 * DEG, 1.3 * DEG, 1.5 * DEG],
            tilt_sf: [0.5 * DEG, -0.3 * DEG, 0.2 * DEG],
            fixed_to_body: [0.05 * DEG, 0.1 * DEG, -0.2 * DEG],
        }
    }

    /// The outer sine [`NavComputer::track_outer`] keeps changes no attitude: on a dual-axis
    /// table with every angle of the chain tilted and both encoder offsets assumed, C_g^b of
    /// a tracking computer equals bit for bit the nine-matrix chain evaluated afresh,
    /// ChainMatrices::c_g_b(outer − offset, inner − offset), for readings at the tracked outer
    /// angle and at others (a stale sine must not be used), and a computer that never
    /// tracked gives the same. Exact equality: the kept value is the same sin_cos of the same
    /// angle, so anything short of the same bits is a defect.
    #[test]
    fn the_kept_outer_sine_gives_the_chain_bit_for_bit() {
        let geometry = every_angle_tilted();
        let mut table = TurntableConfig {
            scheme: Some(crate::table::scheme::preset(
                crate::table::scheme::SchemePreset::SixteenPositionImproved,
                crate::table::scheme::OuterAxis::Y,
            )),
            structure: Structure::Traditional,
            geometry,
            assumed: crate::table::turntable::AssumedGeometry::True,
            ..TurntableConfig::default()
        };
        table.encoder.bias_rad = 3e-4;
        table.outer.encoder.bias_rad = -2e-4;
        table.outer.tilt = [1e-3, -2e-3, 5e-4];
        assert!(table.is_dual());
        let assumed = table.assumed_geometry();
        let outer = table.assumed_outer().unwrap();
        let chain = ChainMatrices::new(&assumed, table.outer_axis, &outer);
        let (off_i, off_o) = (table.assumed_encoder_offset_rad(), outer.encoder.bias_rad);
        assert!(off_i != 0.0 && off_o != 0.0);
        let fresh = NavComputer::for_table(&table);
        let mut tracking = fresh.clone();
        for tracked in [0.0, 1.3, -2.9] {
            tracking.track_outer(tracked);
            for outer_rad in [tracked, tracked + 1e-9, 0.7] {
                for inner_rad in [0.0, 0.4, -3.1, 2.2] {
                    let r = TableReading {
                        inner_rad,
                        outer_rad,
                    };
                    let want = chain.c_g_b(outer_rad - off_o, inner_rad - off_i).matrix();
                    for (who, comp) in [("tracking", &tracking), ("fresh", &fresh)] {
                        let got = comp.c_g_b(r).matrix();
                        for (g, w) in got.iter().zip(want.iter()) {
                            assert_eq!(g.to_bits(), w.to_bits(), "{who} at {r:?}");
                        }
                    }
                }
            }
        }
    }

    /// The inner sine [`NavComputer::track_inner`] keeps serves only the reading it was kept
    /// for, and there it is close to the library's: on a single-axis table with every angle
    /// tilted and the encoder offset assumed, a computer fed a table's readings (6 °/s at
    /// 50 Hz, 2.1 mrad a step, across several of [`Near`]'s re-anchors at 1/32 rad,
    /// back again and then a jump) gives at each tracked reading a C_g^b within the bound
    /// below of a computer that never tracked (which takes the library's sin_cos), exactly
    /// the same at the first reading (the anchor: the library's own values), and bit for bit
    /// the same at any other reading (a stale sine must never be used).
    ///
    /// Bound: C_g^b = A cos θ + B sin θ + D element by element, with |A_ij|, |B_ij|, |D_ij| ≤ 1
    /// (parts of products of rotations). The tracked (s, c) is within 2 ulp(1) of the true
    /// values and the library's within half an ulp, so they differ by ≤ 2.5 EPS each and the
    /// exact results by ≤ (|A_ij| + |B_ij|)·2.5 EPS ≤ 5 EPS; each side's evaluation rounds
    /// within γ₃ (|A c| + |B s| + |D|) ≤ 3.01 EPS · 3, so the two differ by at most
    /// 5 EPS + 2·9.03 EPS < 24 EPS. A stale or wrong sine is off by the step, 2.1e-3.
    #[test]
    fn the_kept_inner_sine_serves_its_reading_within_a_few_ulp() {
        let mut table = TurntableConfig {
            schedule: Schedule::Continuous {
                rate_rps: 6.0 * DEG,
            },
            structure: Structure::Modified,
            geometry: every_angle_tilted(),
            assumed: crate::table::turntable::AssumedGeometry::True,
            ..TurntableConfig::default()
        };
        table.encoder.bias_rad = 3e-4;
        let fresh = NavComputer::for_table(&table);
        assert!(fresh.table_angle(1.0) != 1.0, "the offset must be assumed");
        let mut tracking = fresh.clone();
        let step = 6.0 * DEG / 50.0;
        let readings = (0..100)
            .map(|k| 0.05 + step * f64::from(k))
            .chain((0..40).map(|k| 0.05 + step * f64::from(100 - k)))
            .chain([3.1, 3.1 + step]);
        let bound = 24.0 * f64::EPSILON;
        let mut worst = 0.0f64;
        for (k, inner_rad) in readings.enumerate() {
            tracking.track_inner(inner_rad);
            let at = |inner_rad| TableReading {
                inner_rad,
                outer_rad: 0.0,
            };
            let (got, want) = (tracking.c_g_b(at(inner_rad)), fresh.c_g_b(at(inner_rad)));
            for (g, w) in got.matrix().iter().zip(want.matrix().iter()) {
                if k == 0 {
                    assert_eq!(g.to_bits(), w.to_bits(), "the anchor at {inner_rad}");
                }
                assert!((g - w).abs() <= bound, "{inner_rad}: {g} against {w}");
                worst = worst.max((g - w).abs());
            }
            for other in [inner_rad + 1e-9, inner_rad - step, 0.0] {
                let (got, want) = (tracking.c_g_b(at(other)), fresh.c_g_b(at(other)));
                for (g, w) in got.matrix().iter().zip(want.matrix().iter()) {
                    assert_eq!(
                        g.to_bits(),
                        w.to_bits(),
                        "untracked {other} after {inner_rad}"
                    );
                }
            }
        }
        // The series did serve (some readings are not the library's bits): a tracker that
        // re-anchored at every reading would pass the checks above without testing them.
        // Under `reference-math` it is the library at every reading, exactly.
        assert_eq!(worst > 0.0, !cfg!(feature = "reference-math"), "{worst:e}");
    }

    /// The maps the analytic model uses are the computer's own rebuild: the rebuilt
    /// increments are linear in the six outputs (the table-rate term aside), so for any
    /// output perturbation δ, increments(raw + δ) − increments(raw) = K δ with K the gyro map
    /// ([`NavComputer::error_map`]) for the gyro rows and the accelerometer map
    /// ([`NavComputer::accel_error_map`]) for the velocity rows. Checked for both structures,
    /// both placements of the accelerometers and a geometry with every angle non-zero. The
    /// rebuild is exactly linear, so the two sides differ only by rounding: a few ulps of the
    /// increments (size ≤ 0.2, ulp 2.8e-17) against |δ| = 1.3e-2, ~1e-14 relative, which
    /// 1e-12 bounds a hundred times over.
    #[test]
    fn the_error_maps_are_the_rebuild_linearized() {
        let geometry = every_angle_tilted();
        let raw = RawImu {
            gyro: [1e-5, -2e-5, 2.1e-3],
            accel: [0.03, -0.05, 0.196],
            encoder: [0.7, 0.7 + 2.1e-3],
            encoder_outer: [0.0; 2],
        };
        let delta = [3e-3, -1e-2, 7e-3];
        for structure in [Structure::Modified, Structure::Traditional] {
            for tilted in [TiltedSensors::All, TiltedSensors::Gyros] {
                let table = TurntableConfig {
                    schedule: Schedule::Continuous {
                        rate_rps: 6.0 * DEG,
                    },
                    structure,
                    tilted_sensors: tilted,
                    geometry,
                    assumed: crate::table::turntable::AssumedGeometry::True,
                    ..TurntableConfig::default()
                };
                let comp = NavComputer::for_table(&table);
                let (g0, v0) = comp.increments(&raw);
                let mut moved = raw;
                for (k, d) in delta.iter().enumerate() {
                    moved.gyro[k] += d;
                    moved.accel[k] += d;
                }
                let (g1, v1) = comp.increments(&moved);
                let reading = 0.5 * (raw.encoder[0] + raw.encoder[1]);
                let d = Vector3::from(delta);
                let want_g = comp.error_map(reading) * d;
                let want_v = comp.accel_error_map(reading) * d;
                let what = format!("{structure:?} {tilted:?}");
                assert!(
                    ((g1 - g0).raw() - want_g).norm() < 1e-12 * d.norm(),
                    "{what}"
                );
                assert!(
                    ((v1 - v0).raw() - want_v).norm() < 1e-12 * d.norm(),
                    "{what}"
                );
                // With the accelerometers on s the map differs from the gyros' by Ĉ_s^g,
                // about the 1.2-1.5° tilt: the test would see the wrong one.
                let gap = (comp.accel_error_map(reading) - comp.error_map(reading)).norm();
                if tilted == TiltedSensors::Gyros {
                    assert!(gap > 0.01, "{what}: {gap}");
                } else {
                    assert_eq!(gap, 0.0, "{what}");
                }
            }
        }
    }

    /// [`NavComputer::body_euler`] with a fresh [`EulerNear`] is the bits of
    /// [`Euler::from_c_b_n`] of [`NavComputer::body_attitude`] (the five entries it computes
    /// are those of the full product, summed the same way, and a fresh tracker takes the
    /// library's arc tangents): for both structures on a single-axis table with every
    /// angle tilted, and a dual-axis table, at several attitudes and readings (the tracked
    /// inner sine and fresh ones). Exact equality: the same products of the same numbers,
    /// so anything short of the same bits is a defect.
    #[test]
    fn the_body_angles_are_those_of_the_full_matrix_bit_for_bit() {
        let geometry = every_angle_tilted();
        let single = |structure| TurntableConfig {
            schedule: Schedule::Continuous {
                rate_rps: 6.0 * DEG,
            },
            structure,
            geometry,
            assumed: crate::table::turntable::AssumedGeometry::True,
            ..TurntableConfig::default()
        };
        let dual = TurntableConfig {
            scheme: Some(crate::table::scheme::preset(
                crate::table::scheme::SchemePreset::SixteenPositionImproved,
                crate::table::scheme::OuterAxis::Y,
            )),
            ..single(Structure::Traditional)
        };
        assert!(dual.is_dual());
        for table in [
            single(Structure::Modified),
            single(Structure::Traditional),
            dual,
        ] {
            let mut comp = NavComputer::for_table(&table);
            comp.track_inner(0.4);
            comp.track_outer(1.3);
            for (r, p, h) in [
                (0.0, 0.0, 0.0),
                (0.3, -0.2, 1.0),
                (-2.9, 1.2, 5.5),
                (3.0, 0.1, 3.2),
            ] {
                let c_g_n = Euler::new(r, p, h).to_c_b_n();
                let q: Quat<G, N> = Rot::from_matrix_unchecked(c_g_n.matrix()).to_quat();
                for (inner_rad, outer_rad) in [(0.4, 1.3), (0.0, 0.0), (-3.1, 0.7), (2.2, -2.0)] {
                    let reading = TableReading {
                        inner_rad,
                        outer_rad,
                    };
                    let want = Euler::from_c_b_n(&comp.body_attitude(&q, reading));
                    // A fresh tracker anchors at the library's angles.
                    let got = comp.body_euler(&q, reading, &mut EulerNear::new());
                    for (g, w) in [
                        (got.roll, want.roll),
                        (got.pitch, want.pitch),
                        (got.heading, want.heading),
                    ] {
                        assert_eq!(g.to_bits(), w.to_bits(), "{table:?} {reading:?}");
                    }
                }
            }
        }
    }
}
