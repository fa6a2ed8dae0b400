//! What a search produces: each [`Evaluation`] (a candidate and its scores) as it is made,
//! seen by [`TuneObserver`]s, and the finished [`Tuning`] (every evaluation and the best).

use crate::scores::Scores;

/// One evaluation of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// 0 for the scenario's own values.
    pub index: u64,
    /// 0 for the scenario's own values, then the CMA-ES generation from 1.
    pub generation: u64,
    /// The parameters, in natural units, in [`wmr_core::Tune::parameters`] order.
    pub parameters: Vec<f64>,
    /// On the training draws.
    pub scores: Scores,
}

/// Sees every evaluation as it is made.
pub trait TuneObserver {
    /// After each evaluation (in evaluation order), with the best so far.
    fn evaluated(&mut self, evaluation: &Evaluation, best: &Evaluation);
}

/// A search's result: every evaluation in order and the best.
#[derive(Clone, Debug)]
pub struct Tuning {
    /// Every evaluation, the scenario's own values first.
    pub history: Vec<Evaluation>,
    /// Index into `history` of the best evaluation.
    pub best: usize,
    /// Whether the search stopped before its budget (its stop flag,
    /// [`Tuner::stop_on`](crate::Tuner::stop_on), was set, or the search distribution shrank
    /// to nothing).
    pub stopped_early: bool,
    /// The CMA-ES population size.
    pub lambda: usize,
}

impl Tuning {
    /// The best evaluation.
    pub fn best(&self) -> &Evaluation {
        &self.history[self.best]
    }

    /// The evaluation of the scenario's own values.
    pub fn initial(&self) -> &Evaluation {
        &self.history[0]
    }
}
