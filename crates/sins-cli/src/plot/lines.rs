//! A series as drawable lines: broken at missing samples, decimated per pixel column
//! without losing a spike.

/// Series longer than this are decimated for drawing; shorter ones are drawn point by point.
pub(super) const DECIMATE_ABOVE: usize = 2000;

/// A run of consecutive finite points, in data units (scaled time, value).
pub(super) type Segment = Vec<(f64, f64)>;

/// Splits a series into runs of finite points (NaN or ∞ in time or value ends a run, so the
/// drawn line breaks there) and, for series longer than [`DECIMATE_ABOVE`], keeps per pixel
/// column of the range `x0..x1` (`columns` wide) only the first, the lowest, the highest and
/// the last point, in their original order: at most 4 points per column, and no spike is lost.
pub(super) fn segments(t: &[f64], v: &[f64], x0: f64, x1: f64, columns: usize) -> Vec<Segment> {
    let decimate = t.len() > DECIMATE_ABOVE && columns > 0 && x1 > x0;
    let mut out = Vec::new();
    let mut seg: Segment = Vec::new();
    // (column, first, min, max, last) indices of the column being gathered.
    let mut bucket: Option<(i64, usize, usize, usize, usize)> = None;
    let flush = |bucket: &mut Option<(i64, usize, usize, usize, usize)>, seg: &mut Segment| {
        if let Some((_, first, lo, hi, last)) = bucket.take() {
            let mut idx = [first, lo, hi, last];
            idx.sort_unstable();
            let mut prev = usize::MAX;
            for i in idx {
                if i != prev {
                    seg.push((t[i], v[i]));
                    prev = i;
                }
            }
        }
    };
    let per_x = columns as f64 / (x1 - x0);
    for i in 0..t.len().min(v.len()) {
        if !(t[i].is_finite() && v[i].is_finite()) {
            flush(&mut bucket, &mut seg);
            if !seg.is_empty() {
                out.push(std::mem::take(&mut seg));
            }
            continue;
        }
        if !decimate {
            seg.push((t[i], v[i]));
            continue;
        }
        let col = (((t[i] - x0) * per_x).floor() as i64).clamp(0, columns as i64 - 1);
        match &mut bucket {
            Some((c, _, lo, hi, last)) if *c == col => {
                if v[i] < v[*lo] {
                    *lo = i;
                }
                if v[i] > v[*hi] {
                    *hi = i;
                }
                *last = i;
            }
            _ => {
                flush(&mut bucket, &mut seg);
                bucket = Some((col, i, i, i, i));
            }
        }
    }
    flush(&mut bucket, &mut seg);
    if !seg.is_empty() {
        out.push(seg);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::layout::PLOT_W;

    #[test]
    fn plot_decimation_keeps_spikes() {
        let n = 100_000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.02).collect();
        let mut v: Vec<f64> = t.iter().map(|t| 0.1 * (t / 50.0).sin()).collect();
        v[54_321] = 7.0;
        v[77_777] = -3.0;
        let columns = PLOT_W as usize;
        let segs = segments(&t, &v, 0.0, t[n - 1], columns);
        assert_eq!(segs.len(), 1);
        let pts = &segs[0];
        assert!(pts.len() <= 4 * columns, "{} points", pts.len());
        let max = pts.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = pts.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!((min, max), (-3.0, 7.0));
        assert!(pts.windows(2).all(|w| w[0].0 <= w[1].0), "time order kept");
        assert_eq!(pts[0], (t[0], v[0]));
        assert_eq!(pts[pts.len() - 1], (t[n - 1], v[n - 1]));
    }
}
