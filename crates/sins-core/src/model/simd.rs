//! The crate's SSE2 kernels, its only `unsafe` code: the fast paths that each save more than
//! 3% of a whole run's instructions (callgrind, docs/speed.md), the Philox generator of
//! [`crate::model::rng`] four blocks at once and the paired turned sums of
//! the turntable's `GeometryMatrices`. Each returns the bits of the scalar code
//! beside its caller, which the feature `reference-math` (or a target without SSE2) uses
//! instead; their tests run under miri (scripts/test.sh). SSE2 is part of the x86_64
//! baseline: the `target_feature` condition only excludes targets built without it.
//!
//! Calling a `target_feature(enable = "sse2")` function is sound when the CPU has SSE2; this
//! module is compiled only with SSE2 enabled for the whole build, which every x86_64 CPU has.

/// Philox4x32-10 in SSE2 lanes, four blocks at once.
pub(crate) mod philox {
    use crate::model::rng::{BUF, PHILOX_M0, PHILOX_M1, PHILOX_W0, PHILOX_W1};
    use core::arch::x86_64::{
        __m128i, _mm_add_epi32, _mm_add_epi64, _mm_mul_epu32, _mm_set1_epi64x, _mm_set_epi64x,
        _mm_shuffle_epi32, _mm_unpackhi_epi32, _mm_unpacklo_epi32, _mm_unpacklo_epi64,
        _mm_xor_si128,
    };

    /// `_mm_shuffle_epi32` control moving each 64-bit lane's high word into its low word.
    const HI_TO_LO: i32 = 0b11_11_01_01;

    /// Two blocks' state: word j of the blocks in the two 64-bit lanes of `w[j]`, in the
    /// low 32 bits of each lane. The high 32 bits of a lane are don't-care: they never reach
    /// a low half, as xor is lane-wise and the only word moved down into a low half is a
    /// product's high word, which `_mm_mul_epu32` computes from the low halves alone.
    type Pair = [__m128i; 4];

    /// One Philox4x32 round on a [`Pair`], as [`crate::model::rng::philox_round`] lane by lane:
    /// (hi(M1·c2) ⊕ c1 ⊕ k0, lo(M1·c2), hi(M0·c0) ⊕ c3 ⊕ k1, lo(M0·c0)). `k0`, `k1` hold the
    /// round key words in the low halves of the 64-bit lanes; `m0`, `m1` the multipliers.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn round(w: Pair, k0: __m128i, k1: __m128i, m0: __m128i, m1: __m128i) -> Pair {
        let p0 = _mm_mul_epu32(w[0], m0);
        let p1 = _mm_mul_epu32(w[2], m1);
        // pshufd copies and shifts in one instruction (psrlq would need a copy first).
        let h0 = _mm_shuffle_epi32::<HI_TO_LO>(p0);
        let h1 = _mm_shuffle_epi32::<HI_TO_LO>(p1);
        [
            _mm_xor_si128(_mm_xor_si128(h1, w[1]), k0),
            p1,
            _mm_xor_si128(_mm_xor_si128(h0, w[3]), k1),
            p0,
        ]
    }

    /// The two blocks of a [`Pair`] as four `u64` in stream order: lane 0's
    /// `w0 | w1 << 32`, `w2 | w3 << 32`, then lane 1's (a 4×4 transpose of 32-bit words that
    /// also drops the don't-care halves).
    #[target_feature(enable = "sse2")]
    #[inline]
    fn store(w: Pair) -> [__m128i; 2] {
        let lo01 = _mm_unpacklo_epi32(w[0], w[1]); // [l0.w0, l0.w1, –, –]
        let hi01 = _mm_unpackhi_epi32(w[0], w[1]); // [l1.w0, l1.w1, –, –]
        let lo23 = _mm_unpacklo_epi32(w[2], w[3]);
        let hi23 = _mm_unpackhi_epi32(w[2], w[3]);
        [
            _mm_unpacklo_epi64(lo01, lo23),
            _mm_unpacklo_epi64(hi01, hi23),
        ]
    }

    /// The same buffer as `philox_blocks_scalar`: blocks `block` … `block + 3`
    /// (wrapping at 2⁶⁴) of stream `stream` of run `seed`, two `u64` each, in stream order.
    /// Lanes: blocks `block`, `block + 1` in one [`Pair`], `block + 2`, `block + 3` in the
    /// other. A 64-bit lane holding a 64-bit number has its low word in the low half and
    /// its high word in the high half, so counter word 0 is the lane's block number itself
    /// (a carry into the high word is the lane's 64-bit add), word 2 the stream id, and
    /// `k`, the seed in every lane, is k0 in place, both key words bumped by one 32-bit add
    /// of (W0, W1); words 1 and 3 and k1 are those high halves moved down.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn philox4x32_10_x4_sse2(block: u64, stream: u64, seed: u64) -> [u64; BUF] {
        // The `as i64` casts only reinterpret bits for the intrinsics' signatures.
        let m0 = _mm_set1_epi64x(i64::from(PHILOX_M0));
        let m1 = _mm_set1_epi64x(i64::from(PHILOX_M1));
        let w = _mm_set1_epi64x((u64::from(PHILOX_W0) | u64::from(PHILOX_W1) << 32) as i64);
        let mut k = _mm_set1_epi64x(seed as i64);
        let c2 = _mm_set1_epi64x(stream as i64);
        let c3 = _mm_shuffle_epi32::<HI_TO_LO>(c2);
        let b01 = _mm_set_epi64x(block.wrapping_add(1) as i64, block as i64);
        let b23 = _mm_add_epi64(b01, _mm_set1_epi64x(2));
        let mut a = [b01, _mm_shuffle_epi32::<HI_TO_LO>(b01), c2, c3];
        let mut b = [b23, _mm_shuffle_epi32::<HI_TO_LO>(b23), c2, c3];
        let k1 = _mm_shuffle_epi32::<HI_TO_LO>(k);
        a = round(a, k, k1, m0, m1);
        b = round(b, k, k1, m0, m1);
        // Rounds 2 to 10, each after a key bump, written out: as a loop LLVM keeps them
        // rolled, and the loop-carried registers then cost a copy per word and round (36
        // instructions a round instead of about 22).
        macro_rules! bumped_round {
            () => {
                // 32-bit lane adds wrap, as `wrapping_add` in the scalar key schedule.
                k = _mm_add_epi32(k, w);
                let k1 = _mm_shuffle_epi32::<HI_TO_LO>(k);
                a = round(a, k, k1, m0, m1);
                b = round(b, k, k1, m0, m1);
            };
        }
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        bumped_round!();
        let [v0, v1] = store(a);
        let [v2, v3] = store(b);
        // SAFETY: `[__m128i; 4]` and `[u64; BUF]` are both 64 bytes of plain integer data
        // (`transmute` checks the sizes at compile time, so BATCH must be 4), every bit
        // pattern is a valid value of either, and x86_64 is little-endian, so each vector's
        // 32-bit words [w0, w1, w2, w3] become the `u64` pair (w0 | w1 << 32, w2 | w3 << 32).
        unsafe { core::mem::transmute::<[__m128i; 4], [u64; BUF]>([v0, v1, v2, v3]) }
    }

    /// [`crate::model::rng`]'s refill buffer by [`philox4x32_10_x4_sse2`].
    #[inline(always)]
    pub(crate) fn philox4x32_10_x4(block: u64, stream: u64, seed: u64) -> [u64; BUF] {
        // SAFETY: an SSE2 function in an SSE2 build (see the module doc).
        unsafe { philox4x32_10_x4_sse2(block, stream, seed) }
    }
}

