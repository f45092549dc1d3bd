//! Calibration tolerances: for each angle of the turntable's geometry, the largest calibration
//! residual that keeps one error quantity inside a budget, and the largest residual magnitude
//! that does so in the worst direction of all the angles together. The angles are those whose
//! residuals the scenario's computer uses ([`angles`]): 10 on a single-axis table, 14 on a
//! dual-axis one (the outer bearing's tilt and the outer encoder's offset added).
//!
//! # What is budgeted
//! The residual's own cost: the errors of the run with the residual less those of the same run
//! (same scenario, seed and truth) with a perfect calibration. The sensor errors of the
//! scenario stay in both, so what the residual does through them counts, and their own errors
//! do not. A budget `<q>_err_<unit>=B` bounds the largest |cost| over the run, `final_…` the
//! |cost| at the end; `horiz` is the length of the north and east costs.
//!
//! # How
//! The linear model (`analytic`) is linear in its drive, and the drive of a residual vector r
//! is, to far below the model's resolution, quadratic in r: the rebuild error −q̂·d/q̂_z of
//! `docs/analytic.md` §6.4 has terms in r and in r² (1 − ĉ·c), the next ones smaller by r²/12
//! (≤ 3e-7 at 3600″), and the reporting offset is exact. So each reported quantity's cost is
//! c_k(t; r) = Σᵢ a_ik(t) rᵢ + Σᵢⱼ B_ijk(t) rᵢ rⱼ, and [`probes`] are the predictions that give
//! a and B exactly: the perfect calibration, ±h on each angle (a and B's diagonal), and h on
//! each pair (B's off-diagonal), h = [`PROBE_ARCSEC`]. Per angle, the tolerance is the first
//! residual along +eᵢ or −eᵢ where the cost reaches the budget; in the worst direction, the
//! smallest such residual over a set of directions (the ± axes, the direction of the linear
//! response at its peaks, the eigenvectors of B at the end, and [`RANDOM_DIRECTIONS`] fixed
//! pseudo-random ones): an upper bound of the true worst case, tight where one of those
//! directions is the worst. Each tolerance is then confirmed by simulating the run at that
//! residual beside the perfectly calibrated one.
//!
//! # Memory
//! None of it grows with the run. The probes are predicted side by side on their jobs, a
//! stretch of `STRETCH` logged instants at a time (each job resumes its probe's
//! `PredictionRun`), and each instant's values are folded before the next stretch. A first
//! pass finds what is known only at the end: the linear response at its peak over the run
//! and B at the last instant, whose directions are searched; that is all a `final_` budget
//! needs. For a budget over the run a second pass folds, along each searched direction, the
//! scan and bisection of `Response::tolerance_along` instant by instant into a few numbers
//! (`Search`): the first scan step reached, and the smallest bisection result of the
//! instants whose answers grow with ρ, which are nearly all (the rest are kept whole). A
//! confirmation keeps one number, its cost folded as its two runs go ([`Cost`]). The
//! tolerances are those of the full series, bit for bit; the price is the second pass's
//! predictions.

use crate::lockstep::PredictionRun;
use crate::model::math::{exp, ln, sqrt, ARCSEC};
use crate::model::rng::Stream;
use crate::nav::errors::{quantity_index, N_QUANTITIES, QUANTITIES};
use crate::nav::FidelityMode;
use crate::sim::SimConfig;
use crate::table::turntable::{AssumedGeometry, Residuals};
use alloc::boxed::Box;
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// The residual of each probe, arcsec: in the middle of the residuals' range (±3600″), where
/// the quadratic form is exact to ~1e-7 and far above the model's rounding.
pub const PROBE_ARCSEC: f64 = 300.0;

/// The largest residual searched, arcsec (the range of the `[nav.calibration]` keys).
pub const MAX_ARCSEC: f64 = 3600.0;

/// Pseudo-random directions searched for the worst case (fixed seed: the same answer every
/// time).
pub const RANDOM_DIRECTIONS: usize = 400;

/// Where an angle's residual lives: the field of `Residuals` and its element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// `Residuals::tilt_gs``[i]`.
    TiltGs(usize),
    /// `Residuals::tilt_sf``[i]` (on a dual-axis table, the inner bearing's tilt on the
    /// outer gimbal: the two axes' non-orthogonality).
    TiltSf(usize),
    /// `Residuals::fixed_to_body``[i]`.
    FixedToBody(usize),
    /// `Residuals::encoder``[i]`: 0 the inner (or only) axis, 1 the outer axis.
    Encoder(usize),
    /// `Residuals::tilt_outer``[i]` (dual-axis).
    TiltOuter(usize),
}

/// One angle of the geometry whose calibration residual is probed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Angle {
    /// The residual it is.
    pub slot: Slot,
    /// A short label (`g-s α`, `outer encoder`).
    pub label: &'static str,
}

impl Angle {
    /// The scenario key of its residual, with the element for an array key
    /// (`nav.calibration.residual_gs_arcsec[0]`, `nav.calibration.residual_outer_encoder_arcsec`).
    pub fn key(&self) -> String {
        let (key, i) = match self.slot {
            Slot::TiltGs(i) => ("residual_gs_arcsec", Some(i)),
            Slot::TiltSf(i) => ("residual_sf_arcsec", Some(i)),
            Slot::FixedToBody(i) => ("residual_fixed_to_body_arcsec", Some(i)),
            // The inner offset is a one-element array; the outer one a number.
            Slot::Encoder(0) => ("residual_encoder_arcsec", Some(0)),
            Slot::Encoder(_) => ("residual_outer_encoder_arcsec", None),
            Slot::TiltOuter(i) => ("residual_outer_tilt_arcsec", Some(i)),
        };
        match i {
            Some(i) => format!("nav.calibration.{key}[{i}]"),
            None => format!("nav.calibration.{key}"),
        }
    }

    /// Sets its residual in `r` to `rad`.
    pub fn set(&self, r: &mut Residuals, rad: f64) {
        match self.slot {
            Slot::TiltGs(i) => r.tilt_gs[i] = rad,
            Slot::TiltSf(i) => r.tilt_sf[i] = rad,
            Slot::FixedToBody(i) => r.fixed_to_body[i] = rad,
            Slot::Encoder(i) => r.encoder[i] = rad,
            Slot::TiltOuter(i) => r.tilt_outer[i] = rad,
        }
    }
}

const fn angle(slot: Slot, label: &'static str) -> Angle {
    Angle { slot, label }
}

/// The angles of a single-axis table, in the order of the residual vector.
pub const SINGLE_AXIS_ANGLES: [Angle; 10] = [
    angle(Slot::TiltGs(0), "g-s α"),
    angle(Slot::TiltGs(1), "g-s β"),
    angle(Slot::TiltGs(2), "g-s γ"),
    angle(Slot::TiltSf(0), "s-f a"),
    angle(Slot::TiltSf(1), "s-f b"),
    angle(Slot::TiltSf(2), "s-f c"),
    angle(Slot::FixedToBody(0), "f-b x"),
    angle(Slot::FixedToBody(1), "f-b y"),
    angle(Slot::FixedToBody(2), "f-b z"),
    angle(Slot::Encoder(0), "encoder"),
];

/// The angles of a dual-axis table, in the order of the residual vector: the single-axis
/// ones, with the s-f tilt labelled as what it is there (the inner bearing on the outer
/// gimbal: the two axes' non-orthogonality, see `crate::table::turntable::OuterGimbal`), then the
/// outer bearing's tilt against f and the outer encoder's offset.
pub const DUAL_AXIS_ANGLES: [Angle; 14] = [
    angle(Slot::TiltGs(0), "g-s α"),
    angle(Slot::TiltGs(1), "g-s β"),
    angle(Slot::TiltGs(2), "g-s γ"),
    angle(Slot::TiltSf(0), "inner-outer a"),
    angle(Slot::TiltSf(1), "inner-outer b"),
    angle(Slot::TiltSf(2), "inner-outer c"),
    angle(Slot::FixedToBody(0), "f-b x"),
    angle(Slot::FixedToBody(1), "f-b y"),
    angle(Slot::FixedToBody(2), "f-b z"),
    angle(Slot::Encoder(0), "inner encoder"),
    angle(Slot::TiltOuter(0), "outer a"),
    angle(Slot::TiltOuter(1), "outer b"),
    angle(Slot::TiltOuter(2), "outer c"),
    angle(Slot::Encoder(1), "outer encoder"),
];

/// The angles whose residuals act on `cfg`'s computer, in the order of the residual vector:
/// [`SINGLE_AXIS_ANGLES`], or on a dual-axis table ([`crate::table::turntable::TurntableConfig::is_dual`])
/// [`DUAL_AXIS_ANGLES`], whose outer residuals a single-axis computer never uses.
pub fn angles(cfg: &SimConfig) -> &'static [Angle] {
    if cfg.turntable.is_dual() {
        &DUAL_AXIS_ANGLES
    } else {
        &SINGLE_AXIS_ANGLES
    }
}

/// The number of predictions [`analyse`] makes for `n` angles, 1 + 2n + n(n−1)/2 (the
/// probes of [`probes_for`]): 66 for the 10 angles of a single-axis table, 120 for the 14
/// of a dual-axis one; then n + 1 tolerances are each confirmed by a pair of simulations.
pub(crate) const fn probe_count(n: usize) -> usize {
    1 + 2 * n + n * n.saturating_sub(1) / 2
}

/// The passes over the whole run that [`analyse`] makes for `cfg`: the `probe_count`
/// predictions, then a pair of simulations for each of the n + 1 confirmed tolerances
/// (`sinsrot tolerance` announces this count before it starts).
pub fn run_count(cfg: &SimConfig) -> usize {
    let n = angles(cfg).len();
    probe_count(n) + 2 * (n + 1)
}

