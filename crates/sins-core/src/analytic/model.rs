//! The linear SINS error equations in ENU: the state layout and the system matrix F of
//! ẋ = F x + drive, evaluated at one operating point of the truth.
//!
//! Notation (all at the true position): R_M + h = r_m, R_N + h = r_n, Ω = ω_ie, L latitude,
//! v = [v_E, v_N, v_U]. The perturbations of the Earth and transport rates by the state are
//!
//! δω_ie^n = [0, −Ω sin L δL, Ω cos L δL],
//! δω_en^n = [−δv_N/r_m + v_N δh/r_m², δv_E/r_n − v_E δh/r_n²,
//!            δv_E tan L/r_n + v_E sec²L δL/r_n − v_E tan L δh/r_n²]
//!
//! (the change of the radii with latitude is of the order e²·δL against 1 and is left out,
//! as in every textbook form). δg^n = [0, 0, −(∂γ/∂L δL + ∂γ/∂h δh)] with γ the normal
//! gravity of [`crate::model::earth::gravity`]: the free-air term −∂γ/∂h ≈ 2γ/R makes the free
//! vertical channel unstable with time constant √(R/2g).

use crate::model::earth::{gravity, EarthState, Position};
use crate::model::frames::{Vec3, N};
use crate::nav::mechanization::{DAMPING_OMEGA_RPS, DAMPING_ZETA};
use crate::nav::VerticalChannel;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// Number of error states.
pub const N_STATES: usize = 9;

/// A 9×9 matrix over the error state.
pub type StateMatrix = SMatrix<f64, N_STATES, N_STATES>;

/// Index of the first attitude state.
pub const PHI: usize = 0;
/// Index of the first velocity state.
pub const VEL: usize = 3;
/// Index of the first position state (δL, δλ, δh).
pub const POS: usize = 6;

/// The truth at which F is evaluated: position, velocity and specific force in n.
#[derive(Clone, Copy, Debug)]
pub struct OperatingPoint {
    /// True position.
    pub pos: Position,
    /// True velocity in n, m/s.
    pub v_n: Vec3<N>,
    /// True specific force in n, m/s² (the mean over the propagation step).
    pub f_n: Vec3<N>,
}

/// Step (m or rad) of the central differences of γ: γ is quadratic in h, so the height
/// derivative is exact up to rounding (~1e-16·γ/1 m); in L the truncation error is
/// ~(1e-4)²/6·|∂³γ/∂L³| ≈ 1e-10 of ∂γ/∂L, far below anything the model resolves.
const DIFF_H_M: f64 = 1.0;
const DIFF_LAT_RAD: f64 = 1e-4;

/// ∂γ/∂L (m/s² per rad) and ∂γ/∂h (1/s²) of the normal gravity at `pos`.
pub fn gravity_gradient(pos: &Position) -> (f64, f64) {
    let (l, h) = (pos.lat, pos.height);
    let d_lat =
        (gravity(l + DIFF_LAT_RAD, h) - gravity(l - DIFF_LAT_RAD, h)) / (2.0 * DIFF_LAT_RAD);
    let d_h = (gravity(l, h + DIFF_H_M) - gravity(l, h - DIFF_H_M)) / (2.0 * DIFF_H_M);
    (d_lat, d_h)
}

