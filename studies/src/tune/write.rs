//! [`write`]: a tuning's files staged into its result folder.

use super::run::Results;
use crate::error::StudyError;
use wmr_report::plot::{self, Panel, Series, PALETTE};
use wmr_report::ResultDir;

/// Stages `tuned.toml` (the scenario at the best values, with its `[tune]` table),
/// `history.csv`, `report.json` and `convergence.svg` into `dir`.
pub fn write(dir: &ResultDir, results: &Results) -> Result<(), StudyError> {
    let (problem, tuning) = (&results.problem, &results.tuning);
    let tuned = problem
        .scenario_at(&tuning.best().parameters)
        .map_err(|e| e.within("tune"))?;
    dir.write("tuned.toml", tuned.to_toml().as_bytes())?;
    dir.write("history.csv", tuning.history_csv(problem).as_bytes())?;
    dir.write(
        "report.json",
        results.assessment.json(problem, tuning).as_bytes(),
    )?;
    let (mut ex, mut ey, mut bx, mut by) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut best: Option<f64> = None;
    for e in &tuning.history {
        if e.scores.feasible() {
            ex.push(e.index as f64);
            ey.push(e.scores.objective);
            best = Some(best.map_or(e.scores.objective, |b: f64| b.min(e.scores.objective)));
        }
        if let Some(b) = best {
            bx.push(e.index as f64);
            by.push(b);
        }
    }
    let panel = Panel {
        title: format!(
            "{}: objective over {} evaluations (feasible only)",
            problem.scenario.name,
            tuning.history.len()
        ),
        x_label: "evaluation".into(),
        y_label: "objective".into(),
        series: vec![
            Series::solid("each evaluation", &ex, &ey, PALETTE[0]),
            Series::solid("best so far", &bx, &by, PALETTE[1]),
        ],
        markers: Vec::new(),
    };
    Ok(plot::render(&panel, dir, "convergence.svg", (900, 500))?)
}
