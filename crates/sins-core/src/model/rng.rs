//! Counter-based random numbers: Philox4x32-10 and the distributions built on it.
//!
//! Philox4x32-10 (Salmon, Moraes, Dror, Shaw, "Parallel random numbers: as easy as 1, 2, 3",
//! SC'11) is a keyed bijection of 128-bit counters: output = Philox_key(counter). It needs no
//! state besides the counter, so any number of streams can be created in O(1), independently
//! of one another and of the order in which they are used. That is what makes a sweep
//! reproducible whatever the thread count ("same seed ⇒ identical results").
//!
//! # Stream derivation
//! A [`Stream`] is named by a 64-bit run `seed` and a 64-bit `stream` id:
//!
//! - key     = (seed_lo, seed_hi), the two 32-bit halves of `seed`;
//! - counter = (block_lo, block_hi, stream_lo, stream_hi), where `block` = 0, 1, 2, … counts
//!   the 128-bit output blocks of this stream.
//!
//! Every (seed, stream, block) triple is a distinct (key, counter) pair, so no two streams,
//! and no two seeds, ever share an output block; each stream is 2⁶⁴ blocks (2⁶⁵ `u64`) long.
//! Stream ids are built with [`stream_id`]`(owner, purpose)` = owner·2³² + purpose.
//! Owners 0..=5 are the IMU's sensors (x, y, z gyro, x, y, z accelerometer), with the
//! purposes listed in [`crate::sensors::sensor`]; other subsystems that need randomness should take
//! owner ids from 0x100 upwards and note them here.
//!
//! # Reproducibility
//! Philox, [`Stream::next_u64`] and [`Stream::uniform`] are integer arithmetic and exact
//! conversions: bit-identical on every platform. [`Stream::normal`] is a ziggurat whose fast
//! path (98.5 % of tries) is one multiplication and a comparison; only its rare wedge and tail
//! branches call `exp`/`ln` from [`crate::model::math`], so its results are identical for a given
//! build and, in practice, across platforms too.

use crate::model::math::{exp, ln};

/// Philox4x32 round multipliers (Salmon et al., table 2; Random123 `PHILOX_M4x32_0/1`).
pub(crate) const PHILOX_M0: u32 = 0xD251_1F53;
pub(crate) const PHILOX_M1: u32 = 0xCD9E_8D57;
/// Philox key-schedule Weyl increments: golden ratio and √3 − 1 (Random123 `PHILOX_W32_0/1`).
pub(crate) const PHILOX_W0: u32 = 0x9E37_79B9;
pub(crate) const PHILOX_W1: u32 = 0xBB67_AE85;

/// High and low halves of the 64-bit product of two 32-bit words.
#[inline(always)]
#[cfg(test)]
fn mulhilo(a: u32, b: u32) -> (u32, u32) {
    let p = u64::from(a) * u64::from(b);
    ((p >> 32) as u32, p as u32)
}

/// One Philox4x32 S-P round (Random123 `_philox4x32round`).
#[inline(always)]
#[cfg(test)]
fn philox_round(c: [u32; 4], k: [u32; 2]) -> [u32; 4] {
    let (hi0, lo0) = mulhilo(PHILOX_M0, c[0]);
    let (hi1, lo1) = mulhilo(PHILOX_M1, c[2]);
    [hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0]
}

/// Philox4x32 with `R` rounds; the key is bumped before every round but the first, exactly
/// as Random123's `philox4x32_R`.
#[inline(always)]
#[cfg(test)]
fn philox4x32_rounds<const R: usize>(counter: [u32; 4], key: [u32; 2]) -> [u32; 4] {
    let mut c = counter;
    let mut k = key;
    for r in 0..R {
        if r > 0 {
            k = [k[0].wrapping_add(PHILOX_W0), k[1].wrapping_add(PHILOX_W1)];
        }
        c = philox_round(c, k);
    }
    c
}

/// The Philox4x32-10 block function: the 128-bit output block for `counter` under `key`
/// (word order as in Random123's `philox4x32_ctr_t` / `philox4x32_key_t`).
#[inline]
#[cfg(test)]
pub fn philox4x32_10(counter: [u32; 4], key: [u32; 2]) -> [u32; 4] {
    philox4x32_rounds::<10>(counter, key)
}

/// Names a stream: `sensor`·2³² + `purpose`. `sensor` is the stream's owner — for the IMU
/// the sensor index 0..=5, other owners from 0x100 up (see the module documentation) — and
/// `purpose` tells its streams apart (for sensors the `crate::sensors::sensor::STREAM_*` constants).
#[inline]
pub const fn stream_id(sensor: u32, purpose: u32) -> u64 {
    ((sensor as u64) << 32) | purpose as u64
}

/// 2⁻⁵², the spacing of [`Stream::uniform`]'s values.
const TWO_POW_M52: f64 = 1.0 / (1u64 << 52) as f64;
/// 2⁻⁵³.
const TWO_POW_M53: f64 = 1.0 / (1u64 << 53) as f64;

