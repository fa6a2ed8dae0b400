//! The searches of the tuned comparison: its [`Settings`], the `[tune]` problem of each law
//! on each scenario ([`problem`], from the ranges the law registers) and [`run`], which tunes
//! them all into [`Entry`]s.

use crate::compare::Case;
use crate::error::StudyError;
use crate::progress::Progress;
use wmr_core::catalog::{self, Kind};
use wmr_core::{ConfigError, DynamicLaw};
use wmr_tuner::{Assessment, Draws, Evaluation, Objective, Parameter, Problem, Tune};
use wmr_tuner::{TuneObserver, Tuner, Tuning, Validation};

/// The scenarios of the tuned comparison (names of [`crate::compare::cases`]).
pub const SCENARIOS: [&str; 2] = ["paper", "limited"];

/// The objective's weights: position error in mm, torque total variation.
pub const WEIGHTS: [(&str, f64); 2] = [("rms_position", 1000.0), ("torque_tv", 1e-4)];

/// The largest number of draws or evaluations a flag accepts.
const MAX_COUNT: u64 = 1_000_000;

/// The budget and draws of the comparison, the same for every law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Objective evaluations per law and scenario, the default gains first.
    pub budget: u64,
    /// Training draws.
    pub runs: u64,
    /// Seed of the training draws and of the optimizer; the validation draws use `seed + 1`.
    pub seed: u64,
    /// Held-out validation draws.
    pub validation_runs: u64,
    /// Worker threads [default: one per core]; the results do not depend on it.
    pub threads: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            budget: 100,
            runs: 16,
            seed: 1,
            validation_runs: 32,
            threads: None,
        }
    }
}

impl Settings {
    /// Refuses a count outside `1..=1000000` or a bad thread count, naming the flag.
    pub fn check(&self) -> Result<(), StudyError> {
        for (flag, v, what) in [
            (
                "--budget",
                self.budget,
                "objective evaluations per law and scenario",
            ),
            ("--runs", self.runs, "training draws"),
            (
                "--validation-runs",
                self.validation_runs,
                "validation draws",
            ),
        ] {
            if !(1..=MAX_COUNT).contains(&v) {
                return Err(ConfigError::whole(format!(
                    "{flag} {v}: give 1 to {MAX_COUNT} {what}"
                ))
                .into());
            }
        }
        if self.seed == u64::MAX {
            return Err(ConfigError::whole(format!(
                "--seed {}: the validation draws use seed + 1; give a seed below {}",
                self.seed,
                u64::MAX
            ))
            .into());
        }
        Ok(wmr_batch::check_threads(self.threads)?)
    }

    /// The training draws.
    pub fn training(&self) -> Draws {
        Draws {
            runs: self.runs,
            seed: self.seed,
        }
    }

    /// The held-out draws.
    pub fn validation(&self) -> Draws {
        Draws {
            runs: self.validation_runs,
            seed: self.seed + 1,
        }
    }
}

/// One law tuned on one scenario.
pub struct Entry {
    /// The scenario's name in [`crate::compare::cases`].
    pub case: &'static str,
    /// The law's example name in the catalog.
    pub law: &'static str,
    /// The `[tune]` problem (the scenario with the law at its default gains).
    pub problem: Problem,
    /// Every evaluation of the search, and the best.
    pub tuning: Tuning,
    /// Default (initial) and tuned gains on the training and validation draws.
    pub assessment: Assessment,
}

impl Entry {
    /// The file name stem of this entry's files: `paper-smdc`.
    pub fn stem(&self) -> String {
        format!("{}-{}", self.case, self.law)
    }
}

/// The parameters the catalog registers for the torque-law example `name` (its
/// `register_plugin!`'s `tune [..]`), as paths into a scenario (`dynamic.beta`), or `None`
/// when the example registers none.
pub fn parameters(name: &str) -> Option<Vec<Parameter>> {
    let ranges = catalog::of_kind(Kind::DynamicLaw)
        .into_iter()
        .flat_map(|p| (p.examples)())
        .find(|e| e.name == name)?
        .tunable;
    (!ranges.is_empty()).then(|| {
        ranges
            .iter()
            .map(|r| Parameter {
                path: format!("{}.{}", Kind::DynamicLaw.section(), r.path),
                low: r.low,
                high: r.high,
                scale: r.scale,
            })
            .collect()
    })
}

