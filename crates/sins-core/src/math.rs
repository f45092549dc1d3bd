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
