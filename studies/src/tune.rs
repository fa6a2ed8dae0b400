//! Gain tuning: the `[tune]` problem of a scenario solved by CMA-ES over Monte Carlo draws.
//!
//! Every candidate is run on the same training draws (common random numbers), the scenario's
//! own values first; a generation's candidates x draws run in parallel on a rayon pool and
//! are reduced in a fixed order, so the same seed gives the same result on any thread count.
//! Bounds are kept by a transformation: each parameter maps `[low, high]` (linearly, or
//! linearly in its logarithm) to `[0, 1]`, and the optimizer's unbounded coordinate is folded
//! into `[0, 1]` by reflection (the identity inside). A candidate that a law refuses, or with
//! a diverged draw, is infeasible and ranks after every feasible one; among infeasible ones,
//! those that only break a constraint rank by how far.

pub mod cmaes;
mod encode;
mod search;

pub use search::Search;

use crate::error::StudyError;
use crate::montecarlo::POST;
use rayon::prelude::*;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use wmr_core::tune::{metric, Parameter, Scale, MAX_BUDGET, METRICS, SUCCESS_PROBABILITY};
use wmr_core::{ConfigError, Metrics, MonteCarlo, RunError, Scenario, Tune, Window, WindowMetrics};
use wmr_report::plot::{self, Panel, Series, PALETTE};
use wmr_report::ResultDir;

/// The initial step size of the search in the unit cube of the bounds.
pub const SIGMA0: f64 = 0.25;

/// The stream of the optimizer's random numbers (the draws use streams `0..runs`).
const OPTIMIZER_STREAM: u64 = u64::MAX;

/// The most draws an evaluation holds at once: candidates are scored in groups of about
/// this many draws (one candidate at a time past it), which bounds the memory of a
/// generation whatever its population and `runs`; the scores do not depend on it.
const DRAWS_AT_ONCE: u64 = 1 << 16;

/// The largest population (`lambda`) a search may have.
pub const MAX_LAMBDA: usize = 10_000;

/// A scenario's `[tune]` problem, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The scenario, with its `[tune]` table.
    pub scenario: Scenario,
    pub tune: Tune,
    /// The uncertainty set the draws come from: the `[montecarlo]` table or the default.
    pub spec: MonteCarlo,
    /// The scenario's own parameter values (the first evaluation).
    pub initial: Vec<f64>,
    windows: Vec<Window>,
}

/// Which draws an evaluation uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Draws {
    pub runs: u64,
    pub seed: u64,
}

/// One candidate's scores on a set of draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Scores {
    /// The weighted sum of the objective's aggregated metrics (NaN when refused).
    pub objective: f64,
    /// Each of [`METRICS`] over the objective's window, aggregated like the objective, then
    /// the fraction of draws that succeed.
    pub metrics: Vec<f64>,
    /// Each constraint's aggregated value.
    pub constraints: Vec<f64>,
    /// Draws that diverged.
    pub diverged: u64,
    /// Why the candidate was refused (by validation or a draw), if it was.
    pub refused: Option<String>,
    /// Total constraint violation (0 when every constraint holds).
    pub violation: f64,
}

impl Scores {
    /// Not refused, no diverged draw, every constraint held.
    pub fn feasible(&self) -> bool {
        self.refused.is_none() && self.diverged == 0 && self.violation == 0.0
    }

    /// The ranking key, smaller is better: feasible by objective, then constraint-only
    /// violations by their size, then divergences by their count, then refusals.
    fn key(&self) -> (u8, f64) {
        if self.refused.is_some() {
            (3, 0.0)
        } else if self.diverged > 0 {
            (2, self.diverged as f64)
        } else if self.violation > 0.0 || !self.objective.is_finite() {
            (1, self.violation)
        } else {
            (0, self.objective)
        }
    }

    /// Whether these scores rank strictly before `other`.
    pub fn better_than(&self, other: &Scores) -> bool {
        let (a, b) = (self.key(), other.key());
        a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
    }
}