/// A budget on one quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Budget {
    /// The key as given (`heading_err_deg`, `final_horiz_err_m`).
    pub key: String,
    /// Index into [`QUANTITIES`].
    pub quantity: usize,
    /// Whether the budget bounds the final value (else the largest over the run).
    pub final_only: bool,
    /// The bound, in the quantity's unit.
    pub limit: f64,
}

impl Budget {
    /// Parses `KEY=VALUE`, KEY `<q>_err_<unit>` or `final_<q>_err_<unit>` of [`QUANTITIES`],
    /// VALUE a finite number > 0. The error is one sentence naming the key, the value and
    /// what is allowed.
    pub fn parse(s: &str) -> Result<Self, String> {
        let allowed = || {
            let names: Vec<String> = QUANTITIES
                .iter()
                .map(|(q, u)| format!("{q}_err_{u}"))
                .collect();
            format!(
                "allowed: <q>_err_<unit> (largest |error| over the run) or final_<q>_err_<unit> \
                 (at the end), <q>_err_<unit> one of {}",
                names.join(", ")
            )
        };
        let Some((key, value)) = s.split_once('=') else {
            return Err(format!(
                "`{s}` is not KEY=VALUE (e.g. heading_err_deg=0.05); {}",
                allowed()
            ));
        };
        let (key, value) = (key.trim(), value.trim());
        let (final_only, name) = match key.strip_prefix("final_") {
            Some(rest) => (true, rest),
            None => (false, key),
        };
        let quantity = QUANTITIES
            .iter()
            .position(|(q, u)| format!("{q}_err_{u}") == name)
            .ok_or_else(|| {
                let stat = ["rms_", "time_of_max_", "mean_", "max_", "pred_"]
                    .iter()
                    .find(|p| name.starts_with(*p));
                match stat {
                    Some(p) => format!(
                        "key `{key}`: a `{p}` statistic has no maximum over the run to bound; {}",
                        allowed()
                    ),
                    None => format!("key `{key}`: unknown quantity; {}", allowed()),
                }
            })?;
        let limit: f64 = value.parse().map_err(|_| {
            format!("key `{key}`: `{value}` is not a number; expected a finite bound > 0")
        })?;
        if !(limit.is_finite() && limit > 0.0) {
            return Err(format!(
                "key `{key}`: {value} is not allowed; expected a finite bound > 0 {}",
                QUANTITIES[quantity].1
            ));
        }
        Ok(Self {
            key: key.into(),
            quantity,
            final_only,
            limit,
        })
    }

    /// The quantities the budget reads (indices into [`QUANTITIES`]): its own, or north and
    /// east for `horiz`, in that order. They are all that the tolerances keep of a series.
    pub fn quantities(&self) -> Vec<usize> {
        if QUANTITIES[self.quantity].0 == "horiz" {
            ["north", "east"]
                .iter()
                .filter_map(|q| quantity_index(q))
                .collect()
        } else {
            vec![self.quantity]
        }
    }

    /// |cost| at one instant from the difference `d(j)` of the j-th of [`Self::quantities`].
    fn of(&self, d: impl Fn(usize) -> f64) -> f64 {
        if QUANTITIES[self.quantity].0 == "horiz" {
            let (n, e) = (d(0), d(1));
            return sqrt(n * n + e * e);
        }
        d(0).abs()
    }
}

/// The cost of a run against the same run with a perfect calibration, folded instant by
/// instant as the two go (the samples of `crate::lockstep::run_pair`): the largest |cost|
/// over the run (NaN once any instant's is), or for a `final_` budget the last instant's. It
/// keeps one number, whatever the run's length.
#[derive(Clone, Debug)]
pub struct Cost {
    /// The budget costed.
    budget: Budget,
    /// Its [`Budget::quantities`].
    quantities: Vec<usize>,
    /// The cost so far: 0 before the first instant of a budget over the run, NaN of a
    /// `final_` one.
    value: f64,
}

impl Cost {
    /// No instant yet, for `budget`.
    pub fn new(budget: &Budget) -> Self {
        Self {
            budget: budget.clone(),
            quantities: budget.quantities(),
            value: if budget.final_only { f64::NAN } else { 0.0 },
        }
    }

    /// Takes one instant: the errors of the run (`with`) and of the perfectly calibrated run
    /// (`without`), the 12 quantities of [`QUANTITIES`].
    pub fn push(&mut self, with: &[f64; N_QUANTITIES], without: &[f64; N_QUANTITIES]) {
        let q = &self.quantities;
        let v = self.budget.of(|j| with[q[j]] - without[q[j]]);
        let m = self.value;
        self.value = if self.budget.final_only || v > m || v.is_nan() {
            v
        } else {
            m
        };
    }

    /// The cost, in the budget's unit.
    pub fn value(&self) -> f64 {
        self.value
    }
}

/// Where B_ij (i ≤ j) of an n × n symmetric matrix is in its upper triangle packed row by
/// row: row i starts after the n + (n − 1) + … + (n − i + 1) entries of the rows above.
#[inline]
fn tri(n: usize, i: usize, j: usize) -> usize {
    i * (2 * n - i + 1) / 2 + (j - i)
}

/// A symmetric matrix stored as its packed upper triangle ([`tri`]).
#[derive(Clone, Copy, Debug)]
struct Symmetric<'a> {
    n: usize,
    upper: &'a [f64],
}

impl Symmetric<'_> {
    /// B_ij (= B_ji).
    #[inline]
    fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.upper[tri(self.n, i, j)]
    }
}

/// Where B_ij is in the packed triangle ([`tri`]), for every (i, j) at `[i·n + j]`: the same
/// entries as `Symmetric::get`, without its branch and index sum.
fn packed_index(n: usize) -> Vec<usize> {
    (0..n * n)
        .map(|k| {
            let (i, j) = (k / n, k % n);
            tri(n, i.min(j), i.max(j))
        })
        .collect()
}

/// The linear coefficient of one angle from its probes' values +h and −h: (x₊ − x₋)/(2h).
fn linear(xp: f64, xm: f64, h: f64) -> f64 {
    (xp - xm) / (2.0 * h)
}

/// |a|², summed in the order of the angles.
fn norm2(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>()
}

/// Why a scenario cannot have tolerances, if it cannot: residuals act only on a
/// physical-mode computer.
pub fn check(cfg: &SimConfig) -> Result<(), String> {
    if cfg.nav.mode != FidelityMode::Physical {
        return Err(
            "key `nav.mode`: \"equivalent\" has no calibration to tolerate; allowed: \
             \"physical\" (set it with --set nav.mode=physical)"
                .into(),
        );
    }
    Ok(())
}

/// `cfg` with a calibrated computer whose residuals are `r` (arcsec, one per angle of
/// [`angles`]`(cfg)`, in its order); every other residual is zero.
pub fn with_residuals(cfg: &SimConfig, r: &[f64]) -> SimConfig {
    let mut c = cfg.clone();
    c.turntable.assumed = AssumedGeometry::Calibrated;
    let mut res = Residuals::default();
    for (a, x) in angles(cfg).iter().zip(r) {
        a.set(&mut res, x * ARCSEC);
    }
    c.turntable.residuals = res;
    c
}

/// The residual vectors of the probes of the 10 angles of a single-axis table
/// ([`probes_for`]`(10)`).
pub fn probes() -> Vec<Vec<f64>> {
    probes_for(SINGLE_AXIS_ANGLES.len())
}

/// The residual vectors of the probes of `n` angles, arcsec: zero, then +h and −h on each
/// angle, then h on each pair (i < j), h = [`PROBE_ARCSEC`]; `probe_count``(n)` of them.
pub fn probes_for(n: usize) -> Vec<Vec<f64>> {
    let h = PROBE_ARCSEC;
    let mut out = vec![vec![0.0; n]];
    for i in 0..n {
        for s in [h, -h] {
            let mut r = vec![0.0; n];
            r[i] = s;
            out.push(r);
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let mut r = vec![0.0; n];
            r[i] = h;
            r[j] = h;
            out.push(r);
        }
    }
    out
}

/// The number of angles n whose [`probes_for`] number `count` (the inverse of
/// [`probe_count`]); `None` if no n gives it.
fn angles_of_probe_count(count: usize) -> Option<usize> {
    (0..=count).find(|&n| probe_count(n) == count)
}

/// The quadratic form of the cost, from the probes' predicted series (in the order of
/// [`probes_for`], every series at the same instants): the full series ([`Self::new`]), or
/// one instant of a budget's quantities (the streaming pass, `response_at`), which gives
/// the same tolerances for that budget, bit for bit, in a fraction of the memory.
#[derive(Clone, Debug)]
pub struct Response {
    /// The number of angles n.
    n: usize,
    /// The quantities stored (indices into [`QUANTITIES`]); m of them.
    quantities: Vec<usize>,
    /// Whether only the last instant is stored (for a `final_` budget).
    last_only: bool,
    /// The linear coefficients a (per arcsec), at `[(t·m + s)·n + i]` for instant t, stored
    /// quantity s and angle i.
    a: Vec<f64>,
    /// The symmetric quadratic coefficients B (per arcsec²), each B's upper triangle packed
    /// row by row: B_ij (i ≤ j) at `[(t·m + s)·n(n+1)/2 + tri(n, i, j)]` ([`tri`]), 45% less
    /// than the full matrices for 10 angles.
    b: Vec<f64>,
    /// The number of instants stored.
    n_t: usize,
    /// a of each stored quantity at the instant of the whole run where |a| is largest
    /// (`[s·n + i]`), where the stored instants are not the whole run; `None`: found from them.
    peak_a: Option<Vec<f64>>,
}

