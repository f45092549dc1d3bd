//! Elementary functions that work with and without `std`.
//!
//! With `std` the platform's libm is used (it is faster); without it the pure-Rust `libm`
//! crate. Both are correctly rounded to within an ulp, which is far below every tolerance
//! in this crate; results are reproducible for a given build.

/// Sine of `x` (rad).
#[inline]
pub fn sin(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sin()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sin(x)
    }
}

/// Cosine of `x` (rad).
#[inline]
pub fn cos(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::cos(x)
    }
}

/// Sine and cosine of `x` (rad).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        x.sin_cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sincos(x)
    }
}

/// Tangent of `x` (rad).
#[inline]
pub fn tan(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.tan()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::tan(x)
    }
}

/// Square root.
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

/// Arc sine, rad.
#[inline]
pub fn asin(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.asin()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::asin(x)
    }
}

/// Exponential.
#[inline]
pub fn exp(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::exp(x)
    }
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.ln()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::log(x)
    }
}

/// Largest integer not above `x`.
#[inline]
pub fn floor(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.floor()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::floor(x)
    }
}

/// Four-quadrant arc tangent of `y/x`, rad.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// π.
pub const PI: f64 = core::f64::consts::PI;
/// Degrees to radians.
pub const DEG: f64 = PI / 180.0;
/// Arc seconds to radians.
pub const ARCSEC: f64 = DEG / 3600.0;
/// Standard gravity used for `_ug` units, m/s² (1 g = 9.80665 m/s²).
pub const G0: f64 = 9.80665;
/// One micro-g in m/s².
pub const UG: f64 = 1e-6 * G0;
/// One degree per hour in rad/s.
pub const DPH: f64 = DEG / 3600.0;

/// `sin(x)/x`, accurate near zero.
#[inline]
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-2 {
        // Series to x⁶: the first neglected term x⁸/9! is below 3e-22.
        let x2 = x * x;
        1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0)))
    } else {
        sin(x) / x
    }
}

/// Wraps an angle in radians to (−π, π].
#[inline]
pub fn wrap_pi(x: f64) -> f64 {
    // Every error angle of a run is small: for |x| < 3, (x + π)/2π lies in (0.02, 0.98), so
    // the floor below is 0 and y = x − 0 = x (for −0 too). Returning x skips the floor, a
    // library call on baseline x86-64 (three per evaluated sample), with the same bits.
    if x.abs() < 3.0 {
        return x;
    }
    let two_pi = 2.0 * PI;
    let mut y = x - two_pi * floor((x + PI) / two_pi);
    // floor maps x = π to −π; the convention is (−π, π].
    if y <= -PI {
        y += two_pi;
    }
    y
}

/// The nodes and weights of the 4-point Gauss-Legendre rule on [a, b]: ∫ f dt ≈ Σ w_k f(t_k),
/// exact for polynomials up to degree 7. For f = a sine or cosine of an angle that moves by Δ
/// over [a, b] its relative error is at most (b − a)·Δ⁸·(4!)⁴/(9·(8!)³) (the remainder
/// f⁽⁸⁾(ξ)·(b − a)⁹(4!)⁴/(9·(8!)³), with |f⁽⁸⁾| ≤ (Δ/(b − a))⁸ for the sine of a linear angle):
/// 1e-11 at Δ = 0.6 rad, 1e-27 at the 0.6° a 6 °/s table turns in a 10 Hz interval.
#[inline]
pub fn gauss_legendre_4(a: f64, b: f64) -> [(f64, f64); 4] {
    // Nodes ±√(3/7 ∓ (2/7)√(6/5)), weights (18 ± √30)/36, on [−1, 1].
    const X: [f64; 2] = [0.339_981_043_584_856_3, 0.861_136_311_594_052_6];
    const W: [f64; 2] = [0.652_145_154_862_546_1, 0.347_854_845_137_453_9];
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    [
        (m - h * X[1], h * W[1]),
        (m - h * X[0], h * W[0]),
        (m + h * X[0], h * W[0]),
        (m + h * X[1], h * W[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The |x| < 3 shortcut of [`wrap_pi`] returns what the floor formula gives, bit for
    /// bit: the formula is written out here and compared over a dense sweep of (−3, 3)
    /// (steps of 1e-3 with offsets of a few ulps), ±0, the tiniest numbers and the values
    /// next to ±3 on both sides. Exact equality is the claim (the shortcut is x − 2π·0);
    /// a shortcut range too wide (past π) would return an unwrapped angle and fail.
    #[test]
    fn the_small_angle_shortcut_of_wrap_pi_is_the_formula() {
        let formula = |x: f64| {
            let two_pi = 2.0 * PI;
            let mut y = x - two_pi * floor((x + PI) / two_pi);
            if y <= -PI {
                y += two_pi;
            }
            y
        };
        let mut xs = alloc::vec![0.0, -0.0, 5e-324, -5e-324, f64::MIN_POSITIVE];
        for k in -3000..=3000 {
            let x = k as f64 * 1e-3;
            xs.extend([
                x,
                f64::from_bits(x.to_bits() + 1),
                -f64::from_bits(x.to_bits() + 3),
            ]);
        }
        for edge in [3.0_f64, -3.0] {
            let below = f64::from_bits(edge.abs().to_bits() - 1).copysign(edge);
            xs.extend([edge, below, 3.1 * edge.signum(), PI * edge.signum()]);
        }
        for x in xs {
            assert_eq!(wrap_pi(x).to_bits(), formula(x).to_bits(), "{x:e}");
        }
    }
}
