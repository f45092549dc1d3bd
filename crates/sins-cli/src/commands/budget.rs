//! `sinsrot budget`: the error budget of `sins_core::budget` on a scenario, as a terminal
//! table, `budget.md`, `budget.csv`, `budget.json` and a Pareto chart `budget_<q>.svg`;
//! `--verify` runs its simulations on all cores.

use crate::args::BudgetArgs;
use crate::error::CliError;
use crate::exec::{interrupted, load_scenario};
use crate::output::{json_text, prepare_dir, write_atomic};
use crate::plot::{pareto_svg, Bar};
use rayon::prelude::*;
use serde_json::{json, Map, Value};
use sins_core::analytic::LINEAR_LIMIT_RAD;
use sins_core::budget::{analyse, check_at, Budget, Field, Kind, DETERMINISTIC_TOLERANCE};
use sins_core::tolerance::Series;
use sins_core::QUANTITIES;
use std::fmt::Write as _;

/// `sinsrot budget`: returns the exit status.
pub fn budget(a: &BudgetArgs) -> Result<i32, CliError> {
    let (label, base) = load_scenario(&a.scenario)?;
    let scenario = base.with_overrides(&crate::exec::scheme_then_set(&a.scheme, &a.set)?)?;
    let cfg = scenario.to_sim_config();
    sins_core::limits::checked_steps(&scenario).map_err(CliError::usage)?;
    let at_s = a.at_s.unwrap_or(cfg.steps() as f64 * cfg.dt_s());
    check_at(&cfg, at_s).map_err(CliError::usage)?;
    if a.verify {
        let runs = sins_core::budget::verify_run_count(&cfg, a.runs);
        crate::work::announce(
            &crate::work::of_runs("budget --verify", &cfg, runs, a.jobs),
            a.yes,
        )?;
    }
    prepare_dir(&a.out, crate::exec::overwrite_if(a.force))?;
    let pool = crate::exec::worker_pool(a.jobs)?;
    let map = |n: usize, f: &(dyn Fn(usize) -> Series + Sync)| -> Vec<Series> {
        pool.install(|| (0..n).into_par_iter().map(f).collect())
    };
    let stop = || interrupted();
    let verify = a.verify.then_some(a.runs);
    let Some(b) = analyse(&cfg, at_s, a.sort, verify, &map, &stop) else {
        return crate::exec::no_result(&[&cfg]);
    };
    if b.largest_angle_rad > LINEAR_LIMIT_RAD {
        eprintln!(
            "sinsrot: note: {}",
            sins_core::analytic::outside_linear_regime(b.largest_angle_rad).unwrap_or_default()
        );
    }
    let (q, u) = QUANTITIES[b.sort];
    let svg_name = format!("budget_{q}.svg");
    write_atomic(&a.out.join("budget.md"), markdown(&label, &b).as_bytes())?;
    write_atomic(&a.out.join("budget.csv"), csv_text(&b).as_bytes())?;
    write_atomic(
        &a.out.join("budget.json"),
        json_text(&to_json(&label, &scenario.to_toml(), &b)).as_bytes(),
    )?;
    write_atomic(&a.out.join(&svg_name), chart(&label, &b).as_bytes())?;
    crate::output::print(&text(&b))?;
    crate::output::print(&format!(
        "wrote budget.md, budget.csv, budget.json and {svg_name} in {} (sorted by {q}_err_{u})\n",
        a.out.display()
    ))?;
    Ok(0)
}

/// A number in 4 significant digits: fixed-point in [1e-3, 1e5), else in exponent form.
fn num(x: f64) -> String {
    if x.is_nan() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.3e}")
    }
}

/// "mean", "1σ" or "interaction".
fn kind_text(k: Kind) -> &'static str {
    match k {
        Kind::Mean => "mean",
        Kind::Sigma => "1σ",
        Kind::Interaction => "interaction",
    }
}

/// The columns of the terminal and markdown tables for the sort quantity.
fn rows(b: &Budget) -> (Vec<String>, Vec<Vec<String>>) {
    let (q, u) = QUANTITIES[b.sort];
    let mut head = vec![
        "source".to_string(),
        "value".into(),
        "kind".into(),
        format!("max |{q}| ({u})"),
        format!("{q} at {} s ({u})", num(b.at_s)),
        "share".into(),
    ];
    let verified = b.runs.is_some();
    if verified {
        head.extend([
            format!("sim. max |{q}|"),
            format!("sim. {q} at {} s", num(b.at_s)),
            "agrees".into(),
        ]);
    }
    let s = b.sort;
    let mut out: Vec<Vec<String>> = b
        .rows
        .iter()
        .map(|r| {
            let mut v = vec![
                r.entry.label.clone(),
                r.entry.value.clone(),
                kind_text(r.entry.kind).into(),
                num(r.max[s]),
                num(r.at[s]),
                format!("{:.1}%", 100.0 * r.share[s]),
            ];
            if verified {
                v.push(r.sim_max.map_or("—".into(), |m| num(m[s])));
                v.push(r.sim_at.map_or("—".into(), |m| num(m[s])));
                v.push(match r.agrees {
                    Some(true) => "yes".into(),
                    Some(false) => "NO".into(),
                    None => "—".into(),
                });
            }
            v
        })
        .collect();
    for (label, st) in [
        ("total (sum of means)", &b.total_mean),
        ("total (RSS of 1σ)", &b.total_sigma),
    ] {
        let mut v = vec![
            label.to_string(),
            String::new(),
            String::new(),
            num(st.max_abs[s]),
            num(st.at[s]),
            "100%".into(),
        ];
        if verified {
            v.extend(["".into(), "".into(), "".into()]);
        }
        out.push(v);
    }
    (head, out)
}