impl Response {
    /// From the full predicted series of [`probes_for`] (`series[p][t][k]`, all 12
    /// quantities at every instant); the number of angles is the one whose probes number
    /// `series.len()`.
    ///
    /// # Panics
    /// If `series.len()` is no `probe_count` (a programming error: the series are those of
    /// [`probes_for`]).
    pub fn new(series: &[Vec<[f64; N_QUANTITIES]>]) -> Self {
        let n_t = series.first().map_or(0, Vec::len);
        Self::build(
            series.len(),
            (0..N_QUANTITIES).collect(),
            false,
            n_t,
            |p, t, k| series[p][t][k],
            None,
        )
    }

    /// From `probes` series whose value of probe p at instant t for stored quantity s is
    /// `x(p, t, s)`.
    fn build(
        probes: usize,
        quantities: Vec<usize>,
        last_only: bool,
        n_t: usize,
        x: impl Fn(usize, usize, usize) -> f64,
        peak_a: Option<Vec<f64>>,
    ) -> Self {
        let n = angles_of_probe_count(probes)
            .unwrap_or_else(|| panic!("{probes} series are no probe set"));
        let m = quantities.len();
        let h = PROBE_ARCSEC;
        let mut pair = vec![0usize; n * n];
        let mut p = 1 + 2 * n;
        for i in 0..n {
            for j in i + 1..n {
                pair[i * n + j] = p;
                p += 1;
            }
        }
        let mut a = vec![0.0; n_t * m * n];
        let packed = n * (n + 1) / 2;
        let mut b_packed = vec![0.0; n_t * m * packed];
        let mut b = vec![0.0; n * n];
        for t in 0..n_t {
            for k in 0..m {
                let at = (t * m + k) * n;
                let a = &mut a[at..at + n];
                let x0 = x(0, t, k);
                for i in 0..n {
                    let (xp, xm) = (x(1 + 2 * i, t, k), x(2 + 2 * i, t, k));
                    a[i] = linear(xp, xm, h);
                    b[i * n + i] = (xp + xm - 2.0 * x0) / (2.0 * h * h);
                }
                for i in 0..n {
                    for j in i + 1..n {
                        // c(h eᵢ + h eⱼ) = h(aᵢ + aⱼ) + h²(Bᵢᵢ + Bⱼⱼ + 2Bᵢⱼ).
                        let c = x(pair[i * n + j], t, k) - x0;
                        let lin = h * (a[i] + a[j]);
                        let diag = h * h * (b[i * n + i] + b[j * n + j]);
                        let bij = (c - lin - diag) / (2.0 * h * h);
                        b[i * n + j] = bij;
                        b[j * n + i] = bij;
                    }
                }
                let at = (t * m + k) * packed;
                for i in 0..n {
                    for j in i..n {
                        b_packed[at + tri(n, i, j)] = b[i * n + j];
                    }
                }
            }
        }
        Self {
            n,
            quantities,
            last_only,
            a,
            b: b_packed,
            n_t,
            peak_a,
        }
    }

    /// The number of angles.
    pub fn n_angles(&self) -> usize {
        self.n
    }

    /// The number of instants stored: every logged instant, or 1 for one instant's form.
    pub fn n_instants(&self) -> usize {
        self.n_t
    }

    /// The number of quantities stored: 12 from [`Self::new`], the budget's for one
    /// instant's form (1, or 2 for `horiz`).
    pub fn n_quantities(&self) -> usize {
        self.quantities.len()
    }

    /// Where each of `budget`'s quantities is stored.
    ///
    /// # Panics
    /// If the response does not store them, or stores only the last instant and `budget`
    /// bounds the whole run (a programming error: it was built for another budget).
    fn slots(&self, budget: &Budget) -> Vec<usize> {
        assert!(
            budget.final_only || !self.last_only,
            "a response kept for a final_ budget has no run to bound ({})",
            budget.key
        );
        budget
            .quantities()
            .iter()
            .map(|k| {
                self.quantities
                    .iter()
                    .position(|q| q == k)
                    .unwrap_or_else(|| panic!("the response keeps no {}", QUANTITIES[*k].0))
            })
            .collect()
    }

    /// a at instant t, stored quantity s.
    fn a_at(&self, t: usize, s: usize) -> &[f64] {
        let at = (t * self.quantities.len() + s) * self.n;
        &self.a[at..at + self.n]
    }

    /// B at instant t, stored quantity s: its packed upper triangle ([`tri`]).
    fn b_at(&self, t: usize, s: usize) -> Symmetric<'_> {
        let (n, packed) = (self.n, self.n * (self.n + 1) / 2);
        let at = (t * self.quantities.len() + s) * packed;
        Symmetric {
            n,
            upper: &self.b[at..at + packed],
        }
    }

    /// Along the unit direction `u`: per instant from `from` on and stored quantity of
    /// `slots`, (a·u, uᵀBu), at `[(t − from)·slots.len() + j]`.
    fn along(&self, u: &[f64], slots: &[usize], from: usize) -> Vec<(f64, f64)> {
        let packed_at = packed_index(self.n);
        let mut out = Vec::with_capacity(self.n_t.saturating_sub(from) * slots.len());
        for t in from..self.n_t {
            for &s in slots {
                out.push(self.along_at(t, s, u, &packed_at));
            }
        }
        out
    }

    /// (a·u, uᵀBu) at instant t for stored quantity s, B read through `packed_at`
    /// ([`packed_index`]): the one sum of [`Self::along`] and of the streamed search.
    #[inline]
    fn along_at(&self, t: usize, s: usize, u: &[f64], packed_at: &[usize]) -> (f64, f64) {
        let n = self.n;
        let (a, b) = (self.a_at(t, s), self.b_at(t, s).upper);
        let lin: f64 = (0..n).map(|i| a[i] * u[i]).sum();
        let quad: f64 = (0..n)
            .map(|i| {
                let row = &packed_at[i * n..(i + 1) * n];
                u[i] * row.iter().zip(u).map(|(&k, uj)| b[k] * uj).sum::<f64>()
            })
            .sum();
        (lin, quad)
    }

    /// The smallest residual magnitude (arcsec) along unit direction `u` (one entry per
    /// angle) at which the modelled cost reaches the budget; `None` if it stays inside up to
    /// [`MAX_ARCSEC`]. The cost need not grow monotonically (linear and quadratic parts may
    /// cancel), so the range is first scanned on a fine geometric grid ([`SCAN_STEPS`]
    /// steps), then the first crossing bisected to 1e-6 relative. Each step asks only whether
    /// the largest cost over the run reaches the budget, so it reads only the instants that
    /// can (bounded by ρ|l| + ρ²|q|); the answer is that of every instant's, bit for bit.
    pub(crate) fn tolerance_along(&self, budget: &Budget, u: &[f64]) -> Option<f64> {
        let slots = self.slots(budget);
        // A final_ budget reads the last instant only.
        let from = if budget.final_only {
            self.n_t.saturating_sub(1)
        } else {
            0
        };
        let coef = self.along(u, &slots, from);
        let reach = Reach::new(budget, &coef, slots.len());
        let mut lo = 0.0;
        let mut hi = None;
        for (s, &rho) in reach.grid.iter().enumerate() {
            if reach.reaches(s, rho) {
                hi = Some((s, rho));
                break;
            }
            lo = rho;
        }
        let (s, mut hi) = hi?;
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            // Below the grid point `s`, so the instants that can reach the budget there
            // are all that can at `mid`.
            if reach.reaches(s, mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }

    /// The directions searched for the worst case (unit vectors): ± each axis, the direction
    /// of the linear response a of the budgeted quantity at the instant where it is largest
    /// (and of north and east for `horiz`), the eigenvectors of B at the end, and
    /// [`RANDOM_DIRECTIONS`] pseudo-random ones.
    fn directions(&self, budget: &Budget) -> Vec<Vec<f64>> {
        let n = self.n;
        let mut out = Vec::new();
        let push = |v: Vec<f64>, out: &mut Vec<Vec<f64>>| {
            let norm = sqrt(v.iter().map(|x| x * x).sum::<f64>());
            if norm > 0.0 && norm.is_finite() {
                out.push(v.iter().map(|x| x / norm).collect());
                out.push(v.iter().map(|x| -x / norm).collect());
            }
        };
        for i in 0..n {
            let mut v = vec![0.0; n];
            v[i] = 1.0;
            push(v, &mut out);
        }
        for s in self.slots(budget) {
            let peak = match &self.peak_a {
                Some(p) => Some(p[s * n..(s + 1) * n].to_vec()),
                None => {
                    let norm = |t: &usize| norm2(self.a_at(*t, s));
                    (0..self.n_t)
                        .max_by(|x, y| norm(x).total_cmp(&norm(y)))
                        .map(|t| self.a_at(t, s).to_vec())
                }
            };
            if let Some(v) = peak {
                push(v, &mut out);
            }
            if let Some(t) = self.n_t.checked_sub(1) {
                let b = self.b_at(t, s);
                let m = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| b.get(i, j));
                let eig = m.symmetric_eigen();
                for c in eig.eigenvectors.column_iter() {
                    push(c.iter().copied().collect(), &mut out);
                }
            }
        }
        let mut rng = Stream::new(0x746f6c6572616e63, 0);
        for _ in 0..RANDOM_DIRECTIONS {
            push((0..n).map(|_| rng.normal()).collect(), &mut out);
        }
        out
    }

    /// The worst direction: the smallest `Self::tolerance_along` over the searched directions,
    /// with its direction; `None` if no searched direction reaches the budget.
    pub fn worst(&self, budget: &Budget) -> Option<(f64, Vec<f64>)> {
        self.directions(budget)
            .into_iter()
            .filter_map(|u| self.tolerance_along(budget, &u).map(|t| (t, u)))
            .min_by(|x, y| x.0.total_cmp(&y.0))
    }
}