/// Maps 64 random bits to the open interval (0, 1): the top 52 bits j give (j + ½)·2⁻⁵².
/// j + ½ < 2⁵² needs 53 significant bits, so the sum and the scaling are exact: the result
/// lies on the grid 2⁻⁵³, 3·2⁻⁵³, …, 1 − 2⁻⁵³, is never 0 (so `ln` is finite) nor 1, and is
/// symmetric about ½.
#[inline(always)]
fn open01(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * TWO_POW_M52
}

/// Maps the top 53 of 64 random bits to the open interval (−1, 1): (2j + 1 − 2⁵³)·2⁻⁵³ for
/// j = bits >> 11. The integer is odd with magnitude < 2⁵³, hence exact in f64; the result is
/// symmetric about 0 and never 0 or ±1. The low 11 bits stay free for the ziggurat's layer
/// index, so index and abscissa come from disjoint bits (no index/value correlation, the
/// defect Doornik 2005 found in the original ziggurat).
#[inline(always)]
fn open_pm1(bits: u64) -> f64 {
    let j = (bits >> 11) as i64;
    (2 * j + 1 - (1i64 << 53)) as f64 * TWO_POW_M53
}

// ---------------------------------------------------------------------------------------
// Ziggurat tables (Marsaglia & Tsang, "The ziggurat method for generating random
// variables", J. Stat. Softw. 5(8), 2000), 256 layers of the half-density f(x) = exp(−x²/2).
//
// R is the start of the tail and V the common area of the layers (base strip plus tail
// included). They were solved for in 50-digit arithmetic (mpmath) so that the recursion
// below closes exactly at the top, x₂₅₆ = 0:
//   V(R) = R f(R) + √(π/2) erfc(R/√2);  x₁ = R;  x_{i+1} = √(−2 ln(V/x_i + f(x_i)));
//   require V/x₂₅₅ + f(x₂₅₅) = 1.
// Result: R = 3.65415288536100877164…, V = 0.00492867323397465534736… (Marsaglia & Tsang
// print V = 0.00492867323399, off in the 12th significant digit). The test `ziggurat_tables_are_exact`
// checks the closure and the equal areas against the runtime libm.
//
// The tables are computed at compile time by the `const fn`s below (Rust's const evaluation
// is exact IEEE arithmetic, so they are the same on every target).
// ---------------------------------------------------------------------------------------

/// Start of the Gaussian tail in the ziggurat.
const ZIG_R: f64 = 3.654_152_885_361_009;
/// Area of each ziggurat layer (unnormalised density exp(−x²/2)).
const ZIG_V: f64 = 0.004_928_673_233_974_655;
/// Number of layers.
const ZIG_N: usize = 256;

/// ln 2 split for Cody–Waite range reduction, fdlibm's `ln2_hi` (low 21 bits of its
/// significand zero, so k·LN2_HI is exact for |k| < 2²⁰) and `ln2_lo` = ln 2 − `ln2_hi`.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// exp(t) for moderate |t| at compile time: t = k ln 2 + r, |r| ≤ ½ ln 2, Taylor series of
/// e^r (28 terms, truncation < 1e-30) by Horner, then exact scaling by 2^k. Within about
/// 1 ulp of libm (test `ziggurat_tables_are_exact`).
const fn const_exp(t: f64) -> f64 {
    let kf = t / (LN2_HI + LN2_LO);
    // Round to nearest integer without `round` (not const).
    let k = if kf >= 0.0 {
        (kf + 0.5) as i64
    } else {
        (kf - 0.5) as i64
    };
    let r = (t - k as f64 * LN2_HI) - k as f64 * LN2_LO;
    // Horner form, highest order first, so that rounding errors stay at the ulp level.
    let mut sum = 1.0;
    let mut n = 28;
    while n > 0 {
        sum = 1.0 + sum * r / n as f64;
        n -= 1;
    }
    let mut i = 0;
    if k >= 0 {
        while i < k {
            sum *= 2.0;
            i += 1;
        }
    } else {
        while i < -k {
            sum *= 0.5;
            i += 1;
        }
    }
    sum
}

/// ln(y) for y > 0 at compile time: y = 2^e·m with m in [1/√2, √2] (exact scaling), then
/// ln m = 2 atanh z, z = (m − 1)/(m + 1) (exact numerator), |z| ≤ 0.172, by its odd series
/// (40 terms). Within about 2 ulp of libm.
const fn const_ln(y: f64) -> f64 {
    let mut m = y;
    let mut e = 0i64;
    while m > core::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    while m < core::f64::consts::FRAC_1_SQRT_2 {
        m *= 2.0;
        e -= 1;
    }
    let z = (m - 1.0) / (m + 1.0);
    let z2 = z * z;
    // Σ_{n<40} z^{2n+1}/(2n+1) = z·(1 + z²(1/3 + z²(1/5 + …))), summed by Horner.
    let mut poly = 0.0;
    let mut n = 40;
    while n > 0 {
        n -= 1;
        poly = 1.0 / (2 * n + 1) as f64 + z2 * poly;
    }
    let sum = z * poly;
    2.0 * sum + (e as f64 * LN2_LO + e as f64 * LN2_HI)
}

