//! The page of the tuned comparison: per scenario, every law at its default and its tuned
//! gains (the training objective and the validation metrics, each number pointing into
//! `tuned.json`).

use super::{gains_text, Entry, Settings, COLUMNS, SCENARIOS};
use crate::compare::{Case, AFTER};
use std::path::PathBuf;
use std::time::Instant;
use wmr_report::html::{Cell, Page, Provenance};
use wmr_report::{OutputError, ResultDir};
use wmr_tuner as tune;

/// `dir/index.html` of the tuned comparison: per scenario, a table of every law at its
/// default and its tuned gains (the training objective and the validation metrics, each number
/// pointing into `tuned.json`), and the tuned gains.
pub fn page(
    dir: &ResultDir,
    cases: &[Case],
    entries: &[Entry],
    settings: &Settings,
    started: Instant,
) -> Result<PathBuf, OutputError> {
    let file = "tuned.json";
    let mut headers = vec!["law", "gains"];
    headers.extend(COLUMNS);
    let (t, v) = (settings.training(), settings.validation());
    let mut report = Page::new("wmr: torque laws compared tuned").paragraph(format!(
        "Each torque law, with the paper's backstepping, tuned by CMA-ES with the same \
         objective (mean over the draws of 1000 rms_position + 1e-4 torque_tv after {AFTER} s), \
         the same budget ({} evaluations, the default gains first) and the same {} training \
         draws (seed {}); then its default and tuned gains scored on {} held-out validation \
         draws (seed {}). Metrics are means over the draws of the window after {AFTER} s; the \
         numbers are those of tuned.json (tuned.csv in SI units).",
        settings.budget, t.runs, t.seed, v.runs, v.seed
    ));
    let mut prov = Provenance::collect("compare --tuned", started);
    for case in cases.iter().filter(|c| SCENARIOS.contains(&c.name)) {
        let mut rows = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            if e.case != case.name {
                continue;
            }
            for gains in ["default", "tuned"] {
                let side = if gains == "default" {
                    &e.assessment.initial
                } else {
                    &e.assessment.tuned
                };
                let (train, val) = (&side.training, &side.validation);
                let at = |draws: &str, key: &str| format!("/entries/{i}/{gains}/{draws}/{key}");
                let cell = |s: &tune::Scores, draws: &str, name: &str, d: usize, scale: f64| {
                    let k = tune::metric_names().iter().position(|n| n == name);
                    match k.map(|k| s.metrics[k]).filter(|v| v.is_finite()) {
                        Some(v) => {
                            Cell::metric(v, d, scale, file, &at(draws, &format!("metrics/{name}")))
                        }
                        None => Cell::text("-"),
                    }
                };
                let objective = |s: &tune::Scores, draws: &str| {
                    if s.objective.is_finite() {
                        Cell::metric(s.objective, 4, 1.0, file, &at(draws, "objective"))
                    } else {
                        Cell::text("-")
                    }
                };
                rows.push(vec![
                    Cell::text(e.law),
                    Cell::text(if gains == "default" {
                        "default".to_string()
                    } else {
                        gains_text(e)
                    }),
                    objective(train, "training"),
                    objective(val, "validation"),
                    cell(val, "validation", "rms_position", 4, 1e3),
                    cell(val, "validation", "max_position", 3, 1e3),
                    cell(val, "validation", "torque_tv", 1, 1.0),
                    cell(val, "validation", "peak_torque", 2, 1.0),
                    cell(val, "validation", "success_probability", 0, 100.0),
                    Cell::metric(
                        val.diverged as f64,
                        0,
                        1.0,
                        file,
                        &at("validation", "diverged"),
                    ),
                ]);
            }
        }
        report = report
            .heading(format!("{} ({}), tuned", case.name, case.what))
            .table(None, &headers, rows);
        prov = prov.scenario(&case.scenario);
    }
    report
        .provenance(prov.seed(format!(
            "training and optimizer seed {}, validation seed {}",
            t.seed, v.seed
        )))
        .write(dir)
}
