//! Elementary functions that work with and without `std`.
//!
//! With `std` the platform's libm is used (it is faster) except for [`atan2`]; without it
//! the pure-Rust `libm` crate. Both are correctly rounded to within an ulp, which is far below every tolerance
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

/// Four-quadrant arc tangent of `y/x`, rad: the pure-Rust `libm` crate's with and without
/// `std`, being the faster here (callgrind on x86-64 glibc: 89 instructions a call against
/// 143 for the platform's, which is correctly rounded where this one is within an ulp).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// The sine, cosine and four-quadrant angle of a quantity that moves in small steps (a
/// table angle, an encoder reading, a latitude, a vehicle's Euler angle or the direction its
/// roll and heading are read from): the one anchored series of the crate. It keeps an anchor
/// angle a with the library's s₀ = sin a, c₀ = cos a and answers from them:
///
/// - [`Self::sin_cos`]: with d = θ − a, sin θ = s₀ + (c₀ sin d + s₀ (cos d − 1)) and
///   cos θ = c₀ + (c₀ (cos d − 1) − s₀ sin d), the series to d⁷ and d⁸, for |d| ≤ 1/32;
/// - [`Self::atan2`]: with the direction turned back by a, x' = x c₀ + y s₀,
///   y' = y c₀ − x s₀, atan2(y, x) = a + atan(y'/x'), the series of atan to t⁹, for x' > 0
///   and |y'/x'| ≤ 1/32;
///
/// and re-anchors with the library's [`sin_cos`] (and [`atan2`]) anywhere else, and at the
/// first call. The feature `reference-math` makes both the library's functions at every
/// call (the plain formula the series stands for).
///
/// Error of `sin_cos`: the series leaves out d⁹/9! and d¹⁰/10!, below 7e-20 for |d| ≤ 1/32;
/// the bracketed correction is at most 0.032, so its rounding is below 2⁻⁵⁷; what remains is
/// the anchor's own error (under an ulp) and the final sum's half ulp: within 2 ulp(1) =
/// 4.4e-16 of the true sine and cosine of the floating-point θ, against half an ulp for the
/// library. Error of `atan2`, with r = √(x² + y²) and EPS = 2⁻⁵²: y' is the exact turned
/// coordinate to within 2 EPS·r (2 EPS in angle; a's own error does not count, as the turn
/// is by the floating-point a); x', the quotient and the series add under EPS/4; the series
/// leaves out t¹¹/11 < 2.6e-18; the final sum rounds within ulp(π)/2 = EPS: within 3.3 EPS
/// of the exact angle, against the library's ulp (≤ 2 EPS for |θ| ≤ π). At d = 0 (y' = 0)
/// each returns the anchor's values exactly. Deterministic: a result depends on the
/// sequence of arguments asked for, which a run fixes. One tracker serves one quantity, and
/// one kind of query (the anchor an `atan2` sets is the angle it returned).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Near {
    /// The anchor angle, rad (NaN: none yet, which no step is near).
    angle: f64,
    s: f64,
    c: f64,
}

impl Default for Near {
    fn default() -> Self {
        Self::new()
    }
}

impl Near {
    /// Largest step |θ − a| (and |tan(θ − a)|) served by the series.
    pub const MAX_STEP: f64 = 1.0 / 32.0;

    /// A tracker with no anchor yet (the first call sets it).
    pub const fn new() -> Self {
        Self {
            angle: f64::NAN,
            s: f64::NAN,
            c: f64::NAN,
        }
    }

    /// (sin θ, cos θ) for `theta` (rad).
    #[inline]
    pub fn sin_cos(&mut self, theta: f64) -> (f64, f64) {
        let d = theta - self.angle;
        // A NaN step (no anchor yet, or a NaN angle) fails the test and re-anchors.
        if !cfg!(feature = "reference-math") && d.abs() <= Self::MAX_STEP {
            let d2 = d * d;
            let sd = d
                * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))));
            let cm1 = -d2
                * 0.5
                * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
            let (s0, c0) = (self.s, self.c);
            return (s0 + (c0 * sd + s0 * cm1), c0 + (c0 * cm1 - s0 * sd));
        }
        self.anchor(theta);
        (self.s, self.c)
    }

    /// atan2(`y`, `x`), rad, in [−π, π].
    #[inline]
    pub fn atan2(&mut self, y: f64, x: f64) -> f64 {
        if cfg!(feature = "reference-math") {
            return atan2(y, x);
        }
        let (s0, c0) = (self.s, self.c);
        let xr = x * c0 + y * s0;
        let yr = y * c0 - x * s0;
        // NaN (no anchor yet, or a NaN direction) fails the test and re-anchors; so does a
        // direction more than atan(1/32) from the anchor, or behind it (x' ≤ 0).
        if yr.abs() <= xr * Self::MAX_STEP {
            let t = yr / xr;
            let t2 = t * t;
            let atan_t = t
                * (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0 - t2 * (1.0 / 9.0)))));
            let theta = self.angle + atan_t;
            if theta.abs() <= PI {
                return theta;
            }
        }
        self.anchor(atan2(y, x));
        self.angle
    }

    /// Makes `angle` the anchor, with the library's sine and cosine. Out of line and cold:
    /// the library's sine clobbers every vector register, and a caller that inlines the
    /// series should not spill its live values on the common path for it (the register
    /// allocator places the spill code by the branch weights, which `#[cold]` sets).
    #[cold]
    #[inline(never)]
    fn anchor(&mut self, angle: f64) {
        let (s, c) = sin_cos(angle);
        *self = Self { angle, s, c };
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
    let mut y = x - two_pi * floor_inline((x + PI) / two_pi);
    // floor maps x = π to −π; the convention is (−π, π].
    if y <= -PI {
        y += two_pi;
    }
    y
}

