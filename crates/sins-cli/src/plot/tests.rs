//! The figures as a reader gets them: valid SVG, every run and prediction drawn, errors
//! before anything is written.

use super::axes::Ticks;
use super::data::column;
use super::layout::{FIGURES, PALETTE, PANEL_GAP, PANEL_H, TOP_MULTI, TOP_SINGLE};
use super::lines::segments;
use super::svg::xml_escape;
use super::*;
use std::collections::BTreeMap;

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
