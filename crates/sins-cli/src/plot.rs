//! Figures and the Table-1 report: the two human-readable outputs of DESIGN.md "Outputs".
//!
//! Section 1, figures: hand-written SVG 1.1 (no plotting crate) of error histories like the
//! paper's Figs. 3-6: roll, pitch and heading error, latitude and longitude error in two stacked
//! panels, and the horizontal position error in metres, several runs overlaid with a legend.
//! A run with an analytic prediction (`/analytic`, from `--analytic`) also gets, in its
//! colour, the predicted mean as a dashed line and the mean ± 1σ envelope as thin dotted
//! lines on every panel, with a legend entry "label (predicted)".
//!
//! Section 2, the Table-1 report: the paper's Table 1 (maximum errors for the static, land and
//! air motion states) beside ours, as Markdown for a file and as an aligned text table for the
//! terminal.
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

use crate::error::CliError;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

// =============================================================================================
// Section 1: SVG figures
// =============================================================================================

/// One run's error history, as read from its log or collected from a simulation.
///
/// `values` maps an error-quantity column name (`roll_err_deg`, `pitch_err_deg`,
/// `heading_err_deg`, `lat_err_deg`, `lon_err_deg`, `north_err_m`, `east_err_m`, `up_err_m`,
/// `horiz_err_m`, `vel_east_err_mps`, `vel_north_err_mps`, `vel_up_err_mps`) to one value per
/// entry of `time_s`. Not every column need be present, only those a figure draws (see
/// [`write_figures`]). NaN marks a missing sample and breaks the drawn line there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend label of the run (any text; it is escaped for SVG and Markdown).
    pub label: String,
    /// Sample times, s, non-decreasing.
    pub time_s: Vec<f64>,
    /// Error values by column name, each as long as `time_s`.
    pub values: BTreeMap<String, Vec<f64>>,
    /// The run's analytic prediction, drawn over it if present.
    pub prediction: Option<PredictedSeries>,
}

/// A run's analytic prediction: for every plotted column (the names of [`Series::values`];
/// `horiz_err_m` must be present itself) the predicted mean and its 1σ, one value per entry
/// of `time_s`. NaN marks a missing value and breaks the drawn line there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedSeries {
    /// Times of the predicted samples, s, non-decreasing.
    pub time_s: Vec<f64>,
    /// Predicted mean error by column name.
    pub mean: BTreeMap<String, Vec<f64>>,
    /// Predicted 1σ by column name.
    pub sigma: BTreeMap<String, Vec<f64>>,
}

/// Dash pattern of a predicted mean.
const PREDICTED_DASH: &str = "6 4";
/// Dash pattern and width of the ±1σ envelope lines.
const SIGMA_DASH: &str = "1 3";
const SIGMA_WIDTH: f64 = 0.9;

/// The file names [`write_figures`] writes, in this order.
pub const FIGURE_FILES: [&str; 5] = [
    "roll_err.svg",
    "pitch_err.svg",
    "heading_err.svg",
    "latlon_err.svg",
    "horiz_err.svg",
];

/// One panel: a column drawn against time.
struct PanelSpec {
    column: &'static str,
    /// Heading above the panel; empty for single-panel figures, whose title says it all.
    subtitle: &'static str,
    y_label: &'static str,
}

/// One SVG file: a title and one or more panels stacked over a shared time axis.
struct FigureSpec {
    file: &'static str,
    title: &'static str,
    panels: &'static [PanelSpec],
}

const FIGURES: [FigureSpec; 5] = [
    FigureSpec {
        file: FIGURE_FILES[0],
        title: "Roll error",
        panels: &[PanelSpec {
            column: "roll_err_deg",
            subtitle: "",
            y_label: "Roll error (°)",
        }],
    },
    FigureSpec {
        file: FIGURE_FILES[1],
        title: "Pitch error",
        panels: &[PanelSpec {
            column: "pitch_err_deg",
            subtitle: "",
            y_label: "Pitch error (°)",
        }],
    },
    FigureSpec {
        file: FIGURE_FILES[2],
        title: "Heading error",
        panels: &[PanelSpec {
            column: "heading_err_deg",
            subtitle: "",
            y_label: "Heading error (°)",
        }],
    },
    // Fig. 6 of the paper puts latitude and longitude error in one figure.
    FigureSpec {
        file: FIGURE_FILES[3],
        title: "Latitude and longitude error",
        panels: &[
            PanelSpec {
                column: "lat_err_deg",
                subtitle: "Latitude error",
                y_label: "Latitude error (°)",
            },
            PanelSpec {
                column: "lon_err_deg",
                subtitle: "Longitude error",
                y_label: "Longitude error (°)",
            },
        ],
    },
    FigureSpec {
        file: FIGURE_FILES[4],
        title: "Horizontal position error",
        panels: &[PanelSpec {
            column: "horiz_err_m",
            subtitle: "",
            y_label: "Horizontal error (m)",
        }],
    },
];

/// SVG width, px.
const WIDTH: f64 = 800.0;
/// Left margin: room for the rotated y label and tick labels such as `−1.5×10⁻⁶`.
const MARGIN_L: f64 = 100.0;
const MARGIN_R: f64 = 24.0;
/// Plot-area height of one panel, px.
const PANEL_H: f64 = 340.0;
/// Vertical distance between stacked panels: x tick labels of the upper one, subtitle of the
/// lower one.
const PANEL_GAP: f64 = 72.0;
/// Above the first panel: the title, plus a subtitle in multi-panel figures.
const TOP_SINGLE: f64 = 50.0;
const TOP_MULTI: f64 = 72.0;
const PLOT_W: f64 = WIDTH - MARGIN_L - MARGIN_R;
/// Series longer than this are decimated for drawing; shorter ones are drawn point by point.
const DECIMATE_ABOVE: usize = 2000;
/// Run length above which the time axis is in minutes rather than seconds.
const MINUTES_ABOVE_S: f64 = 600.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Okabe-Ito colours (colour-blind safe), ordered for contrast on white; the yellow, which is
/// hard to see on white, comes last.
const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442",
];
/// After the eight colours are used up, the cycle repeats dashed, then dotted, so that more
/// than eight runs stay distinguishable.
const DASHES: [&str; 3] = ["", "7 4", "2 3"];