/// The steps of [`Response::tolerance_along`]'s scan from 0.01″ to [`MAX_ARCSEC`].
pub(crate) const SCAN_STEPS: usize = 200;

/// The residual of step `s` of the scan, arcsec: geometric from 0.01″ to [`MAX_ARCSEC`].
fn scan_rho(s: usize) -> f64 {
    0.01 * exp(ln(MAX_ARCSEC / 0.01) * s as f64 / SCAN_STEPS as f64)
}

/// Whether the modelled cost along one direction reaches the budget at ρ (the largest cost
/// of the instants, or the last instant's for a `final_` budget, ≥ the limit), asked step by
/// step of the scan. An instant's cost at ρ, |Σ (lⱼρ + qⱼρ²) eⱼ| over the budget's
/// quantities, is at most ρ|l| + ρ²|q| (the triangle inequality), which grows with ρ: an
/// instant whose bound stays below the limit up to ρ cannot reach it there, so each step
/// reads only the instants whose bound has reached the limit by its grid point (found once,
/// in the order of the first such point). The bound is taken with a margin of 1e-9 relative,
/// far above the few ulp by which the computed cost and bound can differ from the exact
/// ones, so the answer is that of all instants, bit for bit (for a `final_` budget, or a
/// limit that is no positive number, all are read).
struct Reach<'a> {
    budget: &'a Budget,
    /// (a·u, uᵀBu) per instant and quantity ([`Response::along`]).
    coef: &'a [(f64, f64)],
    /// The budget's quantities per instant.
    m: usize,
    /// The instants by the first scan step at which their bound reaches the limit (none
    /// that never does), and that step of each.
    order: Vec<usize>,
    first: Vec<usize>,
    /// Whether every instant is read each time.
    all: bool,
    /// The residual of each scan step, arcsec ([`scan_rho`]).
    grid: Vec<f64>,
}

impl<'a> Reach<'a> {
    fn new(budget: &'a Budget, coef: &'a [(f64, f64)], m: usize) -> Self {
        let all = budget.final_only || budget.limit.is_nan() || budget.limit <= 0.0;
        let grid: Vec<f64> = (0..=SCAN_STEPS).map(scan_rho).collect();
        let mut first = Vec::new();
        let mut order = Vec::new();
        if !all {
            let limit = budget.limit / (1.0 + 1e-9);
            for c in coef.chunks_exact(m) {
                let (l2, q2) = c
                    .iter()
                    .fold((0.0, 0.0), |(l, q), (a, b)| (l + a * a, q + b * b));
                let (l, q) = (sqrt(l2), sqrt(q2));
                let bound = |rho: f64| l * rho + q * rho * rho;
                // The first grid point where the bound reaches the limit (SCAN_STEPS + 1:
                // none; a NaN bound never does, as a NaN cost never counts).
                let k = grid.partition_point(|&rho| {
                    let b = bound(rho);
                    b.is_nan() || b < limit
                });
                first.push(k);
            }
            order = (0..first.len()).collect();
            order.sort_by_key(|&t| first[t]);
        }
        Self {
            budget,
            coef,
            m,
            order,
            first,
            all,
            grid,
        }
    }

    /// Whether the cost at `rho` reaches the limit, `rho` at most scan step `s`'s residual.
    fn reaches(&self, s: usize, rho: f64) -> bool {
        let (budget, m) = (self.budget, self.m);
        let cost = |c: &[(f64, f64)]| budget.of(|j| c[j].0 * rho + c[j].1 * rho * rho);
        if self.all {
            let mut per_instant = self.coef.chunks_exact(m);
            let c = if budget.final_only {
                per_instant.next_back().map_or(f64::NAN, cost)
            } else {
                per_instant.map(cost).fold(0.0, f64::max)
            };
            return c >= budget.limit;
        }
        self.order
            .iter()
            .take_while(|&&t| self.first[t] <= s)
            .any(|&t| cost(&self.coef[t * m..(t + 1) * m]) >= budget.limit)
    }
}

/// One angle's tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleTolerance {
    /// Index into the angles ([`angles`]).
    pub angle: usize,
    /// The largest residual magnitude inside the budget, arcsec (`None`: inside up to
    /// [`MAX_ARCSEC`]).
    pub tolerance_arcsec: Option<f64>,
    /// The sign of the residual that reaches the budget first (+1 or −1).
    pub sign: f64,
}

/// Each angle's tolerance from the response.
pub fn per_angle(resp: &Response, budget: &Budget) -> Vec<AngleTolerance> {
    let n = resp.n_angles();
    (0..n)
        .map(|i| {
            let mut best = AngleTolerance {
                angle: i,
                tolerance_arcsec: None,
                sign: 1.0,
            };
            for sign in [1.0, -1.0] {
                let mut u = vec![0.0; n];
                u[i] = sign;
                if let Some(t) = resp.tolerance_along(budget, &u) {
                    if best.tolerance_arcsec.is_none_or(|b| t < b) {
                        best.tolerance_arcsec = Some(t);
                        best.sign = sign;
                    }
                }
            }
            best
        })
        .collect()
}

/// An error series: the 12 quantities of [`QUANTITIES`] at each logged instant; `None` if
/// the work was asked to stop.
pub type Series = Option<Vec<[f64; N_QUANTITIES]>>;

/// What a job of [`analyse`] returns: a stretch of one probe's prediction (the values the
/// budget reads, and the prediction to resume), or a confirmation's [`Cost`]. Opaque: the
/// callers only carry it from their threads back to [`analyse`].
#[derive(Clone, Debug)]
pub struct Job(JobKind);

#[derive(Clone, Debug)]
enum JobKind {
    /// A probe's prediction after a stretch, and the budget's quantities at its instants
    /// (`[t·m + j]`).
    Stretch {
        run: Box<PredictionRun>,
        values: Vec<f64>,
    },
    /// A confirmation's cost; `None` where there is nothing to confirm.
    Cost(Option<f64>),
}

/// What a job of [`analyse`] returns ([`Job`]); `None` if the work was asked to stop.
pub type Values = Option<Job>;

/// Runs job `i` of `n` for every `i` and returns the results in order: sequentially, or on
/// threads (the CLI and Python pass a parallel one; the results do not depend on it). The
/// jobs return, by default, a [`Series`] (`sins_core::budget`), or [`Values`] ([`analyse`]).
pub(crate) type MapJobs<'a, T = Vec<[f64; N_QUANTITIES]>> =
    &'a dyn Fn(usize, &(dyn Fn(usize) -> Option<T> + Sync)) -> Vec<Option<T>>;

/// The logged instants of the probes and confirmations, Hz: the model's own grid
/// (`crate::analytic::GRID_S`), fine enough for the table-rate ripple (60 samples a turn at
/// 6°/s).
pub const LOG_RATE_HZ: f64 = 1.0;

/// A tolerance beside its confirming simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Confirmed {
    /// The residual vector at the tolerance, arcsec (order of [`Tolerances::probed`]);
    /// `None` where the budget is not reached up to [`MAX_ARCSEC`].
    pub residual_arcsec: Option<Vec<f64>>,
    /// Its magnitude, arcsec.
    pub tolerance_arcsec: Option<f64>,
    /// The simulated cost at that residual, in the budget's unit.
    pub simulated: Option<f64>,
}

/// The tolerances of one scenario and budget.
#[derive(Clone, Debug, PartialEq)]
pub struct Tolerances {
    /// The budget.
    pub budget: Budget,
    /// The angles probed ([`angles`] of the scenario), in the order of the residual vectors.
    pub probed: &'static [Angle],
    /// Per angle (order of [`Self::probed`]).
    pub angles: Vec<Confirmed>,
    /// In the worst direction searched.
    pub worst: Confirmed,
    /// The prediction's largest angle with a perfect calibration, rad (see
    /// [`crate::analytic::largest_predicted_angle_rad`]): past
    /// [`crate::analytic::LINEAR_LIMIT_RAD`] the tolerances are outside the model's regime.
    pub baseline_largest_angle_rad: f64,
}

/// One reported row: an angle (or the worst direction) and its confirmed tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct ToleranceRow {
    /// A short label (`g-s α`, `worst direction`).
    pub label: &'static str,
    /// The scenario key and element (`nav.calibration.residual_gs_arcsec[0]`), or `all` for
    /// the worst direction.
    pub key: String,
    /// The sign of the residual that reaches the budget first (+1, −1); `None` where it is
    /// not reached, and for the worst direction.
    pub sign: Option<f64>,
    /// The tolerance with its confirming simulation.
    pub confirmed: Confirmed,
}

impl Tolerances {
    /// The rows the CLI and Python report: each angle in the order of [`Self::probed`],
    /// then the worst direction.
    pub fn rows(&self) -> Vec<ToleranceRow> {
        let mut out: Vec<ToleranceRow> = self
            .angles
            .iter()
            .zip(self.probed)
            .enumerate()
            .map(|(i, (c, angle))| ToleranceRow {
                label: angle.label,
                key: angle.key(),
                sign: c
                    .residual_arcsec
                    .as_ref()
                    .map(|r| if r[i] < 0.0 { -1.0 } else { 1.0 }),
                confirmed: c.clone(),
            })
            .collect();
        out.push(ToleranceRow {
            label: "worst direction",
            key: "all".into(),
            sign: None,
            confirmed: self.worst.clone(),
        });
        out
    }
}