/// The turned sums of two sets of vectors in the two lanes of SSE2 registers.
pub(crate) mod turned {
    use core::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_setzero_pd,
        _mm_sub_pd, _mm_unpackhi_pd,
    };
    use nalgebra::{Matrix3, Vector3};

    /// A 3×3 matrix entry by entry in both lanes: `m[k][i]` = [M[k, i], M[k, i]].
    pub(crate) type Lanes = [[__m128d; 3]; 3];

    /// A turned pair ((sin θ, cos θ), u, v) on plain vectors.
    pub(crate) type RawPair = ((f64, f64), Vector3<f64>, Vector3<f64>);

    /// `m` as [`Lanes`].
    #[target_feature(enable = "sse2")]
    fn lanes_sse2(m: &Matrix3<f64>) -> Lanes {
        let mut l = [[_mm_setzero_pd(); 3]; 3];
        for (k, row) in l.iter_mut().enumerate() {
            for (i, e) in row.iter_mut().enumerate() {
                *e = _mm_set1_pd(m[(k, i)]);
            }
        }
        l
    }

    /// A pair of vectors as lanes: component i of `u` in lane 0 and of `v` in lane 1.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn pair(u: &Vector3<f64>, v: &Vector3<f64>) -> [__m128d; 3] {
        // `_mm_set_pd` takes the high lane first.
        [0, 1, 2].map(|i| _mm_set_pd(v[i], u[i]))
    }

    /// Lane 0 and lane 1 of three components as two vectors.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn unpair(x: [__m128d; 3]) -> (Vector3<f64>, Vector3<f64>) {
        let lo = |x: __m128d| _mm_cvtsd_f64(x);
        let hi = |x: __m128d| _mm_cvtsd_f64(_mm_unpackhi_pd(x, x));
        (
            Vector3::new(lo(x[0]), lo(x[1]), lo(x[2])),
            Vector3::new(hi(x[0]), hi(x[1]), hi(x[2])),
        )
    }

    /// `turned_sum` lane by lane for terms ((s, c), x) whose vectors x are lane pairs,
    /// operation for operation (the accumulators start at +0.0 as there, which is not a
    /// no-op for a −0.0 term).
    #[target_feature(enable = "sse2")]
    #[inline]
    fn turned_lanes<const K: usize>(
        [a, b, d]: &[Lanes; 3],
        terms: [((f64, f64), [__m128d; 3]); K],
    ) -> [__m128d; 3] {
        let z = _mm_setzero_pd();
        let (mut cu, mut su, mut uu) = ([z; 3], [z; 3], [z; 3]);
        for ((s, c), x) in terms {
            let (s, c) = (_mm_set1_pd(s), _mm_set1_pd(c));
            for i in 0..3 {
                cu[i] = _mm_add_pd(cu[i], _mm_mul_pd(c, x[i]));
                su[i] = _mm_add_pd(su[i], _mm_mul_pd(s, x[i]));
                uu[i] = _mm_add_pd(uu[i], x[i]);
            }
        }
        let mut out = [z; 3];
        for (i, o) in out.iter_mut().enumerate() {
            // (Mᵀx)ᵢ = Σₖ M[k, i] xₖ, left to right as in `turned_sum`.
            let col = |m: &Lanes, x: &[__m128d; 3]| {
                _mm_add_pd(
                    _mm_add_pd(_mm_mul_pd(m[0][i], x[0]), _mm_mul_pd(m[1][i], x[1])),
                    _mm_mul_pd(m[2][i], x[2]),
                )
            };
            *o = _mm_add_pd(_mm_add_pd(col(a, &cu), col(b, &su)), col(d, &uu));
        }
        out
    }

    /// `turned_sum(abd, terms (s, c), u)` in lane 0 and `turned_sum(abd, terms (s, c), v)`
    /// in lane 1.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn turned_sum2_sse2<const K: usize>(
        abd: &[Lanes; 3],
        terms: [RawPair; K],
    ) -> (Vector3<f64>, Vector3<f64>) {
        unpair(turned_lanes(
            abd,
            terms.map(|(sc, u, v)| (sc, pair(&u, &v))),
        ))
    }

    /// `m u` in lane 0 and `m v` in lane 1 for `m` as [`Lanes`] by rows (`m[i][j]` =
    /// M\[i, j\]), component i as `(M[i, 0] x₀ + M[i, 1] x₁) + M[i, 2] x₂`.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn rotate2_sse2(m: &Lanes, u: Vector3<f64>, v: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let x = pair(&u, &v);
        unpair([0, 1, 2].map(|i| {
            _mm_add_pd(
                _mm_add_pd(_mm_mul_pd(m[i][0], x[0]), _mm_mul_pd(m[i][1], x[1])),
                _mm_mul_pd(m[i][2], x[2]),
            )
        }))
    }

    /// The turntable's `GeometryMatrices::c_b_g_simpson2` in lanes: the Simpson terms of `p` in
    /// lane 0 and of `q` in lane 1, each (Δ, x₀, x₁), formed lane by lane as the scalar
    /// code forms them.
    #[target_feature(enable = "sse2")]
    #[inline]
    fn simpson2_sse2(
        abd: &[Lanes; 3],
        [sc0, sc1, scm]: [(f64, f64); 3],
        w: f64,
        p: [Vector3<f64>; 3],
        q: [Vector3<f64>; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let w = _mm_set1_pd(w);
        let (delta, x0, x1) = (pair(&p[0], &q[0]), pair(&p[1], &q[1]), pair(&p[2], &q[2]));
        let u0 = x0.map(|x| _mm_mul_pd(x, w));
        let u1 = x1.map(|x| _mm_mul_pd(x, w));
        let um = [0, 1, 2].map(|i| _mm_sub_pd(_mm_sub_pd(delta[i], u0[i]), u1[i]));
        unpair(turned_lanes(abd, [(sc0, u0), (sc1, u1), (scm, um)]))
    }

    /// `m` as [`Lanes`], by [`lanes_sse2`].
    pub(crate) fn lanes(m: &Matrix3<f64>) -> Lanes {
        // SAFETY: an SSE2 function in an SSE2 build (see the module doc).
        unsafe { lanes_sse2(m) }
    }

    /// The two turned sums, by [`turned_sum2_sse2`].
    #[inline(always)]
    pub(crate) fn turned_sum2<const K: usize>(
        abd: &[Lanes; 3],
        terms: [RawPair; K],
    ) -> (Vector3<f64>, Vector3<f64>) {
        // SAFETY: an SSE2 function in an SSE2 build (see the module doc).
        unsafe { turned_sum2_sse2(abd, terms) }
    }

    /// `m u` and `m v`, by [`rotate2_sse2`].
    #[inline(always)]
    pub(crate) fn rotate2(
        m: &Lanes,
        u: Vector3<f64>,
        v: Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        // SAFETY: an SSE2 function in an SSE2 build (see the module doc).
        unsafe { rotate2_sse2(m, u, v) }
    }

    /// The two Simpson sums, by [`simpson2_sse2`].
    #[inline(always)]
    pub(crate) fn simpson2(
        abd: &[Lanes; 3],
        sc: [(f64, f64); 3],
        w: f64,
        p: [Vector3<f64>; 3],
        q: [Vector3<f64>; 3],
    ) -> (Vector3<f64>, Vector3<f64>) {
        // SAFETY: an SSE2 function in an SSE2 build (see the module doc).
        unsafe { simpson2_sse2(abd, sc, w, p, q) }
    }
}

