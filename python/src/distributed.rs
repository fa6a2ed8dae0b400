//! The pieces `wmr.distributed` spreads over a cluster: a Monte Carlo study as parts of its
//! run indices (each part run anywhere, encoded losslessly as text, merged here into the
//! study one machine gives), and a tuning search as ask/tell generations whose candidates
//! are scored anywhere. Results depend only on the seed, never on where a part ran.

use crate::errors;
use crate::errors::Failure;
use crate::scenario::PyScenario;
use crate::studies::{problem, study_files, tuning_files};
use pyo3::prelude::*;
use wmr_batch::{self as mc, Flags, Study};
use wmr_core::Scenario;
use wmr_tuner::{Assessment, Problem, Scores, Search};

/// The spec of a study of `scenario` with `runs` and `seed` overridden, as `wmr.montecarlo`.
fn spec(
    s: &Scenario,
    runs: Option<u64>,
    seed: Option<u64>,
) -> Result<wmr_core::MonteCarlo, Failure> {
    Ok(mc::spec_with(
        s,
        &Flags {
            runs,
            seed,
            ..Flags::default()
        },
    )?)
}

/// The number of runs of the study of `scenario` with `runs` and `seed` overridden; refused
/// (naming the field) as `wmr.montecarlo` refuses it.
#[pyfunction]
#[pyo3(signature = (scenario, runs=None, seed=None))]
pub fn montecarlo_runs(
    scenario: &PyScenario,
    runs: Option<u64>,
    seed: Option<u64>,
) -> PyResult<u64> {
    let s = scenario.load()?;
    spec(&s, runs, seed)
        .map(|m| m.runs)
        .map_err(|e| errors::study(&e))
}

/// Runs the runs `start..stop` of the study (on `threads` threads) and returns them encoded.
#[pyfunction]
#[pyo3(signature = (scenario, runs, seed, start, stop, threads=None))]
pub fn montecarlo_part(
    py: Python<'_>,
    scenario: &PyScenario,
    runs: Option<u64>,
    seed: Option<u64>,
    start: u64,
    stop: u64,
    threads: Option<usize>,
) -> PyResult<String> {
    let s = scenario.load()?;
    py.detach(|| {
        let spec = spec(&s, runs, seed)?;
        Ok(mc::run_range(&s, &spec, start..stop, threads, &|| ())?.encode())
    })
    .map_err(|e: Failure| errors::study(&e))
}

/// Merges encoded parts into the study and returns the text of `runs.csv` and
/// `summary.json`; refused when the parts are not the whole study, once each.
#[pyfunction]
pub fn montecarlo_merge(py: Python<'_>, parts: Vec<String>) -> PyResult<(String, String)> {
    py.detach(|| {
        let studies = parts
            .iter()
            .map(|p| Study::decode(p))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(study_files(&Study::merge(studies)?))
    })
    .map_err(|e: Failure| errors::study(&e))
}

/// Scores the candidates (natural units, `[tune]` parameter order) on the training draws of
/// the problem and returns each candidate's scores encoded.
#[pyfunction]
#[pyo3(signature = (scenario, budget, seed, candidates, threads=None))]
pub fn tune_scores(
    py: Python<'_>,
    scenario: &PyScenario,
    budget: Option<u64>,
    seed: Option<u64>,
    candidates: Vec<Vec<f64>>,
    threads: Option<usize>,
) -> PyResult<Vec<String>> {
    let problem = problem(scenario, budget, seed)?;
    py.detach(|| {
        mc::check_threads(threads)?;
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            pool = pool.num_threads(t);
        }
        let scores = pool
            .build()?
            .install(|| problem.evaluate(&candidates, problem.training()));
        Ok(scores.iter().map(Scores::encode).collect())
    })
    .map_err(|e: Failure| errors::study(&e))
}

/// A tuning search driven from Python: `ask` the candidates of a generation, score them
/// anywhere (`tune_scores`), `tell` their encoded scores, until `ask` gives None; then
/// `result`.
#[pyclass(module = "wmr._native")]
pub struct TuneSearch {
    problem: Problem,
    search: Option<Search>,
}

#[pymethods]
impl TuneSearch {
    #[new]
    #[pyo3(signature = (scenario, budget=None, seed=None))]
    fn new(scenario: &PyScenario, budget: Option<u64>, seed: Option<u64>) -> PyResult<Self> {
        let problem = problem(scenario, budget, seed)?;
        let search = Search::new(&problem, None);
        Ok(Self {
            problem,
            search: Some(search),
        })
    }

    /// The candidates to score next, or None when the search is over.
    fn ask(&mut self) -> Option<Vec<Vec<f64>>> {
        self.search.as_mut().and_then(Search::ask)
    }

    /// How many evaluations were told so far.
    fn told(&self) -> usize {
        self.search.as_ref().map_or(0, |s| s.history().len())
    }

    /// Stops the search before its budget (Ctrl-C in `wmr.distributed.tune`): `result` then
    /// says it stopped early, and leaves out candidates asked and not told.
    fn stop(&mut self) {
        if let Some(s) = self.search.as_mut() {
            s.stop();
        }
    }

    /// The encoded scores of the candidates of the last `ask`, in their order.
    fn tell(&mut self, scores: Vec<String>) -> PyResult<()> {
        let scores = scores
            .iter()
            .map(|s| Scores::decode(s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| errors::study(&e.into()))?;
        let search = self.search.as_mut().ok_or_else(over)?;
        search.tell(scores).map_err(|e| errors::study(&e.into()))
    }

    /// The tuned scenario and the text of `report.json` and `history.csv`, as `wmr.tune`
    /// gives them (the validation draws run here, on `threads` threads). Ends the search.
    #[pyo3(signature = (threads=None))]
    fn result(
        &mut self,
        py: Python<'_>,
        threads: Option<usize>,
    ) -> PyResult<(PyScenario, String, String)> {
        if self.search.as_ref().is_some_and(|s| s.history().is_empty()) {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "no result yet: tell the scores of the scenario's own values (the first ask) first",
            ));
        }
        let Some(outcome) = self.search.take().ok_or_else(over)?.outcome() else {
            unreachable!("a search with a history has an outcome")
        };
        let problem = &self.problem;
        py.detach(|| {
            mc::check_threads(threads)?;
            let assessment = Assessment::new(problem, &outcome, threads)?;
            tuning_files(problem, &outcome, &assessment)
        })
        .map_err(|e: Failure| errors::study(&e))
    }
}

fn over() -> PyErr {
    pyo3::exceptions::PyRuntimeError::new_err("the search is over: its result was taken")
}
