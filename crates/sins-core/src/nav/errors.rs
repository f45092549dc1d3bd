//! Navigation errors against truth: per-sample values and running statistics.
//!
//! Error = navigation − truth. Attitude errors are differences of roll, pitch and heading,
//! wrapped to (−180°, 180°]; latitude and longitude errors in degrees and as metres north and
//! east (δL·(R_M + h), δλ·(R_N + h)·cos L at the true position); up = δh; horizontal =
//! √(north² + east²); velocity errors east, north, up. The statistics keep O(1) memory.

use crate::model::attitude::{angle_diff, Euler};
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Vec3, N};
use crate::model::math::{sqrt, DEG};
use crate::nav::align::AlignOutcome;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// Radians to degrees (a product is cheaper than five divisions per sample).
const TO_DEG: f64 = 1.0 / DEG;

/// Number of error quantities.
pub const N_QUANTITIES: usize = 12;

/// The error quantities: (name, unit) in the order of `ErrorSample::values`. Summary keys
/// are `max_<name>_err_<unit>`, `time_of_max_<name>_err_s`, `final_<name>_err_<unit>` and
/// `rms_<name>_err_<unit>`.
pub const QUANTITIES: [(&str, &str); N_QUANTITIES] = [
    ("roll", "deg"),
    ("pitch", "deg"),
    ("heading", "deg"),
    ("lat", "deg"),
    ("lon", "deg"),
    ("north", "m"),
    ("east", "m"),
    ("up", "m"),
    ("horiz", "m"),
    ("vel_east", "mps"),
    ("vel_north", "mps"),
    ("vel_up", "mps"),
];

/// The field name of each quantity as logged and returned, `<name>_err_<unit>`
/// (`heading_err_deg`, …), in the order of [`QUANTITIES`]: the `/errors` MCAP fields, the
/// Python series columns, the `/analytic` means.
pub fn field_names() -> Vec<String> {
    QUANTITIES
        .iter()
        .map(|(q, u)| format!("{q}_err_{u}"))
        .collect()
}

/// Index of a quantity by name.
pub fn quantity_index(name: &str) -> Option<usize> {
    QUANTITIES.iter().position(|(n, _)| *n == name)
}

/// What the position errors read of the Earth at the true position: north = δL·(R_M + h),
/// east = δλ·(R_N + h)·cos L. It depends on the latitude and height alone (not on the
/// velocity, as the rest of an [`EarthState`] does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TrueRadii {
    /// R_M + h, m.
    pub r_mh: f64,
    /// R_N + h, m.
    pub r_nh: f64,
    /// cos L.
    pub cos_lat: f64,
}

impl TrueRadii {
    /// The radii and cos L of an Earth state.
    #[inline]
    pub fn of(e: &EarthState) -> Self {
        Self {
            r_mh: e.r_mh,
            r_nh: e.r_nh,
            cos_lat: e.cos_lat,
        }
    }
}

/// The errors at one instant, in the reporting units of [`QUANTITIES`] (deg, m, m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorSample {
    /// Time, s.
    pub t: f64,
    /// Error values in the order of [`QUANTITIES`].
    pub values: [f64; N_QUANTITIES],
}

impl ErrorSample {
    /// The errors of a navigated state against the truth.
    pub fn new(
        t: f64,
        nav_att: &Euler,
        nav_v: &Vec3<N>,
        nav_pos: &Position,
        true_att: &Euler,
        true_v: &Vec3<N>,
        true_pos: &Position,
    ) -> Self {
        let e = TrueRadii::of(&EarthState::new(true_pos, true_v));
        Self::with_radii(t, nav_att, nav_v, nav_pos, true_att, true_v, true_pos, &e)
    }

