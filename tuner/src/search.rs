//! The tuning search as an ask/tell state machine: [`Search::ask`] gives the candidates of the
//! next generation (the scenario's own values first), the caller scores them anywhere (this
//! process's rayon pool in [`Tuner`](crate::Tuner), a cluster of workers) and gives the
//! scores back with [`Search::tell`]. The search is a function of the problem, the seed and
//! the scores alone, so wherever the candidates are scored, the outcome is the same.

use crate::bounds::{from_search, to_unit};
use crate::cmaes::Cmaes;
use crate::error::TuneError;
use crate::evaluation::{Evaluation, TuneObserver, Tuning};
use crate::problem::Problem;
use crate::scores::Scores;
use wmr_core::Parameter;

/// The initial step size of the search in the unit cube of the bounds.
pub const SIGMA0: f64 = 0.25;

/// The stream of the optimizer's random numbers (the draws use streams `0..runs`).
const OPTIMIZER_STREAM: u64 = u64::MAX;

/// The search distribution has shrunk to nothing below this spread (unit-cube coordinates).
const COLLAPSED: f64 = 1e-12;

/// A CMA-ES search of a [`Problem`], driven from outside.
///
/// The loop on a closed-form objective, `(x - 3)^2 + (y + 1)^2` over `[-10, 10]^2`, whose
/// minimum the search finds:
///
/// ```
/// use wmr_tuner::{Parameter, Scale, Scores, Search};
///
/// let p = |path: &str| Parameter { path: path.into(), low: -10.0, high: 10.0, scale: Scale::Linear };
/// let mut search = Search::over(&[p("x"), p("y")], &[0.0, 0.0], 400, 1, None);
/// while let Some(candidates) = search.ask() {
///     let scores = candidates
///         .iter()
///         .map(|c| Scores {
///             objective: (c[0] - 3.0).powi(2) + (c[1] + 1.0).powi(2),
///             metrics: Vec::new(),
///             constraints: Vec::new(),
///             diverged: 0,
///             refused: None,
///             violation: 0.0,
///         })
///         .collect();
///     search.tell(scores)?;
/// }
/// let tuning = search.outcome().expect("the initial values were told");
/// let best = &tuning.best().parameters;
/// assert!((best[0] - 3.0).abs() < 1e-3 && (best[1] + 1.0).abs() < 1e-3, "{best:?}");
/// assert_eq!(tuning.initial().scores.objective, 10.0);
/// # Ok::<(), wmr_tuner::TuneError>(())
/// ```
#[derive(Debug)]
pub struct Search {
    parameters: Vec<Parameter>,
    initial: Vec<f64>,
    budget: usize,
    lambda: usize,
    es: Cmaes,
    history: Vec<Evaluation>,
    best: usize,
    stop: bool,
    stopped_early: bool,
    pending: Option<Pending>,
}

/// The candidates asked and not yet told.
#[derive(Debug)]
struct Pending {
    generation: u64,
    /// The candidates in natural units.
    candidates: Vec<Vec<f64>>,
    /// The optimizer's points, when the generation is whole (the last one may be cut by the
    /// budget; the distribution then learns nothing from it).
    points: Option<Vec<Vec<f64>>>,
}

impl Search {
    /// The search of `problem` with population `lambda` (at least 2) [default: `4 + floor(3
    /// ln n)`]: the scenario's own values, then CMA-ES generations from them (step
    /// [`SIGMA0`] in the unit cube of the bounds, seeded by the `[tune]` seed) until the
    /// budget is spent.
    pub fn new(problem: &Problem, lambda: Option<usize>) -> Self {
        Self::over(
            &problem.tune.parameters,
            &problem.initial,
            problem.tune.budget,
            problem.tune.seed,
            lambda,
        )
    }

    /// The search of `parameters` (bounds and scales) from `initial` (within the bounds, one
    /// value per parameter), `budget` evaluations, `initial` first, the optimizer seeded by
    /// `seed`; the population as in [`Search::new`].
    pub fn over(
        parameters: &[Parameter],
        initial: &[f64],
        budget: u64,
        seed: u64,
        lambda: Option<usize>,
    ) -> Self {
        let start: Vec<f64> = parameters
            .iter()
            .zip(initial)
            .map(|(p, x)| to_unit(p, *x))
            .collect();
        let lambda = lambda.unwrap_or_else(|| Cmaes::default_lambda(parameters.len()));
        let es = Cmaes::new(&start, SIGMA0, lambda, seed, OPTIMIZER_STREAM);
        Self {
            // The population as run (at least 2).
            lambda: es.lambda(),
            es,
            parameters: parameters.to_vec(),
            initial: initial.to_vec(),
            budget: budget as usize,
            history: Vec::new(),
            best: 0,
            stop: false,
            stopped_early: false,
            pending: None,
        }
    }

