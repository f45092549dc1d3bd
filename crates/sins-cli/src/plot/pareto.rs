//! A Pareto chart: one horizontal bar per item, largest first, on a linear axis from zero
//! with 1-2-5 ticks (the error budget's chart). Same hand-written SVG as the figures.

use super::axes::Ticks;
use super::svg::{text_width, xml_escape};
use std::fmt::Write as _;

/// One bar: its label, its length (≥ 0, the axis unit) and its fill colour.
pub struct Bar {
    /// The label left of the bar.
    pub label: String,
    /// The length.
    pub value: f64,
    /// An SVG colour.
    pub colour: &'static str,
}

/// The chart as an SVG document: `title` above, `axis` (with its unit) below, the bars in
/// the order given, a legend of (colour, meaning) pairs at the bottom.
pub fn pareto_svg(title: &str, axis: &str, bars: &[Bar], legend: &[(&str, &str)]) -> String {
    let bar_h = 18.0;
    let gap = 6.0;
    let label_w = bars
        .iter()
        .map(|b| text_width(&b.label))
        .fold(120.0f64, f64::max)
        + 16.0;
    let plot_w = 520.0;
    let top = 40.0;
    let plot_h = bars.len() as f64 * (bar_h + gap) + gap;
    let width = label_w + plot_w + 90.0;
    let height = top + plot_h + 80.0;
    let hi = bars
        .iter()
        .map(|b| b.value)
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let ticks = Ticks::new(0.0, if hi > 0.0 { hi } else { 1.0 });
    let (t0, t1) = (ticks.first(), ticks.last());
    let x = |v: f64| label_w + (v - t0) / (t1 - t0) * plot_w;
    let mut s = String::new();
    let _ = write!(
        s,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" \
         version=\"1.1\" width=\"{width:.0}\" height=\"{height:.0}\" \
         font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" \
         fill=\"white\"/>\n<text x=\"{:.1}\" y=\"22\" text-anchor=\"middle\" \
         font-size=\"15\">{}</text>\n",
        width / 2.0,
        xml_escape(title)
    );
    for (v, l) in ticks.values.iter().zip(ticks.labels()) {
        let xv = x(*v);
        let _ = writeln!(
            s,
            "<line x1=\"{xv:.1}\" y1=\"{top:.1}\" x2=\"{xv:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>\
             <text x=\"{xv:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            top + plot_h,
            top + plot_h + 16.0,
            xml_escape(&l)
        );
    }
    for (i, b) in bars.iter().enumerate() {
        let y = top + gap + i as f64 * (bar_h + gap);
        let w = if b.value.is_finite() {
            (x(b.value.max(0.0)) - x(0.0)).max(0.0)
        } else {
            0.0
        };
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\
             <rect x=\"{:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{bar_h:.1}\" fill=\"{}\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\">{}</text>",
            label_w - 8.0,
            y + bar_h - 4.0,
            xml_escape(&b.label),
            x(0.0),
            b.colour,
            x(0.0) + w + 4.0,
            y + bar_h - 5.0,
            xml_escape(&format!("{:.3e}", b.value))
        );
    }
    let _ = writeln!(
        s,
        "<line x1=\"{:.1}\" y1=\"{top:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\"/>\
         <line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\"/>\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
        x(0.0),
        x(0.0),
        top + plot_h,
        x(0.0),
        top + plot_h,
        x(t1),
        top + plot_h,
        label_w + plot_w / 2.0,
        top + plot_h + 36.0,
        xml_escape(axis)
    );
    let mut lx = label_w;
    let ly = top + plot_h + 60.0;
    for (colour, meaning) in legend {
        let _ = writeln!(
            s,
            "<rect x=\"{lx:.1}\" y=\"{:.1}\" width=\"14\" height=\"10\" fill=\"{colour}\"/>\
             <text x=\"{:.1}\" y=\"{ly:.1}\">{}</text>",
            ly - 10.0,
            lx + 20.0,
            xml_escape(meaning)
        );
        lx += 40.0 + text_width(meaning);
    }
    s.push_str("</svg>\n");
    s
}