/// The terminal table: text columns left-aligned, numbers right-aligned, a rule before the
/// totals.
fn text(b: &Budget) -> String {
    let (head, rows) = rows(b);
    let totals = rows.len() - 2;
    crate::output::aligned(&head, &rows, |c| c < 3, Some(totals))
}

/// budget.md.
fn markdown(label: &str, b: &Budget) -> String {
    let (q, u) = QUANTITIES[b.sort];
    let mut s = format!(
        "# Error budget: {label}\n\nEach error source of the scenario taken alone, as the \
         linear model predicts it: for a deterministic source its mean error, for a random one \
         its 1σ; the largest over the run and the value at {} s. Sorted by the largest \
         contribution to `{q}_err_{u}`. Share: |mean| over the sum of the rows' |mean| \
         (deterministic and interaction rows), σ² over the total variance (random rows). \
         Totals: the sum of the means, the root-sum-square of the 1σ. See docs/budget.md.\n\n",
        num(b.at_s)
    );
    let (head, rows) = rows(b);
    let _ = writeln!(s, "| {} |", head.join(" | "));
    let _ = writeln!(
        s,
        "|{}|",
        (0..head.len())
            .map(|c| if c < 3 { "---" } else { "---:" })
            .collect::<Vec<_>>()
            .join("|")
    );
    for r in &rows {
        let _ = writeln!(s, "| {} |", r.join(" | "));
    }
    if let (Some(n), Some((lo, hi))) = (b.runs, b.chi2_ratio) {
        let _ = writeln!(
            s,
            "\nVerified: each deterministic source simulated alone (less the table alone) must \
             agree with its prediction within {:.0}% of its predicted peak; each random source's \
             spread over {n} Monte Carlo seeds must lie inside the 99% χ² interval \
             [{lo:.3}, {hi:.3}]·σ ({} degrees of freedom).",
            100.0 * DETERMINISTIC_TOLERANCE,
            n - 1
        );
    }
    s.push_str("\nLargest |mean| (or 1σ) over the run of every quantity:\n\n| source |");
    for (q, u) in QUANTITIES {
        let _ = write!(s, " {q} ({u}) |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---:|".repeat(QUANTITIES.len()));
    s.push('\n');
    for r in &b.rows {
        let _ = write!(s, "| {} ({}) |", r.entry.label, kind_text(r.entry.kind));
        for v in r.max {
            let _ = write!(s, " {} |", num(v));
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "\nLargest predicted angle of the totals: {:.4}° (the model's regime ends at {:.2}°).",
        b.largest_angle_rad.to_degrees(),
        LINEAR_LIMIT_RAD.to_degrees()
    );
    s
}

/// The shared rows as CSV (numbers in Rust's shortest round-trip form, NaN as empty).
fn csv_text(b: &Budget) -> String {
    let table = b.table();
    let mut w = ::csv::WriterBuilder::new().from_writer(Vec::new());
    if let Some(first) = table.first() {
        // Writing into a Vec cannot fail.
        let _ = w.write_record(first.iter().map(|(k, _)| k.as_str()));
    }
    for r in &table {
        let _ = w.write_record(r.iter().map(|(_, f)| match f {
            Field::Text(t) => t.clone(),
            Field::Number(x) if x.is_finite() => format!("{x:?}"),
            Field::Number(_) => String::new(),
        }));
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// budget.json: the shared rows as objects (NaN as null).
fn to_json(label: &str, scenario_toml: &str, b: &Budget) -> Value {
    let rows: Vec<Value> = b
        .table()
        .into_iter()
        .map(|r| {
            let mut m = Map::new();
            for (k, f) in r {
                m.insert(
                    k,
                    match f {
                        Field::Text(t) => json!(t),
                        Field::Number(x) if x.is_finite() => json!(x),
                        Field::Number(_) => Value::Null,
                    },
                );
            }
            Value::Object(m)
        })
        .collect();
    let (q, u) = QUANTITIES[b.sort];
    json!({
        "scenario": label,
        "at_s": b.at_s,
        "sort": format!("{q}_err_{u}"),
        "runs": b.runs,
        "chi2_ratio_interval": b.chi2_ratio.map(|(lo, hi)| vec![lo, hi]),
        "deterministic_tolerance": DETERMINISTIC_TOLERANCE,
        "largest_angle_rad": b.largest_angle_rad,
        "rows": rows,
        "resolved_scenario": scenario_toml,
        "version": env!("CARGO_PKG_VERSION"),
    })
}

/// The Pareto chart of the sort quantity's largest contributions.
fn chart(label: &str, b: &Budget) -> String {
    let (q, u) = QUANTITIES[b.sort];
    let colour = |k: Kind| match k {
        Kind::Mean => "#1f77b4",
        Kind::Sigma => "#ff7f0e",
        Kind::Interaction => "#7f7f7f",
    };
    let bars: Vec<Bar> = b
        .rows
        .iter()
        .map(|r| Bar {
            label: r.entry.label.clone(),
            value: r.max[b.sort],
            colour: colour(r.entry.kind),
        })
        .collect();
    pareto_svg(
        &format!("Error budget of {label}: largest {q} error per source"),
        &format!("max |{q} error| over the run ({u}); 1σ for random sources"),
        &bars,
        &[
            ("#1f77b4", "deterministic (mean)"),
            ("#ff7f0e", "random (1σ)"),
            ("#7f7f7f", "interaction"),
        ],
    )
}
