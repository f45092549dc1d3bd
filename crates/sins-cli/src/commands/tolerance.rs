//! `sinsrot tolerance`: the calibration tolerances of `sins_core::tolerance` on a scenario,
//! computed on all cores, as a terminal table, `tolerance.md` and `tolerance.json`.

use crate::args::ToleranceArgs;
use crate::error::CliError;
use crate::exec::{interrupted, load_scenario};
use crate::output::{json_text, prepare_dir, write_atomic};
use rayon::prelude::*;
use serde_json::{json, Value};
use sins_core::analytic::LINEAR_LIMIT_RAD;
use sins_core::tolerance::{
    analyse, check, Confirmed, Tolerances, Values, DUAL_AXIS_ANGLES, MAX_ARCSEC,
};
use sins_core::DEG;
use sins_core::QUANTITIES;
use std::fmt::Write as _;

/// `sinsrot tolerance`: returns the exit status.
pub fn tolerance(a: &ToleranceArgs) -> Result<i32, CliError> {
    let (label, base) = load_scenario(&a.scenario)?;
    let scenario = base.with_overrides(&crate::exec::scheme_then_set(&a.scheme, &a.set)?)?;
    let cfg = scenario.to_sim_config();
    check(&cfg).map_err(CliError::usage)?;
    sins_core::limits::checked_steps(&scenario).map_err(CliError::usage)?;
    let runs = sins_core::tolerance::run_count(&cfg);
    crate::work::announce(
        &crate::work::of_runs("tolerance", &cfg, runs, a.jobs),
        a.yes,
    )?;
    prepare_dir(&a.out, crate::exec::overwrite_if(a.force))?;
    let pool = crate::exec::worker_pool(a.jobs)?;
    let map = |n: usize, f: &(dyn Fn(usize) -> Values + Sync)| -> Vec<Values> {
        pool.install(|| (0..n).into_par_iter().map(f).collect())
    };
    let stop = || interrupted();
    let Some(t) = analyse(&cfg, &a.budget, &map, &stop) else {
        return crate::exec::no_result(&[&cfg]);
    };
    if t.baseline_largest_angle_rad > LINEAR_LIMIT_RAD {
        eprintln!(
            "sinsrot: note: {}",
            sins_core::analytic::outside_linear_regime(t.baseline_largest_angle_rad)
                .unwrap_or_default()
        );
    }
    let md = markdown(&label, &t);
    write_atomic(&a.out.join("tolerance.md"), md.as_bytes())?;
    write_atomic(
        &a.out.join("tolerance.json"),
        json_text(&to_json(&label, &scenario.to_toml(), &t)).as_bytes(),
    )?;
    crate::output::print(&text(&t))?;
    crate::output::print(&format!(
        "wrote tolerance.md and tolerance.json in {}\n",
        a.out.display()
    ))?;
    Ok(0)
}

/// The tolerance as text: `> 3600` where the budget is not reached in the searched range.
fn arcsec(c: &Confirmed) -> String {
    match c.tolerance_arcsec {
        Some(t) => format!("{t:.1}"),
        None => format!("> {MAX_ARCSEC:.0}"),
    }
}

/// Simulated cost over the budget, as a ratio.
fn ratio(c: &Confirmed, limit: f64) -> String {
    c.simulated
        .map_or("—".into(), |s| format!("{:.3}", s / limit))
}

/// The rows: label, tolerance, simulated cost, ratio.
fn rows(t: &Tolerances) -> Vec<[String; 4]> {
    let unit = QUANTITIES[t.budget.quantity].1;
    t.rows()
        .iter()
        .map(|r| {
            let sign = match r.sign {
                Some(s) if s < 0.0 => " (−)",
                Some(_) => " (+)",
                None => "",
            };
            let c = &r.confirmed;
            [
                format!("{}{sign}", r.label),
                arcsec(c),
                c.simulated
                    .map_or("—".into(), |s| format!("{s:.4e} {unit}")),
                ratio(c, t.budget.limit),
            ]
        })
        .collect()
}

const HEAD: [&str; 4] = [
    "angle",
    "tolerance (″)",
    "simulated cost",
    "simulated / budget",
];

