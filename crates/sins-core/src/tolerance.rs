//! Calibration tolerances: for each angle of the turntable's geometry, the largest calibration
//! residual that keeps one error quantity inside a budget, and the largest residual magnitude
//! that does so in the worst direction of all the angles together.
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

use crate::errors::{quantity_index, N_QUANTITIES, QUANTITIES};
use crate::math::{exp, ln, sqrt, ARCSEC};
use crate::nav::FidelityMode;
use crate::rng::Stream;
use crate::sim::SimConfig;
use crate::turntable::AssumedGeometry;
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

/// The angles of the geometry, in the order of the residual vector: scenario key, element,
/// and a short label.
pub const ANGLES: [(&str, usize, &str); N_ANGLES] = [
    ("nav.calibration.residual_gs_arcsec", 0, "g-s α"),
    ("nav.calibration.residual_gs_arcsec", 1, "g-s β"),
    ("nav.calibration.residual_gs_arcsec", 2, "g-s γ"),
    ("nav.calibration.residual_sf_arcsec", 0, "s-f a"),
    ("nav.calibration.residual_sf_arcsec", 1, "s-f b"),
    ("nav.calibration.residual_sf_arcsec", 2, "s-f c"),
    ("nav.calibration.residual_fixed_to_body_arcsec", 0, "f-b x"),
    ("nav.calibration.residual_fixed_to_body_arcsec", 1, "f-b y"),
    ("nav.calibration.residual_fixed_to_body_arcsec", 2, "f-b z"),
    ("nav.calibration.residual_encoder_arcsec", 0, "encoder"),
];

/// Number of angles.
pub const N_ANGLES: usize = 10;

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

    /// The cost of a run's error series against the perfect calibration's, both at the same
    /// instants (every element the 12 quantities of [`QUANTITIES`]).
    pub fn cost(&self, with: &[[f64; N_QUANTITIES]], without: &[[f64; N_QUANTITIES]]) -> f64 {
        let one = |a: &[f64; N_QUANTITIES], b: &[f64; N_QUANTITIES]| self.of(|k| a[k] - b[k]);
        if self.final_only {
            return match (with.last(), without.last()) {
                (Some(a), Some(b)) => one(a, b),
                _ => f64::NAN,
            };
        }
        with.iter()
            .zip(without)
            .map(|(a, b)| one(a, b))
            .fold(0.0, |m, v| if v > m || v.is_nan() { v } else { m })
    }

    /// |cost| at one instant from the per-quantity difference `d`.
    fn of(&self, d: impl Fn(usize) -> f64) -> f64 {
        if QUANTITIES[self.quantity].0 == "horiz" {
            let (n, e) = (quantity_index("north"), quantity_index("east"));
            let (n, e) = (d(n.unwrap_or(0)), d(e.unwrap_or(0)));
            return sqrt(n * n + e * e);
        }
        d(self.quantity).abs()
    }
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

/// `cfg` with a calibrated computer whose residuals are `r` (arcsec, in the order of
/// [`ANGLES`]).
pub fn with_residuals(cfg: &SimConfig, r: &[f64; N_ANGLES]) -> SimConfig {
    let mut c = cfg.clone();
    c.turntable.assumed = AssumedGeometry::Calibrated;
    let res = &mut c.turntable.residuals;
    for k in 0..3 {
        res.tilt_gs[k] = r[k] * ARCSEC;
        res.tilt_sf[k] = r[3 + k] * ARCSEC;
        res.fixed_to_body[k] = r[6 + k] * ARCSEC;
    }
    res.encoder[0] = r[9] * ARCSEC;
    c
}

/// The residual vectors of the probes, arcsec: zero, then +h and −h on each angle, then h on
/// each pair (i < j), h = [`PROBE_ARCSEC`].
pub fn probes() -> Vec<[f64; N_ANGLES]> {
    let h = PROBE_ARCSEC;
    let mut out = vec![[0.0; N_ANGLES]];
    for i in 0..N_ANGLES {
        for s in [h, -h] {
            let mut r = [0.0; N_ANGLES];
            r[i] = s;
            out.push(r);
        }
    }
    for i in 0..N_ANGLES {
        for j in i + 1..N_ANGLES {
            let mut r = [0.0; N_ANGLES];
            r[i] = h;
            r[j] = h;
            out.push(r);
        }
    }
    out
}