/// The logged instants each probe's prediction runs on its job before the probes' values
/// are folded: the memory of the probes' values is STRETCH × probes × the budget's
/// quantities, whatever the run's length (0.5 MiB for 120 probes of `horiz`), and the jobs
/// are long enough (STRETCH seconds of the run) for their hand-over to cost nothing.
const STRETCH: usize = 512;

/// The probes predicted over one truth on one job ([`PredictionRun`]). One: sharing the
/// truth among 4 probes saved no measurable CPU (farm-bench, `static` 600 s: 0.996×; the
/// models, not the truth, are the cost), and one probe a job keeps every core busy.
const PROBES_PER_JOB: usize = 1;

/// Steps the predictions of the probes `pr` side by side, [`PROBES_PER_JOB`] of them over
/// one truth on each job, for a stretch of [`STRETCH`] instants at a time, and gives `each`
/// every logged instant in order: the values of the budget's quantities for every probe,
/// `[p·m + j]`. `None` if `stop` asked to stop. The values are, bit for bit, those of
/// [`crate::lockstep::predict`] of each probe.
fn probes_side_by_side(
    cfg: &SimConfig,
    pr: &[Vec<f64>],
    budget: &Budget,
    map: MapJobs<'_, Job>,
    stop: &(dyn Fn() -> bool + Sync),
    each: &mut dyn FnMut(&[f64]),
) -> Option<()> {
    let quantities = budget.quantities();
    let m = quantities.len();
    let cfgs: Vec<SimConfig> = pr.iter().map(|r| with_residuals(cfg, r)).collect();
    let mut runs: Vec<PredictionRun> = cfgs
        .chunks(PROBES_PER_JOB)
        .map(|group| {
            let group: Vec<&SimConfig> = group.iter().collect();
            PredictionRun::new(&group, LOG_RATE_HZ)
        })
        .collect();
    drop(cfgs);
    let mut x = vec![0.0; pr.len() * m];
    loop {
        let out = map(runs.len(), &|i| {
            let mut run = runs[i].clone();
            // The group's values in its models' order at each instant: `[(t·g + k)·m + j]`.
            let mut values = Vec::with_capacity(STRETCH * PROBES_PER_JOB * m);
            let mut sink = |_: usize, p: &crate::analytic::PredictionSample| {
                values.extend(quantities.iter().map(|&k| p.mean[k]));
            };
            run.advance(STRETCH, &mut sink, stop).ok()?;
            Some(Job(JobKind::Stretch {
                run: Box::new(run),
                values,
            }))
        });
        let mut stretch = Vec::with_capacity(runs.len());
        for (slot, job) in runs.iter_mut().zip(out) {
            let JobKind::Stretch { run, values } = job?.0 else {
                return None;
            };
            *slot = *run;
            stretch.push(values);
        }
        // Every group runs on one clock: the same instants in every stretch.
        let group = |g: usize| PROBES_PER_JOB.min(pr.len() - g * PROBES_PER_JOB);
        let n_t = stretch.first().map_or(0, Vec::len) / (group(0) * m);
        for t in 0..n_t {
            for (g, v) in stretch.iter().enumerate() {
                let size = group(g) * m;
                let at = g * PROBES_PER_JOB * m;
                x[at..at + size].copy_from_slice(&v[t * size..(t + 1) * size]);
            }
            each(&x);
        }
        if n_t == 0 || runs.iter().all(PredictionRun::is_over) {
            return Some(());
        }
    }
}

/// The quadratic form of one instant from the probes' values there (`x[p·m + j]`, as
/// [`probes_side_by_side`] gives them), as [`Response::new`] builds each instant: the
/// same a and B, bit for bit. `peak` is the peak linear response for the directions.
fn response_at(budget: &Budget, probes: usize, x: &[f64], peak: Option<Vec<f64>>) -> Response {
    let m = budget.quantities().len();
    Response::build(
        probes,
        budget.quantities(),
        budget.final_only,
        1,
        |p, _, s| x[p * m + s],
        peak,
    )
}

/// What one pass over the probes gives: the peak linear response of the run (`[s·n +
/// i]`, folded instant by instant: the latest instant of largest |a|, as `max_by` takes it)
/// and the probes' values at the last instant.
struct FirstPass {
    peak: Vec<f64>,
    last: Vec<f64>,
}

/// The pass that finds [`FirstPass`].
fn first_pass(
    cfg: &SimConfig,
    pr: &[Vec<f64>],
    budget: &Budget,
    map: MapJobs<'_, Job>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<FirstPass> {
    let n = pr.first().map_or(0, Vec::len);
    let m = budget.quantities().len();
    let h = PROBE_ARCSEC;
    let mut best: Vec<Option<(f64, Vec<f64>)>> = vec![None; m];
    let mut last = Vec::new();
    probes_side_by_side(cfg, pr, budget, map, stop, &mut |x| {
        for (s, b) in best.iter_mut().enumerate() {
            let a: Vec<f64> = (0..n)
                .map(|i| linear(x[(1 + 2 * i) * m + s], x[(2 + 2 * i) * m + s], h))
                .collect();
            let norm = norm2(&a);
            if b.as_ref()
                .is_none_or(|(top, _)| norm.total_cmp(top) != core::cmp::Ordering::Less)
            {
                *b = Some((norm, a));
            }
        }
        last.clear();
        last.extend_from_slice(x);
    })?;
    let mut peak = Vec::with_capacity(m * n);
    for b in best {
        peak.extend(b?.1);
    }
    Some(FirstPass { peak, last })
}

/// The search of [`Response::tolerance_along`] along one direction, folded instant by
/// instant: the same answer, bit for bit, from a few numbers instead of every instant's.
///
/// The scan asks at each grid point ρ_s whether any instant's cost reaches the budget, so
/// its first such point is the smallest over the instants of each one's own first point
/// (`best`). The bisection then asks the same of points inside (ρ_{s−1}, ρ_s]; an instant
/// whose answer, over the points a bisection can ask (grid points and mid-points, ≥ 5e-7
/// apart relatively), is "no" up to some point and "yes" from there on (an up-set) adds to
/// the answers only the points from its own bisection's result on; so the bisection over all
/// instants ends at the smallest of those results (`walk`), among the instants whose own
/// first grid point is `best`, as long as every instant is an up-set on [0, ρ_best]. Each
/// instant is checked to be one ([`certified`]); one that is not is kept whole (`kept`, its
/// 2m coefficients) and asked at the end beside the others. Kept instants are those whose
/// cost, linear and quadratic parts of opposite sign, turns down near the budget inside the
/// range searched; they are few, and none on the scenarios measured.
#[derive(Clone, Debug)]
struct Search {
    /// The first scan step any instant reaches; `SCAN_STEPS + 1`: none yet.
    best: usize,
    /// The smallest bisection result at `best` of the up-set instants whose first step it
    /// is (∞: none).
    walk: f64,
    /// The instants kept whole: (a·u, uᵀBu) of each of the budget's quantities.
    kept: Vec<(f64, f64)>,
}

/// The scan's grid and the budget, shared by every direction's [`Search`].
struct Scan<'a> {
    budget: &'a Budget,
    m: usize,
    grid: Vec<f64>,
    /// The limit with the margin of [`Reach`]'s bound.
    limit: f64,
}

impl<'a> Scan<'a> {
    fn new(budget: &'a Budget) -> Self {
        Self {
            budget,
            m: budget.quantities().len(),
            grid: (0..=SCAN_STEPS).map(scan_rho).collect(),
            limit: budget.limit / (1.0 + 1e-9),
        }
    }

    /// Whether one instant's cost at `rho` reaches the budget: the cost of
    /// [`Reach::reaches`], NaN never reaching it.
    #[inline]
    fn reaches(&self, c: &[(f64, f64)], rho: f64) -> bool {
        self.budget.of(|j| c[j].0 * rho + c[j].1 * rho * rho) >= self.budget.limit
    }

    /// ρ|l| + ρ²|q|, at least the cost at ρ ([`Reach`]).
    fn bound(c: &[(f64, f64)]) -> (f64, f64) {
        let (l2, q2) = c
            .iter()
            .fold((0.0, 0.0), |(l, q), (a, b)| (l + a * a, q + b * b));
        (sqrt(l2), sqrt(q2))
    }