/// The terminal table.
fn text(t: &Tolerances) -> String {
    let mut s = format!("budget: {} ≤ {}\n", t.budget.key, t.budget.limit);
    s.push_str(&crate::output::aligned(&HEAD, &rows(t), |c| c == 0, None));
    s
}

/// tolerance.md.
fn markdown(label: &str, t: &Tolerances) -> String {
    let mut s = format!(
        "# Calibration tolerances: {label}\n\nBudget: `{}` ≤ {} — the {} |{} error| that a \
         calibration residual adds to the run (the run with the residual less the perfectly \
         calibrated one, same seed).\n\n",
        t.budget.key,
        t.budget.limit,
        if t.budget.final_only {
            "final"
        } else {
            "largest over the run of the"
        },
        QUANTITIES[t.budget.quantity].0,
    );
    s.push_str("| angle | scenario key | tolerance (″) | simulated cost | simulated / budget |\n");
    s.push_str("|---|---|---:|---:|---:|\n");
    for (r, row) in rows(t).iter().zip(t.rows()) {
        let key = if row.key == "all" {
            "all at once".to_string()
        } else {
            format!("`{}`", row.key)
        };
        let _ = writeln!(s, "| {} | {key} | {} | {} | {} |", r[0], r[1], r[2], r[3]);
    }
    s.push_str(
        "\nEach tolerance is the smallest residual of that angle alone (either sign, all others \
         zero) at which the linear model's cost reaches the budget; (+) or (−) is the sign that \
         reaches it first. \"Worst direction\" is the smallest residual magnitude that reaches \
         it with every angle free, searched over the ± axes, the directions of the linear \
         response at its peak, the eigenvectors of its quadratic part and 400 fixed \
         pseudo-random directions (an upper bound of the true worst case). \"Simulated\" is \
         the full simulation at that residual; at a tolerance it equals the budget to the \
         model's accuracy. `> 3600` means the budget is not reached inside the residuals' \
         range.\n",
    );
    if t.probed == &DUAL_AXIS_ANGLES[..] {
        s.push_str(
            "\nOn this dual-axis table the s-f tilt is the inner bearing's tilt on the outer \
             gimbal (inner-outer a, b, c: the two axes' non-orthogonality), and the outer \
             bearing's tilt against the fixed layer (outer a, b, c) and the outer encoder's \
             offset are probed too.\n",
        );
    }
    if let Some(r) = &t.worst.residual_arcsec {
        s.push_str("\nThe worst direction found (″):\n\n| angle | residual (″) |\n|---|---:|\n");
        for (x, angle) in r.iter().zip(t.probed) {
            let _ = writeln!(s, "| {} | {x:.2} |", angle.label);
        }
    }
    let _ = writeln!(
        s,
        "\nLargest predicted angle with a perfect calibration: {:.4}° (the model's regime ends at \
         {:.2}°).",
        t.baseline_largest_angle_rad / DEG,
        LINEAR_LIMIT_RAD / DEG
    );
    s
}

/// tolerance.json.
fn to_json(label: &str, scenario_toml: &str, t: &Tolerances) -> Value {
    let row = |c: &Confirmed| {
        json!({
            "tolerance_arcsec": c.tolerance_arcsec,
            "residual_arcsec": c.residual_arcsec,
            "simulated": c.simulated,
        })
    };
    json!({
        "scenario": label,
        "budget": {
            "key": t.budget.key,
            "quantity": format!("{}_err_{}", QUANTITIES[t.budget.quantity].0, QUANTITIES[t.budget.quantity].1),
            "final": t.budget.final_only,
            "limit": t.budget.limit,
        },
        "angles": t.rows().iter().take(t.probed.len()).map(|r| {
            let mut v = row(&r.confirmed);
            v["key"] = json!(r.key);
            v["label"] = json!(r.label);
            v["sign"] = json!(r.sign);
            v
        }).collect::<Vec<Value>>(),
        "worst_direction": row(&t.worst),
        "max_arcsec": MAX_ARCSEC,
        "baseline_largest_angle_rad": t.baseline_largest_angle_rad,
        "resolved_scenario": scenario_toml,
        "version": env!("CARGO_PKG_VERSION"),
    })
}
