//! A local East-North-Up tangent plane at a fixed origin: where a geodetic position lies, in
//! metres east, north and up of the origin.
//!
//! The offsets are δλ·(R_N + h₀) cos L₀, δL·(R_M + h₀) and δh with the radii of curvature at
//! the origin ([`EarthState`]): the flat-Earth approximation, good to a few metres per 10 km.
//! That is what a 3D view of a run needs (the MCAP poses put each run in the plane at its
//! true start); the navigation itself never uses it.

use crate::model::attitude::angle_diff;
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Vec3, N};

/// The tangent plane at an origin: the origin and the Earth radii there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalEnu {
    origin: Position,
    /// R_M + h₀, m.
    r_mh: f64,
    /// (R_N + h₀) cos L₀, m.
    lon_radius: f64,
}

impl LocalEnu {
    /// The plane at `origin`.
    pub fn new(origin: &Position) -> Self {
        // Only the radii are used, which do not depend on the velocity.
        let e = EarthState::new(origin, &Vec3::<N>::zeros());
        Self {
            origin: *origin,
            r_mh: e.r_mh,
            lon_radius: e.r_nh * e.cos_lat,
        }
    }

    /// The origin.
    pub fn origin(&self) -> Position {
        self.origin
    }

    /// [east, north, up] of `p` from the origin, m. Longitude differences are wrapped to
    /// (−π, π], so that a track across the antimeridian stays continuous.
    pub fn enu_m(&self, p: &Position) -> [f64; 3] {
        [
            angle_diff(p.lon, self.origin.lon) * self.lon_radius,
            (p.lat - self.origin.lat) * self.r_mh,
            p.height - self.origin.height,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_enu_offsets_follow_the_tangent_plane() {
        let d = core::f64::consts::PI / 180.0;
        let p0 = Position {
            lat: 20.0 * d,
            lon: 110.0 * d,
            height: 500.0,
        };
        let o = LocalEnu::new(&p0);
        let e = EarthState::new(&p0, &Vec3::<N>::zeros());
        let p = Position {
            lat: p0.lat + 1e-5,
            lon: p0.lon - 2e-5,
            height: 510.0,
        };
        let [east, north, up] = o.enu_m(&p);
        assert!((east - (-2e-5 * e.r_nh * e.cos_lat)).abs() < 1e-9);
        assert!((north - 1e-5 * e.r_mh).abs() < 1e-9);
        assert_eq!(up, 10.0);
        // 1e-5 rad of latitude is ~63.8 m near 20° (R_M + h ≈ 6.38e6 m): the radii are the
        // Earth's, not degrees.
        assert!((north - 63.8).abs() < 1.0, "{north}");
        // Across the antimeridian the east offset stays small.
        let o = LocalEnu::new(&Position {
            lon: core::f64::consts::PI - 1e-6,
            ..p0
        });
        let [w, _, _] = o.enu_m(&Position {
            lon: -core::f64::consts::PI + 1e-6,
            ..p0
        });
        assert!(w > 0.0 && w < 20.0, "{w}");
    }
}
