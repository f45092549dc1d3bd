//! `sinsrot align`: the self-alignment of a scenario alone (`sins_core::align`, the entry
//! point the run uses before it navigates): the final φ against truth, the filter's 1σ, the
//! bias estimates against the increments' true mean errors, the still table's closed form;
//! `align.json`, `align.csv` (1 Hz) and `align.svg` (heading error and ±1σ against time).
//! `--compare-table` aligns still, continuous and on the scheme side by side.

use crate::args::AlignArgs;
use crate::error::CliError;
use crate::exec::{load_scenario, overwrite_if};
use crate::output::{json_text, prepare_dir, write_atomic};
use serde_json::{json, Value};
use sins_core::scenario::Scenario;
use sins_core::{AlignOutcome, AlignSample, AlignTable, ARCSEC, DPH, UG};
use std::fmt::Write as _;

/// One alignment: its label, its scenario, its history and its outcome.
struct Aligned {
    label: String,
    scenario: Scenario,
    history: Vec<AlignSample>,
    outcome: AlignOutcome,
}

/// `sinsrot align`: returns the exit status.
pub fn align_cmd(a: &AlignArgs) -> Result<i32, CliError> {
    let (_, base) = load_scenario(&a.scenario)?;
    let mut pairs = vec![("nav.init".to_string(), "\"self-align\"".to_string())];
    pairs.extend(a.set.iter().cloned());
    let scenario = base.with_overrides(&pairs)?;
    let tables: Vec<Option<AlignTable>> = if a.compare_table {
        AlignTable::ALL.iter().copied().map(Some).collect()
    } else {
        vec![None]
    };
    let mut all = Vec::new();
    for t in tables {
        let s = match t {
            Some(t) => scenario.with_override("alignment.table", t.as_str())?,
            None => scenario.clone(),
        };
        let mut history = Vec::new();
        let outcome = sins_core::align(&s.to_sim_config(), &mut |r| history.push(*r))
            .map_err(|e| CliError::failure(format!("align: {e}")))?;
        all.push(Aligned {
            label: s.alignment.table.as_str().to_string(),
            scenario: s,
            history,
            outcome,
        });
    }
    prepare_dir(&a.out, overwrite_if(a.force))?;
    let json = if a.compare_table {
        Value::Object(all.iter().map(|x| (x.label.clone(), to_json(x))).collect())
    } else {
        to_json(&all[0])
    };
    write_atomic(&a.out.join("align.json"), json_text(&json).as_bytes())?;
    write_atomic(&a.out.join("align.csv"), csv_text(&all).as_bytes())?;
    write_atomic(&a.out.join("align.svg"), svg(&all).as_bytes())?;
    let text = if a.compare_table {
        compare_text(&all)
    } else {
        text(&all[0])
    };
    crate::output::print(&text)?;
    crate::output::print(&format!(
        "wrote align.json, align.csv and align.svg in {}\n",
        a.out.display()
    ))?;
    Ok(0)
}

fn arcsec(v: [f64; 3]) -> [f64; 3] {
    v.map(|x| x / ARCSEC)
}

fn per(v: [f64; 3], unit: f64) -> [f64; 3] {
    v.map(|x| x / unit)
}

/// The fields of issue #24 (kept exactly), then the context.
fn to_json(x: &Aligned) -> Value {
    let o = &x.outcome;
    let s = &x.scenario;
    json!({
        "phi_arcsec": arcsec(o.last.phi_rad),
        "body_phi_arcsec": arcsec(o.last.body_phi_rad),
        "sigma_arcsec": o.last.sigma_rad.map(arcsec),
        "closed_form_arcsec": o.closed_form_rad.map(arcsec),
        "gyro_bias_estimate_dph": per(o.last.gyro_bias_estimate_rps, DPH),
        "accel_bias_estimate_ug": per(o.last.accel_bias_estimate_mps2, UG),
        "gyro_bias_true_dph": o.true_bias.map(|(e, _)| per(e, DPH)),
        "accel_bias_true_ug": o.true_bias.map(|(_, d)| per(d, UG)),
        "gyro_bias_sigma_dph": per(o.gyro_bias_sigma_rps, DPH),
        "accel_bias_sigma_ug": per(o.accel_bias_sigma_mps2, UG),
        "heading_err_arcsec": o.heading_err_rad / ARCSEC,
        "duration_s": o.duration_s,
        "mode": s.nav.mode.as_str(),
        "method": s.alignment.method.as_str(),
        "table": s.alignment.table.as_str(),
        "frame": frame(s),
    })
}