/// √x for x ≥ 0 at compile time: Newton's iteration from above, stopped when it no longer
/// decreases (within 1 ulp of the true root).
const fn const_sqrt(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let mut g = if x > 1.0 { x } else { 1.0 };
    let mut i = 0;
    while i < 2000 {
        let next = 0.5 * (g + x / g);
        if next >= g {
            break;
        }
        g = next;
        i += 1;
    }
    g
}

/// Layer abscissae x[0..=256] and f(x) = exp(−x²/2) at them. x[0] = V/f(R) is the virtual
/// width of the base strip (whose part beyond R stands for the tail), x[1] = R, decreasing
/// to x[256] = 0; layer i ≥ 1 is the rectangle [0, x_i] × [f_i, f_{i+1}]. f[256] is the top
/// of the last layer, 1 + O(1e-12) (see `build_zig_tables`).
struct ZigTables {
    x: [f64; ZIG_N + 1],
    f: [f64; ZIG_N + 1],
}

const fn build_zig_tables() -> ZigTables {
    let mut x = [0.0; ZIG_N + 1];
    let mut f = [0.0; ZIG_N + 1];
    let f_r = const_exp(-0.5 * ZIG_R * ZIG_R);
    x[0] = ZIG_V / f_r;
    f[0] = const_exp(-0.5 * x[0] * x[0]);
    x[1] = ZIG_R;
    f[1] = f_r;
    let mut i = 1;
    while i < ZIG_N - 1 {
        x[i + 1] = const_sqrt(-2.0 * const_ln(ZIG_V / x[i] + f[i]));
        f[i + 1] = const_exp(-0.5 * x[i + 1] * x[i + 1]);
        i += 1;
    }
    // Closing the top: the recursion's rounding (amplified ~10³ along the chain) leaves
    // x₂₅₅(1 − f(x₂₅₅)) ≠ V by ~1e-12. Instead of f = 1 at x = 0, the top rectangle is given
    // height V/x₂₅₅ so that its area is V like all others; it reaches (by the test
    // `ziggurat_tables_are_exact`) a hair above the curve's peak 1, and the wedge test rejects
    // that excess. So every layer has area V to rounding and the sampler stays exact.
    x[ZIG_N] = 0.0;
    f[ZIG_N] = f[ZIG_N - 1] + ZIG_V / x[ZIG_N - 1];
    ZigTables { x, f }
}

/// The ziggurat tables, one copy for the whole program (a `static`, so hot in cache once).
static ZIG: ZigTables = build_zig_tables();

/// Philox blocks generated per refill of a [`Stream`]'s buffer. On x86_64 the four are
/// computed together in SSE2 lanes (`crate::model::simd::philox::philox4x32_10_x4`, two blocks to a 128-bit
/// register, one `pmuludq` for two 32×32→64 products): 226 instructions a refill, 28 a
/// `u64`, against 259 for the two blocks of the scalar pair it replaces (65 a `u64`).
/// Callgrind, 1 h 50 Hz static physical run (`benches/chain_cpu.rs`): `Stream::refill`
/// 35.7 M → 15.6 M instructions, the run 552.8 M → 532.8 M, with every output bit the same.
/// Eight blocks (four registers per word: 16 of state, all the x86_64 has) measured worse:
/// 535 instructions a refill, 67 a block, the state spilling to the stack; the run 535.7 M.
/// Elsewhere the scalar code computes the four as two pairs (`SCALAR_LANES`). The output
/// sequence does not depend on this number.
const BATCH: usize = 4;
/// Buffered `u64` values per refill (two per block).
pub(crate) const BUF: usize = 2 * BATCH;

/// Blocks the scalar fallback computes side by side: two blocks lane-wise ran at the scalar
/// Philox throughput (≈ 30 cycles a block on a 2.6 GHz Xeon); one block at a time, or four
/// and more, measured 20–60 % slower (register pressure).
const SCALAR_LANES: usize = 2;

/// Philox4x32-10 of `L` counters under one key, in scalar code. The state is held word-major
/// (`w[word][block]`) so that each round is the same operation on `L` independent lanes,
/// which the optimiser schedules side by side.
#[inline(always)]
fn philox4x32_10_lanes<const L: usize>(counters: [[u32; 4]; L], key: [u32; 2]) -> [[u32; 4]; L] {
    let mut w = [[0u32; L]; 4];
    for (l, c) in counters.iter().enumerate() {
        for j in 0..4 {
            w[j][l] = c[j];
        }
    }
    let mut k = key;
    for r in 0..10 {
        if r > 0 {
            k = [k[0].wrapping_add(PHILOX_W0), k[1].wrapping_add(PHILOX_W1)];
        }
        let mut n = [[0u32; L]; 4];
        for l in 0..L {
            let p0 = u64::from(PHILOX_M0) * u64::from(w[0][l]);
            let p1 = u64::from(PHILOX_M1) * u64::from(w[2][l]);
            n[0][l] = (p1 >> 32) as u32 ^ w[1][l] ^ k[0];
            n[1][l] = p1 as u32;
            n[2][l] = (p0 >> 32) as u32 ^ w[3][l] ^ k[1];
            n[3][l] = p0 as u32;
        }
        w = n;
    }
    let mut out = [[0u32; 4]; L];
    for (l, o) in out.iter_mut().enumerate() {
        for j in 0..4 {
            o[j] = w[j][l];
        }
    }
    out
}

