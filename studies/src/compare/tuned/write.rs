//! The files of the tuned comparison: `tuned.csv`, `gains.csv`, `tuned.md`, `tuned.json`, the
//! tuned scenarios and the searches' histories ([`write`]).

use super::run::{Entry, Settings, SCENARIOS, WEIGHTS};
use crate::compare::Case;
use crate::error::StudyError;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use wmr_report::ResultDir;
use wmr_tuner::{metric_names, Scores};

/// The four score sets of an entry: (gains, draws, scores).
fn sides(e: &Entry) -> [(&'static str, &'static str, &Scores); 4] {
    let r = &e.assessment;
    [
        ("default", "training", &r.initial.training),
        ("default", "validation", &r.initial.validation),
        ("tuned", "training", &r.tuned.training),
        ("tuned", "validation", &r.tuned.validation),
    ]
}

/// `tuned.csv`: per scenario, law, gains (default or tuned) and draws (training or
/// validation): the objective and every metric of the post-transient window (SI units).
pub fn write_csv<W: std::io::Write>(entries: &[Entry], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = ["scenario", "law", "gains", "draws", "runs", "seed"]
        .map(String::from)
        .into();
    header.extend(["feasible", "diverged", "objective"].map(String::from));
    header.extend(metric_names());
    header.push("evaluations".into());
    w.write_record(&header)?;
    for e in entries {
        for (gains, draws, s) in sides(e) {
            let d = if draws == "training" {
                e.problem.training()
            } else {
                e.problem.validation()
            };
            let mut row = vec![
                e.case.to_string(),
                e.law.to_string(),
                gains.to_string(),
                draws.to_string(),
                d.runs.to_string(),
                d.seed.to_string(),
                s.feasible().to_string(),
                s.diverged.to_string(),
                s.objective.to_string(),
            ];
            row.extend(s.metrics.iter().map(|v| v.to_string()));
            row.push(e.tuning.history.len().to_string());
            w.write_record(&row)?;
        }
    }
    w.flush()
}

/// `gains.csv`: per scenario, law and parameter: the bounds, the default and the tuned value.
pub fn write_gains<W: std::io::Write>(entries: &[Entry], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "scenario",
        "law",
        "parameter",
        "low",
        "high",
        "scale",
        "default",
        "tuned",
    ])?;
    for e in entries {
        for (k, p) in e.problem.tune.parameters.iter().enumerate() {
            w.write_record([
                e.case.to_string(),
                e.law.to_string(),
                p.path.clone(),
                p.low.to_string(),
                p.high.to_string(),
                format!("{:?}", p.scale).to_lowercase(),
                e.assessment.initial.parameters[k].to_string(),
                e.assessment.tuned.parameters[k].to_string(),
            ])?;
        }
    }
    w.flush()
}

/// A number of the JSON file: finite as a number, else `"NaN"`, `"inf"` (never a null).
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        json!(v.to_string())
    }
}

fn scores_json(s: &Scores) -> Value {
    let metrics: serde_json::Map<String, Value> = metric_names()
        .into_iter()
        .zip(&s.metrics)
        .map(|(n, v)| (n, num(*v)))
        .collect();
    json!({
        "feasible": s.feasible(),
        "diverged": s.diverged,
        "objective": num(s.objective),
        "metrics": metrics,
        "refused": s.refused,
    })
}

/// `tuned.json`: the settings, the objective, and per entry its parameters (bounds, default,
/// tuned) and the default and tuned scores on the training and validation draws. The HTML
/// report's numbers point into it.
pub fn json(entries: &[Entry], settings: &Settings) -> String {
    let list: Vec<Value> = entries
        .iter()
        .map(|e| {
            let parameters: Vec<Value> = e
                .problem
                .tune
                .parameters
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    json!({
                        "path": p.path,
                        "low": num(p.low),
                        "high": num(p.high),
                        "default": num(e.assessment.initial.parameters[k]),
                        "tuned": num(e.assessment.tuned.parameters[k]),
                    })
                })
                .collect();
            let mut side: BTreeMap<&str, BTreeMap<&str, Value>> = BTreeMap::new();
            for (gains, draws, s) in sides(e) {
                side.entry(gains).or_default().insert(draws, scores_json(s));
            }
            json!({
                "scenario": e.case,
                "law": e.law,
                "evaluations": e.tuning.history.len(),
                "best_evaluation": e.tuning.best().index,
                "stopped_early": e.tuning.stopped_early,
                "scenario_file": format!("scenarios/{}.toml", e.stem()),
                "parameters": parameters,
                "default": side["default"],
                "tuned": side["tuned"],
            })
        })
        .collect();
    let out = json!({
        "budget": settings.budget,
        "training": settings.training(),
        "validation": settings.validation(),
        "objective": {
            "window": entries.first().map(|e| e.problem.tune.objective.window.clone()),
            "aggregate": "mean",
            "weights": WEIGHTS.iter().map(|(m, w)| (m.to_string(), num(*w))).collect::<serde_json::Map<_, _>>(),
        },
        "entries": list,
    });
    serde_json::to_string_pretty(&out).expect("plain data") + "\n"
}