/// One evaluation of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// 0 for the scenario's own values.
    pub index: u64,
    /// 0 for the scenario's own values, then the CMA-ES generation from 1.
    pub generation: u64,
    /// The parameters, in natural units, in [`Tune::parameters`] order.
    pub parameters: Vec<f64>,
    /// On the training draws.
    pub scores: Scores,
}

/// Sees every evaluation as it is made.
pub trait TuneObserver {
    /// After each evaluation (in evaluation order), with the best so far.
    fn evaluated(&mut self, evaluation: &Evaluation, best: &Evaluation);
}

/// Column names of [`Scores::metrics`].
pub fn metric_names() -> Vec<String> {
    METRICS
        .iter()
        .map(|m| m.to_string())
        .chain([SUCCESS_PROBABILITY.to_string()])
        .collect()
}

/// One draw's metrics: the diverged flag and the windows the problem reads.
struct DrawResult {
    diverged: bool,
    windows: Vec<WindowMetrics>,
}

impl Problem {
    /// The problem of `scenario`'s `[tune]` table; refused (naming the field) without one or
    /// when the table does not validate.
    pub fn new(scenario: &Scenario) -> Result<Self, StudyError> {
        let tune = scenario.tune.clone().ok_or_else(|| {
            ConfigError::at(
                "tune",
                "this scenario has no [tune] table; see `wmr show tune-smdc`",
            )
        })?;
        tune.validate(scenario).map_err(|e| e.within("tune"))?;
        let spec = scenario.montecarlo.clone().unwrap_or_default();
        spec.validate(scenario.sim.t_end, &*scenario.plant, &scenario.disturbances)
            .map_err(|e| e.within("montecarlo"))?;
        let initial = tune.initial(scenario).map_err(|e| e.within("tune"))?;
        // Only the windows the problem reads, then the post-transient window of the success
        // test (always last, so a user window of the same name cannot shadow it).
        let used: Vec<&str> = std::iter::once(tune.objective.window.as_str())
            .chain(tune.constraints.iter().filter_map(|c| c.window.as_deref()))
            .collect();
        let mut windows: Vec<Window> = scenario
            .windows
            .iter()
            .filter(|w| used.contains(&w.name.as_str()))
            .cloned()
            .collect();
        windows.push(Window::new(POST, spec.transient, scenario.sim.t_end));
        Ok(Self {
            scenario: scenario.clone(),
            tune,
            spec,
            initial,
            windows,
        })
    }

    /// The training draws.
    pub fn training(&self) -> Draws {
        Draws {
            runs: self.tune.runs,
            seed: self.tune.seed,
        }
    }

    /// The held-out draws.
    pub fn validation(&self) -> Draws {
        let v = self.tune.validation();
        Draws {
            runs: v.runs,
            seed: v.seed,
        }
    }

    /// The complete scenario (with its `[tune]` table) at `parameters`.
    pub fn scenario_at(&self, parameters: &[f64]) -> Result<Scenario, ConfigError> {
        self.tune.apply(&self.scenario, parameters, true)
    }

    /// Scores every candidate on `draws`, candidates x draws in parallel on the current rayon
    /// pool, reduced in order (the result does not depend on the thread count); at most
    /// [`DRAWS_AT_ONCE`] draws (or one candidate's) are held at a time.
    pub fn evaluate(&self, candidates: &[Vec<f64>], draws: Draws) -> Vec<Scores> {
        let group = (DRAWS_AT_ONCE / draws.runs.max(1)).max(1) as usize;
        candidates
            .chunks(group)
            .flat_map(|c| self.evaluate_group(c, draws))
            .collect()
    }

