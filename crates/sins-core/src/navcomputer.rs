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

use crate::frames::{Quat, Rot, Vec3, B, G, N};
use crate::imu::RawImu;
use crate::turntable::{Geometry, GeometryMatrices, Structure, TurntableConfig};
use nalgebra::{Matrix3, Vector3};

/// Rebuilds navigated-frame increments for the physical mode.
#[derive(Clone, Debug)]
pub struct NavComputer {
    structure: Structure,
    geo: GeometryMatrices,
    /// Assumed spin axis in g, ĉ = Ĉ_s^g e_z.
    spin_g: Vector3<f64>,
    nominal: bool,
    /// The encoder offset the computer subtracts from each reading, rad.
    encoder_offset_rad: f64,
}

impl NavComputer {
    /// A computer that assumes `assumed` geometry for a table of `structure` and takes the
    /// encoder reading for the table angle (no offset).
    pub fn new(structure: Structure, assumed: &Geometry) -> Self {
        Self {
            structure,
            geo: assumed.matrices(),
            spin_g: assumed.spin_axis_g().raw(),
            nominal: *assumed == Geometry::nominal(),
            encoder_offset_rad: 0.0,
        }
    }

    /// The computer of a turntable's configuration: its structure, the geometry it assumes
    /// and the encoder offset it assumes ([`TurntableConfig::assumed_encoder_offset_rad`]).
    pub fn for_table(table: &TurntableConfig) -> Self {
        Self {
            encoder_offset_rad: table.assumed_encoder_offset_rad(),
            ..Self::new(table.structure, &table.assumed_geometry())
        }
    }

    /// The table angle the computer takes from an encoder reading, rad: the reading less the
    /// offset it assumes.
    #[inline]
    pub fn table_angle(&self, reading: f64) -> f64 {
        reading - self.encoder_offset_rad
    }

    /// The assumed C_g^b at encoder reading `reading`.
    #[inline]
    pub fn c_g_b(&self, reading: f64) -> Rot<G, B> {
        self.geo.c_g_b(self.table_angle(reading))
    }

    /// Body attitude from the navigated g-frame attitude and the encoder reading.
    #[inline]
    pub fn body_attitude(&self, q_g_n: &Quat<G, N>, reading: f64) -> Rot<B, N> {
        q_g_n.to_rot() * self.c_g_b(reading).transpose()
    }

    /// The navigated g-frame attitude that corresponds to body attitude `c_b_n` at encoder
    /// reading `reading` (the `body` initialisation).
    pub fn sensor_attitude(&self, c_b_n: &Rot<B, N>, reading: f64) -> Quat<G, N> {
        (*c_b_n * self.c_g_b(reading)).to_quat()
    }

    /// The linear map from the sensors' own errors (x, y on the rotating layer; z on its
    /// layer) to the errors of the increments [`Self::increments`] rebuilds, at encoder angle
    /// reading `reading`: the identity for the traditional structure and for nominal
    /// geometry; for the modified structure with tilts the z row is ĉ_z^T M⁻¹ (the rebuilt z
    /// increment is (Ĉ_f^g)_z · ω^f with ω^f = M⁻¹[x, y, z_f]). The same map serves the gyros
    /// and the accelerometers (the table-rate term is not a sensor error).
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

    /// Ĉ_f^g(θ) and the matrix M whose rows are its x and y rows and e_zᵀ, at table angle
    /// `theta` (offset already removed).
    fn rebuild_matrices(&self, theta: f64) -> (Matrix3<f64>, Matrix3<f64>) {
        // Ĉ_f^g(θ) = Ĉ_b^g(θ) Ĉ_f^b.
        let c_f_g: Matrix3<f64> =
            self.geo.c_g_b(theta).matrix().transpose() * self.geo.c_f_b.matrix();
        let mut m = Matrix3::zeros();
        m.set_row(0, &c_f_g.row(0));
        m.set_row(1, &c_f_g.row(1));
        m[(2, 2)] = 1.0;
        (c_f_g, m)
    }

    /// Increments of the navigated g frame: (Δθ^g, Δv^g).
    pub fn increments(&self, raw: &RawImu) -> (Vec3<G>, Vec3<G>) {
        let [g0, g1, g2] = raw.gyro;
        let [a0, a1, a2] = raw.accel;
        if self.structure == Structure::Traditional {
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
        let v_f = m_inv * Vector3::new(a0, a1, a2);
        let az = c_f_g.row(2).dot(&v_f.transpose());
        (Vec3::new(g0, g1, gz), Vec3::new(a0, a1, az))
    }
}
