//! The text of a tuning: `report.json` of an [`Assessment`] (every `f64` a JSON number, or
//! `"NaN"` / `"inf"`) and `history.csv` of a [`Tuning`] (one row per evaluation).

use crate::assessment::{Assessment, Side};
use crate::evaluation::Tuning;
use crate::problem::{Draws, Problem};
use crate::scores::{metric_names, Scores};
use crate::search::SIGMA0;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;

/// An `f64` in JSON: a number, or `"NaN"` / `"inf"` (never a silent null).
#[derive(Clone, Copy, Debug)]
struct Num(f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        wmr_core::metrics::number(&self.0, s)
    }
}

#[derive(Serialize)]
struct ScoresJson {
    feasible: bool,
    objective: Num,
    diverged: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    refused: Option<String>,
    metrics: BTreeMap<String, Num>,
    constraints: BTreeMap<String, Num>,
}

#[derive(Serialize)]
struct SideJson {
    parameters: BTreeMap<String, Num>,
    training: ScoresJson,
    validation: ScoresJson,
}

#[derive(Serialize)]
struct AssessmentJson<'a> {
    scenario: &'a str,
    optimizer: String,
    evaluations: usize,
    budget: u64,
    stopped_early: bool,
    best_evaluation: u64,
    best_generation: u64,
    window: &'a str,
    aggregate: String,
    training: Draws,
    validation: Draws,
    initial: SideJson,
    tuned: SideJson,
}

impl Assessment {
    /// `report.json`: the search, and the initial and tuned candidates on both sets of draws.
    pub fn json(&self, problem: &Problem, tuning: &Tuning) -> String {
        let scores = |sc: &Scores| ScoresJson {
            feasible: sc.feasible(),
            objective: Num(sc.objective),
            diverged: sc.diverged,
            refused: sc.refused.clone(),
            metrics: metric_names()
                .into_iter()
                .zip(&sc.metrics)
                .map(|(n, v)| (n, Num(*v)))
                .collect(),
            constraints: problem
                .tune
                .constraints
                .iter()
                .zip(&sc.constraints)
                .map(|(c, v)| (c.label(), Num(*v)))
                .collect(),
        };
        let side = |s: &Side| SideJson {
            parameters: self
                .names
                .iter()
                .cloned()
                .zip(s.parameters.iter().map(|v| Num(*v)))
                .collect(),
            training: scores(&s.training),
            validation: scores(&s.validation),
        };
        let best = tuning.best();
        let report = AssessmentJson {
            scenario: &self.problem_name,
            optimizer: format!(
                "CMA-ES (mu/mu_w, {}) with rank-one and rank-mu updates, sigma0 = {SIGMA0} in the unit cube of the bounds",
                tuning.lambda
            ),
            evaluations: tuning.history.len(),
            budget: problem.tune.budget,
            stopped_early: tuning.stopped_early,
            best_evaluation: best.index,
            best_generation: best.generation,
            window: &problem.tune.objective.window,
            aggregate: format!("{:?}", problem.tune.objective.aggregate).to_lowercase(),
            training: problem.training(),
            validation: self.validation,
            initial: side(&self.initial),
            tuned: side(&self.tuned),
        };
        serde_json::to_string_pretty(&report).expect("a report is plain data") + "\n"
    }
}

impl Tuning {
    /// `history.csv`: one row per evaluation (parameters, objective, metrics, constraints,
    /// diverged draws, feasibility, why refused).
    pub fn history_csv(&self, problem: &Problem) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["evaluation".to_string(), "generation".to_string()];
        header.extend(problem.tune.names());
        header.push("objective".into());
        header.extend(metric_names());
        header.extend(problem.tune.constraints.iter().map(|c| c.label()));
        header.extend(["diverged", "feasible", "refused"].map(String::from));
        let mut rows = vec![header];
        for e in &self.history {
            let s = &e.scores;
            let mut row = vec![e.index.to_string(), e.generation.to_string()];
            row.extend(e.parameters.iter().map(|v| v.to_string()));
            row.push(s.objective.to_string());
            row.extend(s.metrics.iter().map(|v| v.to_string()));
            row.extend(s.constraints.iter().map(|v| v.to_string()));
            row.push(s.diverged.to_string());
            row.push(s.feasible().to_string());
            row.push(s.refused.clone().unwrap_or_default());
            rows.push(row);
        }
        for row in rows {
            w.write_record(&row)
                .expect("writing into memory cannot fail");
        }
        let bytes = w.into_inner().expect("writing into memory cannot fail");
        String::from_utf8(bytes).expect("the fields are strings")
    }
}