/// The system matrix F at `op` for vertical channel `vertical`.
///
/// With the channel `fixed` the mechanization resets height and vertical velocity to the
/// reference after every update, so δh and δv_U are identically zero: their rows are zero
/// (and they start at zero). With `damped` the loop δḣ = δv_U − k₁ δh, δv̇_U = … − k₂ δh of
/// the mechanization is added, k₁ = 2ζω₀, k₂ = ω₀².
pub fn system_matrix(op: &OperatingPoint, vertical: VerticalChannel) -> StateMatrix {
    let e = EarthState::new(&op.pos, &op.v_n);
    let (s, c) = (e.sin_lat, e.cos_lat);
    let (rm, rn) = (e.r_mh, e.r_nh);
    let tan_l = s / c;
    let sec_l = 1.0 / c;
    let (ve, vn) = (op.v_n.x(), op.v_n.y());
    let w = crate::model::earth::OMEGA_IE;

    // ∂δω_en/∂δv and ∂(δω_ie, δω_en)/∂(δL, δλ, δh).
    let m_v = Matrix3::new(
        0.0,
        -1.0 / rm,
        0.0, //
        1.0 / rn,
        0.0,
        0.0, //
        tan_l / rn,
        0.0,
        0.0,
    );
    let ie_p = Matrix3::new(
        0.0,
        0.0,
        0.0, //
        -w * s,
        0.0,
        0.0, //
        w * c,
        0.0,
        0.0,
    );
    let en_p = Matrix3::new(
        0.0,
        0.0,
        vn / (rm * rm), //
        0.0,
        0.0,
        -ve / (rn * rn), //
        ve * sec_l * sec_l / rn,
        0.0,
        -ve * tan_l / (rn * rn),
    );
    let (dg_dl, dg_dh) = gravity_gradient(&op.pos);
    let g_p = Matrix3::new(
        0.0, 0.0, 0.0, //
        0.0, 0.0, 0.0, //
        -dg_dl, 0.0, -dg_dh,
    );
    let v = op.v_n.raw().cross_matrix();
    let w_in = e.omega_in_n().raw();
    let w_cor: Vector3<f64> = e.omega_ie_n.raw() * 2.0 + e.omega_en_n.raw();

    let mut f = StateMatrix::zeros();
    f.fixed_view_mut::<3, 3>(PHI, PHI)
        .copy_from(&(-w_in.cross_matrix()));
    f.fixed_view_mut::<3, 3>(PHI, VEL).copy_from(&m_v);
    f.fixed_view_mut::<3, 3>(PHI, POS).copy_from(&(ie_p + en_p));
    f.fixed_view_mut::<3, 3>(VEL, PHI)
        .copy_from(&op.f_n.raw().cross_matrix());
    f.fixed_view_mut::<3, 3>(VEL, VEL)
        .copy_from(&(-w_cor.cross_matrix() + v * m_v));
    f.fixed_view_mut::<3, 3>(VEL, POS)
        .copy_from(&(v * (ie_p * 2.0 + en_p) + g_p));
    let (lat, lon, hgt) = (POS, POS + 1, POS + 2);
    f[(lat, VEL + 1)] = 1.0 / rm;
    f[(lat, hgt)] = -vn / (rm * rm);
    f[(lon, VEL)] = sec_l / rn;
    f[(lon, lat)] = ve * sec_l * tan_l / rn;
    f[(lon, hgt)] = -ve * sec_l / (rn * rn);
    f[(hgt, VEL + 2)] = 1.0;
    match vertical {
        VerticalChannel::Free => {}
        VerticalChannel::Fixed => {
            for j in 0..N_STATES {
                f[(VEL + 2, j)] = 0.0;
                f[(hgt, j)] = 0.0;
            }
        }
        VerticalChannel::Damped => {
            f[(hgt, hgt)] -= 2.0 * DAMPING_ZETA * DAMPING_OMEGA_RPS;
            f[(VEL + 2, hgt)] -= DAMPING_OMEGA_RPS * DAMPING_OMEGA_RPS;
        }
    }
    f
}

/// Whether state `i` is held at zero by the vertical channel.
pub fn held(i: usize, vertical: VerticalChannel) -> bool {
    vertical == VerticalChannel::Fixed && (i == VEL + 2 || i == POS + 2)
}