/// The quadratic form of the cost, from the probes' predicted series (in the order of
/// [`probes`], every series at the same instants).
#[derive(Clone, Debug)]
pub struct Response {
    /// Per instant and quantity: the linear coefficients a (per arcsec).
    a: Vec<[[f64; N_ANGLES]; N_QUANTITIES]>,
    /// Per instant and quantity: the symmetric quadratic coefficients B (per arcsec²).
    b: Vec<[[[f64; N_ANGLES]; N_ANGLES]; N_QUANTITIES]>,
}

impl Response {
    /// From the predicted series of [`probes`] (`series[p][t][k]`).
    pub fn new(series: &[Vec<[f64; N_QUANTITIES]>]) -> Self {
        let h = PROBE_ARCSEC;
        let n_t = series.first().map_or(0, Vec::len);
        let zero = &series[0];
        let plus = |i: usize| &series[1 + 2 * i];
        let minus = |i: usize| &series[2 + 2 * i];
        let mut pair = [[0usize; N_ANGLES]; N_ANGLES];
        let mut p = 1 + 2 * N_ANGLES;
        for (i, row) in pair.iter_mut().enumerate() {
            for cell in row.iter_mut().skip(i + 1) {
                *cell = p;
                p += 1;
            }
        }
        let mut a = vec![[[0.0; N_ANGLES]; N_QUANTITIES]; n_t];
        let mut b = vec![[[[0.0; N_ANGLES]; N_ANGLES]; N_QUANTITIES]; n_t];
        for t in 0..n_t {
            for k in 0..N_QUANTITIES {
                let x0 = zero[t][k];
                for i in 0..N_ANGLES {
                    let (xp, xm) = (plus(i)[t][k], minus(i)[t][k]);
                    a[t][k][i] = (xp - xm) / (2.0 * h);
                    b[t][k][i][i] = (xp + xm - 2.0 * x0) / (2.0 * h * h);
                }
                for i in 0..N_ANGLES {
                    for j in i + 1..N_ANGLES {
                        // c(h eᵢ + h eⱼ) = h(aᵢ + aⱼ) + h²(Bᵢᵢ + Bⱼⱼ + 2Bᵢⱼ).
                        let c = series[pair[i][j]][t][k] - x0;
                        let lin = h * (a[t][k][i] + a[t][k][j]);
                        let diag = h * h * (b[t][k][i][i] + b[t][k][j][j]);
                        let bij = (c - lin - diag) / (2.0 * h * h);
                        b[t][k][i][j] = bij;
                        b[t][k][j][i] = bij;
                    }
                }
            }
        }
        Self { a, b }
    }

    /// Along the unit direction `u`: per instant and quantity, (a·u, uᵀBu).
    fn along(&self, u: &[f64; N_ANGLES]) -> Vec<[(f64, f64); N_QUANTITIES]> {
        self.a
            .iter()
            .zip(&self.b)
            .map(|(a, b)| {
                core::array::from_fn(|k| {
                    let lin: f64 = (0..N_ANGLES).map(|i| a[k][i] * u[i]).sum();
                    let quad: f64 = (0..N_ANGLES)
                        .map(|i| u[i] * (0..N_ANGLES).map(|j| b[k][i][j] * u[j]).sum::<f64>())
                        .sum();
                    (lin, quad)
                })
            })
            .collect()
    }

    /// The modelled cost of residual ρ·u (ρ arcsec) from [`Self::along`]'s coefficients.
    fn cost_along(budget: &Budget, coef: &[[(f64, f64); N_QUANTITIES]], rho: f64) -> f64 {
        let at = |c: &[(f64, f64); N_QUANTITIES]| budget.of(|k| c[k].0 * rho + c[k].1 * rho * rho);
        if budget.final_only {
            return coef.last().map_or(f64::NAN, at);
        }
        coef.iter().map(at).fold(0.0, f64::max)
    }

