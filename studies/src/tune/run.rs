//! [`run`]: the search of a [`Problem`] on its training draws, then the initial and tuned
//! values scored on the held-out draws, as [`Results`]; and the problem of a scenario with
//! the command line's overrides ([`problem`]).

use crate::error::StudyError;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use wmr_core::{ConfigError, Scenario};
use wmr_tuner::{Assessment, Problem, TuneError, TuneObserver, Tuner, Tuning, MAX_BUDGET};

impl From<TuneError> for StudyError {
    /// A refused table or setting stays a [`StudyError::Config`], worker threads that do not
    /// start a [`StudyError::Threads`]; an ask/tell exchange or scores text that does not fit
    /// is a [`StudyError::Parts`].
    fn from(e: TuneError) -> Self {
        match e {
            TuneError::Config(c) => StudyError::Config(c),
            TuneError::Threads(t) => StudyError::Threads(t),
            other => StudyError::Parts(other.to_string()),
        }
    }
}

/// A finished (or stopped) tuning: the problem, the search and the assessment of its result.
#[derive(Clone, Debug)]
pub struct Results {
    /// The scenario's `[tune]` problem, with the overrides applied.
    pub problem: Problem,
    /// Every evaluation of the search, and the best.
    pub tuning: Tuning,
    /// The initial and tuned values on the training and validation draws.
    pub assessment: Assessment,
}

/// The `[tune]` problem of `scenario`, with `--budget` (refused outside `1..=`
/// [`MAX_BUDGET`]) and `--seed` in place of the table's.
pub fn problem(
    mut scenario: Scenario,
    budget: Option<u64>,
    seed: Option<u64>,
) -> Result<Problem, StudyError> {
    if let Some(b) = budget.filter(|b| !(1..=MAX_BUDGET).contains(b)) {
        return Err(ConfigError::whole(format!(
            "--budget {b}: give 1 to {MAX_BUDGET} evaluations"
        ))
        .into());
    }
    if let Some(t) = scenario.tune.as_mut() {
        if let Some(b) = budget {
            t.budget = b;
        }
        if let Some(seed) = seed {
            t.seed = seed;
        }
    }
    Ok(Problem::new(&scenario)?)
}

/// Tunes `problem` on `threads` worker threads [default: one per core], showing every
/// evaluation to `observer`, stopping after the generation under way once `stop` is set (the
/// best so far is still assessed).
pub fn run(
    problem: Problem,
    threads: Option<usize>,
    stop: &AtomicBool,
    observer: Option<&mut dyn TuneObserver>,
) -> Result<Results, StudyError> {
    let mut tuner = Tuner::new(&problem).threads(threads).stop_on(stop);
    if let Some(o) = observer {
        tuner = tuner.observe(o);
    }
    let tuning = tuner.run()?;
    let assessment = Assessment::new(&problem, &tuning, threads)?;
    Ok(Results {
        problem,
        tuning,
        assessment,
    })
}

impl Results {
    /// What `wmr tune` prints: the search in one line, the initial-vs-tuned table on the
    /// validation draws and the files written into `dir`.
    pub fn text(&self, dir: &Path) -> String {
        let (s, t) = (&self.problem.scenario, &self.tuning);
        let best = t.best();
        let mut text = format!(
            "{}: {} evaluations{}, best #{} (generation {}), training objective {:.6} -> {:.6}\n",
            s.name,
            t.history.len(),
            if t.stopped_early {
                " (stopped early)"
            } else {
                ""
            },
            best.index,
            best.generation,
            t.initial().scores.objective,
            best.scores.objective
        );
        text.push_str(&self.assessment.table(&self.problem));
        let _ = writeln!(
            text,
            "wrote {}, {}, {} and {}",
            dir.join("tuned.toml").display(),
            dir.join("history.csv").display(),
            dir.join("report.json").display(),
            dir.join("convergence.svg").display()
        );
        text
    }
}