    /// The bisection of [`Response::tolerance_along`] in scan step `s`'s interval, asking
    /// `reaches`.
    fn bisect(&self, s: usize, reaches: impl Fn(f64) -> bool) -> f64 {
        let mut lo = if s == 0 { 0.0 } else { self.grid[s - 1] };
        let mut hi = self.grid[s];
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            if reaches(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Whether the instant `c`'s answers are an up-set on [0, `r`] (see [`Search`]). Each
    /// quantity's cost g(ρ) = lρ + qρ²: with l and q of one sign, |g| computed never
    /// decreases as ρ grows (every rounding is monotone); of opposite signs, |g| grows up
    /// to its peak at ρ_p = |l|/(2|q|), falls to 0 at ρ₀ = 2ρ_p and grows after. Up to
    /// ρ_p(1 − 10⁻³) its slope is at least 10⁻³|l|, so between two points 5e-7 apart it
    /// grows by ~5e-10|l|ρ, far more than the ~1e-15|l|ρ of its rounding; after ρ₀ it
    /// grows faster still. So the instant is an up-set if every quantity is of one sign or
    /// before its peak up to `r`; or else if its largest cost up to z = min(max ρ₀, r),
    /// bounded from each quantity's largest |g| there (the peak |l|²/(4|q|) or an end),
    /// stays below the budget (by 1e-6 relative, far above the rounding), after which every
    /// quantity grows.
    fn certified(&self, c: &[(f64, f64)], r: f64) -> bool {
        let one_sign = |l: f64, q: f64| (l >= 0.0 && q >= 0.0) || (l <= 0.0 && q <= 0.0);
        let rising = |l: f64, q: f64| r <= l.abs() / (2.0 * q.abs()) * (1.0 - 1e-3);
        let mut z: Option<f64> = None;
        for &(l, q) in c {
            if !(l.is_finite() && q.is_finite()) {
                return false;
            }
            if !(one_sign(l, q) || rising(l, q)) {
                let rho0 = l.abs() / q.abs();
                z = Some(z.map_or(rho0, |z| z.max(rho0)));
            }
        }
        let Some(z) = z else {
            return true;
        };
        let z = z.min(r);
        let mut sum = 0.0;
        for &(l, q) in c {
            let (a, b) = (l.abs(), q.abs());
            let reach = a * z + b * z * z;
            let largest = if one_sign(l, q) || rising(l, q) {
                reach
            } else {
                let end = (a * z - b * z * z).abs();
                if a / (2.0 * b) <= z {
                    end.max(a * a / (4.0 * b))
                } else {
                    end
                }
            };
            let largest = largest * (1.0 + 1e-9) + 1e-12 * reach;
            sum += largest * largest;
        }
        sqrt(sum) * (1.0 + 1e-6) < self.budget.limit
    }
}

impl Search {
    fn new() -> Self {
        Self {
            best: SCAN_STEPS + 1,
            walk: f64::INFINITY,
            kept: Vec::new(),
        }
    }

    /// Takes one instant: (a·u, uᵀBu) of each of the budget's quantities there.
    fn push(&mut self, scan: &Scan<'_>, c: &[(f64, f64)]) {
        if c.iter().any(|(l, q)| l.is_nan() || q.is_nan()) {
            // Its cost is NaN at every ρ > 0, which never reaches the budget.
            return;
        }
        let top = self.best.min(SCAN_STEPS);
        let (bl, bq) = Scan::bound(c);
        let bound = |rho: f64| bl * rho + bq * rho * rho;
        let below = |rho: f64| {
            let b = bound(rho);
            b.is_nan() || b < scan.limit
        };
        if below(scan.grid[top]) {
            // Below the budget at every point up to the step that counts.
            return;
        }
        let first = scan.grid[..=top].partition_point(|&rho| below(rho));
        // An up-set up to the step that counts is one up to any step below it: its first
        // step reached is then found by bisecting the grid.
        let (reached, up_set) = if scan.certified(c, scan.grid[top]) {
            if !scan.reaches(c, scan.grid[top]) {
                return;
            }
            let k = first + scan.grid[first..top].partition_point(|&rho| !scan.reaches(c, rho));
            (Some(k), true)
        } else {
            let reached = (first..=top).find(|&s| scan.reaches(c, scan.grid[s]));
            let r = scan.grid[reached.unwrap_or(top)];
            (reached, scan.certified(c, r))
        };
        if let Some(s) = reached {
            if s < self.best {
                self.best = s;
                self.walk = f64::INFINITY;
                let keep = scan.grid[s];
                let m = scan.m;
                let mut kept = Vec::with_capacity(self.kept.len());
                for k in self.kept.chunks_exact(m) {
                    let (bl, bq) = Scan::bound(k);
                    let b = bl * keep + bq * keep * keep;
                    if b >= scan.limit || b.is_nan() {
                        kept.extend_from_slice(k);
                    }
                }
                self.kept = kept;
            }
            if up_set {
                // An up-set that does not reach the budget at `walk` (a point a bisection
                // asks, or the step's end) reaches it at none below: its own bisection
                // would end above `walk`.
                if self.walk.is_finite() && !scan.reaches(c, self.walk) {
                    return;
                }
                let w = scan.bisect(s, |rho| scan.reaches(c, rho));
                self.walk = self.walk.min(w);
                return;
            }
        } else if up_set {
            // No at every point up to `r`, where the step that counts ends.
            return;
        }
        self.kept.extend_from_slice(c);
    }

    /// The tolerance along the direction: [`Response::tolerance_along`] over every instant
    /// taken.
    fn tolerance(&self, scan: &Scan<'_>) -> Option<f64> {
        if self.best > SCAN_STEPS {
            return None;
        }
        let walk = self.walk;
        Some(scan.bisect(self.best, |rho| {
            rho >= walk || self.kept.chunks_exact(scan.m).any(|c| scan.reaches(c, rho))
        }))
    }
}

/// The per-angle tolerances and the worst direction with its residual magnitude.
type Found = (Vec<AngleTolerance>, Option<(f64, Vec<f64>)>);

/// The per-angle tolerances and the worst direction of a budget over the run, from a
/// second pass over the probes: the directions of [`per_angle`] and of
/// [`Response::worst`] (known from the first pass: `dirs` the response of the last
/// instant with the run's peak linear response), each searched by a [`Search`] folded
/// instant by instant. The answers of [`per_angle`] and [`Response::worst`] over the
/// response of every instant, bit for bit.
fn over_the_run(
    cfg: &SimConfig,
    pr: &[Vec<f64>],
    budget: &Budget,
    dirs: &Response,
    map: MapJobs<'_, Job>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Found> {
    let n = dirs.n_angles();
    let mut directions: Vec<Vec<f64>> = Vec::new();
    for i in 0..n {
        for sign in [1.0, -1.0] {
            let mut u = vec![0.0; n];
            u[i] = sign;
            directions.push(u);
        }
    }
    directions.extend(dirs.directions(budget));
    let scan = Scan::new(budget);
    let slots = dirs.slots(budget);
    let packed_at = packed_index(n);
    let mut searches = vec![Search::new(); directions.len()];
    let mut c = vec![(0.0, 0.0); slots.len()];
    probes_side_by_side(cfg, pr, budget, map, stop, &mut |x| {
        let r = response_at(budget, pr.len(), x, None);
        for (u, search) in directions.iter().zip(searches.iter_mut()) {
            for (cj, &s) in c.iter_mut().zip(&slots) {
                *cj = r.along_at(0, s, u, &packed_at);
            }
            search.push(&scan, &c);
        }
    })?;
    let found: Vec<Option<f64>> = searches.iter().map(|s| s.tolerance(&scan)).collect();
    let per_angle = (0..n)
        .map(|i| {
            let mut best = AngleTolerance {
                angle: i,
                tolerance_arcsec: None,
                sign: 1.0,
            };
            for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
                if let Some(t) = found[2 * i + k] {
                    if best.tolerance_arcsec.is_none_or(|b| t < b) {
                        best.tolerance_arcsec = Some(t);
                        best.sign = sign;
                    }
                }
            }
            best
        })
        .collect();
    let worst = directions
        .into_iter()
        .zip(found)
        .skip(2 * n)
        .filter_map(|(u, t)| t.map(|t| (t, u)))
        .min_by(|x, y| x.0.total_cmp(&y.0));
    Some((per_angle, worst))
}

/// The simulated cost of residual `r` ([`Cost`]): the run with it beside the perfectly
/// calibrated run, over one truth (the same seed, so the same sensor noise), as one value.
fn simulated_cost(
    cfg: &SimConfig,
    r: &[f64],
    budget: &Budget,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<f64> {
    let with = with_residuals(cfg, r);
    let without = with_residuals(cfg, &[]);
    let mut cost = Cost::new(budget);
    let mut sink = |a: &crate::sim::Sample, b: &crate::sim::Sample| {
        cost.push(&a.errors.values, &b.errors.values);
    };
    crate::lockstep::run_pair(&with, &without, LOG_RATE_HZ, &mut sink, stop).ok()?;
    Some(cost.value())
}

/// The tolerances of `cfg` (a physical-mode scenario; see [`check`]) for `budget`, one per
/// angle of [`angles`]`(cfg)` and the worst direction: the `probe_count` probes predicted
/// and the tolerances confirmed by simulation, each set through `map` (whose order of work
/// does not matter: every job is independent and the results are taken in job order).
///
/// The memory does not grow with the run. The probes are predicted side by side, a stretch
/// of `STRETCH` instants at a time, and only what the budget reads is kept of them: a
/// first pass finds the directions known only at the end (the linear response at its peak,
/// B at the last instant), which is all a `final_` budget needs; for a budget over the run, a
/// second pass folds the search along every direction instant by instant (`Search`). A
/// confirmation keeps one number ([`Cost`]). The answers are, bit for bit, those of
/// [`per_angle`] and [`Response::worst`] over the full series. `None` if `stop` asked to
/// stop.
pub fn analyse(
    cfg: &SimConfig,
    budget: &Budget,
    map: MapJobs<'_, Job>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Tolerances> {
    let probed = angles(cfg);
    let n = probed.len();
    let pr = probes_for(n);
    let first = first_pass(cfg, &pr, budget, map, stop)?;
    let last = response_at(budget, pr.len(), &first.last, Some(first.peak));
    let (per_angle, worst) = if budget.final_only {
        (per_angle(&last, budget), last.worst(budget))
    } else {
        over_the_run(cfg, &pr, budget, &last, map, stop)?
    };
    drop(last);
    let base = crate::lockstep::predict(
        &with_residuals(cfg, &[]),
        LOG_RATE_HZ,
        &mut crate::analytic::NullPredictionSink,
        stop,
    )
    .ok()?;
    let mut points: Vec<Option<Vec<f64>>> = per_angle
        .iter()
        .map(|t| {
            t.tolerance_arcsec.map(|m| {
                let mut r = vec![0.0; n];
                r[t.angle] = t.sign * m;
                r
            })
        })
        .collect();
    points.push(worst.map(|(m, u)| u.iter().map(|x| x * m).collect()));
    let sims = map(points.len(), &|i| {
        let cost = match &points[i] {
            Some(r) => Some(simulated_cost(cfg, r, budget, stop)?),
            None => None,
        };
        Some(Job(JobKind::Cost(cost)))
    });
    let mut rows = Vec::with_capacity(points.len());
    for (p, s) in points.iter().zip(sims) {
        let JobKind::Cost(s) = s?.0 else {
            return None;
        };
        rows.push(Confirmed {
            residual_arcsec: p.clone(),
            tolerance_arcsec: p
                .as_ref()
                .map(|r| sqrt(r.iter().map(|x| x * x).sum::<f64>())),
            simulated: p.as_ref().and(s),
        });
    }
    let worst = rows.pop().unwrap_or(Confirmed {
        residual_arcsec: None,
        tolerance_arcsec: None,
        simulated: None,
    });
    Some(Tolerances {
        budget: budget.clone(),
        probed,
        angles: rows,
        worst,
        baseline_largest_angle_rad: base.largest_angle_rad(),
    })
}

/// Runs the jobs one after the other.
pub fn sequential<T>(n: usize, f: &(dyn Fn(usize) -> Option<T> + Sync)) -> Vec<Option<T>> {
    (0..n).map(f).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_packed_triangle_holds_each_entry_of_a_symmetric_matrix_once() {
        for n in 1..8 {
            let packed = n * (n + 1) / 2;
            let mut seen = vec![false; packed];
            for i in 0..n {
                for j in i..n {
                    let k = tri(n, i, j);
                    assert!(k < packed && !seen[k], "n {n}: ({i}, {j}) at {k}");
                    seen[k] = true;
                }
            }
            assert!(seen.iter().all(|&x| x), "n {n}: every slot used");
            let upper: Vec<f64> = (0..packed).map(|k| k as f64).collect();
            let m = Symmetric { n, upper: &upper };
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(m.get(i, j), m.get(j, i));
                    assert_eq!(m.get(i, j), tri(n, i.min(j), i.max(j)) as f64);
                }
            }
        }
    }