/// Writes the error-history figures of `series` into `out_dir` (created if missing) and
/// returns the paths written, in the order of [`FIGURE_FILES`].
///
/// Every series must have samples and the columns `roll_err_deg`, `pitch_err_deg`,
/// `heading_err_deg`, `lat_err_deg`, `lon_err_deg` and `horiz_err_m` (the last may instead be
/// derived from `north_err_m` and `east_err_m`), each as long as `time_s`; otherwise a usage
/// error names the run and what is missing, and nothing is written. Each file is written to
/// `<name>.tmp` and renamed, so a reader never sees half a figure.
pub fn write_figures(series: &[Series], out_dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    // Check and render everything before touching the disk: an error leaves no partial set.
    let svgs = render_figures(series)?;
    fs::create_dir_all(out_dir).map_err(|e| CliError::write(out_dir, &e))?;
    let mut written = Vec::with_capacity(svgs.len());
    for (name, svg) in svgs {
        let path = out_dir.join(name);
        write_atomically(&path, svg.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// Writes `bytes` to `<path>.tmp`, then renames it to `path`.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let cleanup = |e: std::io::Error, p: &Path| {
        let _ = fs::remove_file(&tmp);
        CliError::write(p, &e)
    };
    fs::write(&tmp, bytes).map_err(|e| cleanup(e, &tmp))?;
    fs::rename(&tmp, path).map_err(|e| cleanup(e, path))
}

/// Renders all figures as (file name, SVG text) after checking the input.
fn render_figures(series: &[Series]) -> Result<Vec<(&'static str, String)>, CliError> {
    if series.is_empty() {
        return Err(CliError::usage(
            "no runs to plot: the list of series is empty",
        ));
    }
    // Resolve every column of every figure first, so that a missing one is reported before
    // any drawing work.
    let mut columns: Vec<Vec<Vec<Cow<'_, [f64]>>>> = Vec::with_capacity(FIGURES.len());
    let mut overlays: Vec<Vec<Vec<Option<Overlay>>>> = Vec::with_capacity(FIGURES.len());
    for fig in &FIGURES {
        let mut per_panel = Vec::with_capacity(fig.panels.len());
        let mut over_panel = Vec::with_capacity(fig.panels.len());
        for panel in fig.panels {
            let cols = series
                .iter()
                .map(|s| column(s, panel.column))
                .collect::<Result<Vec<_>, _>>()?;
            per_panel.push(cols);
            let over = series
                .iter()
                .map(|s| overlay(s, panel.column))
                .collect::<Result<Vec<_>, _>>()?;
            over_panel.push(over);
        }
        columns.push(per_panel);
        overlays.push(over_panel);
    }

    // One time axis for all figures: same unit and range, so figures line up side by side.
    let (t_min, t_max) = finite_range(series.iter().flat_map(|s| {
        let predicted = s.prediction.iter().flat_map(|p| p.time_s.iter());
        s.time_s.iter().chain(predicted).copied()
    }));
    let (t_scale, x_label) = if t_max - t_min > MINUTES_ABOVE_S {
        (1.0 / 60.0, "Time (min)")
    } else {
        (1.0, "Time (s)")
    };
    let scaled = |t: &[f64]| -> Vec<f64> { t.iter().map(|t| t * t_scale).collect() };
    let times: Vec<Vec<f64>> = series.iter().map(|s| scaled(&s.time_s)).collect();
    let pred_times: Vec<Option<Vec<f64>>> = series
        .iter()
        .map(|s| s.prediction.as_ref().map(|p| scaled(&p.time_s)))
        .collect();
    let x_ticks = Ticks::time(t_min * t_scale, t_max * t_scale);
    let mut legend = Vec::with_capacity(2 * series.len());
    for (i, s) in series.iter().enumerate() {
        let (colour, dash) = style(i);
        legend.push(LegendEntry {
            label: s.label.clone(),
            colour,
            dash,
            width: 2.0,
        });
        if s.prediction.is_some() {
            legend.push(LegendEntry {
                label: format!("{} (predicted)", s.label),
                colour,
                dash: PREDICTED_DASH,
                width: 2.0,
            });
        }
    }

    Ok(FIGURES
        .iter()
        .zip(columns.iter().zip(&overlays))
        .map(|(fig, (cols, over))| {
            let data = FigureData {
                columns: cols,
                overlays: over,
                times: &times,
                pred_times: &pred_times,
            };
            (
                fig.file,
                render_figure(fig, &data, &legend, &x_ticks, x_label),
            )
        })
        .collect())
}

/// What one figure draws: per panel and series the column, and the prediction if any.
struct FigureData<'a, 'b> {
    columns: &'a [Vec<Cow<'b, [f64]>>],
    overlays: &'a [Vec<Option<Overlay>>],
    times: &'a [Vec<f64>],
    pred_times: &'a [Option<Vec<f64>>],
}

/// One entry of the legend.
struct LegendEntry {
    label: String,
    colour: &'static str,
    dash: &'static str,
    width: f64,
}

/// A predicted column ready to draw: the mean and the envelope mean − σ, mean + σ.
struct Overlay {
    mean: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

/// The prediction of column `name` of `s`, checked, if `s` has a prediction.
fn overlay(s: &Series, name: &str) -> Result<Option<Overlay>, CliError> {
    let Some(p) = &s.prediction else {
        return Ok(None);
    };
    let get = |map: &BTreeMap<String, Vec<f64>>, what: &str| -> Result<Vec<f64>, CliError> {
        match map.get(name) {
            Some(v) if v.len() == p.time_s.len() => Ok(v.clone()),
            Some(v) => Err(CliError::usage(format!(
                "cannot plot the prediction of run `{}`: its {what} of `{name}` has {} values but its `time_s` has {}",
                s.label,
                v.len(),
                p.time_s.len()
            ))),
            None => Err(CliError::usage(format!(
                "cannot plot the prediction of run `{}`: it has no {what} of `{name}`",
                s.label
            ))),
        }
    };
    let mean = get(&p.mean, "mean")?;
    let sigma = get(&p.sigma, "1σ")?;
    let lo = mean.iter().zip(&sigma).map(|(m, s)| m - s).collect();
    let hi = mean.iter().zip(&sigma).map(|(m, s)| m + s).collect();
    Ok(Some(Overlay { mean, lo, hi }))
}

/// The column `name` of `s`, checked; `horiz_err_m` falls back to √(north² + east²).
fn column<'a>(s: &'a Series, name: &str) -> Result<Cow<'a, [f64]>, CliError> {
    if s.time_s.is_empty() {
        return Err(CliError::usage(format!(
            "cannot plot run `{}`: it has no samples (`time_s` is empty)",
            s.label
        )));
    }
    let checked = |col: &str| -> Result<Option<&'a [f64]>, CliError> {
        match s.values.get(col) {
            None => Ok(None),
            Some(v) if v.len() == s.time_s.len() => Ok(Some(v.as_slice())),
            Some(v) => Err(CliError::usage(format!(
                "cannot plot run `{}`: column `{col}` has {} values but `time_s` has {}",
                s.label,
                v.len(),
                s.time_s.len()
            ))),
        }
    };
    if let Some(v) = checked(name)? {
        return Ok(Cow::Borrowed(v));
    }
    if name == "horiz_err_m" {
        if let (Some(n), Some(e)) = (checked("north_err_m")?, checked("east_err_m")?) {
            return Ok(Cow::Owned(
                n.iter().zip(e).map(|(n, e)| n.hypot(*e)).collect(),
            ));
        }
    }
    let have: Vec<&str> = s.values.keys().map(String::as_str).collect();
    let alt = if name == "horiz_err_m" {
        " (or `north_err_m` and `east_err_m`)"
    } else {
        ""
    };
    Err(CliError::usage(format!(
        "cannot plot run `{}`: no column `{name}`{alt}; it has: {}",
        s.label,
        if have.is_empty() {
            "no columns".to_string()
        } else {
            have.join(", ")
        }
    )))
}