/// The frame the computer aligns in the scenario's mode.
fn frame(s: &Scenario) -> &'static str {
    match s.nav.mode {
        sins_core::FidelityMode::Physical => "g",
        sins_core::FidelityMode::Equivalent => "b",
    }
}

/// A number for the tables: 3 decimals, `—` for none.
fn n(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        "—".into()
    }
}

fn row(name: &str, v: Option<[f64; 3]>) -> String {
    let c = v.map_or(["—".to_string(), "—".into(), "—".into()], |v| {
        v.map(n)
    });
    format!("{name:<28}{:>12}{:>12}{:>12}\n", c[0], c[1], c[2])
}

/// The terminal table of one alignment.
fn text(x: &Aligned) -> String {
    let o = &x.outcome;
    let s = &x.scenario;
    let mut t = format!(
        "alignment of {}: {} s, {}, table {}, {} mode (aligns {})\n",
        s.name,
        n(o.duration_s),
        s.alignment.method.as_str(),
        s.alignment.table.as_str(),
        s.nav.mode.as_str(),
        frame(s)
    );
    t.push_str(&format!(
        "{:<28}{:>12}{:>12}{:>12}\n",
        "", "E (″)", "N (″)", "U (″)"
    ));
    t.push_str(&row("φ against truth", Some(arcsec(o.last.phi_rad))));
    t.push_str(&row("filter 1σ", o.last.sigma_rad.map(arcsec)));
    t.push_str(&row("closed form (still)", o.closed_form_rad.map(arcsec)));
    t.push_str(&row(
        "body φ handed over",
        Some(arcsec(o.last.body_phi_rad)),
    ));
    t.push_str(&format!("{:<28}{:>12}{:>12}{:>12}\n", "", "x", "y", "z"));
    t.push_str(&row(
        "gyro bias estimate (°/h)",
        Some(per(o.last.gyro_bias_estimate_rps, DPH)),
    ));
    t.push_str(&row(
        "gyro bias true (°/h)",
        o.true_bias.map(|(e, _)| per(e, DPH)),
    ));
    t.push_str(&row(
        "accel bias estimate (µg)",
        Some(per(o.last.accel_bias_estimate_mps2, UG)),
    ));
    t.push_str(&row(
        "accel bias true (µg)",
        o.true_bias.map(|(_, d)| per(d, UG)),
    ));
    let _ = writeln!(
        t,
        "heading error handed over: {}″",
        n(o.heading_err_rad / ARCSEC)
    );
    t
}

/// Still, continuous and scheme side by side.
fn compare_text(all: &[Aligned]) -> String {
    let mut t = format!(
        "{:<12}{:>12}{:>12}{:>12}{:>12}{:>14}\n",
        "table", "φ_E (″)", "φ_N (″)", "φ_U (″)", "1σ_U (″)", "heading (″)"
    );
    for x in all {
        let o = &x.outcome;
        let p = arcsec(o.last.phi_rad);
        let _ = writeln!(
            t,
            "{:<12}{:>12}{:>12}{:>12}{:>12}{:>14}",
            x.label,
            n(p[0]),
            n(p[1]),
            n(p[2]),
            o.last.sigma_rad.map_or("—".into(), |s| n(s[2] / ARCSEC)),
            n(o.heading_err_rad / ARCSEC)
        );
    }
    t
}