    #[test]
    fn budgets_parse_and_refuse_with_the_key_the_value_and_what_is_allowed() {
        let b = Budget::parse("heading_err_deg=0.05").unwrap();
        assert_eq!((b.quantity, b.final_only, b.limit), (2, false, 0.05));
        let f = Budget::parse("final_horiz_err_m = 100").unwrap();
        assert!(f.final_only && QUANTITIES[f.quantity].0 == "horiz");
        for (bad, want) in [
            ("heading_err_dg=1", "unknown quantity"),
            ("rms_heading_err_deg=1", "has no maximum"),
            ("time_of_max_heading_err_s=1", "has no maximum"),
            ("heading_err_deg=0", "finite bound > 0"),
            ("heading_err_deg=nan", "finite bound > 0"),
            ("heading_err_deg=abc", "not a number"),
            ("heading_err_deg", "not KEY=VALUE"),
        ] {
            let e = Budget::parse(bad).unwrap_err();
            assert!(e.contains(want), "{bad}: {e}");
            assert!(
                e.contains("allowed") || e.contains("expected"),
                "{bad}: {e}"
            );
        }
    }

    /// A synthetic quadratic response of all 12 quantities, distinct per quantity, whose
    /// linear part turns with time (so |a| peaks before the end, in another direction than
    /// at the end): c_k(t; r) = Σᵢ sin(0.3(k+1)(i+1) + 0.7t)·rᵢ + (t/10)(r₁² + (k+1)r₀r₂/3)/10⁴,
    /// at instants t = 0..=10, for every probe of 10 angles.
    /// The directions the search tests run along: ± every axis of the `n` angles, then 300
    /// random unit vectors (a fixed seed, so a failure is reproducible).
    fn test_directions(n: usize) -> Vec<Vec<f64>> {
        let mut rng = Stream::new(7, 0);
        let mut dirs: Vec<Vec<f64>> = (0..n)
            .flat_map(|i| {
                [1.0, -1.0].map(|s| {
                    let mut v = vec![0.0; n];
                    v[i] = s;
                    v
                })
            })
            .collect();
        for _ in 0..300 {
            let v: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let norm = sqrt(norm2(&v));
            dirs.push(v.iter().map(|x| x / norm).collect());
        }
        dirs
    }