    /// The smallest residual magnitude (arcsec) along unit direction `u` at which the modelled
    /// cost reaches the budget; `None` if it stays inside up to [`MAX_ARCSEC`]. The cost need
    /// not grow monotonically (linear and quadratic parts may cancel), so the range is first
    /// scanned on a fine geometric grid, then the first crossing bisected to 1e-6 relative.
    pub fn tolerance_along(&self, budget: &Budget, u: &[f64; N_ANGLES]) -> Option<f64> {
        let coef = self.along(u);
        let f = |rho: f64| Self::cost_along(budget, &coef, rho);
        let mut lo = 0.0;
        let mut hi = None;
        let steps = 200;
        for s in 0..=steps {
            // From 0.01″ to MAX_ARCSEC, geometric.
            let rho = 0.01 * exp(ln(MAX_ARCSEC / 0.01) * s as f64 / steps as f64);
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

    /// The directions searched for the worst case (unit vectors): ± each axis, the direction
    /// of the linear response a of the budgeted quantity at the instant where it is largest
    /// (and of north and east for `horiz`), the eigenvectors of B at the end, and
    /// [`RANDOM_DIRECTIONS`] pseudo-random ones.
    fn directions(&self, budget: &Budget) -> Vec<[f64; N_ANGLES]> {
        let mut out = Vec::new();
        let push = |v: [f64; N_ANGLES], out: &mut Vec<[f64; N_ANGLES]>| {
            let n = sqrt(v.iter().map(|x| x * x).sum::<f64>());
            if n > 0.0 && n.is_finite() {
                out.push(v.map(|x| x / n));
                out.push(v.map(|x| -x / n));
            }
        };
        for i in 0..N_ANGLES {
            let mut v = [0.0; N_ANGLES];
            v[i] = 1.0;
            push(v, &mut out);
        }
        let ks: Vec<usize> = if QUANTITIES[budget.quantity].0 == "horiz" {
            ["north", "east"]
                .iter()
                .filter_map(|q| quantity_index(q))
                .collect()
        } else {
            vec![budget.quantity]
        };
        for &k in &ks {
            let norm =
                |a: &[[f64; N_ANGLES]; N_QUANTITIES]| a[k].iter().map(|x| x * x).sum::<f64>();
            if let Some(a) = self.a.iter().max_by(|x, y| norm(x).total_cmp(&norm(y))) {
                push(a[k], &mut out);
            }
            if let Some(b) = self.b.last() {
                let m = nalgebra::SMatrix::<f64, N_ANGLES, N_ANGLES>::from_fn(|i, j| b[k][i][j]);
                let eig = m.symmetric_eigen();
                for c in eig.eigenvectors.column_iter() {
                    push(core::array::from_fn(|i| c[i]), &mut out);
                }
            }
        }
        let mut rng = Stream::new(0x746f6c6572616e63, 0);
        for _ in 0..RANDOM_DIRECTIONS {
            push(core::array::from_fn(|_| rng.normal()), &mut out);
        }
        out
    }

    /// The worst direction: the smallest [`Self::tolerance_along`] over the searched directions,
    /// with its direction; `None` if no searched direction reaches the budget.
    pub fn worst(&self, budget: &Budget) -> Option<(f64, [f64; N_ANGLES])> {
        self.directions(budget)
            .into_iter()
            .filter_map(|u| self.tolerance_along(budget, &u).map(|t| (t, u)))
            .min_by(|x, y| x.0.total_cmp(&y.0))
    }
}

/// One angle's tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleTolerance {
    /// Index into [`ANGLES`].
    pub angle: usize,
    /// The largest residual magnitude inside the budget, arcsec (`None`: inside up to
    /// [`MAX_ARCSEC`]).
    pub tolerance_arcsec: Option<f64>,
    /// The sign of the residual that reaches the budget first (+1 or −1).
    pub sign: f64,
}

/// Each angle's tolerance from the response.
pub fn per_angle(resp: &Response, budget: &Budget) -> Vec<AngleTolerance> {
    (0..N_ANGLES)
        .map(|i| {
            let mut best = AngleTolerance {
                angle: i,
                tolerance_arcsec: None,
                sign: 1.0,
            };
            for sign in [1.0, -1.0] {
                let mut u = [0.0; N_ANGLES];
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

/// Runs job `i` of `n` for every `i` and returns the results in order: sequentially, or on
/// threads (the CLI and Python pass a parallel one; the results do not depend on it).
pub type MapJobs<'a> = &'a dyn Fn(usize, &(dyn Fn(usize) -> Series + Sync)) -> Vec<Series>;

/// The logged instants of the probes and confirmations, Hz: the model's own grid
/// ([`crate::analytic::GRID_S`]), fine enough for the table-rate ripple (60 samples a turn at
/// 6°/s).
pub const LOG_RATE_HZ: f64 = 1.0;

/// A tolerance beside its confirming simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Confirmed {
    /// The residual vector at the tolerance, arcsec (order of [`ANGLES`]); `None` where the
    /// budget is not reached up to [`MAX_ARCSEC`].
    pub residual_arcsec: Option<[f64; N_ANGLES]>,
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
    /// Per angle (order of [`ANGLES`]).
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
    /// The rows the CLI and Python report: each angle in the order of [`ANGLES`], then the
    /// worst direction.
    pub fn rows(&self) -> Vec<ToleranceRow> {
        let mut out: Vec<ToleranceRow> = self
            .angles
            .iter()
            .zip(ANGLES)
            .enumerate()
            .map(|(i, (c, (key, k, label)))| ToleranceRow {
                label,
                key: format!("{key}[{k}]"),
                sign: c
                    .residual_arcsec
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

/// The predicted error series of `cfg` at [`LOG_RATE_HZ`].
fn predicted(cfg: &SimConfig, stop: &(dyn Fn() -> bool + Sync)) -> Series {
    let mut out = Vec::new();
    let mut sink = |p: &crate::analytic::PredictionSample| out.push(p.mean);
    crate::lockstep::predict(cfg, LOG_RATE_HZ, &mut sink, stop).ok()?;
    Some(out)
}

/// The simulated cost series of residual `r`: the run with it less the perfectly calibrated
/// run, over one truth (the same seed, so the same sensor noise), as a two-element list
/// [with, without] flattened into one series of `2n` instants.
fn simulated_pair(
    cfg: &SimConfig,
    r: &[f64; N_ANGLES],
    stop: &(dyn Fn() -> bool + Sync),
) -> Series {
    use crate::analytic::NullPredictionSink;
    use crate::lockstep::{run_group, Run, SplitSink};
    let with = with_residuals(cfg, r);
    let without = with_residuals(cfg, &[0.0; N_ANGLES]);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let mut sa = |s: &crate::sim::Sample| a.push(s.errors.values);
    let mut sb = |s: &crate::sim::Sample| b.push(s.errors.values);
    let (mut na, mut nb) = (NullPredictionSink, NullPredictionSink);
    let mut ka = SplitSink {
        samples: &mut sa,
        predictions: &mut na,
    };
    let mut kb = SplitSink {
        samples: &mut sb,
        predictions: &mut nb,
    };
    let mut runs = [
        Run {
            cfg: &with,
            sink: &mut ka,
            prediction: None,
        },
        Run {
            cfg: &without,
            sink: &mut kb,
            prediction: None,
        },
    ];
    run_group(&mut runs, &[], LOG_RATE_HZ, stop).ok()?;
    a.extend(b);
    Some(a)
}

/// The tolerances of `cfg` (a physical-mode scenario; see [`check`]) for `budget`: the
/// probes predicted and the tolerances confirmed by simulation, each set through `map`.
/// `None` if `stop` asked to stop.
pub fn analyse(
    cfg: &SimConfig,
    budget: &Budget,
    map: MapJobs<'_>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Tolerances> {
    let pr = probes();
    let series: Vec<Vec<[f64; N_QUANTITIES]>> =
        map(pr.len(), &|i| predicted(&with_residuals(cfg, &pr[i]), stop))
            .into_iter()
            .collect::<Option<_>>()?;
    let resp = Response::new(&series);
    let base = crate::lockstep::predict(
        &with_residuals(cfg, &[0.0; N_ANGLES]),
        LOG_RATE_HZ,
        &mut crate::analytic::NullPredictionSink,
        stop,
    )
    .ok()?;
    let mut points: Vec<Option<[f64; N_ANGLES]>> = per_angle(&resp, budget)
        .iter()
        .map(|t| {
            t.tolerance_arcsec.map(|m| {
                let mut r = [0.0; N_ANGLES];
                r[t.angle] = t.sign * m;
                r
            })
        })
        .collect();
    points.push(resp.worst(budget).map(|(m, u)| u.map(|x| x * m)));
    let sims = map(points.len(), &|i| match &points[i] {
        Some(r) => simulated_pair(cfg, r, stop),
        None => Some(Vec::new()),
    });
    let mut rows = Vec::with_capacity(points.len());
    for (p, s) in points.iter().zip(sims) {
        let s = s?;
        let (with, without) = s.split_at(s.len() / 2);
        rows.push(Confirmed {
            residual_arcsec: *p,
            tolerance_arcsec: p.map(|r| sqrt(r.iter().map(|x| x * x).sum::<f64>())),
            simulated: p.map(|_| budget.cost(with, without)),
        });
    }
    let worst = rows.pop().unwrap_or(Confirmed {
        residual_arcsec: None,
        tolerance_arcsec: None,
        simulated: None,
    });
    Some(Tolerances {
        budget: budget.clone(),
        angles: rows,
        worst,
        baseline_largest_angle_rad: base.largest_angle_rad(),
    })
}

/// Runs the jobs one after the other.
pub fn sequential(n: usize, f: &(dyn Fn(usize) -> Series + Sync)) -> Vec<Series> {
    (0..n).map(f).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