    /// As [`ErrorSample::new`] with the radii and cos L of the true position given (all the
    /// errors read of the Earth there).
    // Always inlined: a run calls it at every IMU sample, and out of line its dozen values
    // go back through memory (LLVM's budget drops it once wrap_pi takes its floor inline).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn with_radii(
        t: f64,
        nav_att: &Euler,
        nav_v: &Vec3<N>,
        nav_pos: &Position,
        true_att: &Euler,
        true_v: &Vec3<N>,
        true_pos: &Position,
        e: &TrueRadii,
    ) -> Self {
        let dlat = nav_pos.lat - true_pos.lat;
        let dlon = angle_diff(nav_pos.lon, true_pos.lon);
        let north = dlat * e.r_mh;
        let east = dlon * e.r_nh * e.cos_lat;
        let dv = *nav_v - *true_v;
        Self {
            t,
            values: [
                angle_diff(nav_att.roll, true_att.roll) * TO_DEG,
                (nav_att.pitch - true_att.pitch) * TO_DEG,
                angle_diff(nav_att.heading, true_att.heading) * TO_DEG,
                dlat * TO_DEG,
                dlon * TO_DEG,
                north,
                east,
                nav_pos.height - true_pos.height,
                sqrt(north * north + east * east),
                dv.x(),
                dv.y(),
                dv.z(),
            ],
        }
    }

    /// The value of a quantity by name.
    pub fn get(&self, name: &str) -> Option<f64> {
        quantity_index(name).map(|i| self.values[i])
    }
}

/// Running statistics of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuantityStats {
    /// The signed value where |error| was largest.
    pub max: f64,
    /// Time of that value, s.
    pub time_of_max_s: f64,
    /// Last value.
    pub last: f64,
    sum_sq: f64,
    /// The number of samples in `sum_sq`: a copy of [`Summary::samples`], so that
    /// [`Self::rms`] needs nothing else.
    n: u64,
}

impl QuantityStats {
    /// Root mean square over all samples so far.
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            sqrt(self.sum_sq / self.n as f64)
        }
    }
    /// Adds sample `x` at time `t`, the `n`-th of the summary. The first sample of a summary
    /// has set `max` to its value already ([`Summary::push`]), so no sample needs to ask
    /// whether it is the first.
    #[inline]
    fn push(&mut self, t: f64, x: f64, n: u64) {
        if x.abs() > self.max.abs() {
            self.max = x;
            self.time_of_max_s = t;
        }
        self.last = x;
        self.sum_sq += x * x;
        self.n = n;
    }
}

/// Summary statistics of every error quantity over a run, in O(1) memory.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// Per-quantity statistics in the order of [`QUANTITIES`].
    pub stats: [QuantityStats; N_QUANTITIES],
    /// Number of samples that entered the statistics (the start and every IMU interval).
    pub samples: u64,
    /// The self-alignment the run ran before it navigated (`nav.init = "self-align"`), as
    /// it handed over; `None` for a run started otherwise. The summary row's `align_`
    /// columns read it here: the run aligns once.
    pub alignment: Option<AlignOutcome>,
}

impl Summary {
    /// Adds one sample.
    #[inline]
    pub fn push(&mut self, s: &ErrorSample) {
        // The first sample is every quantity's extreme so far (whatever its sign or size, NaN
        // included), and stays so unless a later |value| is strictly larger: one test per
        // sample rather than one per quantity, which runs at every IMU interval.
        if self.samples == 0 {
            for (st, &x) in self.stats.iter_mut().zip(s.values.iter()) {
                st.max = x;
                st.time_of_max_s = s.t;
            }
        }
        self.samples += 1;
        for (st, &x) in self.stats.iter_mut().zip(s.values.iter()) {
            st.push(s.t, x, self.samples);
        }
    }

    /// The statistics as (key, value) pairs: every `max_…`, then `time_of_max_…`, `final_…`,
    /// `rms_…`, each in the order of [`QUANTITIES`].
    pub fn entries(&self) -> Vec<(String, f64)> {
        let mut out = Vec::with_capacity(4 * N_QUANTITIES);
        for (st, (q, u)) in self.stats.iter().zip(QUANTITIES.iter()) {
            out.push((format!("max_{q}_err_{u}"), st.max));
        }
        for (st, (q, _)) in self.stats.iter().zip(QUANTITIES.iter()) {
            out.push((format!("time_of_max_{q}_err_s"), st.time_of_max_s));
        }
        for (st, (q, u)) in self.stats.iter().zip(QUANTITIES.iter()) {
            out.push((format!("final_{q}_err_{u}"), st.last));
        }
        for (st, (q, u)) in self.stats.iter().zip(QUANTITIES.iter()) {
            out.push((format!("rms_{q}_err_{u}"), st.rms()));
        }
        out
    }

