//! What the figures show and how: the five figures and their panels, the page geometry, the
//! colours and dash patterns of the runs and of their predictions.

/// Dash pattern of a predicted mean.
pub(super) const PREDICTED_DASH: &str = "6 4";
/// Dash pattern and width of the ±1σ envelope lines.
pub(super) const SIGMA_DASH: &str = "1 3";
pub(super) const SIGMA_WIDTH: f64 = 0.9;

/// The file names [`write_figures`](super::write_figures) writes, in this order.
pub const FIGURE_FILES: [&str; 5] = [
    "roll_err.svg",
    "pitch_err.svg",
    "heading_err.svg",
    "latlon_err.svg",
    "horiz_err.svg",
];

/// One panel: a column drawn against time.
pub(super) struct PanelSpec {
    pub(super) column: &'static str,
    /// Heading above the panel; empty for single-panel figures, whose title says it all.
    pub(super) subtitle: &'static str,
    pub(super) y_label: &'static str,
}

/// One SVG file: a title and one or more panels stacked over a shared time axis.
pub(super) struct FigureSpec {
    pub(super) file: &'static str,
    pub(super) title: &'static str,
    pub(super) panels: &'static [PanelSpec],
}

pub(super) const FIGURES: [FigureSpec; 5] = [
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
pub(super) const WIDTH: f64 = 800.0;
/// Left margin: room for the rotated y label and tick labels such as `−1.5×10⁻⁶`.
pub(super) const MARGIN_L: f64 = 100.0;
pub(super) const MARGIN_R: f64 = 24.0;
/// Plot-area height of one panel, px.
pub(super) const PANEL_H: f64 = 340.0;
/// Vertical distance between stacked panels: x tick labels of the upper one, subtitle of the
/// lower one.
pub(super) const PANEL_GAP: f64 = 72.0;
/// Above the first panel: the title, plus a subtitle in multi-panel figures.
pub(super) const TOP_SINGLE: f64 = 50.0;
pub(super) const TOP_MULTI: f64 = 72.0;
pub(super) const PLOT_W: f64 = WIDTH - MARGIN_L - MARGIN_R;
/// Run length above which the time axis is in minutes rather than seconds.
pub(super) const MINUTES_ABOVE_S: f64 = 600.0;
pub(super) const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Okabe-Ito colours (colour-blind safe), ordered for contrast on white; the yellow, which is
/// hard to see on white, comes last.
pub(super) const PALETTE: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442",
];
/// After the eight colours are used up, the cycle repeats dashed, then dotted, so that more
/// than eight runs stay distinguishable.
pub(super) const DASHES: [&str; 3] = ["", "7 4", "2 3"];

/// Line style of the `i`-th series: (colour, dash array or "").
pub(super) fn style(i: usize) -> (&'static str, &'static str) {
    (
        PALETTE[i % PALETTE.len()],
        DASHES[(i / PALETTE.len()) % DASHES.len()],
    )
}