/// `name = default -> tuned` for each parameter, the path's last key as the name.
pub fn gains_text(e: &Entry) -> String {
    e.problem
        .tune
        .parameters
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let name = p.path.rsplit('.').next().unwrap_or(&p.path);
            format!(
                "{name} {} -> {}",
                short(e.assessment.initial.parameters[k]),
                short(e.assessment.tuned.parameters[k])
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Four significant digits.
fn short(v: f64) -> String {
    format!("{}", format!("{v:.3e}").parse::<f64>().unwrap_or(v))
}

/// The objective and metrics cells of one score set, as text; `-` for what a refused or
/// diverged candidate lacks.
fn cells(s: &Scores) -> Vec<String> {
    let m = |name: &str| {
        metric_names()
            .iter()
            .position(|n| n == name)
            .map_or(f64::NAN, |i| s.metrics[i])
    };
    let show = |v: f64, scale: f64, d: usize| {
        if v.is_finite() {
            format!("{:.*}", d, v * scale)
        } else {
            "-".to_string()
        }
    };
    vec![
        show(s.objective, 1.0, 4),
        show(m("rms_position"), 1e3, 4),
        show(m("max_position"), 1e3, 3),
        show(m("torque_tv"), 1.0, 1),
        show(m("peak_torque"), 1.0, 2),
        show(m("success_probability"), 100.0, 0),
        s.diverged.to_string(),
    ]
}

/// The columns of [`markdown`] after law and gains.
pub const COLUMNS: [&str; 8] = [
    "objective (training)",
    "objective (validation)",
    "RMS e_p (mm)",
    "max e_p (mm)",
    "torque TV (N m)",
    "peak abs tau (N m)",
    "success (%)",
    "diverged draws",
];

/// The table as markdown, one section per scenario: per law, the default and the tuned gains
/// with the training objective and every validation metric (post-transient window, mean over
/// the draws).
pub fn markdown(cases: &[Case], entries: &[Entry], settings: &Settings) -> String {
    let mut out = String::new();
    let (t, v) = (settings.training(), settings.validation());
    let spec = entries
        .first()
        .map(|e| e.problem.spec.clone())
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "Objective: mean over the draws of 1000 rms_position + 1e-4 torque_tv after {} s; {} \
         evaluations per law on {} training draws (seed {}); metrics on {} validation draws \
         (seed {}), means over the draws; success: max error after {} s below {} m.",
        crate::compare::AFTER,
        settings.budget,
        t.runs,
        t.seed,
        v.runs,
        v.seed,
        spec.transient,
        spec.threshold,
    );
    for case in cases.iter().filter(|c| SCENARIOS.contains(&c.name)) {
        let _ = writeln!(out, "\n### {} ({}), tuned\n", case.name, case.what);
        let _ = writeln!(out, "| law | gains | {} |", COLUMNS.join(" | "));
        let _ = writeln!(out, "|---|---|{}", "---:|".repeat(COLUMNS.len()));
        for e in entries.iter().filter(|e| e.case == case.name) {
            let r = &e.assessment;
            for (label, train, val) in [
                ("default", &r.initial.training, &r.initial.validation),
                ("tuned", &r.tuned.training, &r.tuned.validation),
            ] {
                let gains = if label == "tuned" {
                    gains_text(e)
                } else {
                    "default".to_string()
                };
                let mut row = vec![e.law.to_string(), gains, cells(train)[0].clone()];
                row.extend(cells(val));
                let _ = writeln!(out, "| {} |", row.join(" | "));
            }
        }
    }
    out
}

/// Stages every file of the tuned comparison into `dir`: `tuned.csv`, `gains.csv`,
/// `tuned.md`, `tuned.json`, `scenarios/<scenario>-<law>.toml` (the complete scenario at the
/// tuned gains, with its `[tune]` table, for `wmr run`, `wmr montecarlo` or `wmr tune`) and
/// `history/<scenario>-<law>.csv` (every evaluation of the search).
pub fn write(
    dir: &ResultDir,
    cases: &[Case],
    entries: &[Entry],
    settings: &Settings,
) -> Result<(), StudyError> {
    let mut f = dir.create("tuned.csv")?;
    write_csv(entries, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let mut f = dir.create("gains.csv")?;
    write_gains(entries, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    dir.write("tuned.md", markdown(cases, entries, settings).as_bytes())?;
    dir.write("tuned.json", json(entries, settings).as_bytes())?;
    for e in entries {
        let s = e
            .problem
            .scenario_at(&e.tuning.best().parameters)
            .map_err(|err| err.within(&e.stem()))?;
        dir.write(
            &format!("scenarios/{}.toml", e.stem()),
            s.to_toml().as_bytes(),
        )?;
        dir.write(
            &format!("history/{}.csv", e.stem()),
            e.tuning.history_csv(&e.problem).as_bytes(),
        )?;
    }
    Ok(())
}