    fn synthetic_series() -> Vec<Vec<[f64; N_QUANTITIES]>> {
        probes()
            .iter()
            .map(|r| {
                (0..=10)
                    .map(|t| {
                        let t = t as f64;
                        core::array::from_fn(|k| {
                            let lin: f64 = r
                                .iter()
                                .enumerate()
                                .map(|(i, x)| {
                                    (0.3 * (k + 1) as f64 * (i + 1) as f64 + 0.7 * t).sin() * x
                                })
                                .sum();
                            let quad = (t / 10.0)
                                * (r[1] * r[1] + (k + 1) as f64 * r[0] * r[2] / 3.0)
                                / 1e4;
                            lin + quad
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// (a·u, uᵀBu) along a direction through the packed triangle's index table are, bit for
    /// bit, those summed through `Symmetric::get` (the same entries in the same order).
    #[test]
    fn the_quadratic_form_along_a_direction_is_summed_as_through_get() {
        let full = Response::new(&synthetic_series());
        let n = full.n_angles();
        let slots: Vec<usize> = (0..N_QUANTITIES).collect();
        let mut rng = Stream::new(11, 0);
        for _ in 0..50 {
            let u: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
            let mut want = Vec::new();
            for t in 0..full.n_instants() {
                for &s in &slots {
                    let (a, b) = (full.a_at(t, s), full.b_at(t, s));
                    let lin: f64 = (0..n).map(|i| a[i] * u[i]).sum();
                    let quad: f64 = (0..n)
                        .map(|i| u[i] * (0..n).map(|j| b.get(i, j) * u[j]).sum::<f64>())
                        .sum();
                    want.push((lin.to_bits(), quad.to_bits()));
                }
            }
            let got: Vec<(u64, u64)> = full
                .along(&u, &slots, 0)
                .iter()
                .map(|(l, q)| (l.to_bits(), q.to_bits()))
                .collect();
            assert_eq!(got, want);
        }
    }

    /// The search of [`Response::tolerance_along`] as it was, every instant read at every
    /// step: the largest cost over the run (the last instant's for a final_ budget).
    fn tolerance_along_reading_every_instant(
        r: &Response,
        budget: &Budget,
        u: &[f64],
    ) -> Option<f64> {
        let slots = r.slots(budget);
        let from = if budget.final_only {
            r.n_t.saturating_sub(1)
        } else {
            0
        };
        let coef = r.along(u, &slots, from);
        let m = slots.len();
        let f = |rho: f64| {
            let at = |c: &[(f64, f64)]| budget.of(|j| c[j].0 * rho + c[j].1 * rho * rho);
            let mut per_instant = coef.chunks_exact(m);
            if budget.final_only {
                return per_instant.next_back().map_or(f64::NAN, at);
            }
            per_instant.map(at).fold(0.0, f64::max)
        };
        let mut lo = 0.0;
        let mut hi = None;
        for s in 0..=200 {
            let rho = 0.01 * exp(ln(MAX_ARCSEC / 0.01) * s as f64 / 200.0);
            if f(rho) >= budget.limit {
                hi = Some(rho);
                break;
            }
            lo = rho;
        }
        let mut hi = hi?;
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            if f(mid) >= budget.limit {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }

    /// The search reads only the instants whose bound ρ|l| + ρ²|q| reaches the limit, and
    /// finds the tolerance of every direction, bit for bit, that reading every instant
    /// does: over the synthetic response (its linear and quadratic parts of either sign, so
    /// they cancel along some directions), for one quantity and for horiz, over the run and
    /// final_, at limits crossed early, late and never, along the axes and 300 random
    /// directions; and with a NaN instant, which neither counts.
    #[test]
    fn the_search_reads_only_the_instants_that_can_reach_the_budget() {
        let series = synthetic_series();
        let mut with_nan = series.clone();
        with_nan[5][4][2] = f64::NAN;
        let dirs = test_directions(SINGLE_AXIS_ANGLES.len());
        let (mut found, mut missed) = (0, 0);
        for s in [&series, &with_nan] {
            let full = Response::new(s);
            for q in ["heading", "horiz", "final_heading", "final_horiz"] {
                for limit in ["0.05", "1", "30", "1000", "1e9"] {
                    let budget = Budget::parse(&format!(
                        "{q}_err_{}={limit}",
                        if q.ends_with("horiz") { "m" } else { "deg" }
                    ))
                    .unwrap();
                    for u in &dirs {
                        let want = tolerance_along_reading_every_instant(&full, &budget, u);
                        let got = full.tolerance_along(&budget, u);
                        assert_eq!(
                            got.map(f64::to_bits),
                            want.map(f64::to_bits),
                            "{q} ≤ {limit}"
                        );
                        match want {
                            Some(_) => found += 1,
                            None => missed += 1,
                        }
                    }
                }
            }
        }
        // Both kinds of answer were compared.
        assert!(
            found > 1000 && missed > 1000,
            "{found} found, {missed} missed"
        );
    }

    /// A confirmation's cost, folded instant by instant, is that of the full series: the
    /// largest (or last) |difference| of the quantity, or the length of north and east's,
    /// bit for bit; and NaN, once an instant's is, stays (a run gone wrong is not inside
    /// any budget).
    #[test]
    fn the_folded_cost_is_the_cost_of_the_full_series() {
        let series = synthetic_series();
        let (with, without) = (&series[3], &series[0]);
        let (n, e) = (
            quantity_index("north").unwrap(),
            quantity_index("east").unwrap(),
        );
        let horiz = |t: usize| {
            let (dn, de) = (with[t][n] - without[t][n], with[t][e] - without[t][e]);
            sqrt(dn * dn + de * de)
        };
        let heading = |t: usize| (with[t][2] - without[t][2]).abs();
        let max = |f: &dyn Fn(usize) -> f64| (0..with.len()).map(f).fold(0.0, f64::max);
        let last = with.len() - 1;
        let folded = |budget: &Budget, with: &[[f64; N_QUANTITIES]]| {
            let mut c = Cost::new(budget);
            with.iter().zip(without).for_each(|(a, b)| c.push(a, b));
            c.value()
        };
        for (key, want) in [
            ("heading_err_deg=1", max(&heading)),
            ("horiz_err_m=1", max(&horiz)),
            ("final_heading_err_deg=1", heading(last)),
            ("final_horiz_err_m=1", horiz(last)),
        ] {
            let budget = Budget::parse(key).unwrap();
            assert_eq!(folded(&budget, with).to_bits(), want.to_bits(), "{key}");
        }
        // The synthetic series differ between instants, so max and last are not one number.
        assert_ne!(max(&horiz), horiz(last));
        // A NaN at one instant is the cost of a budget over the run, however large the
        // instants after it.
        let mut broken = with.clone();
        broken[1][2] = f64::NAN;
        broken[last][2] = 1e9;
        assert!(folded(&Budget::parse("heading_err_deg=1").unwrap(), &broken).is_nan());
    }

    /// The scan and bisection of [`Response::tolerance_along`] over every instant of `coef`
    /// ((a·u, uᵀBu) of m quantities per instant), written out plainly: the reference of the
    /// folded [`Search`].
    fn search_every_instant(budget: &Budget, coef: &[(f64, f64)], m: usize) -> Option<f64> {
        let f = |rho: f64| {
            coef.chunks_exact(m)
                .map(|c| budget.of(|j| c[j].0 * rho + c[j].1 * rho * rho))
                .fold(0.0, f64::max)
        };
        let mut lo = 0.0;
        let mut hi = None;
        for s in 0..=SCAN_STEPS {
            let rho = scan_rho(s);
            if f(rho) >= budget.limit {
                hi = Some(rho);
                break;
            }
            lo = rho;
        }
        let mut hi = hi?;
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            if f(mid) >= budget.limit {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }

    /// `coef` through a [`Search`], instant by instant: its answer and how many instants it
    /// kept whole.
    fn folded(budget: &Budget, coef: &[(f64, f64)], m: usize) -> (Option<f64>, usize) {
        let scan = Scan::new(budget);
        let mut search = Search::new();
        for c in coef.chunks_exact(m) {
            search.push(&scan, c);
        }
        (search.tolerance(&scan), search.kept.len() / m)
    }

    /// The folded search finds, bit for bit, the tolerance of the search over every instant,
    /// along the axes and 300 random directions of the synthetic response (linear and
    /// quadratic parts of either sign, cancelling along some directions), with and without
    /// a NaN instant, for one quantity and for horiz, at limits crossed early, late and never.
    #[test]
    fn the_folded_search_finds_the_tolerance_of_every_instant() {
        let series = synthetic_series();
        let mut with_nan = series.clone();
        with_nan[5][4][2] = f64::NAN;
        let dirs = test_directions(SINGLE_AXIS_ANGLES.len());
        let (mut found, mut missed, mut kept) = (0, 0, 0);
        for s in [&series, &with_nan] {
            let full = Response::new(s);
            for (q, unit) in [("heading", "deg"), ("horiz", "m")] {
                for limit in ["0.05", "1", "30", "1000", "1e9"] {
                    let budget = Budget::parse(&format!("{q}_err_{unit}={limit}")).unwrap();
                    let slots = full.slots(&budget);
                    for u in &dirs {
                        let want = full.tolerance_along(&budget, u);
                        let coef = full.along(u, &slots, 0);
                        assert_eq!(
                            search_every_instant(&budget, &coef, slots.len()).map(f64::to_bits),
                            want.map(f64::to_bits)
                        );
                        let (got, k) = folded(&budget, &coef, slots.len());
                        assert_eq!(
                            got.map(f64::to_bits),
                            want.map(f64::to_bits),
                            "{q} ≤ {limit}"
                        );
                        kept += k;
                        match want {
                            Some(_) => found += 1,
                            None => missed += 1,
                        }
                    }
                }
            }
        }
        assert!(
            found > 1000 && missed > 1000,
            "{found} found, {missed} missed"
        );
        // Instants kept whole are rare: the fold holds a few numbers per direction.
        assert!(
            kept < found / 10,
            "{kept} instants kept over {found} searches"
        );
    }

    /// The instants a fold cannot summarise: costs whose linear and quadratic parts are of
    /// opposite signs, so that |lρ + qρ²| peaks at ρ_p = |l|/(2|q|) and falls back to zero at
    /// 2ρ_p, with the peak a hair above or below the limit (a bump the scan's grid can
    /// miss and a bisection can hit), beside instants that cross the limit in the same scan
    /// step. Such instants are kept whole, and the answer is still, bit for bit, the search
    /// over every instant; the planted cases must make the fold keep some (else they test
    /// nothing).
    #[test]
    fn bumps_near_the_budget_are_kept_and_searched_exactly() {
        let mut rng = Stream::new(23, 0);
        let mut uniform = || rng.uniform();
        let (mut kept, mut found, mut missed) = (0, 0, 0);
        for case in 0..400 {
            let budget = Budget::parse(if case % 2 == 0 {
                "heading_err_deg=1"
            } else {
                "horiz_err_m=1"
            })
            .unwrap();
            let m = budget.quantities().len();
            let mut coef = Vec::new();
            for _ in 0..20 {
                for j in 0..m {
                    // A bump at ρ_p in [0.05″, 3000″], its peak within ±1e-3 of the limit, or
                    // (one time in three) a plain rising cost crossing near ρ_p, or nothing.
                    let rho_p = 0.05 * exp(ln(3000.0 / 0.05) * uniform());
                    let peak = 1.0 + 2e-3 * (uniform() - 0.5);
                    let l = 2.0 * peak / rho_p;
                    let q = -l / (2.0 * rho_p);
                    let pair = match (uniform() * 3.0) as u32 {
                        0 => (l, q),
                        1 => (l * 0.5, q.abs() * 0.3),
                        _ => (-l, -q),
                    };
                    coef.push(if j == 0 {
                        pair
                    } else {
                        (pair.0 * 0.2, pair.1 * 0.1)
                    });
                }
            }
            let want = search_every_instant(&budget, &coef, m);
            let (got, k) = folded(&budget, &coef, m);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "case {case}");
            kept += k;
            match want {
                Some(_) => found += 1,
                None => missed += 1,
            }
        }
        // (Tolerances not found are compared in the test above.)
        assert!(
            kept > 0 && found > 100,
            "{kept} kept, {found} found, {missed} missed"
        );
    }

    #[test]
    #[should_panic(expected = "kept for a final_ budget")]
    fn a_response_kept_for_a_final_budget_bounds_no_run() {
        let f = Budget::parse("final_heading_err_deg=1").unwrap();
        let series = synthetic_series();
        let quantities = f.quantities();
        let x: Vec<f64> = series
            .iter()
            .flat_map(|s| quantities.iter().map(|&k| s.last().unwrap()[k]))
            .collect();
        let r = response_at(&f, series.len(), &x, None);
        let _ = per_angle(&r, &Budget::parse("heading_err_deg=1").unwrap());
    }

    /// A response known in closed form: c(t; r) = t·(2r₀ + r₁²/100) on the heading. The
    /// tolerance of r₀ is B/(2T) exactly; of r₁, 10√(B/T); the worst direction lies in the
    /// (r₀, r₁) plane, at ρ with max over φ of 2ρ cos φ + ρ² sin²φ/100 = B/T.
    #[test]
    fn the_quadratic_form_is_recovered_from_the_probes_and_inverted() {
        let k = 2;
        let t_end = 10.0;
        let series: Vec<Vec<[f64; N_QUANTITIES]>> = probes()
            .iter()
            .map(|r| {
                (0..=10)
                    .map(|t| {
                        let mut q = [0.0; N_QUANTITIES];
                        q[k] = t as f64 * (2.0 * r[0] + r[1] * r[1] / 100.0);
                        q
                    })
                    .collect()
            })
            .collect();
        let resp = Response::new(&series);
        let budget = Budget::parse("heading_err_deg=1000").unwrap();
        let tol = per_angle(&resp, &budget);
        let t0 = tol[0].tolerance_arcsec.unwrap();
        assert!((t0 - 1000.0 / (2.0 * t_end)).abs() < 1e-4, "{t0}");
        let t1 = tol[1].tolerance_arcsec.unwrap();
        assert!((t1 - 10.0 * sqrt(1000.0 / t_end)).abs() < 1e-4, "{t1}");
        assert_eq!(tol[2].tolerance_arcsec, None);
        let (w, _) = resp.worst(&budget).unwrap();
        // Along eᵢ the worst is at most the per-angle tolerance; the true worst is the
        // smallest ρ with max_φ(2ρ cos φ + ρ² sin²φ/100) = 100, found here by brute force.
        let worst = |rho: f64| {
            (0..=100_000)
                .map(|i| {
                    let p = i as f64 / 100_000.0 * core::f64::consts::PI;
                    2.0 * rho * p.cos() + rho * rho * p.sin().powi(2) / 100.0
                })
                .fold(f64::MIN, f64::max)
        };
        let (mut lo, mut hi) = (0.0, t0);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if worst(m) >= 100.0 {
                hi = m
            } else {
                lo = m
            }
        }
        assert!(
            w <= t0 + 1e-9 && (w - hi).abs() < 1e-3 * hi,
            "{w} against {hi}"
        );
    }
}