/// Smallest and largest finite value; NaN, NaN if there is none.
fn finite_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::NAN, f64::NAN), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

/// Axis ticks at a "nice" step of 1, 2 or 5 × 10^k covering a data range.
#[derive(Clone, Debug, PartialEq)]
struct Ticks {
    values: Vec<f64>,
    /// k of the step m·10^k: decides how many decimals the labels need.
    step_exp: i32,
}

impl Ticks {
    /// Ticks for a value axis: first ≤ `lo`, last ≥ `hi`, 4 to 8 of them. A constant or empty
    /// range is widened first, so that the axis never has zero span.
    fn new(lo: f64, hi: f64) -> Self {
        Self::with_density(lo, hi, 5.0)
    }

    /// Ticks for the time axis, which is twice as long as a panel is high: 5 to 10 of them.
    fn time(lo: f64, hi: f64) -> Self {
        Self::with_density(lo, hi, 7.0)
    }

    /// The smallest 1-2-5 step ≥ span/`d` gives at most d + 2 intervals and, since consecutive
    /// candidate steps differ by at most 2.5×, more than d/2.5 of them: 4-8 ticks for d = 5,
    /// 4-10 for d = 7.
    fn with_density(lo: f64, hi: f64, d: f64) -> Self {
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

    fn first(&self) -> f64 {
        self.values[0]
    }

    fn last(&self) -> f64 {
        self.values[self.values.len() - 1]
    }

    /// Labels for the ticks: fixed-point with as many decimals as the step needs, or, for tiny
    /// (< 10⁻³) and huge (≥ 10⁵) values, mantissas with one common power of ten, `1.5×10⁻⁶`.
    fn labels(&self) -> Vec<String> {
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
fn widen(lo: f64, hi: f64) -> (f64, f64) {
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
fn nice_step(raw: f64) -> (f64, i32) {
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
fn superscript(exp: i32) -> String {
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

/// Escapes text for SVG (XML) content and attribute values.
fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters other than tab/newline are not allowed in XML 1.0 at all.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// A run of consecutive finite points, in data units (scaled time, value).
type Segment = Vec<(f64, f64)>;

/// Splits a series into runs of finite points (NaN or ∞ in time or value ends a run, so the
/// drawn line breaks there) and, for series longer than [`DECIMATE_ABOVE`], keeps per pixel
/// column of the range `x0..x1` (`columns` wide) only the first, the lowest, the highest and
/// the last point, in their original order: at most 4 points per column, and no spike is lost.
fn segments(t: &[f64], v: &[f64], x0: f64, x1: f64, columns: usize) -> Vec<Segment> {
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

/// Line style of the `i`-th series: (colour, dash array or "").
fn style(i: usize) -> (&'static str, &'static str) {
    (
        PALETTE[i % PALETTE.len()],
        DASHES[(i / PALETTE.len()) % DASHES.len()],
    )
}

/// ` stroke-dasharray="…"` for a dashed style, nothing for a solid one.
fn dash_attr(dash: &str) -> String {
    if dash.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{dash}\"")
    }
}

/// Estimated width of a label in px at 13 px sans-serif (no font metrics without a renderer;
/// the estimate errs wide so that legend entries do not overlap).
fn text_width(s: &str) -> f64 {
    s.chars().count() as f64 * 7.5
}

/// Legend layout: rows of (entry index, x) entries flowing left to right.
fn legend_rows(labels: &[&str]) -> Vec<Vec<(usize, f64)>> {
    let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new()];
    let mut x = MARGIN_L;
    for (i, label) in labels.iter().enumerate() {
        let w = 34.0 + text_width(label) + 20.0;
        let row_used = !rows.last().is_some_and(Vec::is_empty);
        if row_used && x + w > WIDTH - MARGIN_R {
            rows.push(Vec::new());
            x = MARGIN_L;
        }
        if let Some(row) = rows.last_mut() {
            row.push((i, x));
        }
        x += w;
    }
    rows
}

/// One complete SVG document.
fn render_figure(
    fig: &FigureSpec,
    data: &FigureData<'_, '_>,
    entries: &[LegendEntry],
    x_ticks: &Ticks,
    x_label: &str,
) -> String {
    let multi = fig.panels.len() > 1;
    let top0 = if multi { TOP_MULTI } else { TOP_SINGLE };
    let n_panels = fig.panels.len() as f64;
    let plots_bottom = top0 + n_panels * PANEL_H + (n_panels - 1.0) * PANEL_GAP;
    let labels: Vec<&str> = entries.iter().map(|e| e.label.as_str()).collect();
    let legend = legend_rows(&labels);
    let legend_top = plots_bottom + 64.0;
    let height = (legend_top + legend.len() as f64 * 20.0 + 8.0).ceil();

    let mut s = String::with_capacity(64 * 1024);
    let _ = writeln!(
        s,
        r#"<?xml version="1.0" encoding="UTF-8" standalone="no"?>"#
    );
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{w}" height="{height}" viewBox="0 0 {w} {height}" font-family="{FONT}" font-size="13">"#,
        w = WIDTH,
    );
    let title = xml_escape(fig.title);
    let _ = writeln!(s, "<title>{title}</title>");
    let _ = writeln!(
        s,
        r##"<rect x="0" y="0" width="{WIDTH}" height="{height}" fill="#ffffff"/>"##
    );
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="30" text-anchor="middle" font-size="18" font-weight="bold">{title}</text>"#,
        WIDTH / 2.0
    );

    for (p, (panel, (cols, over))) in fig
        .panels
        .iter()
        .zip(data.columns.iter().zip(data.overlays))
        .enumerate()
    {
        let top = top0 + p as f64 * (PANEL_H + PANEL_GAP);
        let last = p + 1 == fig.panels.len();
        render_panel(
            &mut s,
            p,
            top,
            panel,
            (cols, over),
            (data.times, data.pred_times),
            x_ticks,
            last.then_some(x_label),
        );
    }

    for (r, row) in legend.iter().enumerate() {
        let y = legend_top + r as f64 * 20.0;
        for &(i, x) in row {
            let e = &entries[i];
            let _ = writeln!(
                s,
                r#"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="{}" stroke-width="{}"{}/>"#,
                x + 28.0,
                e.colour,
                e.width,
                dash_attr(e.dash)
            );
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
                x + 34.0,
                y + 4.5,
                xml_escape(labels[i])
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The `d` of an SVG path through the finite points of `t`, `v` (a new subpath after each gap,
/// a dot for a lone point), in pixels.
fn path_d(
    t: &[f64],
    v: &[f64],
    (x0, x1): (f64, f64),
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
) -> String {
    let mut d = String::new();
    for seg in segments(t, v, x0, x1, PLOT_W as usize) {
        let mut pts = seg.iter();
        if let Some(&(x, y)) = pts.next() {
            let _ = write!(d, "M{:.2} {:.2}", px(x), py(y));
        }
        if seg.len() == 1 {
            // A lone point between gaps: a zero-length subpath, drawn as a dot by the
            // round line cap.
            d.push_str("l0 0");
        }
        for &(x, y) in pts {
            let _ = write!(d, "L{:.2} {:.2}", px(x), py(y));
        }
    }
    d
}

/// Grid, axes, ticks, labels and one path per series for one panel; for a series with a
/// prediction also its dashed mean and dotted ±1σ envelope.
#[allow(clippy::too_many_arguments)]
fn render_panel(
    s: &mut String,
    index: usize,
    top: f64,
    panel: &PanelSpec,
    (cols, overlays): (&[Cow<'_, [f64]>], &[Option<Overlay>]),
    (times, pred_times): (&[Vec<f64>], &[Option<Vec<f64>>]),
    x_ticks: &Ticks,
    x_label: Option<&str>,
) {
    let (x0, x1) = (x_ticks.first(), x_ticks.last());
    let y_ticks = {
        let finite_t = |(v, t): (&f64, &f64)| t.is_finite().then_some(*v);
        let simulated = cols
            .iter()
            .zip(times)
            .flat_map(|(v, t)| v.iter().zip(t).filter_map(finite_t));
        // The envelope is in the range too; mean ± σ brackets the mean unless σ is NaN.
        let predicted = overlays
            .iter()
            .zip(pred_times)
            .filter_map(|(o, t)| o.as_ref().zip(t.as_ref()))
            .flat_map(|(o, t)| {
                let mean = o.mean.iter().zip(t).filter_map(finite_t);
                let lo = o.lo.iter().zip(t).filter_map(finite_t);
                let hi = o.hi.iter().zip(t).filter_map(finite_t);
                mean.chain(lo).chain(hi)
            });
        let (lo, hi) = finite_range(simulated.chain(predicted));
        Ticks::new(lo, hi)
    };
    let (y0, y1) = (y_ticks.first(), y_ticks.last());
    let left = MARGIN_L;
    let right = MARGIN_L + PLOT_W;
    let bottom = top + PANEL_H;
    let px = |x: f64| left + (x - x0) / (x1 - x0) * PLOT_W;
    let py = |y: f64| bottom - (y - y0) / (y1 - y0) * PANEL_H;

    if !panel.subtitle.is_empty() {
        let _ = writeln!(
            s,
            r#"<text x="{left:.1}" y="{:.1}" font-size="15" font-weight="bold">{}</text>"#,
            top - 10.0,
            xml_escape(panel.subtitle)
        );
    }
    let clip = format!("clip{index}");
    let _ = writeln!(
        s,
        r#"<defs><clipPath id="{clip}"><rect x="{left:.1}" y="{top:.1}" width="{PLOT_W:.1}" height="{PANEL_H:.1}"/></clipPath></defs>"#
    );

    // Grid first, data over it, frame over both.
    s.push_str(r##"<g stroke="#dddddd" stroke-width="1">"##);
    s.push('\n');
    for &x in &x_ticks.values {
        let xp = px(x);
        let _ = writeln!(
            s,
            r#"<line x1="{xp:.2}" y1="{top:.2}" x2="{xp:.2}" y2="{bottom:.2}"/>"#
        );
    }
    for &y in &y_ticks.values {
        let yp = py(y);
        // The zero line is darker: whether an error changes sign is what one looks for first.
        let zero = if y == 0.0 {
            r##" stroke="#999999""##
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<line x1="{left:.2}" y1="{yp:.2}" x2="{right:.2}" y2="{yp:.2}"{zero}/>"#
        );
    }
    s.push_str("</g>\n");

    let _ = writeln!(
        s,
        r#"<g clip-path="url(#{clip})" fill="none" stroke-width="1.5" stroke-linejoin="round" stroke-linecap="round">"#
    );
    for (i, (v, t)) in cols.iter().zip(times).enumerate() {
        let (colour, dash) = style(i);
        let d = path_d(t, v, (x0, x1), &px, &py);
        let _ = writeln!(
            s,
            r#"<path class="series" d="{d}" stroke="{colour}"{}/>"#,
            dash_attr(dash)
        );
    }
    // Predictions over the simulated lines, in the run's colour.
    for (i, (o, t)) in overlays.iter().zip(pred_times).enumerate() {
        let (Some(o), Some(t)) = (o, t) else {
            continue;
        };
        let (colour, _) = style(i);
        for v in [&o.lo, &o.hi] {
            let d = path_d(t, v, (x0, x1), &px, &py);
            let _ = writeln!(
                s,
                r#"<path class="sigma" d="{d}" stroke="{colour}" stroke-width="{SIGMA_WIDTH}"{}/>"#,
                dash_attr(SIGMA_DASH)
            );
        }
        let d = path_d(t, &o.mean, (x0, x1), &px, &py);
        let _ = writeln!(
            s,
            r#"<path class="predicted" d="{d}" stroke="{colour}"{}/>"#,
            dash_attr(PREDICTED_DASH)
        );
    }
    s.push_str("</g>\n");

    let _ = writeln!(
        s,
        r##"<rect x="{left:.2}" y="{top:.2}" width="{PLOT_W:.2}" height="{PANEL_H:.2}" fill="none" stroke="#333333" stroke-width="1"/>"##
    );

    // Tick marks and labels.
    s.push_str(r##"<g stroke="#333333" stroke-width="1">"##);
    s.push('\n');
    for &x in &x_ticks.values {
        let xp = px(x);
        let _ = writeln!(
            s,
            r#"<line x1="{xp:.2}" y1="{bottom:.2}" x2="{xp:.2}" y2="{:.2}"/>"#,
            bottom + 5.0
        );
    }
    for &y in &y_ticks.values {
        let yp = py(y);
        let _ = writeln!(
            s,
            r#"<line x1="{:.2}" y1="{yp:.2}" x2="{left:.2}" y2="{yp:.2}"/>"#,
            left - 5.0
        );
    }
    s.push_str("</g>\n");
    for (&x, label) in x_ticks.values.iter().zip(x_ticks.labels()) {
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            px(x),
            bottom + 20.0,
            xml_escape(&label)
        );
    }
    for (&y, label) in y_ticks.values.iter().zip(y_ticks.labels()) {
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            left - 8.0,
            py(y) + 4.5,
            xml_escape(&label)
        );
    }
    let mid_y = top + PANEL_H / 2.0;
    let _ = writeln!(
        s,
        r#"<text x="20" y="{mid_y:.2}" text-anchor="middle" transform="rotate(-90 20 {mid_y:.2})" font-size="14">{}</text>"#,
        xml_escape(panel.y_label)
    );
    if let Some(x_label) = x_label {
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="14">{}</text>"#,
            left + PLOT_W / 2.0,
            bottom + 42.0,
            xml_escape(x_label)
        );
    }
}

// =============================================================================================
// Section 2: the Table-1 reproduction report
// =============================================================================================

/// Our maximum errors for one run, in the quantities of the paper's Table 1: each is the signed
/// value where |error| is largest (the `max_*` statistics of the summary), in degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Table1Row {
    /// Run label; matched against the paper's motion states (see [`table1_markdown`]).
    pub label: String,
    /// Roll error, °.
    pub max_roll_err_deg: f64,
    /// Pitch error, °.
    pub max_pitch_err_deg: f64,
    /// Heading error, °.
    pub max_heading_err_deg: f64,
    /// Latitude error, °.
    pub max_lat_err_deg: f64,
    /// Longitude error, °.
    pub max_lon_err_deg: f64,
}

impl Table1Row {
    /// The five values in the column order of [`PAPER_TABLE1`].
    pub fn values(&self) -> [f64; 5] {
        [
            self.max_roll_err_deg,
            self.max_pitch_err_deg,
            self.max_heading_err_deg,
            self.max_lat_err_deg,
            self.max_lon_err_deg,
        ]
    }
}

/// The paper's Table 1, "Maximum values of system errors" (°), exactly as printed: motion state,
/// then roll, pitch, heading, latitude and longitude error. Gyro 0.1°/h, g-s misalignment
/// [1.2°, 1.3°, 1.5°], 6°/s rotation, 1 h at 20° N (§3.2). These are the authors' results, not
/// ground truth.
pub const PAPER_TABLE1: [(&str, [f64; 5]); 3] = [
    ("Static motion", [0.0131, 0.0063, 0.2021, -0.0152, -0.0239]),
    ("Land-motion", [0.0249, 0.0588, 3.4048, -0.1050, 0.8974]),
    ("Air-motion", [2.8832, 2.9230, 1.8963, -1.0299, -5.0984]),
];

/// Column headings of Table 1, in the order of [`PAPER_TABLE1`]'s values.
const TABLE1_QUANTITIES: [&str; 5] = [
    "Roll error",
    "Pitch error",
    "Heading error",
    "Latitude error",
    "Longitude error",
];

/// The fixed note on the paper's own inconsistencies (DESIGN.md). Numbers: at 20° N the WGS-84
/// meridian radius is 6343 km, so 1° of latitude is 110.7 km.
const PAPER_NOTE: &str = "\
The paper's printed numbers are not self-consistent. In §3.1 the steady-state latitude error \
from eq. (13) is given as δL = −0.0025°, and the text then calls it \"0.002° and equal to \
180 m\"; at 20° N one degree of latitude is about 110.7 km (WGS-84), so 0.0025° is about 277 m \
(278 m on a 6371 km sphere), 0.002° about 221 m, and 180 m would be 0.0016°. The formulas of \
eq. (13) are garbled in print, and the text around Figs. 3-6 speaks of errors \"of about 0.01°\" \
while the static heading error of Table 1 is 0.2021°. The values of Table 1 are therefore the \
authors' results to compare against, not ground truth; ours are checked against physics \
(exact identities and textbook error theory) and against the paper's qualitative claims.";

/// Lower-case letters and digits only, without a trailing "motion": "Land-motion", "land",
/// "LAND_MOTION" all become "land".
fn normalize_state(s: &str) -> String {
    let n: String = s
        .chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect();
    match n.strip_suffix("motion") {
        Some(stem) if !stem.is_empty() => stem.to_string(),
        _ => n,
    }
}

/// Index into [`PAPER_TABLE1`] of the motion state a run reproduces, if any.
fn paper_row_of(label: &str, paper_labels: &[&str]) -> Option<usize> {
    paper_labels
        .iter()
        .take(PAPER_TABLE1.len())
        .position(|l| *l == label)
        .or_else(|| {
            let n = normalize_state(label);
            PAPER_TABLE1
                .iter()
                .position(|(state, _)| normalize_state(state) == n)
        })
}

/// `x` with `digits` significant digits; scientific notation below 10⁻³ and from 10⁶.
fn sig(x: f64, digits: usize) -> String {
    if x.is_nan() {
        return "n/a".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let digits = digits.max(1);
    let mut e = x.abs().log10().floor() as i32;
    // Rounding can carry into the next decade (9.9996 → 10.00): redo with that exponent.
    let decimals = |e: i32| (digits as i32 - 1 - e).max(0) as usize;
    if format!("{:.*}", decimals(e), x.abs())
        .parse::<f64>()
        .unwrap_or(0.0)
        >= 10f64.powi(e + 1)
    {
        e += 1;
    }
    if !(-3..6).contains(&e) {
        format!("{:.*e}", digits - 1, x)
    } else if e >= digits as i32 {
        // More integer digits than significant ones: round them off (12345.6 → 12350).
        let unit = 10f64.powi(e + 1 - digits as i32);
        format!("{:.0}", (x / unit).round() * unit)
    } else {
        format!("{:.*}", decimals(e), x)
    }
}

/// Text for a Markdown table cell: pipes escaped, line breaks flattened.
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The Table-1 reproduction as a Markdown document.
///
/// (a) One table row per motion state, quantity and run: the paper's value as printed, ours,
/// and the ratio ours/paper (negative when the signs differ). A run reproduces
/// `PAPER_TABLE1[k]` when its label equals `paper_labels[k]` (so `paper_labels` names, in the
/// paper's order static, land, air, the runs of ours; extra entries are ignored) or, failing
/// that, when it names the state itself ("static", "Land-motion", "air_motion"). States no run
/// reproduces are shown with "—"; runs that reproduce no state get a table of their own.
/// (b) `interpretations`: how the paper's set-up was read, one bullet each.
/// (c) A fixed note on the paper's inconsistencies.
pub fn table1_markdown(
    ours: &[Table1Row],
    paper_labels: &[&str],
    interpretations: &[String],
) -> String {
    let matched: Vec<Option<usize>> = ours
        .iter()
        .map(|r| paper_row_of(&r.label, paper_labels))
        .collect();
    let mut s = String::new();
    s.push_str("# Table 1 reproduction\n\n");
    s.push_str(
        "Maximum errors (the signed value where |error| is largest), in degrees. Paper: Zhang, \
         Lai, Liu, Lü, \"Analysis of un-coincide coordinate error in single-axis rotating fiber \
         optic SINS\", Trans. NUAA 28(2), 2011, Table 1 \"Maximum values of system errors\". \
         Ratio = ours / paper; a negative ratio means the signs differ.\n\n",
    );
    s.push_str("| Motion state | Quantity | Paper (°) | Run | Ours (°) | Ours / paper |\n");
    s.push_str("|---|---|---:|---|---:|---:|\n");
    for (k, (state, paper)) in PAPER_TABLE1.iter().enumerate() {
        let runs: Vec<&Table1Row> = ours
            .iter()
            .zip(&matched)
            .filter(|(_, m)| **m == Some(k))
            .map(|(r, _)| r)
            .collect();
        for (q, quantity) in TABLE1_QUANTITIES.iter().enumerate() {
            // The paper prints four decimals; {:.4} reproduces its values digit for digit.
            let p = paper[q];
            if runs.is_empty() {
                let _ = writeln!(s, "| {state} | {quantity} | {p:.4} | — | — | — |");
            }
            for r in &runs {
                let o = r.values()[q];
                let _ = writeln!(
                    s,
                    "| {state} | {quantity} | {p:.4} | {} | {} | {} |",
                    md_cell(&r.label),
                    sig(o, 4),
                    sig(o / p, 3)
                );
            }
        }
    }

    let others: Vec<&Table1Row> = ours
        .iter()
        .zip(&matched)
        .filter(|(_, m)| m.is_none())
        .map(|(r, _)| r)
        .collect();
    if !others.is_empty() {
        s.push_str("\n## Runs without a counterpart in the paper\n\n| Run |");
        for q in TABLE1_QUANTITIES {
            let _ = write!(s, " {q} (°) |");
        }
        s.push_str("\n|---|");
        s.push_str(&"---:|".repeat(TABLE1_QUANTITIES.len()));
        s.push('\n');
        for r in others {
            let _ = write!(s, "| {} |", md_cell(&r.label));
            for v in r.values() {
                let _ = write!(s, " {} |", sig(v, 4));
            }
            s.push('\n');
        }
    }

    s.push_str("\n## How the paper's set-up was interpreted\n\n");
    if interpretations.is_empty() {
        s.push_str("- (none recorded)\n");
    }
    for i in interpretations {
        // A bullet is one line; continuation lines are indented to stay inside it.
        let _ = writeln!(s, "- {}", i.trim().replace('\n', "\n  "));
    }

    s.push_str("\n## On the paper's numbers\n\n");
    s.push_str(PAPER_NOTE);
    s.push('\n');
    s
}

/// Table-1 quantities of our runs as an aligned text table for the terminal, 4 significant
/// digits, numbers right-aligned.
pub fn table1_text(ours: &[Table1Row]) -> String {
    const HEAD: [&str; 6] = [
        "run",
        "roll (°)",
        "pitch (°)",
        "heading (°)",
        "lat (°)",
        "lon (°)",
    ];
    let rows: Vec<[String; 6]> = ours
        .iter()
        .map(|r| {
            let v = r.values();
            [
                r.label.replace(['\n', '\r'], " "),
                sig(v[0], 4),
                sig(v[1], 4),
                sig(v[2], 4),
                sig(v[3], 4),
                sig(v[4], 4),
            ]
        })
        .collect();
    // Widths in chars, not bytes: "°" is two bytes.
    let mut width = HEAD.map(|h| h.chars().count());
    for row in &rows {
        for (w, cell) in width.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let line = |cells: &[&str]| -> String {
        let mut l = String::new();
        for (c, (cell, w)) in cells.iter().zip(width).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            if c == 0 {
                let _ = write!(l, "{cell}{pad}");
            } else {
                let _ = write!(l, "  {pad}{cell}");
            }
        }
        l.push('\n');
        l
    };
    let mut s = line(&HEAD);
    let total: usize = width.iter().sum::<usize>() + 2 * (width.len() - 1);
    s.push_str(&"-".repeat(total));
    s.push('\n');
    for row in &rows {
        s.push_str(&line(&row.each_ref().map(String::as_str)));
    }
    s
}

// =============================================================================================
// Tests
// =============================================================================================

#[cfg(test)]
mod tests {
    use super::*;

    /// A series with every plotted column set to `f(t)`.
    fn synthetic(label: &str, n: usize, dt: f64, f: impl Fn(f64) -> f64) -> Series {
        let time_s: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let v: Vec<f64> = time_s.iter().map(|&t| f(t)).collect();
        let mut values = BTreeMap::new();
        for c in [
            "roll_err_deg",
            "pitch_err_deg",
            "heading_err_deg",
            "lat_err_deg",
            "lon_err_deg",
            "horiz_err_m",
        ] {
            values.insert(c.to_string(), v.clone());
        }
        Series {
            label: label.to_string(),
            time_s,
            values,
            prediction: None,
        }
    }

    /// Checks that tags are balanced and that every `&` starts an entity: enough XML
    /// well-formedness for what this module writes (no CDATA, no comments).
    fn check_xml(s: &str) {
        let mut stack: Vec<&str> = Vec::new();
        let mut rest = s;
        while let Some(open) = rest.find('<') {
            let text = &rest[..open];
            check_entities(text);
            let close = rest[open..].find('>').expect("unterminated tag") + open;
            let tag = &rest[open + 1..close];
            check_entities(tag);
            assert!(!tag.contains('<'), "`<` inside a tag: {tag}");
            if tag.starts_with('?') || tag.starts_with('!') {
            } else if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop(), Some(name.trim()), "mismatched </{name}>");
            } else if !tag.ends_with('/') {
                let name = tag.split_whitespace().next().expect("empty tag");
                stack.push(name);
            }
            rest = &rest[close + 1..];
        }
        check_entities(rest);
        assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    }

    fn check_entities(s: &str) {
        for (i, _) in s.match_indices('&') {
            let tail = &s[i..];
            assert!(
                ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                    .iter()
                    .any(|e| tail.starts_with(e)),
                "bare `&` at {tail:.20}"
            );
        }
    }

    #[test]
    fn plot_writes_all_figures_as_valid_svg() {
        let dir = tempfile::tempdir().unwrap();
        let series = [
            // 1 h at 1 s: the time axis is in minutes.
            synthetic("sin <0.1°/h> & co", 3601, 1.0, |t| {
                1e-2 * (t / 300.0).sin()
            }),
            synthetic("cos", 900, 2.0, |t| 5e-3 * (t / 200.0).cos()),
        ];
        let paths = write_figures(&series, dir.path()).unwrap();
        let names: Vec<String> = paths
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, FIGURE_FILES);
        for entry in fs::read_dir(dir.path()).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "left behind: {name}");
        }
        for (path, fig) in paths.iter().zip(&FIGURES) {
            let svg = fs::read_to_string(path).unwrap();
            assert!(svg.starts_with("<?xml"), "{}", path.display());
            assert!(svg.contains(r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1""#));
            assert!(svg.trim_end().ends_with("</svg>"));
            check_xml(&svg);
            assert_eq!(
                svg.matches(r#"<path class="series""#).count(),
                series.len() * fig.panels.len(),
                "{}",
                path.display()
            );
            assert!(svg.contains(">sin &lt;0.1°/h&gt; &amp; co</text>"));
            assert!(svg.contains(">cos</text>"));
            assert!(svg.contains("Time (min)"));
            assert!(svg.contains(&xml_escape(fig.title)));
            for panel in fig.panels {
                assert!(svg.contains(panel.y_label));
            }
        }
    }

    #[test]
    fn plot_short_run_in_seconds_and_constant_series() {
        let dir = tempfile::tempdir().unwrap();
        let series = [synthetic("flat", 100, 0.5, |_| 0.25)];
        write_figures(&series, dir.path()).unwrap();
        let svg = fs::read_to_string(dir.path().join("roll_err.svg")).unwrap();
        assert!(svg.contains("Time (s)"));
        check_xml(&svg);
        // A constant draws inside a real axis span, not a degenerate one (NaN coordinates).
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        let t = Ticks::new(0.25, 0.25);
        assert!(t.first() < 0.25 && t.last() > 0.25);
    }

    #[test]
    fn plot_errors_name_what_is_missing() {
        let dir = tempfile::tempdir().unwrap();
        let e = write_figures(&[], dir.path()).unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_USAGE);

        let empty = Series {
            label: "nothing".into(),
            ..Series::default()
        };
        let e = write_figures(&[empty], dir.path()).unwrap_err();
        assert!(e.message.contains("`nothing`") && e.message.contains("no samples"));

        let mut s = synthetic("partial", 10, 1.0, |t| t);
        s.values.remove("heading_err_deg");
        let e = write_figures(&[s.clone()], dir.path()).unwrap_err();
        assert!(e.message.contains("`partial`") && e.message.contains("`heading_err_deg`"));

        s.values.insert("heading_err_deg".into(), vec![0.0; 3]);
        let e = write_figures(&[s], dir.path()).unwrap_err();
        assert!(e.message.contains("3 values") && e.message.contains("has 10"));
        // Errors are found before anything is written.
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn plot_horizontal_error_derived_from_north_and_east() {
        let mut s = synthetic("ne", 5, 1.0, |_| 0.0);
        s.values.remove("horiz_err_m");
        s.values.insert("north_err_m".into(), vec![3.0; 5]);
        s.values.insert("east_err_m".into(), vec![4.0; 5]);
        assert_eq!(&*column(&s, "horiz_err_m").unwrap(), &[5.0; 5]);
    }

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

    #[test]
    fn plot_nan_breaks_lines() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let mut v = t.clone();
        v[4] = f64::NAN;
        v[7] = f64::NAN;
        let segs = segments(&t, &v, 0.0, 9.0, 100);
        let lens: Vec<usize> = segs.iter().map(Vec::len).collect();
        assert_eq!(lens, [4, 2, 2]);
        // Also in a decimated series.
        let t: Vec<f64> = (0..5000).map(f64::from).collect();
        let mut v = t.clone();
        v[2500] = f64::NAN;
        assert_eq!(segments(&t, &v, 0.0, 4999.0, 600).len(), 2);

        // In the SVG: one path per series, a new subpath after the gap, a dot for a lone point.
        let dir = tempfile::tempdir().unwrap();
        let mut s = synthetic("gappy", 10, 1.0, |t| t);
        let roll = s.values.get_mut("roll_err_deg").unwrap();
        roll[4] = f64::NAN;
        roll[6] = f64::NAN;
        write_figures(&[s], dir.path()).unwrap();
        let svg = fs::read_to_string(dir.path().join("roll_err.svg")).unwrap();
        let d = svg.split(r#"<path class="series" d=""#).nth(1).unwrap();
        let d = &d[..d.find('"').unwrap()];
        assert_eq!(d.matches('M').count(), 3, "{d}");
        assert!(d.contains("l0 0"), "{d}");
    }

    /// `synthetic` with a prediction: every column's mean `m(t)` and 1σ `sd(t)`.
    fn with_prediction(mut s: Series, m: impl Fn(f64) -> f64, sd: impl Fn(f64) -> f64) -> Series {
        let t = s.time_s.clone();
        let mut p = PredictedSeries {
            time_s: t.clone(),
            ..PredictedSeries::default()
        };
        for c in s.values.keys() {
            p.mean.insert(c.clone(), t.iter().map(|&t| m(t)).collect());
            p.sigma
                .insert(c.clone(), t.iter().map(|&t| sd(t)).collect());
        }
        s.prediction = Some(p);
        s
    }

    /// The `d` attributes of the paths of `class` in `svg`, in order.
    fn paths<'a>(svg: &'a str, class: &str) -> Vec<(&'a str, &'a str)> {
        let open = format!(r#"<path class="{class}" d=""#);
        svg.split(open.as_str())
            .skip(1)
            .map(|rest| {
                let d = &rest[..rest.find('"').unwrap()];
                let tag = &rest[..rest.find("/>").unwrap()];
                (d, tag)
            })
            .collect()
    }

    /// The y pixel coordinates of a path's points.
    fn ys(d: &str) -> Vec<f64> {
        d.split(['M', 'L'])
            .filter(|p| !p.is_empty())
            .map(|p| p.split_whitespace().nth(1).unwrap().parse().unwrap())
            .collect()
    }

    #[test]
    fn plot_overlays_the_prediction_dashed_with_a_dotted_envelope() {
        let dir = tempfile::tempdir().unwrap();
        // The first run with a prediction far above its own values (the axis must take it
        // in), the second without.
        let a = with_prediction(
            synthetic("run a", 600, 1.0, |t| 1e-3 * (t / 60.0).sin()),
            |t| 5e-3 + 1e-6 * t,
            |t| 1e-3 + 1e-6 * t,
        );
        let b = synthetic("run b", 600, 1.0, |t| -1e-3 * (t / 90.0).cos());
        let paths_written = write_figures(&[a, b], dir.path()).unwrap();
        for (path, fig) in paths_written.iter().zip(&FIGURES) {
            let svg = fs::read_to_string(path).unwrap();
            check_xml(&svg);
            let n = fig.panels.len();
            assert_eq!(paths(&svg, "series").len(), 2 * n, "{}", fig.file);
            let predicted = paths(&svg, "predicted");
            let sigma = paths(&svg, "sigma");
            assert_eq!(
                predicted.len(),
                n,
                "one predicted mean per panel: {}",
                fig.file
            );
            assert_eq!(
                sigma.len(),
                2 * n,
                "mean − σ and mean + σ per panel: {}",
                fig.file
            );
            // In the colour of run a (the first), dashed; the envelope thin and dotted.
            for (_, tag) in &predicted {
                assert!(
                    tag.contains(&format!(r#"stroke="{}""#, PALETTE[0])),
                    "{tag}"
                );
                assert!(tag.contains(r#"stroke-dasharray="6 4""#), "{tag}");
            }
            for (_, tag) in &sigma {
                assert!(
                    tag.contains(&format!(r#"stroke="{}""#, PALETTE[0])),
                    "{tag}"
                );
                assert!(tag.contains(r#"stroke-dasharray="1 3""#), "{tag}");
                assert!(tag.contains(r#"stroke-width="0.9""#), "{tag}");
            }
            // Every predicted point inside its panel: the y axis covers mean ± σ.
            let top0 = if n > 1 { TOP_MULTI } else { TOP_SINGLE };
            for (p, (mean, env)) in predicted.iter().zip(sigma.chunks(2)).enumerate() {
                let top = top0 + p as f64 * (PANEL_H + PANEL_GAP);
                let (mean, lo, hi) = (ys(mean.0), ys(env[0].0), ys(env[1].0));
                let all: Vec<f64> = mean.iter().chain(&lo).chain(&hi).copied().collect();
                assert_eq!(all.len(), 3 * 600);
                assert!(
                    all.iter()
                        .all(|y| (top - 1e-6..=top + PANEL_H + 1e-6).contains(y)),
                    "{}: a predicted point outside panel {p}",
                    fig.file
                );
                // mean + σ is above (smaller y) the mean, mean − σ below.
                assert!(lo[0] > mean[0] && hi[0] < mean[0]);
            }
            // Legend: run a, "run a (predicted)" with a dashed sample line, run b; no entry
            // for a prediction run b does not have.
            assert!(svg.contains(">run a</text>") && svg.contains(">run b</text>"));
            assert!(svg.contains(">run a (predicted)</text>"));
            assert!(!svg.contains("run b (predicted)"));
            assert_eq!(svg.matches("(predicted)").count(), 1);
            assert!(svg.contains(&format!(
                r#"stroke="{}" stroke-width="2" stroke-dasharray="6 4"/>"#,
                PALETTE[0]
            )));
        }
    }

    #[test]
    fn plot_without_a_prediction_has_no_overlay() {
        let dir = tempfile::tempdir().unwrap();
        let series = [synthetic("plain", 100, 1.0, |t| t)];
        for path in write_figures(&series, dir.path()).unwrap() {
            let svg = fs::read_to_string(&path).unwrap();
            assert!(!svg.contains(r#"class="predicted""#), "{}", path.display());
            assert!(!svg.contains(r#"class="sigma""#), "{}", path.display());
            assert!(!svg.contains("(predicted)"), "{}", path.display());
            assert!(
                !svg.contains(r#"stroke-dasharray="6 4""#),
                "{}",
                path.display()
            );
        }
    }

    #[test]
    fn plot_a_prediction_with_gaps_and_bad_columns() {
        // NaN in σ breaks the envelope, not the mean.
        let dir = tempfile::tempdir().unwrap();
        let s = with_prediction(
            synthetic("gappy", 10, 1.0, |t| t),
            |t| t,
            |t| if t == 4.0 { f64::NAN } else { 1.0 },
        );
        write_figures(&[s], dir.path()).unwrap();
        let svg = fs::read_to_string(dir.path().join("roll_err.svg")).unwrap();
        assert_eq!(paths(&svg, "predicted")[0].0.matches('M').count(), 1);
        for (d, _) in paths(&svg, "sigma") {
            assert_eq!(d.matches('M').count(), 2, "{d}");
        }
        // A missing or short predicted column is an error naming the run and the column,
        // found before anything is written.
        let dir = tempfile::tempdir().unwrap();
        let mut s = with_prediction(synthetic("odd", 10, 1.0, |t| t), |t| t, |_| 1.0);
        let p = s.prediction.as_mut().unwrap();
        p.mean.remove("heading_err_deg");
        let e = write_figures(std::slice::from_ref(&s), dir.path()).unwrap_err();
        assert_eq!(e.code, crate::error::EXIT_USAGE);
        assert!(
            e.message.contains("prediction of run `odd`")
                && e.message.contains("mean of `heading_err_deg`"),
            "{}",
            e.message
        );
        let p = s.prediction.as_mut().unwrap();
        p.mean.insert("heading_err_deg".into(), vec![0.0; 10]);
        p.sigma.insert("lat_err_deg".into(), vec![0.0; 3]);
        let e = write_figures(&[s], dir.path()).unwrap_err();
        assert!(
            e.message.contains("1σ of `lat_err_deg` has 3 values") && e.message.contains("has 10"),
            "{}",
            e.message
        );
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn plot_table1_constants_as_printed() {
        // Table 1 of the paper, digits as printed (the paper groups them: "0.013 1").
        assert_eq!(PAPER_TABLE1[0].0, "Static motion");
        assert_eq!(PAPER_TABLE1[1].1[2], 3.4048);
        assert_eq!(PAPER_TABLE1[2].1[4], -5.0984);
    }

    fn row(label: &str, v: [f64; 5]) -> Table1Row {
        Table1Row {
            label: label.into(),
            max_roll_err_deg: v[0],
            max_pitch_err_deg: v[1],
            max_heading_err_deg: v[2],
            max_lat_err_deg: v[3],
            max_lon_err_deg: v[4],
        }
    }

    #[test]
    fn plot_table1_markdown() {
        let paper_static = PAPER_TABLE1[0].1;
        let ours = [
            row("paper-static", paper_static.map(|x| 2.0 * x)),
            row("land", PAPER_TABLE1[1].1.map(|x| -0.5 * x)),
            row("two-axis | extra", [1e-5, 2e-5, 3e-5, 4e-5, 5e-5]),
        ];
        let interp = vec![
            "Gyro accuracy 0.1°/h read as a constant bias on each gyro".to_string(),
            "Eulerian angles [1.2°, 1.3°, 1.5°] read as (α, β, γ)".to_string(),
        ];
        let md = table1_markdown(&ours, &["paper-static"], &interp);
        for (_, values) in PAPER_TABLE1 {
            for v in values {
                assert!(
                    md.contains(&format!("| {v:.4} |")),
                    "paper value {v:.4} missing"
                );
            }
        }
        for printed in [
            "0.0131", "-0.0152", "2.9230", "-0.1050", "3.4048", "-5.0984",
        ] {
            assert!(md.contains(printed));
        }
        // Ratio is ours / paper.
        let line = |state: &str, q: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("| {state} | {q} |")))
                .unwrap_or_else(|| panic!("no row {state} {q}"))
                .to_string()
        };
        assert_eq!(
            line("Static motion", "Roll error"),
            "| Static motion | Roll error | 0.0131 | paper-static | 0.02620 | 2.00 |"
        );
        assert!(line("Land-motion", "Heading error").ends_with("| -1.702 | -0.500 |"));
        assert!(line("Air-motion", "Pitch error").ends_with("| — | — | — |"));
        assert!(md.contains("## Runs without a counterpart in the paper"));
        assert!(md.contains("| two-axis \\| extra | 1.000e-5 |"));
        for i in &interp {
            assert!(md.contains(&format!("- {i}\n")));
        }
        assert!(md.contains("δL = −0.0025°") && md.contains("180 m") && md.contains("277 m"));
        assert!(md.contains("not ground truth"));
    }

    #[test]
    fn plot_table1_text_aligned() {
        let ours = [
            row("static", [0.0123456, 0.006, 0.2021, -0.0152, -0.0239]),
            row(
                "a much longer label",
                [1.23456, 12345.6, 9.99996, -1e-7, 0.0],
            ),
        ];
        let text = table1_text(&ours);
        let widths: Vec<usize> = text.lines().map(|l| l.chars().count()).collect();
        assert_eq!(widths.len(), 4);
        assert!(widths.iter().all(|w| *w == widths[0]), "{text}");
        for cell in [
            "0.01235",
            "0.006000",
            "1.235",
            "12350",
            "10.00",
            "-1.000e-7",
            " 0",
        ] {
            assert!(text.contains(cell), "{cell} missing in\n{text}");
        }
    }
}