    /// The candidates to score next, in natural units in [`wmr_core::Tune::parameters`]
    /// order: first the scenario's own values alone, then one CMA-ES generation (the last one
    /// cut to the budget). The same candidates again until they are told. `None` once the
    /// budget is spent, the distribution has collapsed, or [`Search::stop`] was called.
    pub fn ask(&mut self) -> Option<Vec<Vec<f64>>> {
        if let Some(p) = &self.pending {
            return Some(p.candidates.clone());
        }
        let pending = if self.history.is_empty() {
            Pending {
                generation: 0,
                candidates: vec![self.initial.clone()],
                points: None,
            }
        } else {
            if self.history.len() >= self.budget {
                return None;
            }
            if self.stop || self.es.spread() < COLLAPSED {
                self.stopped_early = true;
                return None;
            }
            let points = self.es.ask();
            let take = points.len().min(self.budget - self.history.len());
            let candidates = points[..take]
                .iter()
                .map(|y| {
                    self.parameters
                        .iter()
                        .zip(y)
                        .map(|(p, v)| from_search(p, *v))
                        .collect()
                })
                .collect();
            Pending {
                generation: self.es.generation() + 1,
                candidates,
                points: (take == points.len()).then_some(points),
            }
        };
        let candidates = pending.candidates.clone();
        self.pending = Some(pending);
        Some(candidates)
    }

    /// Takes the scores of the candidates of the last [`Search::ask`], in their order.
    /// Refused (the search unchanged) without candidates asked or with another number of
    /// scores.
    pub fn tell(&mut self, scores: Vec<Scores>) -> Result<(), TuneError> {
        self.tell_observed(scores, &mut [])
    }

    /// [`Search::tell`], showing each new evaluation to `observers` with the best so far.
    pub fn tell_observed(
        &mut self,
        scores: Vec<Scores>,
        observers: &mut [&mut dyn TuneObserver],
    ) -> Result<(), TuneError> {
        let Some(pending) = self.pending.take() else {
            return Err(TuneError::NotAsked);
        };
        if scores.len() != pending.candidates.len() {
            let e = TuneError::ScoreCount {
                asked: pending.candidates.len(),
                told: scores.len(),
            };
            self.pending = Some(pending);
            return Err(e);
        }
        let mut order: Vec<usize> = (0..scores.len()).collect();
        order.sort_by(|&a, &b| {
            let (ka, kb) = (scores[a].key(), scores[b].key());
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(&b))
        });
        for (x, s) in pending.candidates.into_iter().zip(scores) {
            self.record(pending.generation, x, s, observers);
        }
        if let Some(points) = pending.points {
            self.es.tell(&points, &order);
        }
        Ok(())
    }

    /// Appends an evaluation, updates the best (strictly better only, so ties keep the
    /// earlier) and tells the observers.
    fn record(
        &mut self,
        generation: u64,
        parameters: Vec<f64>,
        scores: Scores,
        observers: &mut [&mut dyn TuneObserver],
    ) {
        self.history.push(Evaluation {
            index: self.history.len() as u64,
            generation,
            parameters,
            scores,
        });
        let last = self.history.len() - 1;
        if last > 0
            && self.history[last]
                .scores
                .better_than(&self.history[self.best].scores)
        {
            self.best = last;
        }
        for o in observers.iter_mut() {
            o.evaluated(&self.history[last], &self.history[self.best]);
        }
    }

    /// Ends the search after the generation under way: the next [`Search::ask`] (after the
    /// scenario's own values, which are always scored) gives `None` and the outcome says it
    /// stopped early (also when the generation asked is never told: an interrupted caller).
    pub fn stop(&mut self) {
        self.stop = true;
    }

    /// Every evaluation so far, in order.
    pub fn history(&self) -> &[Evaluation] {
        &self.history
    }

    /// The best evaluation so far, once any is told.
    pub fn best(&self) -> Option<&Evaluation> {
        self.history.get(self.best)
    }

    /// The population size.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The search's result. Call it once `ask` gives `None` (or earlier, for the search so
    /// far); `None` until the scenario's own values (the first ask) have been told.
    pub fn outcome(self) -> Option<Tuning> {
        if self.history.is_empty() {
            return None;
        }
        let stopped_early = self.stopped_early || (self.stop && self.history.len() < self.budget);
        Some(Tuning {
            history: self.history,
            best: self.best,
            stopped_early,
            lambda: self.lambda,
        })
    }
}
