//! One SVG document: the title, its panels stacked over a shared time axis, the legend.
//!
//! Text is built with `write!` into a `String`; writing to a `String` cannot fail, so the
//! `fmt::Result`s are discarded with `let _ =`.

use super::axes::{finite_range, Ticks};
use super::data::{column, overlay, Overlay, Series};
use super::layout::{
    style, FigureSpec, FIGURES, FONT, MARGIN_L, MARGIN_R, MINUTES_ABOVE_S, PANEL_GAP, PANEL_H,
    PREDICTED_DASH, TOP_MULTI, TOP_SINGLE, WIDTH,
};
use super::panel::render_panel;
use super::svg::{dash_attr, text_width, xml_escape};
use crate::error::CliError;
use std::borrow::Cow;
use std::fmt::Write as _;

/// Renders all figures as (file name, SVG text) after checking the input.
pub(super) fn render_figures(series: &[Series]) -> Result<Vec<(&'static str, String)>, CliError> {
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
pub(super) struct FigureData<'a, 'b> {
    pub(super) columns: &'a [Vec<Cow<'b, [f64]>>],
    pub(super) overlays: &'a [Vec<Option<Overlay>>],
    pub(super) times: &'a [Vec<f64>],
    pub(super) pred_times: &'a [Option<Vec<f64>>],
}

/// One entry of the legend.
pub(super) struct LegendEntry {
    pub(super) label: String,
    pub(super) colour: &'static str,
    pub(super) dash: &'static str,
    pub(super) width: f64,
}

/// Legend layout: rows of (entry index, x) entries flowing left to right.
pub(super) fn legend_rows(labels: &[&str]) -> Vec<Vec<(usize, f64)>> {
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
pub(super) fn render_figure(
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
