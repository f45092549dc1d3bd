//! The Earth model: WGS-84 ellipsoid, Somigliana normal gravity with height, Earth and
//! transport rates, all in the ENU navigation frame.
//!
//! The truth generator and the navigation computer use this same model, so that ideal
//! sensors navigate back onto the truth; it is not a model of the real gravity field.

use crate::model::frames::{Vec3, N};
use crate::model::math::{sin_cos, sqrt, Near};

/// WGS-84 semi-major axis a, m.
pub const A_M: f64 = 6_378_137.0;
/// WGS-84 flattening f.
pub const FLATTENING: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared e² = f(2 − f).
pub const E2: f64 = FLATTENING * (2.0 - FLATTENING);
/// Earth rotation rate ω_ie, rad/s.
pub const OMEGA_IE: f64 = 7.292_115e-5;
/// Normal gravity at the equator γ_e, m/s².
pub const GAMMA_E: f64 = 9.780_325_335_9;
/// Somigliana's constant k = (b γ_p − a γ_e) / (a γ_e).
pub const SOMIGLIANA_K: f64 = 0.001_931_852_652_41;
/// m = ω² a² b / GM for WGS-84.
pub const M_RATIO: f64 = 0.003_449_786_506_84;

/// Geodetic position: latitude and longitude in radians, height above the ellipsoid in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    /// Geodetic latitude L, rad.
    pub lat: f64,
    /// Longitude λ, rad.
    pub lon: f64,
    /// Height h above the ellipsoid, m.
    pub height: f64,
}

/// Everything the mechanization needs from the Earth at one position and velocity.
#[derive(Clone, Copy, Debug)]
pub struct EarthState {
    /// sin L.
    pub sin_lat: f64,
    /// cos L.
    pub cos_lat: f64,
    /// Meridian radius of curvature R_M, m (no height).
    pub r_m: f64,
    /// Prime-vertical radius of curvature R_N, m (no height).
    pub r_n: f64,
    /// R_M + h, m.
    pub r_mh: f64,
    /// R_N + h, m.
    pub r_nh: f64,
    /// 1/(R_M + h), 1/m.
    pub inv_r_mh: f64,
    /// 1/((R_N + h) cos L), 1/m.
    pub inv_lon_radius: f64,
    /// Earth rate in n, rad/s: [0, ω cos L, ω sin L].
    pub omega_ie_n: Vec3<N>,
    /// Transport rate in n, rad/s: [−v_N/(R_M+h), v_E/(R_N+h), v_E tan L/(R_N+h)].
    pub omega_en_n: Vec3<N>,
    /// Normal gravity in n, m/s²: [0, 0, −γ(L, h)].
    pub g_n: Vec3<N>,
}

impl EarthState {
    /// The Earth quantities at `pos` for a vehicle moving at `v_n` (ENU, m/s).
    #[inline]
    pub fn new(pos: &Position, v_n: &Vec3<N>) -> Self {
        let (s, c) = sin_cos(pos.lat);
        Self::with_sin_cos(pos, v_n, s, c)
    }

    /// As [`EarthState::new`] with the latitude's sine and cosine from `lat`, which follows
    /// the latitudes of one caller (navigation and truth evaluate the Earth several times
    /// per IMU interval at latitudes within 1e-6 rad of each other).
    #[inline]
    pub(crate) fn near(pos: &Position, v_n: &Vec3<N>, lat: &mut Near) -> Self {
        let (s, c) = lat.sin_cos(pos.lat);
        Self::with_sin_cos(pos, v_n, s, c)
    }

    /// As [`EarthState::new`] with sin L and cos L already known.
    #[inline]
    pub fn with_sin_cos(pos: &Position, v_n: &Vec3<N>, s: f64, c: f64) -> Self {
        // Evaluated several times per IMU interval: four divisions and one square root.
        let s2 = s * s;
        let w = 1.0 - E2 * s2;
        let inv_sw = 1.0 / sqrt(w);
        let r_n = A_M * inv_sw;
        let r_m = r_n * (1.0 - E2) * inv_sw * inv_sw;
        let r_mh = r_m + pos.height;
        let r_nh = r_n + pos.height;
        let inv_r_mh = 1.0 / r_mh;
        let inv_r_nh = 1.0 / r_nh;
        let inv_cos = 1.0 / c;
        let omega_ie_n = Vec3::new(0.0, OMEGA_IE * c, OMEGA_IE * s);
        let ve = v_n.x();
        let vn = v_n.y();
        let omega_en_n = Vec3::new(-vn * inv_r_mh, ve * inv_r_nh, ve * s * inv_cos * inv_r_nh);
        let g = normal_gravity(s2, inv_sw, pos.height);
        Self {
            sin_lat: s,
            cos_lat: c,
            r_m,
            r_n,
            r_mh,
            r_nh,
            inv_r_mh,
            inv_lon_radius: inv_r_nh * inv_cos,
            omega_ie_n,
            omega_en_n,
            g_n: Vec3::new(0.0, 0.0, -g),
        }
    }