/// The kernels against the scalar code they stand for, on a few inputs (small enough for
/// miri, which checks the `unsafe` here: scripts/test.sh). Bit equality is the claim; the
/// fuller sweeps are the tests of `model::rng` and `table::turntable`.
#[cfg(test)]
mod tests {

    /// Philox blocks at counters that carry into the high word and wrap at 2⁶⁴, two seeds.
    #[test]
    fn philox_is_the_scalar_code() {
        for (block, stream, seed) in [
            (0, 0, 0),
            (0xFFFF_FFFE, 3, 1),
            (u64::MAX - 1, u64::MAX, 0xDEAD_BEEF_0123_4567),
        ] {
            assert_eq!(
                super::philox::philox4x32_10_x4(block, stream, seed),
                crate::model::rng::philox_blocks_scalar(block, stream, seed)
            );
        }
    }

    /// The paired kernels against the scalar operations they pair, written out here in the
    /// turntable's order (accumulators from +0.0, (Mᵀx)ᵢ = (M₀ᵢx₀ + M₁ᵢx₁) + M₂ᵢx₂), on
    /// matrices and vectors of mixed signs and magnitudes, a −0.0 among them.
    #[test]
    fn turned_pairs_are_the_scalar_code() {
        use super::turned::{lanes, rotate2, simpson2, turned_sum2};
        use nalgebra::{Matrix3, Vector3};
        let m = |k: f64| {
            Matrix3::from_fn(|i, j| (k + (3 * i + j) as f64).sin() * 10f64.powi(j as i32 - 1))
        };
        let (a, b, d) = (m(0.3), m(1.7), m(-2.9));
        let abd = [lanes(&a), lanes(&b), lanes(&d)];
        let col = |m: &Matrix3<f64>, x: &[f64; 3], i: usize| {
            m[(0, i)] * x[0] + m[(1, i)] * x[1] + m[(2, i)] * x[2]
        };
        let scalar = |terms: &[((f64, f64), Vector3<f64>)]| {
            let (mut cu, mut su, mut u) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            for &((s, c), v) in terms {
                for i in 0..3 {
                    cu[i] += c * v[i];
                    su[i] += s * v[i];
                    u[i] += v[i];
                }
            }
            Vector3::from_fn(|i, _| col(&a, &cu, i) + col(&b, &su, i) + col(&d, &u, i))
        };
        let bits = |v: Vector3<f64>| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        let sc = [(0.3f64.sin(), 0.3f64.cos()), (1e-9, 1.0), (-0.6, -0.8)];
        let p = [0, 1, 2].map(|j| Vector3::new(1.0 + j as f64, -0.0, 3e-7));
        let q = [0, 1, 2].map(|j| Vector3::new(-2e5, 0.25 * j as f64, 9.81));
        let (u, v) = turned_sum2(&abd, [0, 1, 2].map(|j| (sc[j], p[j], q[j])));
        assert_eq!(bits(u), bits(scalar(&[0, 1, 2].map(|j| (sc[j], p[j])))));
        assert_eq!(bits(v), bits(scalar(&[0, 1, 2].map(|j| (sc[j], q[j])))));
        let w = 0.02 / 6.0;
        let simpson = |[delta, x0, x1]: [Vector3<f64>; 3]| {
            let (u0, u1) = (x0 * w, x1 * w);
            scalar(&[(sc[0], u0), (sc[1], u1), (sc[2], delta - u0 - u1)])
        };
        let (ps, qs) = simpson2(&abd, sc, w, p, q);
        assert_eq!(bits(ps), bits(simpson(p)));
        assert_eq!(bits(qs), bits(simpson(q)));
        let rows = lanes(&a);
        let (fu, fv) = rotate2(&rows, p[0], q[0]);
        let row = |x: Vector3<f64>| {
            Vector3::from_fn(|i, _| (a[(i, 0)] * x[0] + a[(i, 1)] * x[1]) + a[(i, 2)] * x[2])
        };
        assert_eq!(bits(fu), bits(row(p[0])));
        assert_eq!(bits(fv), bits(row(q[0])));
    }
}