    /// [`Problem::evaluate`] of one group of candidates, all held at once.
    fn evaluate_group(&self, candidates: &[Vec<f64>], draws: Draws) -> Vec<Scores> {
        let mut spec = self.spec.clone();
        spec.runs = draws.runs;
        spec.seed = draws.seed;
        let built: Vec<Result<Scenario, String>> = candidates
            .par_iter()
            .map(|x| {
                self.tune
                    .apply(&self.scenario, x, false)
                    .map_err(|e| e.to_string())
            })
            .collect();
        let jobs: Vec<(usize, u64)> = (0..candidates.len())
            .filter(|&c| built[c].is_ok())
            .flat_map(|c| (0..draws.runs).map(move |i| (c, i)))
            .collect();
        let results: Vec<Result<DrawResult, String>> = jobs
            .par_iter()
            .map(|&(c, i)| {
                let s = built[c].as_ref().expect("only built candidates have jobs");
                self.run_draw(s, &spec, i)
            })
            .collect();
        let mut per: Vec<Vec<DrawResult>> = (0..candidates.len()).map(|_| Vec::new()).collect();
        let mut failed: Vec<Option<String>> = built.iter().map(|b| b.clone().err()).collect();
        for ((c, _), r) in jobs.iter().zip(results) {
            match r {
                Ok(d) => per[*c].push(d),
                Err(e) => {
                    failed[*c].get_or_insert(e);
                }
            }
        }
        per.iter()
            .zip(failed)
            .map(|(d, refused)| self.score(d, refused))
            .collect()
    }

    fn run_draw(&self, s: &Scenario, spec: &MonteCarlo, run: u64) -> Result<DrawResult, String> {
        let draw = s.draw(spec, run).map_err(|e| e.to_string())?;
        let mut metrics = Metrics::new(&self.windows);
        let diverged = match draw.scenario.run(&mut metrics) {
            Ok(_) => false,
            Err(RunError::Diverged(_)) => true,
            Err(RunError::Config(e)) => return Err(e.to_string()),
        };
        Ok(DrawResult {
            diverged,
            windows: metrics.results(),
        })
    }

    fn window_values(&self, draws: &[DrawResult], window: &str, name: &str) -> Vec<f64> {
        draws
            .iter()
            .map(|d| {
                // Every window but the last (the post-transient one) by name.
                d.windows[..d.windows.len() - 1]
                    .iter()
                    .find(|w| w.name == window)
                    .and_then(|w| metric(name, w))
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    fn success_probability(&self, draws: &[DrawResult]) -> f64 {
        let ok = draws
            .iter()
            .filter(|d| {
                !d.diverged
                    && d.windows
                        .last()
                        .is_some_and(|w| w.samples > 0 && w.position.max < self.spec.threshold)
            })
            .count();
        ok as f64 / draws.len().max(1) as f64
    }

    fn score(&self, draws: &[DrawResult], refused: Option<String>) -> Scores {
        let o = &self.tune.objective;
        let nan_constraints = vec![f64::NAN; self.tune.constraints.len()];
        if let Some(r) = refused {
            return Scores {
                objective: f64::NAN,
                metrics: vec![f64::NAN; METRICS.len() + 1],
                constraints: nan_constraints,
                diverged: 0,
                refused: Some(r),
                violation: f64::INFINITY,
            };
        }
        let agg =
            |window: &str, name: &str| o.aggregate.of(&self.window_values(draws, window, name));
        let mut metrics: Vec<f64> = METRICS.iter().map(|m| agg(&o.window, m)).collect();
        metrics.push(self.success_probability(draws));
        let objective = o
            .weights
            .iter()
            .filter(|(_, w)| **w != 0.0)
            .map(|(m, w)| w * agg(&o.window, m))
            .sum::<f64>();
        let constraints: Vec<f64> = self
            .tune
            .constraints
            .iter()
            .map(|c| {
                if c.metric == SUCCESS_PROBABILITY {
                    self.success_probability(draws)
                } else {
                    agg(c.window.as_deref().unwrap_or(&o.window), &c.metric)
                }
            })
            .collect();
        let violation = self
            .tune
            .constraints
            .iter()
            .zip(&constraints)
            .map(|(c, v)| c.violation(*v))
            .sum();
        Scores {
            objective,
            metrics,
            constraints,
            diverged: draws.iter().filter(|d| d.diverged).count() as u64,
            refused: None,
            violation,
        }
    }
}

/// A parameter's position in `[0, 1]` between its bounds.
fn to_unit(p: &Parameter, x: f64) -> f64 {
    let u = match p.scale {
        Scale::Linear => (x - p.low) / (p.high - p.low),
        Scale::Log => (x / p.low).ln() / (p.high / p.low).ln(),
    };
    u.clamp(0.0, 1.0)
}

/// The optimizer's unbounded coordinate folded into `[0, 1]` (reflection), then mapped to the
/// parameter's bounds.
fn from_search(p: &Parameter, y: f64) -> f64 {
    let mut u = y.rem_euclid(2.0);
    if u > 1.0 {
        u = 2.0 - u;
    }
    let x = match p.scale {
        Scale::Linear => p.low + u * (p.high - p.low),
        Scale::Log => p.low * (p.high / p.low).powf(u),
    };
    x.clamp(p.low, p.high)
}

/// The search's result: every evaluation in order and the best.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub history: Vec<Evaluation>,
    /// Index into `history` of the best evaluation.
    pub best: usize,
    /// Whether the search stopped before its budget (its stop flag, [`Tuner::stop_on`], was
    /// set, or the search distribution shrank to nothing).
    pub stopped_early: bool,
    /// The CMA-ES population size.
    pub lambda: usize,
}

impl Outcome {
    pub fn best(&self) -> &Evaluation {
        &self.history[self.best]
    }
    pub fn initial(&self) -> &Evaluation {
        &self.history[0]
    }
}

/// Runs the search, owning the loop: the scenario's own values first, then CMA-ES
/// generations until the budget is spent; observers see every evaluation.
pub struct Tuner<'a> {
    problem: &'a Problem,
    threads: Option<usize>,
    lambda: Option<usize>,
    observers: Vec<&'a mut dyn TuneObserver>,
    stop: Option<&'a AtomicBool>,
}

impl<'a> Tuner<'a> {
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
    pub fn run(mut self) -> Result<Outcome, StudyError> {
        if let Some(l) = self.lambda.filter(|l| !(2..=MAX_LAMBDA).contains(l)) {
            return Err(ConfigError::whole(format!(
                "a population (lambda) of {l}: give 2 to {MAX_LAMBDA} candidates a generation"
            ))
            .into());
        }
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = self.threads {
            pool = pool.num_threads(t);
        }
        let pool = pool.build()?;
        self.search(&pool)
    }

