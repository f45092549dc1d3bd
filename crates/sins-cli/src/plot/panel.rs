//! One panel: grid, axes, ticks and labels, and a line per series (with its prediction).
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

use super::axes::{finite_range, Ticks};
use super::data::Overlay;
use super::layout::{
    style, PanelSpec, MARGIN_L, PANEL_H, PLOT_W, PREDICTED_DASH, SIGMA_DASH, SIGMA_WIDTH,
};
use super::lines::segments;
use super::svg::{dash_attr, xml_escape};
use std::borrow::Cow;
use std::fmt::Write as _;

/// The `d` of an SVG path through the finite points of `t`, `v` (a new subpath after each gap,
/// a dot for a lone point), in pixels.
pub(super) fn path_d(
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
pub(super) fn render_panel(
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