/// The 1 Hz history, one block of rows per alignment (`table` names it).
fn csv_text(all: &[Aligned]) -> String {
    let mut t = String::from(
        "table,t_s,stage,phi_e_arcsec,phi_n_arcsec,phi_u_arcsec,body_phi_e_arcsec,\
         body_phi_n_arcsec,body_phi_u_arcsec,sigma_e_arcsec,sigma_n_arcsec,sigma_u_arcsec,\
         gyro_bias_x_dph,gyro_bias_y_dph,gyro_bias_z_dph,accel_bias_x_ug,accel_bias_y_ug,\
         accel_bias_z_ug\n",
    );
    for x in all {
        for r in &x.history {
            let mut cells = vec![
                x.label.clone(),
                format!("{}", r.t_s),
                if r.fine { "fine" } else { "coarse" }.to_string(),
            ];
            let mut put = |v: [f64; 3]| {
                cells.extend(v.iter().map(|y| {
                    if y.is_finite() {
                        format!("{y}")
                    } else {
                        String::new()
                    }
                }))
            };
            put(arcsec(r.phi_rad));
            put(arcsec(r.body_phi_rad));
            put(r.sigma_rad.map_or([f64::NAN; 3], arcsec));
            put(per(r.gyro_bias_estimate_rps, DPH));
            put(per(r.accel_bias_estimate_mps2, UG));
            t.push_str(&cells.join(","));
            t.push('\n');
        }
    }
    t
}

/// The heading error (+φ_U of the aligned frame: the heading error of a level vehicle) and
/// its ±1σ against time, one colour per alignment: a small SVG 1.1 figure.
fn svg(all: &[Aligned]) -> String {
    const W: f64 = 720.0;
    const H: f64 = 400.0;
    const L: f64 = 80.0;
    const R: f64 = 20.0;
    const T: f64 = 30.0;
    const B: f64 = 50.0;
    const COLOURS: [&str; 3] = ["#1f77b4", "#d62728", "#2ca02c"];
    let t_max = all
        .iter()
        .map(|x| x.outcome.duration_s)
        .fold(1.0_f64, f64::max);
    // The range: the heading and its envelope in the fine stage (the coarse stage's first
    // seconds can be degrees off and would flatten the figure).
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for x in all {
        for r in x
            .history
            .iter()
            .filter(|r| r.fine || x.history.iter().all(|q| !q.fine))
        {
            let u = r.phi_rad[2] / ARCSEC;
            let s = r.sigma_rad.map_or(0.0, |s| s[2] / ARCSEC);
            if u.is_finite() {
                lo = lo.min(u - s);
                hi = hi.max(u + s);
            }
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let px = |t: f64| L + (W - L - R) * t / t_max;
    let py = |y: f64| T + (H - T - B) * (hi - y.clamp(lo, hi)) / (hi - lo);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{W}\" height=\"{H}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{W}\" height=\"{H}\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"18\" text-anchor=\"middle\">Heading error φ_U and ±1σ during the alignment</text>\n\
         <rect x=\"{L}\" y=\"{T}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n",
        W / 2.0,
        W - L - R,
        H - T - B
    );
    for k in 0..=4 {
        let y = lo + (hi - lo) * f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{:.3}</text>",
            L - 6.0,
            py(y) + 4.0,
            y
        );
        let t = t_max * f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{:.0}</text>",
            px(t),
            H - B + 18.0,
            t
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time since the alignment began (s)</text>\n\
         <text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">φ_U (″)</text>",
        (L + W - R) / 2.0,
        H - 12.0,
        (T + H - B) / 2.0,
        (T + H - B) / 2.0
    );
    for (i, x) in all.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let line = |f: &dyn Fn(&AlignSample) -> Option<f64>| -> String {
            x.history
                .iter()
                .filter_map(|r| f(r).filter(|y| y.is_finite()).map(|y| (r.t_s, y)))
                .map(|(t, y)| format!("{:.1},{:.1}", px(t), py(y)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let u = |r: &AlignSample| Some(r.phi_rad[2] / ARCSEC);
        let up = |r: &AlignSample| r.sigma_rad.map(|s| (r.phi_rad[2] + s[2]) / ARCSEC);
        let dn = |r: &AlignSample| r.sigma_rad.map(|s| (r.phi_rad[2] - s[2]) / ARCSEC);
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\" points=\"{}\"/>",
            line(&u)
        );
        for env in [line(&up), line(&dn)] {
            let _ = writeln!(
                s,
                "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"0.8\" stroke-dasharray=\"3,3\" points=\"{env}\"/>"
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" fill=\"{c}\">{} (dashed: ±1σ)</text>",
            L + 10.0,
            T + 16.0 + 14.0 * i as f64,
            x.label
        );
    }
    s.push_str("</svg>\n");
    s
}