/// A refill's buffer in scalar code: blocks `block`, `block + 1`, … (wrapping at 2⁶⁴) of
/// stream `stream` of run `seed`, laid out as [`Stream::next_u64`] documents.
#[inline(always)]
pub(crate) fn philox_blocks_scalar(block: u64, stream: u64, seed: u64) -> [u64; BUF] {
    let key = [seed as u32, (seed >> 32) as u32];
    let mut buf = [0u64; BUF];
    for (g, group) in buf.chunks_exact_mut(2 * SCALAR_LANES).enumerate() {
        let mut ctr = [[0u32; 4]; SCALAR_LANES];
        for (j, c) in ctr.iter_mut().enumerate() {
            // 2⁶⁴ blocks per stream: wrapping can never happen in practice, and must not
            // panic.
            let b = block.wrapping_add((g * SCALAR_LANES + j) as u64);
            *c = [
                b as u32,
                (b >> 32) as u32,
                stream as u32,
                (stream >> 32) as u32,
            ];
        }
        let out = philox4x32_10_lanes(ctr, key);
        for (pair, o) in group.chunks_exact_mut(2).zip(out.iter()) {
            pair[0] = u64::from(o[0]) | (u64::from(o[1]) << 32);
            pair[1] = u64::from(o[2]) | (u64::from(o[3]) << 32);
        }
    }
    buf
}

/// A refill's buffer: blocks `block` … `block + BATCH − 1` (wrapping at 2⁶⁴) of stream
/// `stream` of run `seed`, laid out as [`Stream::next_u64`] documents.
#[inline(always)]
fn philox_blocks(block: u64, stream: u64, seed: u64) -> [u64; BUF] {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    if !cfg!(feature = "reference-math") {
        return crate::model::simd::philox::philox4x32_10_x4(block, stream, seed);
    }
    philox_blocks_scalar(block, stream, seed)
}

/// One random stream: the Philox4x32-10 outputs for a fixed (seed, stream id), block after
/// block. Cheap to create (no table, no warm-up; 96 bytes, most of it the buffer of `BATCH`
/// blocks).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stream {
    /// The run seed: the Philox key (low word first).
    seed: u64,
    /// The stream id: counter words 2 and 3 (low word first).
    stream: u64,
    /// Index of the next block to generate (counter words 0 and 1).
    block: u64,
    /// Values of the last `BATCH` blocks, in stream order.
    buf: [u64; BUF],
    /// Index of the next unused value in `buf`; `BUF` when it is used up.
    pos: u8,
}

impl Stream {
    /// The stream named `stream` (see [`stream_id`]) of the run with `seed`, positioned at
    /// its first block.
    pub fn new(seed: u64, stream: u64) -> Self {
        Self {
            seed,
            stream,
            block: 0,
            buf: [0; BUF],
            pos: BUF as u8,
        }
    }