    /// One statistic by its key (e.g. `max_horiz_err_m`).
    pub fn get(&self, key: &str) -> Option<f64> {
        self.entries()
            .into_iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
    }

    /// Statistics of a quantity by name.
    pub fn quantity(&self, name: &str) -> Option<&QuantityStats> {
        quantity_index(name).map(|i| &self.stats[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_keep_the_signed_extreme() {
        let mut s = Summary::default();
        for (t, x) in [(0.0, 1.0), (1.0, -3.0), (2.0, 2.0)] {
            let mut v = [0.0; N_QUANTITIES];
            v[0] = x;
            s.push(&ErrorSample { t, values: v });
        }
        let r = s.quantity("roll").unwrap();
        assert_eq!(r.max, -3.0);
        assert_eq!(r.time_of_max_s, 1.0);
        assert_eq!(r.last, 2.0);
        // rms = √((1 + 9 + 4)/3)
        assert!((r.rms() - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(s.get("max_roll_err_deg"), Some(-3.0));
        assert_eq!(s.get("time_of_max_horiz_err_s"), Some(0.0));
        assert_eq!(s.entries().len(), 48);
    }

    /// The summary keeps what the definition of each statistic says, sample by sample: the
    /// first value is the extreme until a strictly larger |value| (a tie keeps the earlier
    /// one), and `rms` divides by the samples so far. Checked to the bit against that
    /// definition written out per quantity, on sequences whose first value is −0, +0, NaN,
    /// negative or later tied, so that an extreme left at the default (0 at t = 0) or a
    /// count off by one shows.
    #[test]
    fn the_statistics_follow_their_definition_from_the_first_sample() {
        let firsts = [-0.0, 0.0, f64::NAN, -2.5, 1.0, 1e-300];
        let rest = [-1.0, 1.0, 0.5, -3.0, 3.0, 2.0];
        let mut s = Summary::default();
        // (max, time of max, last, Σx², n) per quantity, as the definition states them.
        let mut want = [(0.0f64, 0.0f64, 0.0f64, 0.0f64, 0u64); N_QUANTITIES];
        for step in 0..=rest.len() {
            let t = 7.0 + step as f64;
            let mut values = [0.0; N_QUANTITIES];
            for (q, v) in values.iter_mut().enumerate() {
                *v = if step == 0 {
                    firsts[q % firsts.len()]
                } else {
                    rest[(q + step) % rest.len()]
                };
                let w = &mut want[q];
                if w.4 == 0 || v.abs() > w.0.abs() {
                    (w.0, w.1) = (*v, t);
                }
                (w.2, w.3, w.4) = (*v, w.3 + *v * *v, w.4 + 1);
            }
            s.push(&ErrorSample { t, values });
            assert_eq!(s.samples, step as u64 + 1);
            for (q, (st, w)) in s.stats.iter().zip(want.iter()).enumerate() {
                let rms = sqrt(w.3 / w.4 as f64);
                let got = [st.max, st.time_of_max_s, st.last, st.rms()];
                for (g, x) in got.iter().zip([w.0, w.1, w.2, rms]) {
                    assert_eq!(g.to_bits(), x.to_bits(), "quantity {q} at step {step}");
                }
            }
        }
        // Quantity 0's extreme is the −3 at t = 10, which the tied +3 at t = 11 leaves.
        assert_eq!(s.stats[0].time_of_max_s, 10.0);
        // A NaN first value stays the extreme: nothing compares larger.
        assert!(s.stats[2].max.is_nan() && s.stats[2].time_of_max_s == 7.0);
    }
}