    /// ω_in^n = ω_ie^n + ω_en^n, rad/s.
    #[inline]
    pub fn omega_in_n(&self) -> Vec3<N> {
        self.omega_ie_n + self.omega_en_n
    }

    /// Rate of change of (L, λ, h) for velocity `v_n`: (v_N/(R_M+h), v_E/((R_N+h) cos L), v_U).
    #[inline]
    pub fn position_rate(&self, v_n: &Vec3<N>) -> (f64, f64, f64) {
        (
            v_n.y() * self.inv_r_mh,
            v_n.x() * self.inv_lon_radius,
            v_n.z(),
        )
    }
}

/// Somigliana normal gravity with the second-order height correction, m/s².
///
/// γ(L, 0) = γ_e (1 + k sin²L) / √(1 − e² sin²L);
/// γ(L, h) = γ(L, 0) [1 − 2/a (1 + f + m − 2 f sin²L) h + 3 h²/a²].
/// `inv_sqrt_w` is 1/√(1 − e² sin²L).
#[inline]
fn normal_gravity(sin2_lat: f64, inv_sqrt_w: f64, h: f64) -> f64 {
    let g0 = GAMMA_E * (1.0 + SOMIGLIANA_K * sin2_lat) * inv_sqrt_w;
    const TWO_OVER_A: f64 = 2.0 / A_M;
    const THREE_OVER_A2: f64 = 3.0 / (A_M * A_M);
    g0 * (1.0 - TWO_OVER_A * (1.0 + FLATTENING + M_RATIO - 2.0 * FLATTENING * sin2_lat) * h
        + THREE_OVER_A2 * h * h)
}

/// Normal gravity magnitude at latitude `lat` (rad) and height `h` (m), m/s².
pub fn gravity(lat: f64, h: f64) -> f64 {
    let (s, _) = sin_cos(lat);
    let s2 = s * s;
    normal_gravity(s2, 1.0 / sqrt(1.0 - E2 * s2), h)
}

/// Schuler angular frequency √(g/R) at `lat`, `h`, with R the geometric mean radius
/// √(R_M R_N) + h, rad/s.
#[cfg(test)]
pub fn schuler_frequency(lat: f64, h: f64) -> f64 {
    let st = EarthState::new(
        &Position {
            lat,
            lon: 0.0,
            height: h,
        },
        &Vec3::zeros(),
    );
    sqrt(gravity(lat, h) / (sqrt(st.r_m * st.r_n) + h))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::DEG;

    #[test]
    fn wgs84_reference_values() {
        // Normal gravity: equator 9.7803253359, pole 9.8321849378 (NIMA TR8350.2 table 3.3).
        assert!((gravity(0.0, 0.0) - 9.780_325_335_9).abs() < 1e-9);
        assert!((gravity(90.0 * DEG, 0.0) - 9.832_184_937_8).abs() < 1e-9);
        // Free-air gradient ≈ −3.086e-6 s⁻² at 45°.
        let grad = (gravity(45.0 * DEG, 1000.0) - gravity(45.0 * DEG, 0.0)) / 1000.0;
        assert!((grad + 3.086e-6).abs() < 0.005e-6);
        // Radii at the equator: R_N = a, R_M = a(1 − e²).
        let st = EarthState::new(
            &Position {
                lat: 0.0,
                lon: 0.0,
                height: 0.0,
            },
            &Vec3::zeros(),
        );
        assert!((st.r_n - A_M).abs() < 1e-6);
        assert!((st.r_m - A_M * (1.0 - E2)).abs() < 1e-6);
    }

    #[test]
    fn schuler_period_is_84_minutes() {
        let t = 2.0 * core::f64::consts::PI / schuler_frequency(20.0 * DEG, 0.0) / 60.0;
        assert!((t - 84.4).abs() < 0.2, "Schuler period {t} min");
    }
}
