//! A scenario's `[tune]` problem, ready to evaluate: every candidate runs on the same draws
//! (common random numbers), candidates x draws in parallel on the current rayon pool, reduced
//! in a fixed order, so the scores do not depend on the thread count.

use crate::candidate::Candidates;
use crate::scores::Scores;
use rayon::prelude::*;
use serde::Serialize;
use wmr_batch::POST;
use wmr_core::WindowMetrics;
use wmr_core::{ConfigError, Metric, Metrics, MonteCarlo, RunError, Scenario, Tune, Window};

/// The most draws an evaluation holds at once: candidates are scored in groups of about
/// this many draws (one candidate at a time past it), which bounds the memory of a
/// generation whatever its population and `runs`; the scores do not depend on it.
const DRAWS_AT_ONCE: u64 = 1 << 16;

/// A scenario's `[tune]` problem, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The scenario, with its `[tune]` table.
    pub scenario: Scenario,
    /// Its `[tune]` table.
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
    /// How many draws.
    pub runs: u64,
    /// The seed of the draws.
    pub seed: u64,
}

/// One draw's metrics: the diverged flag and the windows the problem reads.
struct DrawResult {
    diverged: bool,
    windows: Vec<WindowMetrics>,
}

impl Problem {
    /// The problem of `scenario`'s `[tune]` table; refused (naming the field) without one or
    /// when the table does not validate.
    pub fn new(scenario: &Scenario) -> Result<Self, ConfigError> {
        let tune = scenario.tune.clone().ok_or_else(|| {
            ConfigError::at(
                "tune",
                "this scenario has no [tune] table; see `wmr show tune-smdc`",
            )
        })?;
        tune.validate(scenario.tree(), &scenario.windows)
            .map_err(|e| e.within("tune"))?;
        let spec = scenario.montecarlo.clone().unwrap_or_default();
        spec.validate(
            scenario.sim.t_end,
            &*scenario.plant,
            &scenario.sensors,
            &scenario.disturbances,
        )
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
    /// 2^16 draws (or one candidate's) are held at a time.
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
            .map(|(d, refused)| match refused {
                Some(why) => Scores::refused(why, self.tune.constraints.len()),
                None => self.score(d),
            })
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

    /// Metric `m` of `window` in each draw (NaN where the draw has no such window).
    fn window_values(draws: &[DrawResult], window: &str, m: Metric) -> Vec<f64> {
        draws
            .iter()
            .map(|d| {
                // Every window but the last (the post-transient one) by name.
                d.windows[..d.windows.len() - 1]
                    .iter()
                    .find(|w| w.name == window)
                    .and_then(|w| m.of(w))
                    .unwrap_or(f64::NAN)
            })
            .collect()
    }

    /// The fraction of draws that did not diverge and stayed under the threshold after the
    /// transient.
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

    /// Metric `m` over `window`, aggregated over the draws like the objective.
    fn aggregated(&self, draws: &[DrawResult], window: &str, m: Metric) -> f64 {
        match m {
            Metric::SuccessProbability => self.success_probability(draws),
            _ => (self.tune.objective.aggregate).of(&Self::window_values(draws, window, m)),
        }
    }

    /// The scores of a candidate whose every draw ran.
    fn score(&self, draws: &[DrawResult]) -> Scores {
        let o = &self.tune.objective;
        let metrics: Vec<f64> = Metric::ALL
            .iter()
            .map(|m| self.aggregated(draws, &o.window, *m))
            .collect();
        let objective = o
            .weighed()
            .into_iter()
            .map(|(m, w)| w * self.aggregated(draws, &o.window, m))
            .sum::<f64>();
        let constraints: Vec<f64> = self
            .tune
            .constraints
            .iter()
            .map(|c| match c.named() {
                Some(m) => self.aggregated(draws, c.window.as_deref().unwrap_or(&o.window), m),
                None => f64::NAN,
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