/// The discrete transition over a step of `h` seconds with F constant, and the mean of
/// e^{F s} over the step: (Φ, Φ̄) = (e^{Fh}, (1/h)∫₀ʰ e^{Fs} ds). A constant input u over the
/// step moves the state by Φ̄·(u h). Both by their Taylor series to fourth order: the
/// largest products in F·h are of the form ω_s²h², (2g/R)h², k₁h and Ω h, so for h ≤ 1 s
/// the first neglected terms are below ~1e-9 relative (see `docs/analytic.md`).
pub fn transition(f: &StateMatrix, h: f64) -> (StateMatrix, StateMatrix) {
    let a = f * h;
    let a2 = a * a;
    let a3 = a2 * a;
    let a4 = a3 * a;
    let i = StateMatrix::identity();
    let phi = i + a + a2 * 0.5 + a3 * (1.0 / 6.0) + a4 * (1.0 / 24.0);
    let mean = i + a * 0.5 + a2 * (1.0 / 6.0) + a3 * (1.0 / 24.0) + a4 * (1.0 / 120.0);
    (phi, mean)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::DEG;

    fn at_rest(lat_deg: f64) -> OperatingPoint {
        let pos = Position {
            lat: lat_deg * DEG,
            lon: 0.0,
            height: 0.0,
        };
        OperatingPoint {
            pos,
            v_n: Vec3::zeros(),
            f_n: Vec3::new(0.0, 0.0, gravity(pos.lat, 0.0)),
        }
    }

    #[test]
    fn static_horizontal_block_has_the_schuler_foucault_and_earth_rate_modes() {
        // At rest the exact characteristic polynomial of the horizontal channels (fixed
        // vertical, δλ dropped) is (s² + Ω²)[(s² + ω_s²)² + 4s²Ω² sin²L] up to the R_M ≠ R_N
        // split of ω_s (Britting 1971; docs/analytic.md). Check it through F: for each of
        // the modes s = jω, det(jωI − F₆) must vanish, i.e. be small against the
        // determinant's scale at that frequency.
        let op = at_rest(20.0);
        let f = system_matrix(&op, VerticalChannel::Fixed);
        // The six states φ_E, φ_N, φ_U, δv_E, δv_N, δL.
        let idx = [0usize, 1, 2, 3, 4, 6];
        let mut f6 = nalgebra::DMatrix::<f64>::zeros(6, 6);
        for (a, &i) in idx.iter().enumerate() {
            for (b, &j) in idx.iter().enumerate() {
                f6[(a, b)] = f[(i, j)];
            }
        }
        let e = f6.clone().complex_eigenvalues();
        let mut w: alloc::vec::Vec<f64> = e.iter().map(|z| z.im.abs()).collect();
        w.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let om = crate::model::earth::OMEGA_IE;
        let wf = om * (20.0 * DEG).sin();
        let g = gravity(op.pos.lat, 0.0);
        let st = EarthState::new(&op.pos, &op.v_n);
        // ω_s from each radius: the modes lie between the two.
        let ws_lo = (g / st.r_n).sqrt();
        let ws_hi = (g / st.r_m).sqrt();
        // Earth-rate pair.
        assert!(
            (w[0] - om).abs() < 1e-3 * om && (w[1] - om).abs() < 1e-3 * om,
            "{w:?}"
        );
        // Schuler ± Foucault: √(ω_s² + ω_f²) ∓ ω_f with ω_s between the two radii' values
        // (widened by ω_f²/ω_s ≈ 1e-7 rad/s of the second-order coupling).
        for (k, sign) in [(2usize, -1.0), (4, 1.0)] {
            let lo = (ws_lo * ws_lo + wf * wf).sqrt() + sign * wf - 1e-6;
            let hi = (ws_hi * ws_hi + wf * wf).sqrt() + sign * wf + 1e-6;
            assert!(
                w[k] > lo && w[k] < hi && w[k + 1] > lo && w[k + 1] < hi,
                "{w:?}"
            );
        }
    }

    #[test]
    fn transition_matches_the_exact_exponential() {
        // e^{Fh} of a rotation generator is the rotation: compare with the closed form.
        let mut f = StateMatrix::zeros();
        let w = 0.3;
        f[(0, 1)] = -w;
        f[(1, 0)] = w;
        let (phi, mean) = transition(&f, 1.0);
        // Taylor to 4th order: error ≤ w⁵/120 = 2e-5 for the cosine/sine entries.
        assert!((phi[(0, 0)] - w.cos()).abs() < w.powi(5) / 120.0 * 1.1);
        assert!((phi[(1, 0)] - w.sin()).abs() < w.powi(5) / 120.0 * 1.1);
        // Mean of cos over [0, 1]: sin w / w, error ≤ w⁵/720.
        assert!((mean[(0, 0)] - w.sin() / w).abs() < w.powi(5) / 720.0 * 1.1);
    }
}
