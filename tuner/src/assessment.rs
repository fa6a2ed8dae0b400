//! The initial and the tuned candidates side by side on the training and the held-out
//! validation draws ([`Assessment`]), and its text table.

use crate::error::TuneError;
use crate::evaluation::{Evaluation, Tuning};
use crate::problem::{Draws, Problem};
use crate::scores::{metric_names, Scores};
use crate::tuner::pool;
use std::fmt::Write as _;

/// One candidate of an [`Assessment`]: its parameters and its scores on both sets of draws.
#[derive(Clone, Debug)]
pub struct Side {
    /// The parameters, in natural units, in [`wmr_core::Tune::parameters`] order.
    pub parameters: Vec<f64>,
    /// On the training draws (the search's own scores).
    pub training: Scores,
    /// On the validation draws.
    pub validation: Scores,
}

/// The initial and tuned candidates on the training and validation draws.
#[derive(Clone, Debug)]
pub struct Assessment {
    /// The tuned scenario's name.
    pub problem_name: String,
    /// The parameters' names (their paths).
    pub names: Vec<String>,
    /// The scenario's own values.
    pub initial: Side,
    /// The best evaluation of the search.
    pub tuned: Side,
    /// The held-out draws.
    pub validation: Draws,
}

impl Assessment {
    /// Scores the initial and best candidates of `tuning` on the validation draws (training
    /// scores are the search's own), on `threads` worker threads [default: one per core].
    pub fn new(
        problem: &Problem,
        tuning: &Tuning,
        threads: Option<usize>,
    ) -> Result<Self, TuneError> {
        let pool = pool(threads)?;
        let (i, b) = (tuning.initial(), tuning.best());
        let v = problem.validation();
        let mut val =
            pool.install(|| problem.evaluate(&[i.parameters.clone(), b.parameters.clone()], v));
        let tuned_val = val.remove(1);
        let initial_val = val.remove(0);
        let side = |e: &Evaluation, validation| Side {
            parameters: e.parameters.clone(),
            training: e.scores.clone(),
            validation,
        };
        Ok(Self {
            problem_name: problem.scenario.name.clone(),
            names: problem.tune.names(),
            initial: side(i, initial_val),
            tuned: side(b, tuned_val),
            validation: v,
        })
    }

    /// The initial-vs-tuned table on the validation draws.
    pub fn table(&self, problem: &Problem) -> String {
        let mut s = String::new();
        let v = self.validation;
        let _ = writeln!(
            s,
            "{}: initial vs tuned on {} validation draws (seed {})",
            self.problem_name, v.runs, v.seed
        );
        let _ = writeln!(s, "{:<36} {:>14} {:>14}", "", "initial", "tuned");
        let row = |s: &mut String, name: &str, a: f64, b: f64| {
            let _ = writeln!(s, "{name:<36} {a:>14.6} {b:>14.6}");
        };
        for (k, name) in self.names.iter().enumerate() {
            row(
                &mut s,
                name,
                self.initial.parameters[k],
                self.tuned.parameters[k],
            );
        }
        let (a, b) = (&self.initial.validation, &self.tuned.validation);
        row(&mut s, "objective", a.objective, b.objective);
        for (k, name) in metric_names().iter().enumerate() {
            row(
                &mut s,
                &format!("{name} ({})", problem.tune.objective.window),
                a.metrics[k],
                b.metrics[k],
            );
        }
        for (k, c) in problem.tune.constraints.iter().enumerate() {
            row(&mut s, &c.label(), a.constraints[k], b.constraints[k]);
        }
        row(
            &mut s,
            "diverged draws",
            a.diverged as f64,
            b.diverged as f64,
        );
        let _ = writeln!(
            s,
            "{:<36} {:>14} {:>14}",
            "feasible",
            a.feasible(),
            b.feasible()
        );
        s
    }
}
