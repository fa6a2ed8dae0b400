//! [`page`]: a tuning's `index.html`.

use super::run::Results;
use crate::error::StudyError;
use wmr_report::html::{Cell, Page, Provenance};
use wmr_report::ResultDir;
use wmr_tuner::{metric_names, Scores, Side};

/// Stages `index.html`: the initial and tuned parameters and metrics on the training and
/// validation draws (each number pointing at `report.json`), the convergence figure (staged
/// by [`write`](super::write) first) and the provenance.
pub fn page(
    dir: &ResultDir,
    results: &Results,
    started: std::time::Instant,
) -> Result<(), StudyError> {
    let (problem, outcome, report) = (&results.problem, &results.tuning, &results.assessment);
    let file = "report.json";
    let mut params = Vec::new();
    for (i, name) in report.names.iter().enumerate() {
        let key = name.replace('~', "~0").replace('/', "~1");
        params.push(vec![
            Cell::text(name.clone()),
            Cell::metric(
                report.initial.parameters[i],
                6,
                1.0,
                file,
                &format!("/initial/parameters/{key}"),
            ),
            Cell::metric(
                report.tuned.parameters[i],
                6,
                1.0,
                file,
                &format!("/tuned/parameters/{key}"),
            ),
        ]);
    }
    let mut metrics = Vec::new();
    for draws in ["training", "validation"] {
        let score = |side: &Side| -> Scores {
            if draws == "training" {
                side.training.clone()
            } else {
                side.validation.clone()
            }
        };
        let (a, b) = (score(&report.initial), score(&report.tuned));
        metrics.push(vec![
            Cell::text(format!("objective ({draws})")),
            Cell::metric(
                a.objective,
                6,
                1.0,
                file,
                &format!("/initial/{draws}/objective"),
            ),
            Cell::metric(
                b.objective,
                6,
                1.0,
                file,
                &format!("/tuned/{draws}/objective"),
            ),
        ]);
        for (k, name) in metric_names().iter().enumerate() {
            metrics.push(vec![
                Cell::text(format!("{name} ({draws})")),
                Cell::metric(
                    a.metrics[k],
                    6,
                    1.0,
                    file,
                    &format!("/initial/{draws}/metrics/{name}"),
                ),
                Cell::metric(
                    b.metrics[k],
                    6,
                    1.0,
                    file,
                    &format!("/tuned/{draws}/metrics/{name}"),
                ),
            ]);
        }
    }
    let svg = dir.read("convergence.svg")?;
    let best = outcome.best();
    Page::new(format!("wmr tune: {}", problem.scenario.name))
        .paragraph(format!(
            "CMA-ES over {} evaluations ({} budget{}); best: evaluation {} of generation {}. \
             Every candidate ran on the same {} training draws; the table also scores the \
             initial and the tuned values on held-out validation draws.",
            outcome.history.len(),
            problem.tune.budget,
            if outcome.stopped_early {
                ", stopped early"
            } else {
                ""
            },
            best.index,
            best.generation,
            problem.tune.runs,
        ))
        .table(
            Some("Parameters"),
            &["parameter", "initial", "tuned"],
            params,
        )
        .table(
            Some("Objective and metrics (aggregated over the draws)"),
            &["", "initial", "tuned"],
            metrics,
        )
        .figure(
            "Objective of each feasible evaluation and the best so far",
            &svg,
        )
        .provenance(
            Provenance::collect("wmr tune", started)
                .scenario(&problem.scenario)
                .seed(format!("training and optimizer seed {}", problem.tune.seed)),
        )
        .write(dir)?;
    Ok(())
}