    /// Drives a [`Search`]: each generation scored on the pool, the observers told, the
    /// stop flag read before each generation after the first.
    fn search(&mut self, pool: &rayon::ThreadPool) -> Result<Outcome, StudyError> {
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
struct ReportJson<'a> {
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

/// The initial and tuned candidates on the training and validation draws.
#[derive(Clone, Debug)]
pub struct Report {
    pub problem_name: String,
    pub names: Vec<String>,
    pub initial: (Vec<f64>, Scores, Scores),
    pub tuned: (Vec<f64>, Scores, Scores),
    pub validation: Draws,
}

impl Report {
    /// Scores the initial and best candidates on the validation draws (training scores are the
    /// search's own).
    pub fn new(
        problem: &Problem,
        outcome: &Outcome,
        threads: Option<usize>,
    ) -> Result<Self, StudyError> {
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = threads {
            pool = pool.num_threads(t);
        }
        let pool = pool.build()?;
        let (i, b) = (outcome.initial(), outcome.best());
        let v = problem.validation();
        let mut val =
            pool.install(|| problem.evaluate(&[i.parameters.clone(), b.parameters.clone()], v));
        let tuned_val = val.remove(1);
        let initial_val = val.remove(0);
        Ok(Self {
            problem_name: problem.scenario.name.clone(),
            names: problem.tune.names(),
            initial: (i.parameters.clone(), i.scores.clone(), initial_val),
            tuned: (b.parameters.clone(), b.scores.clone(), tuned_val),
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
            row(&mut s, name, self.initial.0[k], self.tuned.0[k]);
        }
        row(
            &mut s,
            "objective",
            self.initial.2.objective,
            self.tuned.2.objective,
        );
        for (k, name) in metric_names().iter().enumerate() {
            row(
                &mut s,
                &format!("{name} ({})", problem.tune.objective.window),
                self.initial.2.metrics[k],
                self.tuned.2.metrics[k],
            );
        }
        for (k, c) in problem.tune.constraints.iter().enumerate() {
            row(
                &mut s,
                &c.label(),
                self.initial.2.constraints[k],
                self.tuned.2.constraints[k],
            );
        }
        row(
            &mut s,
            "diverged draws",
            self.initial.2.diverged as f64,
            self.tuned.2.diverged as f64,
        );
        let _ = writeln!(
            s,
            "{:<36} {:>14} {:>14}",
            "feasible",
            self.initial.2.feasible(),
            self.tuned.2.feasible()
        );
        s
    }

    /// `report.json`: the search, and the initial and tuned candidates on both sets of draws.
    pub fn json(&self, problem: &Problem, outcome: &Outcome) -> String {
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
        let side = |(x, t, v): &(Vec<f64>, Scores, Scores)| SideJson {
            parameters: self
                .names
                .iter()
                .cloned()
                .zip(x.iter().map(|v| Num(*v)))
                .collect(),
            training: scores(t),
            validation: scores(v),
        };
        let best = outcome.best();
        let report = ReportJson {
            scenario: &self.problem_name,
            optimizer: format!(
                "CMA-ES (mu/mu_w, {}) with rank-one and rank-mu updates, sigma0 = {SIGMA0} in the unit cube of the bounds",
                outcome.lambda
            ),
            evaluations: outcome.history.len(),
            budget: problem.tune.budget,
            stopped_early: outcome.stopped_early,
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

/// `history.csv`: one row per evaluation.
pub fn write_history<W: std::io::Write>(
    problem: &Problem,
    outcome: &Outcome,
    out: W,
) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header = vec!["evaluation".to_string(), "generation".to_string()];
    header.extend(problem.tune.names());
    header.push("objective".into());
    header.extend(metric_names());
    header.extend(problem.tune.constraints.iter().map(|c| c.label()));
    header.extend(["diverged", "feasible", "refused"].map(String::from));
    w.write_record(&header)?;
    for e in &outcome.history {
        let s = &e.scores;
        let mut row = vec![e.index.to_string(), e.generation.to_string()];
        row.extend(e.parameters.iter().map(|v| v.to_string()));
        row.push(s.objective.to_string());
        row.extend(s.metrics.iter().map(|v| v.to_string()));
        row.extend(s.constraints.iter().map(|v| v.to_string()));
        row.push(s.diverged.to_string());
        row.push(s.feasible().to_string());
        row.push(s.refused.clone().unwrap_or_default());
        w.write_record(&row)?;
    }
    w.flush()
}

/// Stages `tuned.toml`, `history.csv`, `report.json` and `convergence.svg` into `dir`.
pub fn write(
    dir: &ResultDir,
    problem: &Problem,
    outcome: &Outcome,
    report: &Report,
) -> Result<(), StudyError> {
    let tuned = problem
        .scenario_at(&outcome.best().parameters)
        .map_err(|e| e.within("tune"))?;
    dir.write("tuned.toml", tuned.to_toml().as_bytes())?;
    let mut f = dir.create("history.csv")?;
    write_history(problem, outcome, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    dir.write("report.json", report.json(problem, outcome).as_bytes())?;
    let (mut ex, mut ey, mut bx, mut by) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut best: Option<f64> = None;
    for e in &outcome.history {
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
            outcome.history.len()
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

/// Stages `index.html`: the initial and tuned parameters and metrics on the training and
/// validation draws (each number pointing at `report.json`), the convergence figure and the
/// provenance.
pub fn write_report(
    dir: &ResultDir,
    problem: &Problem,
    outcome: &Outcome,
    report: &Report,
    started: std::time::Instant,
) -> Result<(), StudyError> {
    use wmr_report::html::{Cell, Page, Provenance};
    let file = "report.json";
    let mut params = Vec::new();
    for (i, name) in report.names.iter().enumerate() {
        let key = name.replace('~', "~0").replace('/', "~1");
        params.push(vec![
            Cell::text(name.clone()),
            Cell::metric(
                report.initial.0[i],
                6,
                1.0,
                file,
                &format!("/initial/parameters/{key}"),
            ),
            Cell::metric(
                report.tuned.0[i],
                6,
                1.0,
                file,
                &format!("/tuned/parameters/{key}"),
            ),
        ]);
    }
    let mut metrics = Vec::new();
    for (draws, pick) in [("training", 1usize), ("validation", 2usize)] {
        let score = |side: &(Vec<f64>, Scores, Scores)| -> Scores {
            if pick == 1 {
                side.1.clone()
            } else {
                side.2.clone()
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

/// Shows the search on stderr, one line rewritten per evaluation.
struct Progress;

impl TuneObserver for Progress {
    fn evaluated(&mut self, e: &Evaluation, best: &Evaluation) {
        eprint!(
            "\rgeneration {:>4}, evaluation {:>5}: best objective {:.6e}{}   ",
            e.generation,
            e.index + 1,
            best.scores.objective,
            if best.scores.feasible() {
                ""
            } else {
                " (infeasible)"
            }
        );
    }
}

/// `wmr tune SCENARIO [--budget N] [--seed S] [--threads T] [--out DIR] [--force]`: tunes,
/// writes the four files and returns the text to print (the initial-vs-tuned table on
/// validation draws).
/// `progress` shows the search on stderr. Ctrl-C stops after the generation under way and
/// still writes the best so far; the second value then says the tuning was interrupted (the
/// program exits 1: results written, not complete).
pub fn command(
    scenario: &str,
    budget: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
    out: Option<PathBuf>,
    force: bool,
    progress: bool,
) -> Result<(String, bool), StudyError> {
    let started = std::time::Instant::now();
    crate::montecarlo::check_threads(threads)?;
    let mut s = wmr_scenarios::load(scenario)?;
    if let Some(b) = budget.filter(|b| !(1..=MAX_BUDGET).contains(b)) {
        return Err(ConfigError::whole(format!(
            "--budget {b}: give 1 to {MAX_BUDGET} evaluations"
        ))
        .into());
    }
    if let Some(t) = s.tune.as_mut() {
        if let Some(b) = budget {
            t.budget = b;
        }
        if let Some(seed) = seed {
            t.seed = seed;
        }
    }
    let problem = Problem::new(&s)?;
    // The folder is checked and locked before the search, not after.
    let dir = ResultDir::options("wmr tune")
        .inputs(wmr_scenarios::scenario_file(scenario))
        .force(force)
        .begin(&out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-tune", s.name))))?;
    // The first Ctrl-C stops after the generation under way (the best so far is still
    // written); a second one ends the program at once.
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\nstopping after this generation (Ctrl-C again to quit now)");
    });
    let mut bar = Progress;
    let mut tuner = Tuner::new(&problem).threads(threads).stop_on(&stop);
    if progress {
        tuner = tuner.observe(&mut bar);
    }
    let outcome = tuner.run()?;
    if progress {
        eprintln!();
    }
    let report = Report::new(&problem, &outcome, threads)?;
    write(&dir, &problem, &outcome, &report)?;
    write_report(&dir, &problem, &outcome, &report, started)?;
    let dir = dir.commit()?;
    let best = outcome.best();
    let mut text = format!(
        "{}: {} evaluations{}, best #{} (generation {}), training objective {:.6} -> {:.6}\n",
        s.name,
        outcome.history.len(),
        if outcome.stopped_early {
            " (stopped early)"
        } else {
            ""
        },
        best.index,
        best.generation,
        outcome.initial().scores.objective,
        best.scores.objective
    );
    text.push_str(&report.table(&problem));
    let _ = writeln!(
        text,
        "wrote {}, {}, {} and {}",
        dir.join("tuned.toml").display(),
        dir.join("history.csv").display(),
        dir.join("report.json").display(),
        dir.join("convergence.svg").display()
    );
    let interrupted = stop.load(Ordering::SeqCst);
    if interrupted {
        text.push_str("stopped by Ctrl-C: the best so far is written, the budget was not spent\n");
    }
    Ok((text, interrupted))
}