/// The laws of `laws` that register tunable ranges, and the names of those that do not
/// (which the tuned comparison skips, with a note).
pub fn tunable<L: Clone>(
    laws: &[(&'static str, L)],
) -> (Vec<(&'static str, L)>, Vec<&'static str>) {
    let (with, without): (Vec<_>, Vec<_>) = laws
        .iter()
        .cloned()
        .partition(|(n, _)| parameters(n).is_some());
    (with, without.into_iter().map(|(n, _)| n).collect())
}

/// The `[tune]` problem of `law` on `case`: the law's parameters of [`tunable`], the shared
/// objective, the settings' budget and draws.
pub fn problem(
    case: &Case,
    name: &str,
    law: Box<dyn DynamicLaw>,
    settings: &Settings,
) -> Result<Problem, StudyError> {
    let parameters = parameters(name).ok_or_else(|| {
        ConfigError::whole(format!(
            "the torque law `{name}` registers no tunable ranges; end its example in \
             register_plugin! with `; tune [\"gain\": log(low, high), ..]`"
        ))
    })?;
    let mut s = case.scenario.clone();
    s.name = format!("{}-{name}-tuned", case.name);
    s.description = format!(
        "compare --tuned: backstepping + {name} on the `{}` scenario ({})",
        case.name, case.what
    );
    s.dynamic = law;
    let window = s
        .windows
        .first()
        .map(|w| w.name.clone())
        .ok_or_else(|| ConfigError::whole("a compare case has no window"))?;
    s.tune = Some(Tune {
        parameters,
        objective: Objective {
            window,
            aggregate: Default::default(),
            weights: WEIGHTS.iter().map(|(m, w)| (m.to_string(), *w)).collect(),
        },
        constraints: Vec::new(),
        runs: settings.runs,
        seed: settings.seed,
        budget: settings.budget,
        validation: Some(Validation {
            runs: settings.validation_runs,
            seed: settings.validation().seed,
        }),
    });
    Problem::new(&s).map_err(|c| StudyError::Config(c.within(&format!("{}/{name}", case.name))))
}

/// Tells the study's [`Progress`] of each evaluation.
struct Tick<'a>(&'a dyn Progress);

impl TuneObserver for Tick<'_> {
    fn evaluated(&mut self, _: &Evaluation, _: &Evaluation) {
        self.0.advance(1);
    }
}

/// Tunes every law on every case of [`SCENARIOS`] in `cases`, one after the other (each
/// search spreads its candidates x draws over the threads); entries in (case, law) order.
/// `progress` is told the evaluations as they are done: the budget of every search in all
/// (the remainder of one that stops early at its end).
pub fn run(
    cases: &[Case],
    laws: &[(&'static str, Box<dyn DynamicLaw>)],
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Vec<Entry>, StudyError> {
    settings.check()?;
    let picked: Vec<&Case> = cases
        .iter()
        .filter(|c| SCENARIOS.contains(&c.name))
        .collect();
    let problems = picked
        .iter()
        .flat_map(|c| laws.iter().map(move |(n, l)| (*c, *n, l)))
        .map(|(c, n, l)| Ok((c.name, n, problem(c, n, l.clone(), settings)?)))
        .collect::<Result<Vec<_>, StudyError>>()?;
    progress.start(problems.len() as u64 * settings.budget, "evaluations");
    let mut entries = Vec::new();
    for (case, law, problem) in problems {
        let mut tick = Tick(progress);
        let tuning = Tuner::new(&problem)
            .threads(settings.threads)
            .observe(&mut tick)
            .run()?;
        // A search that stops early leaves its budget's remainder unticked.
        progress.advance(settings.budget.saturating_sub(tuning.history.len() as u64));
        let assessment = Assessment::new(&problem, &tuning, settings.threads)?;
        entries.push(Entry {
            case,
            law,
            problem,
            tuning,
            assessment,
        });
    }
    progress.finish();
    Ok(entries)
}
