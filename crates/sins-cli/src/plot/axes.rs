//! Axes: the range of the data and ticks at 1-2-5 steps with their labels.

/// Smallest and largest finite value; NaN, NaN if there is none.
pub(super) fn finite_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::NAN, f64::NAN), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// Axis ticks at a "nice" step of 1, 2 or 5 × 10^k covering a data range.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Ticks {
    pub(super) values: Vec<f64>,
    /// k of the step m·10^k: decides how many decimals the labels need.
    pub(super) step_exp: i32,
}

impl Ticks {
    /// Ticks for a value axis: first ≤ `lo`, last ≥ `hi`, 4 to 8 of them. A constant or empty
    /// range is widened first, so that the axis never has zero span.
    pub(super) fn new(lo: f64, hi: f64) -> Self {
        Self::with_density(lo, hi, 5.0)
    }

    /// Ticks for the time axis, which is twice as long as a panel is high: 5 to 10 of them.
    pub(super) fn time(lo: f64, hi: f64) -> Self {
        Self::with_density(lo, hi, 7.0)
    }

    /// The smallest 1-2-5 step ≥ span/`d` gives at most d + 2 intervals and, since consecutive
    /// candidate steps differ by at most 2.5×, more than d/2.5 of them: 4-8 ticks for d = 5,
    /// 4-10 for d = 7.
    pub(super) fn with_density(lo: f64, hi: f64, d: f64) -> Self {
        let (lo, hi) = widen(lo, hi);
        let (mant, step_exp) = nice_step((hi - lo) / d);
        let step = mant * 10f64.powi(step_exp);
        // One correction each way absorbs the rounding of lo/step; widen() keeps lo/step far
        // below 2^53, where integers in f64 are exact.
        let mut k_lo = (lo / step).floor();
        if k_lo * step > lo {
            k_lo -= 1.0;
        }
        let mut k_hi = (hi / step).ceil();
        if k_hi * step < hi {
            k_hi += 1.0;
        }
        let n = (k_hi - k_lo) as usize + 1;
        let values = (0..n)
            .map(|i| {
                let v = (k_lo + i as f64) * step;
                // No "-0" labels.
                if v == 0.0 {
                    0.0
                } else {
                    v
                }
            })
            .collect();
        Self { values, step_exp }
    }

    pub(super) fn first(&self) -> f64 {
        self.values[0]
    }

    pub(super) fn last(&self) -> f64 {
        self.values[self.values.len() - 1]
    }

    /// Labels for the ticks: fixed-point with as many decimals as the step needs, or, for tiny
    /// (< 10⁻³) and huge (≥ 10⁵) values, mantissas with one common power of ten, `1.5×10⁻⁶`.
    pub(super) fn labels(&self) -> Vec<String> {
        let max_abs = self.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if max_abs > 0.0 && !(1e-3..1e5).contains(&max_abs) {
            let exp = max_abs.log10().floor() as i32;
            let decimals = (exp - self.step_exp).max(0) as usize;
            let scale = 10f64.powi(exp);
            self.values
                .iter()
                .map(|&v| {
                    if v == 0.0 {
                        "0".to_string()
                    } else {
                        format!("{:.*}×10{}", decimals, v / scale, superscript(exp))
                    }
                })
                .collect()
        } else {
            let decimals = (-self.step_exp).max(0) as usize;
            self.values
                .iter()
                .map(|&v| format!("{v:.decimals$}"))
                .collect()
        }
    }
}

/// A range with non-zero span that nice ticks can cover exactly.
pub(super) fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite() && (hi - lo).is_finite()) || lo > hi {
        // No finite data (all NaN), or beyond f64: any axis will do, the clip path hides the rest.
        return (-1.0, 1.0);
    }
    let scale = lo.abs().max(hi.abs());
    // A span below 1e-9 of the magnitude is a constant as far as the axis is concerned (and
    // would need more tick digits than f64 has): centre it in ±10 % of its value, or ±1 at 0.
    if hi - lo <= scale * 1e-9 {
        let mid = 0.5 * (lo + hi);
        let half = if mid == 0.0 { 1.0 } else { 0.1 * mid.abs() };
        return (mid - half, mid + half);
    }
    (lo, hi)
}

/// The smallest step m·10^k ≥ `raw` with m ∈ {1, 2, 5}, as (m, k).
pub(super) fn nice_step(raw: f64) -> (f64, i32) {
    let k = raw.log10().floor() as i32;
    let base = 10f64.powi(k);
    for m in [1.0, 2.0, 5.0] {
        if m * base >= raw {
            return (m, k);
        }
    }
    // log10 rounded down, or raw in (5, 10)·10^k.
    (1.0, k + 1)
}

/// An integer exponent in Unicode superscripts (`-6` → `⁻⁶`).
pub(super) fn superscript(exp: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if exp < 0 {
        s.push('⁻');
    }
    for c in exp.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c as usize - '0' as usize]);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_ticks_are_1_2_5_steps_covering_the_range() {
        let ranges = [
            (0.0, 1.0),
            (0.0, 60.0),
            (-0.0152, 0.0131),
            (-5.0984, 2.9230),
            (3.4048, 3.4048),
            (0.0, 0.0),
            (1e-7, 3.3e-6),
            (-2.2e-9, -1.1e-9),
            (1.0e6, 1.0e6 + 1e-4),
            (123.0, 98765.0),
            (-1e12, 3e11),
            (0.999, 1.001),
            (59.9, 60.1),
            (f64::NAN, f64::NAN),
        ];
        for ((lo, hi), t) in ranges.iter().flat_map(|&(lo, hi)| {
            [
                ((lo, hi), Ticks::new(lo, hi)),
                ((lo, hi), Ticks::time(lo, hi)),
            ]
        }) {
            let n = t.values.len();
            assert!(
                (3..=10).contains(&n),
                "{lo}..{hi}: {n} ticks {:?}",
                t.values
            );
            if lo.is_finite() {
                assert!(
                    t.first() <= lo && t.last() >= hi,
                    "{lo}..{hi}: {:?}",
                    t.values
                );
            }
            assert!(t.last() > t.first());
            let step = t.values[1] - t.values[0];
            let mant = step / 10f64.powi(t.step_exp);
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mant - m).abs() < 1e-6),
                "{lo}..{hi}: step {step}"
            );
            for w in t.values.windows(2) {
                assert!(((w[1] - w[0]) / step - 1.0).abs() < 1e-6);
            }
            let labels = t.labels();
            let mut dedup = labels.clone();
            dedup.dedup();
            assert_eq!(dedup.len(), labels.len(), "{lo}..{hi}: {labels:?}");
        }
    }

    #[test]
    fn plot_tick_labels() {
        let t = Ticks::new(0.0, 1.0);
        assert_eq!(t.labels(), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = Ticks::new(-1.5e-6, 1.5e-6);
        let l = t.labels();
        assert!(l.contains(&"0".to_string()), "{l:?}");
        assert!(l.iter().all(|s| s == "0" || s.ends_with("×10⁻⁶")), "{l:?}");
        assert_eq!(l, ["-2×10⁻⁶", "-1×10⁻⁶", "0", "1×10⁻⁶", "2×10⁻⁶"]);
        // A step finer than the common power of ten needs a decimal.
        let t = Ticks::new(0.0, 1.2e-6);
        assert_eq!(t.labels(), ["0", "0.5×10⁻⁶", "1.0×10⁻⁶", "1.5×10⁻⁶"]);
        assert_eq!(superscript(-12), "⁻¹²");
    }
}