/// [`floor`] without the library call (baseline x86-64 has no rounding instruction), the
/// same bits for every x: below 2⁵², |x| + 2⁵² − 2⁵² is |x| rounded to an integer (2⁵² + |x|
/// keeps no fraction bits), given x's sign back (which keeps −0), and one less where that
/// rounded up. A difference of two headings (one near 0, the other near 2π) takes
/// [`wrap_pi`] past its shortcut at most samples of a run headed north, and the call, with
/// the registers saved around it, was the bulk of its cost.
#[inline]
fn floor_inline(x: f64) -> f64 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let a = x.abs();
    if a < TWO_52 {
        let r = ((a + TWO_52) - TWO_52).copysign(x);
        if r > x {
            r - 1.0
        } else {
            r
        }
    } else {
        // NaN, ±∞ and |x| ≥ 2⁵², which are integers already.
        floor(x)
    }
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

    /// [`Near::sin_cos`] against the library's `sin_cos` along angles that move as a table's,
    /// an encoder's and a vehicle's do: forward and backward, small and large steps (up to
    /// MAX_STEP, where the series' truncation is largest, and beyond, which re-anchors),
    /// angles up to 400 rad (a 6 °/s table after an hour). The bound is the error budget
    /// of the type's doc, 2 ulp(1), plus the reference's own half ulp: 2.5·EPS. At a step of
    /// zero the anchor's values come back exactly. A series cut one term short (d⁵ and d⁶)
    /// would be off by d⁷/7! = 5.6e-15 at MAX_STEP, 25·EPS, so the bound can fail.
    #[test]
    fn the_tracked_sine_and_cosine_are_the_librarys_to_two_ulp() {
        let bound = 2.5 * f64::EPSILON;
        let mut worst: f64 = 0.0;
        for (start, step) in [
            (0.0, 2.1e-3),
            (-1.0, 7.3e-5),
            (3.0, -0.0311),
            (377.0, 0.0125),
            (-2.0, Near::MAX_STEP),
            (1.0, 0.2),
            (0.5, 1e-17),
        ] {
            let mut near = Near::new();
            for k in 0..5000 {
                // A wobble on top of the ramp, so that the step size varies.
                let theta = start + step * k as f64 + 0.3 * step * sin(0.01 * k as f64);
                let (s, c) = near.sin_cos(theta);
                let (rs, rc) = sin_cos(theta);
                worst = worst.max((s - rs).abs()).max((c - rc).abs());
                assert!((s - rs).abs() <= bound, "sin {theta}: {s} vs {rs}");
                assert!((c - rc).abs() <= bound, "cos {theta}: {c} vs {rc}");
            }
        }
        // The series differs from the library somewhere; `reference-math` is the library.
        assert_eq!(worst > 0.0, !cfg!(feature = "reference-math"), "{worst:e}");
        let mut near = Near::new();
        let first = near.sin_cos(0.7);
        near.sin_cos(0.71);
        let again = near.sin_cos(0.7);
        assert_eq!(first, sin_cos(0.7));
        assert_eq!(again.0.to_bits(), first.0.to_bits());
        assert_eq!(again.1.to_bits(), first.1.to_bits());
    }

    /// [`Near::atan2`] against the library's `atan2` along directions that move as a vehicle's
    /// roll and heading do: ramps and wobbles in both senses, steps up to atan(MAX_TAN)
    /// (where the series' truncation is largest) and beyond (which re-anchor), through ±π
    /// (a heading due south, where the sum would leave [−π, π]), with lengths r from 1e-3 to
    /// 1e3 (the inputs are entries of a rotation, r = cos pitch, but the type must not
    /// depend on that). Bound: the type's 3.3 EPS plus the library's ulp (2 EPS for
    /// |θ| ≤ π) = 5.3 EPS. A series cut one term short (to t⁷) leaves out t⁹/9 = 3.2e-15 =
    /// 14 EPS at |t| = 1/32, so the bound can fail; at the anchor's direction the anchor comes
    /// back exactly.
    #[test]
    fn the_tracked_angle_is_the_librarys_to_a_few_ulp() {
        let bound = 5.3 * f64::EPSILON;
        let mut worst: f64 = 0.0;
        let near_step = 0.999 * libm::atan(Near::MAX_STEP);
        for (start, step, r) in [
            (0.3, 2.1e-3, 1.0),
            (-1.0, -7.3e-5, 0.97),
            (3.0, 0.0121, 1e3),
            (-3.1, -0.0121, 1e-3),
            (PI - 0.5, near_step, 1.0),
            (-2.0, -near_step, 0.5),
            (1.0, 0.2, 1.0),
            (0.5, 1e-17, 1.0),
        ] {
            let mut near = Near::new();
            for k in 0..5000 {
                let theta = wrap_pi(start + step * k as f64 + 0.3 * step * sin(0.01 * k as f64));
                let (s, c) = sin_cos(theta);
                let (y, x) = (r * s, r * c);
                let (got, want) = (near.atan2(y, x), atan2(y, x));
                // Near ±π both ends name the same direction; the tracker must not move off
                // [−π, π] (it re-anchors instead), so the two agree there as numbers too.
                assert!(got.abs() <= PI, "{got} out of range");
                worst = worst.max((got - want).abs());
                assert!((got - want).abs() <= bound, "{theta}: {got} vs {want}");
            }
        }
        // The series differs from the library somewhere; `reference-math` is the library.
        assert_eq!(worst > 0.0, !cfg!(feature = "reference-math"), "{worst:e}");
        let mut near = Near::new();
        let (s, c) = sin_cos(0.7);
        let first = near.atan2(s, c);
        assert_eq!(first.to_bits(), atan2(s, c).to_bits());
        let (s1, c1) = sin_cos(0.71);
        near.atan2(s1, c1);
        assert_eq!(near.atan2(s, c).to_bits(), first.to_bits());
    }

    /// The |x| < 3 shortcut of [`wrap_pi`] returns what the floor formula gives, bit for
    /// bit: the formula is written out here and compared over a dense sweep of (−3, 3)
    /// (steps of 1e-3 with offsets of a few ulps), ±0, the tiniest numbers and the values
    /// next to ±3 on both sides. Exact equality is the claim (the shortcut is x − 2π·0);
    /// a shortcut range too wide (past π) would return an unwrapped angle and fail. Beyond
    /// the shortcut (the floor taken inline), the same over differences of two headings in
    /// [0, 2π) (up to ±2π), odd multiples of π and their neighbours, and large angles.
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
        for k in 0..=20000 {
            let d = k as f64 * (2.0 * PI / 20000.0);
            xs.extend([
                d,
                -d,
                f64::from_bits(d.to_bits() + 1),
                -f64::from_bits(d.to_bits() + 2),
            ]);
            // A heading just below 2π against one just above 0, and the reverse.
            xs.extend([
                (2.0 * PI - 1e-9 * k as f64) - 1e-7,
                1e-7 - (2.0 * PI - 1e-6),
            ]);
        }
        for m in [1.0, 3.0, 5.0, -1.0, -3.0, -7.0, 1e6 + 1.0] {
            let x = m * PI;
            xs.extend([
                x,
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
            ]);
        }
        xs.extend([400.0, -400.0, 1e15, -1e15, 3e16, -3e16, 1e300, -1e300]);
        for x in xs {
            assert_eq!(wrap_pi(x).to_bits(), formula(x).to_bits(), "{x:e}");
        }
    }

    /// [`floor_inline`] is [`floor`] to the bit: ±0, the tiniest numbers, values around
    /// every integer from −5 to 5 (a few ulps off on either side), halves (which round to
    /// the even integer, up or down), around ±2⁵² and ±2⁶³ (where the rounding trick must
    /// not be used), ±∞ and NaN. A floor that truncated towards zero, rounded without the
    /// correction, or lost the sign of −0, fails here.
    #[test]
    fn the_inline_floor_is_the_librarys() {
        let mut xs = alloc::vec![0.0, -0.0, 5e-324, -5e-324, f64::MIN_POSITIVE, 0.5, -0.5];
        let two52 = 4_503_599_627_370_496.0_f64;
        for c in [
            1.0,
            2.0,
            3.0,
            4.0,
            5.0,
            two52,
            2.0 * two52,
            2.0_f64.powi(63),
        ] {
            for x in [c, -c] {
                for k in 1..4 {
                    xs.extend([
                        x,
                        f64::from_bits(x.to_bits() + k),
                        f64::from_bits(x.to_bits() - k),
                        x + 0.25,
                        x - 0.75,
                    ]);
                }
            }
        }
        // Halves, where rounding to an integer goes to the even one (up or down).
        for k in -6..6 {
            xs.push(k as f64 + 0.5);
        }
        xs.extend([
            two52 - 0.5,
            0.5 - two52,
            two52 / 2.0 + 0.5,
            -two52 / 2.0 - 0.5,
        ]);
        xs.extend([1e300, -1e300, f64::INFINITY, f64::NEG_INFINITY]);
        for x in xs {
            assert_eq!(floor_inline(x).to_bits(), floor(x).to_bits(), "{x:e}");
        }
        assert!(floor_inline(f64::NAN).is_nan());
    }
}