    /// The next 64 uniformly distributed random bits. Block b yields two values,
    /// `out[0] | out[1] << 32` and then `out[2] | out[3] << 32`, with out = Philox4x32-10 of
    /// counter (b_lo, b_hi, stream_lo, stream_hi) under key (seed_lo, seed_hi); blocks are
    /// used in the order b = 0, 1, 2, …
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        if let Some(&v) = self.buf.get(usize::from(self.pos)) {
            self.pos += 1;
            return v;
        }
        self.refill()
    }

    /// Generates the next `BATCH` blocks into the buffer and returns the first value.
    fn refill(&mut self) -> u64 {
        self.buf = philox_blocks(self.block, self.stream, self.seed);
        // 2⁶⁴ blocks per stream: wrapping can never happen in practice, and must not panic.
        self.block = self.block.wrapping_add(BATCH as u64);
        self.pos = 1;
        self.buf[0]
    }

    /// A uniform variate in the open interval (0, 1), dimensionless: (j + ½)·2⁻⁵² for 52
    /// random bits j, never exactly 0 or 1.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        open01(self.next_u64())
    }

    /// A standard normal variate N(0, 1), dimensionless.
    ///
    /// Ziggurat method (Marsaglia & Tsang 2000) with 256 layers. Each try takes one `u64`:
    /// bits 0–7 pick the layer, bits 11–63 the signed abscissa (disjoint bits, per Doornik
    /// 2005). 98.5 % of tries (Σᵢ x_{i+1}/x_i / 256) return after one multiplication and
    /// one comparison; the rest take the wedge test (one more uniform and an `exp`) or, from
    /// the base layer, the tail beyond R ≈ 3.654 by Marsaglia's (1964) exact method.
    /// Deterministic: the result depends only on the stream's bits.
    #[inline]
    pub fn normal(&mut self) -> f64 {
        loop {
            let bits = self.next_u64();
            let i = (bits & 0xff) as usize;
            let u = open_pm1(bits);
            let x = u * ZIG.x[i];
            // Inside the part of layer i that lies wholly under the curve.
            if x.abs() < ZIG.x[i + 1] {
                return x;
            }
            if i == 0 {
                return self.normal_tail(u < 0.0);
            }
            // Wedge: accept (x, y) with y uniform in [f(x_i), f(x_{i+1})] if under f.
            let f0 = ZIG.f[i];
            let f1 = ZIG.f[i + 1];
            if f0 + self.uniform() * (f1 - f0) < exp(-0.5 * x * x) {
                return x;
            }
        }
    }

    /// A draw from the normal tail |x| > R, sign given (Marsaglia 1964): with
    /// a = −ln(u₁)/R and b = −ln(u₂), accept R + a when 2b > a².
    #[cold]
    fn normal_tail(&mut self, negative: bool) -> f64 {
        loop {
            let a = -ln(self.uniform()) / ZIG_R;
            let b = -ln(self.uniform());
            if b + b > a * a {
                return if negative { -(ZIG_R + a) } else { ZIG_R + a };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::sqrt;
    use alloc::vec::Vec;

    // All statistical checks below use k = 5 standard errors: for a correct generator a
    // 5σ excursion has probability ≈ 6e-7 per check, while the fixed seeds make every run
    // reproducible (a failure is a real defect, not flakiness).
    const K: f64 = 5.0;

    /// Random123 `kat_vectors`, lines "philox4x32 R ctr[4] key[2] out[4]".
    #[test]
    fn philox4x32_10_known_answers() {
        let kat: [([u32; 4], [u32; 2], [u32; 4]); 3] = [
            (
                [0; 4],
                [0; 2],
                [0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8],
            ),
            (
                [0xffff_ffff; 4],
                [0xffff_ffff; 2],
                [0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd],
            ),
            (
                [0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344],
                [0xa4093822, 0x299f31d0],
                [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1],
            ),
        ];
        for (ctr, key, want) in kat {
            assert_eq!(philox4x32_10(ctr, key), want);
        }
    }

    /// The 7-round lines of the same file check the round function and key schedule
    /// independently of the round count.
    #[test]
    fn philox4x32_7_known_answers() {
        let kat: [([u32; 4], [u32; 2], [u32; 4]); 3] = [
            (
                [0; 4],
                [0; 2],
                [0x5f6fb709, 0x0d893f64, 0x4f121f81, 0x4f730a48],
            ),
            (
                [0xffff_ffff; 4],
                [0xffff_ffff; 2],
                [0x5207ddc2, 0x45165e59, 0x4d8ee751, 0x8c52f662],
            ),
            (
                [0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344],
                [0xa4093822, 0x299f31d0],
                [0x4dfccaba, 0x190a87f0, 0xc47362ba, 0xb6b5242a],
            ),
        ];
        for (ctr, key, want) in kat {
            assert_eq!(philox4x32_rounds::<7>(ctr, key), want);
        }
    }

    /// Block `b` of stream `id` under `key` as the module documentation lays it out, built
    /// from the one-block function: counter (b_lo, b_hi, id_lo, id_hi), two `u64`.
    fn documented_block(b: u64, id: u64, key: [u32; 2]) -> [u64; 2] {
        let out = philox4x32_10(
            [b as u32, (b >> 32) as u32, id as u32, (id >> 32) as u32],
            key,
        );
        [
            u64::from(out[0]) | (u64::from(out[1]) << 32),
            u64::from(out[2]) | (u64::from(out[3]) << 32),
        ]
    }

    /// The documented mapping of (seed, stream, block) onto Philox key and counter, over
    /// several refills and across the carries of the block counter.
    #[test]
    fn stream_layout_is_as_documented() {
        let seed = 0x0123_4567_89ab_cdef_u64;
        let id = stream_id(0x1122_3344, 0x5566_7788);
        assert_eq!(id, 0x1122_3344_5566_7788);
        let key = [0x89ab_cdef, 0x0123_4567];
        // From block 0 through three refills and into a fourth.
        let mut s = Stream::new(seed, id);
        for block in 0..3 * BATCH as u64 + 1 {
            let want = documented_block(block, id, key);
            assert_eq!([s.next_u64(), s.next_u64()], want, "block {block}");
        }
        // The counter's low word wrapping (b = 2³² − 1 → 2³²) at every position in a
        // refill, and the whole counter wrapping at 2⁶⁴, over two refills each.
        let starts = (1..=BATCH as u64)
            .map(|k| (1u64 << 32) - k)
            .chain([u64::MAX - 1]);
        for start in starts {
            let mut s = Stream {
                block: start,
                ..Stream::new(seed, id)
            };
            for j in 0..2 * BATCH as u64 + 1 {
                let b = start.wrapping_add(j);
                let want = documented_block(b, id, key);
                assert_eq!([s.next_u64(), s.next_u64()], want, "block {b:#x}");
            }
        }
    }

    /// The refill kernels (the SSE2 one on x86_64, through `philox_blocks`, and the scalar
    /// fallback everywhere) against the one-block function, for edge and pseudo-random
    /// (block, stream id, key) triples: blocks whose low word wraps inside the batch at each
    /// lane (2³² − k), the 2⁶⁴ wrap, all-ones and high-bit words in the id and the key.
    #[test]
    fn batch_kernels_equal_the_block_function() {
        // SplitMix64 (Steele, Lea, Flood 2014) for the pseudo-random triples: independent of
        // the generator under test.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut splitmix = move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let mut blocks: Vec<u64> = (0..=BATCH as u64)
            .flat_map(|k| [(1u64 << 32) - k, u64::MAX - k, (0xffff_fffe_u64 << 32) - k])
            .collect();
        blocks.extend([0x1_0000_0000, 0x8000_0000_0000_0000, 0x7fff_ffff_ffff_ffff]);
        let words = [
            0u64,
            u64::MAX,
            0xffff_ffff_0000_0000,
            0x0000_0000_ffff_ffff,
            0x8000_0000_8000_0000,
            0x0123_4567_89ab_cdef,
        ];
        let mut triples = Vec::new();
        for &b in &blocks {
            for &id in &words {
                for &k in &words {
                    triples.push((b, id, k));
                }
            }
        }
        for _ in 0..2000 {
            let b = splitmix();
            // Half of the random blocks just below a low-word wrap.
            let b = if b & 1 == 0 { b | 0xffff_fff0 } else { b };
            triples.push((b, splitmix(), splitmix()));
        }
        for (block, id, seed) in triples {
            let key = [seed as u32, (seed >> 32) as u32];
            let mut want = [0u64; BUF];
            for (j, pair) in want.chunks_exact_mut(2).enumerate() {
                pair.copy_from_slice(&documented_block(block.wrapping_add(j as u64), id, key));
            }
            let what = format!("block {block:#x} id {id:#x} seed {seed:#x}");
            assert_eq!(philox_blocks(block, id, seed), want, "{what}");
            assert_eq!(
                philox_blocks_scalar(block, id, seed),
                want,
                "scalar, {what}"
            );
        }
    }

    #[test]
    fn open_interval_maps_exclude_endpoints() {
        for bits in [0u64, 1, u64::MAX, u64::MAX - 1, 1 << 63, (1 << 63) - 1] {
            let u = open01(bits);
            assert!(u > 0.0 && u < 1.0, "{bits:x} -> {u}");
            let v = open_pm1(bits);
            assert!(v > -1.0 && v < 1.0 && v != 0.0, "{bits:x} -> {v}");
        }
        assert_eq!(open01(0), TWO_POW_M53);
        assert_eq!(open01(u64::MAX), 1.0 - TWO_POW_M53);
        assert_eq!(open_pm1(0), -(1.0 - TWO_POW_M53));
        assert_eq!(open_pm1(u64::MAX), 1.0 - TWO_POW_M53);
        // Symmetry: complementary bits give mirrored values, exactly.
        for bits in [0x1234_5678_9abc_def0_u64, 42, 1 << 40] {
            assert_eq!(open01(bits) + open01(!bits), 1.0);
            assert_eq!(open_pm1(bits), -open_pm1(!bits));
        }
    }

    #[test]
    fn same_name_same_numbers_different_name_different_numbers() {
        let draw = |seed, id| {
            let mut s = Stream::new(seed, id);
            (0..1000).map(|_| s.normal().to_bits()).collect::<Vec<_>>()
        };
        let a = draw(7, stream_id(1, 2));
        assert_eq!(a, draw(7, stream_id(1, 2)));
        assert_ne!(a, draw(8, stream_id(1, 2)));
        assert_ne!(a, draw(7, stream_id(2, 2)));
        assert_ne!(a, draw(7, stream_id(1, 3)));
        // Cloning continues the same sequence.
        let mut s = Stream::new(3, 4);
        s.next_u64();
        let mut t = s.clone();
        assert_eq!(s.next_u64(), t.next_u64());
        assert_eq!(s.next_u64(), t.next_u64());
    }

    /// Uniform(0,1): mean ½ with SE √(1/12 / N); E[(u−½)²] = 1/12 with SE √(1/180 / N)
    /// (Var (u−½)² = E(u−½)⁴ − (1/12)² = 1/80 − 1/144 = 1/180); lag-1 correlation 0 with
    /// SE 1/√N.
    #[test]
    fn uniform_moments() {
        let n = 1_000_000;
        let mut s = Stream::new(11, stream_id(0x100, 0));
        let (mut m1, mut m2, mut c1) = (0.0, 0.0, 0.0);
        let mut prev = s.uniform() - 0.5;
        for _ in 0..n {
            let d = s.uniform() - 0.5;
            m1 += d;
            m2 += d * d;
            c1 += d * prev;
            prev = d;
        }
        let nf = n as f64;
        let (m1, m2, c1) = (m1 / nf, m2 / nf, c1 / nf);
        assert!(m1.abs() < K * sqrt(1.0 / 12.0 / nf), "mean−½ {m1}");
        assert!(
            (m2 - 1.0 / 12.0).abs() < K * sqrt(1.0 / 180.0 / nf),
            "var {m2}"
        );
        // r₁ = c1/(1/12) with SE 1/√N.
        assert!((c1 * 12.0).abs() < K / sqrt(nf), "lag-1 {c1}");
    }

    /// Standard-normal moments with their exact sampling SEs (known mean 0, so no bias
    /// correction): E x = 0, SE √(1/N); E x² = 1, SE √(2/N) (Var x² = 3 − 1);
    /// E x³ = 0, SE √(15/N) (E x⁶ = 15); E x⁴ = 3, SE √(96/N) (Var x⁴ = 105 − 9);
    /// lag-1 E x_k x_{k+1} = 0, SE √(1/N).
    #[test]
    fn normal_moments() {
        let n = 2_000_000;
        let mut s = Stream::new(12, stream_id(0x100, 1));
        let (mut m1, mut m2, mut m3, mut m4, mut c1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut prev = s.normal();
        for _ in 0..n {
            let x = s.normal();
            let x2 = x * x;
            m1 += x;
            m2 += x2;
            m3 += x2 * x;
            m4 += x2 * x2;
            c1 += x * prev;
            prev = x;
        }
        let nf = n as f64;
        let se = |v: f64| K * sqrt(v / nf);
        assert!((m1 / nf).abs() < se(1.0), "mean {}", m1 / nf);
        assert!((m2 / nf - 1.0).abs() < se(2.0), "E x² {}", m2 / nf);
        assert!((m3 / nf).abs() < se(15.0), "E x³ {}", m3 / nf);
        assert!((m4 / nf - 3.0).abs() < se(96.0), "E x⁴ {}", m4 / nf);
        assert!((c1 / nf).abs() < se(1.0), "lag-1 {}", c1 / nf);
    }

    /// Normal CDF Φ(x) = ½ erfc(−x/√2).
    fn phi(x: f64) -> f64 {
        0.5 * libm::erfc(-x / core::f64::consts::SQRT_2)
    }

    /// Histogram against Φ: 64 equal bins on [−4, 4] plus two open tail bins, Pearson's χ²
    /// with ν = 65 degrees of freedom. Bound: Wilson–Hilferty upper quantile
    /// ν (1 − 2/(9ν) + z √(2/(9ν)))³ at z = 5. The bins are finer than the ziggurat's layer
    /// spacing only near the top, so the tail and wedge branches are also checked directly:
    /// P(|x| > R) = erfc(R/√2) (binomial SE √(p(1−p)/N)), and P(|x| < x₂₅₅) — the topmost,
    /// mostly-wedge layer region — the same way.
    #[test]
    fn normal_distribution_matches_cdf() {
        let n = 2_000_000usize;
        let nbins = 64usize;
        let (lo, hi) = (-4.0, 4.0);
        let w = (hi - lo) / nbins as f64;
        let mut counts = [0u64; 66];
        let (mut tail, mut top) = (0u64, 0u64);
        let x255 = ZIG.x[255];
        let mut s = Stream::new(13, stream_id(0x100, 2));
        for _ in 0..n {
            let x = s.normal();
            let b = if x < lo {
                0
            } else if x >= hi {
                nbins + 1
            } else {
                // In 1..=nbins; min() guards the rounding at the upper edge.
                (1 + ((x - lo) / w) as usize).min(nbins)
            };
            counts[b] += 1;
            tail += u64::from(x.abs() > ZIG_R);
            top += u64::from(x.abs() < x255);
        }
        let nf = n as f64;
        let mut chi2 = 0.0;
        for (b, &c) in counts.iter().enumerate() {
            let p = if b == 0 {
                phi(lo)
            } else if b == nbins + 1 {
                1.0 - phi(hi)
            } else {
                let a = lo + (b - 1) as f64 * w;
                phi(a + w) - phi(a)
            };
            let e = p * nf;
            chi2 += (c as f64 - e) * (c as f64 - e) / e;
        }
        let nu = (nbins + 1) as f64;
        let h = 2.0 / (9.0 * nu);
        let c = 1.0 - h + K * sqrt(h);
        let bound = nu * c * c * c;
        assert!(chi2 < bound, "chi2 {chi2} >= {bound}");

        let check = |count: u64, p: f64, what: &str| {
            let se = sqrt(p * (1.0 - p) / nf);
            let got = count as f64 / nf;
            assert!((got - p).abs() < K * se, "{what}: {got} vs {p} ± {se}");
        };
        check(tail, libm::erfc(ZIG_R / core::f64::consts::SQRT_2), "tail");
        check(top, 2.0 * phi(x255) - 1.0, "top layer");
    }

    /// The compile-time tables against the runtime libm and against the ziggurat's defining
    /// property, equal layer areas V. Tolerances are rounding bounds (ε = 2⁻⁵²):
    /// - const exp, ln, sqrt vs libm: 2ε relative (both within ~1 ulp of the truth);
    /// - f_i vs exp(−x_i²/2): 4ε (two functions' ulps plus the rounding of x_i²/2);
    /// - layer i ≥ 1, area x_i(f_{i+1} − f_i): f_{i+1} is exp(−x_{i+1}²/2) with x_{i+1} from
    ///   ln and sqrt of a = V/x_i + f_i; the chain's relative error in f_{i+1} is at most
    ///   ε(3 + 2x_{i+1}²) (2ε in a, ε x²/2 from ln, ε x² from sqrt, ε x²/2 from x², ε from
    ///   exp), which the difference f_{i+1} − f_i magnifies by f_{i+1}/(f_{i+1} − f_i); plus ε
    ///   for evaluating the area, so |area − V| ≤ V ε (1 + (3 + 2x_{i+1}²) f_{i+1}/Δf_i);
    /// - base layer x_0 f_1 = V to 3ε; the top layer's height (f_256 − 1) is the closure
    ///   error, ≥ 0 and ≤ 1e-9 (the forward recursion amplifies ulp errors by ≲ 10⁴ over 255
    ///   steps: 10⁴·255·ε ≈ 6e-10).
    #[test]
    fn ziggurat_tables_are_exact() {
        let eps = f64::EPSILON;
        // R and V are consistent: V = R f(R) + √(π/2) erfc(R/√2), to a few ulp of erfc.
        let tail =
            sqrt(core::f64::consts::PI / 2.0) * libm::erfc(ZIG_R / core::f64::consts::SQRT_2);
        let v = ZIG_R * exp(-0.5 * ZIG_R * ZIG_R) + tail;
        assert!((v - ZIG_V).abs() < 8.0 * eps * ZIG_V, "V {v} vs {ZIG_V}");
        // const elementary functions agree with libm over the ranges the tables use.
        for i in 0..2000 {
            let t = -7.0 + 0.00371 * i as f64;
            let e = libm::exp(t);
            assert!((const_exp(t) - e).abs() <= 2.0 * eps * e, "exp {t}");
            let y = 1e-3 + 0.000_499_5 * i as f64;
            let l = libm::log(y);
            assert!((const_ln(y) - l).abs() <= 2.0 * eps * l.abs(), "ln {y}");
            let r = libm::sqrt(y * 10.0);
            assert!(
                (const_sqrt(y * 10.0) - r).abs() <= 2.0 * eps * r,
                "sqrt {y}"
            );
        }
        assert_eq!(ZIG.x[1], ZIG_R);
        assert_eq!(ZIG.x[ZIG_N], 0.0);
        assert!((ZIG.x[0] * ZIG.f[1] - ZIG_V).abs() <= 3.0 * eps * ZIG_V);
        for i in 0..ZIG_N {
            assert!(ZIG.x[i] > ZIG.x[i + 1], "x not decreasing at {i}");
            let f = exp(-0.5 * ZIG.x[i] * ZIG.x[i]);
            assert!((ZIG.f[i] - f).abs() <= 4.0 * eps * f, "f[{i}]");
        }
        for i in 1..ZIG_N {
            let (x1, f1, f0) = (ZIG.x[i + 1], ZIG.f[i + 1], ZIG.f[i]);
            let area = ZIG.x[i] * (f1 - f0);
            let bound = ZIG_V * eps * (1.0 + (3.0 + 2.0 * x1 * x1) * f1 / (f1 - f0));
            assert!(
                (area - ZIG_V).abs() <= bound,
                "layer {i}: {area} vs {ZIG_V} ± {bound}"
            );
        }
        let closure = ZIG.f[ZIG_N] - 1.0;
        assert!((0.0..=1e-9).contains(&closure), "top of ziggurat {closure}");
    }

    /// Streams of different seeds and ids are uncorrelated: for independent N(0,1) series
    /// the sample correlation Σxy/N has SE 1/√N.
    #[test]
    fn streams_are_uncorrelated() {
        let n = 200_000;
        let names = [
            (1u64, stream_id(0, 0)),
            (1, stream_id(0, 1)),
            (1, stream_id(1, 0)),
            (2, stream_id(0, 0)),
            (u64::MAX, stream_id(0, 0)),
        ];
        let series: Vec<Vec<f64>> = names
            .iter()
            .map(|&(seed, id)| {
                let mut s = Stream::new(seed, id);
                (0..n).map(|_| s.normal()).collect()
            })
            .collect();
        for a in 0..series.len() {
            for b in a + 1..series.len() {
                let c: f64 = series[a].iter().zip(&series[b]).map(|(x, y)| x * y).sum();
                let r = c / n as f64;
                assert!(r.abs() < K / sqrt(n as f64), "{a} {b}: {r}");
            }
        }
    }
}
