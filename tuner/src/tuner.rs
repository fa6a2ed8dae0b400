//! The driver: [`Tuner`] owns the loop of a [`Search`] (the scenario's own values first, then
//! CMA-ES generations until the budget is spent), scores each generation's candidates x
//! draws on a pool of worker threads, tells its observers every evaluation and stops early
//! when the flag it was given is set (the caller decides what sets it: Ctrl-C, a deadline).

use crate::error::TuneError;
use crate::evaluation::{TuneObserver, Tuning};
use crate::problem::Problem;
use crate::search::Search;
use std::sync::atomic::{AtomicBool, Ordering};
use wmr_core::ConfigError;

/// The largest population (`lambda`) a search may have.
pub const MAX_LAMBDA: usize = 10_000;

/// Runs the search of a [`Problem`], owning the loop; observers see every evaluation.
pub struct Tuner<'a> {
    problem: &'a Problem,
    threads: Option<usize>,
    lambda: Option<usize>,
    observers: Vec<&'a mut dyn TuneObserver>,
    stop: Option<&'a AtomicBool>,
}

/// A pool of `threads` worker threads [default: one per core].
pub(crate) fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool, TuneError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        pool = pool.num_threads(t);
    }
    Ok(pool.build()?)
}

impl<'a> Tuner<'a> {
    /// The driver of `problem`'s search, with the defaults below.
    pub fn new(problem: &'a Problem) -> Self {
        Self {
            problem,
            threads: None,
            lambda: None,
            observers: Vec::new(),
            stop: None,
        }
    }

    /// Worker threads [default: one per core]; the result does not depend on it.
    pub fn threads(mut self, threads: Option<usize>) -> Self {
        self.threads = threads;
        self
    }

    /// The population size [default: `4 + floor(3 ln n)`].
    pub fn lambda(mut self, lambda: usize) -> Self {
        self.lambda = Some(lambda);
        self
    }

    /// Shows every evaluation to `observer`.
    pub fn observe(mut self, observer: &'a mut dyn TuneObserver) -> Self {
        self.observers.push(observer);
        self
    }

    /// Stops after the generation under way once `flag` is set.
    pub fn stop_on(mut self, flag: &'a AtomicBool) -> Self {
        self.stop = Some(flag);
        self
    }

    /// Runs the search; a population outside `2..=`[`MAX_LAMBDA`] is refused.
    pub fn run(mut self) -> Result<Tuning, TuneError> {
        if let Some(l) = self.lambda.filter(|l| !(2..=MAX_LAMBDA).contains(l)) {
            return Err(ConfigError::whole(format!(
                "a population (lambda) of {l}: give 2 to {MAX_LAMBDA} candidates a generation"
            ))
            .into());
        }
        let pool = pool(self.threads)?;
        self.search(&pool)
    }

    /// Drives a [`Search`]: each generation scored on the pool, the observers told, the
    /// stop flag read before each generation after the first.
    fn search(&mut self, pool: &rayon::ThreadPool) -> Result<Tuning, TuneError> {
        let pb = self.problem;
        let training = pb.training();
        let mut search = Search::new(pb, self.lambda);
        loop {
            if self.stop.is_some_and(|f| f.load(Ordering::Relaxed)) {
                search.stop();
            }
            let Some(candidates) = search.ask() else {
                break;
            };
            let scores = pool.install(|| pb.evaluate(&candidates, training));
            search.tell_observed(scores, &mut self.observers)?;
        }
        // The loop above always tells the first generation (the scenario's own values).
        Ok(search
            .outcome()
            .expect("the scenario's own values are told before any stop"))
    }
}
