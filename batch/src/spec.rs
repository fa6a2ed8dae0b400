//! The specification of a study as the user gives it: a scenario's `[montecarlo]` table
//! with the command line's overrides ([`Flags`]) applied and checked ([`spec_with`]), and
//! the limits on runs and worker threads.

use crate::error::BatchError;
use wmr_core::{ConfigError, MonteCarlo, Scenario};

/// The most runs one study may have (the results of a million runs take ~300 MB).
pub const MAX_RUNS: u64 = 1_000_000;

/// The most worker threads a study may ask for.
pub const MAX_THREADS: usize = 256;

/// Overrides of a scenario's `[montecarlo]` table from the command line.
#[derive(Clone, Copy, Debug, Default)]
pub struct Flags {
    /// `--runs`: the number of runs.
    pub runs: Option<u64>,
    /// `--seed`: the seed of the draws.
    pub seed: Option<u64>,
    /// `--threshold`: the success threshold on the post-transient max position error (m).
    pub threshold: Option<f64>,
    /// `--transient`: the start of the post-transient window (s).
    pub transient: Option<f64>,
}

/// The spec of `scenario`'s `[montecarlo]` table (or [`MonteCarlo::default`]) with the flags
/// applied, checked against the scenario. A refused value names what the user wrote: the
/// flag (`--runs`), the file's field (`montecarlo.runs`), or the default it came from.
pub fn spec_with(scenario: &Scenario, flags: &Flags) -> Result<MonteCarlo, BatchError> {
    let from_file = scenario.montecarlo.is_some();
    let mut spec = scenario.montecarlo.clone().unwrap_or_default();
    if let Some(runs) = flags.runs {
        if !(1..=MAX_RUNS).contains(&runs) {
            return Err(
                ConfigError::whole(format!("--runs {runs}: give 1 to {MAX_RUNS} runs")).into(),
            );
        }
        spec.runs = runs;
    }
    spec.seed = flags.seed.unwrap_or(spec.seed);
    if let Some(th) = flags.threshold {
        if !(th.is_finite() && th > 0.0) {
            return Err(ConfigError::whole(format!(
                "--threshold {th:?}: the success threshold must be a positive number of metres"
            ))
            .into());
        }
        spec.threshold = th;
    }
    let t_end = scenario.sim.t_end;
    match flags.transient {
        Some(tr) if !(tr.is_finite() && (0.0..t_end).contains(&tr)) => {
            return Err(ConfigError::whole(format!(
                "--transient {tr:?}: must lie in [0, t_end = {t_end:?}) s"
            ))
            .into())
        }
        Some(tr) => spec.transient = tr,
        None if !from_file && spec.transient >= t_end => {
            return Err(ConfigError::whole(format!(
                "the default transient of {:?} s is not before this scenario's t_end = {t_end:?} \
                 s; give --transient (or `transient` in a [montecarlo] table)",
                spec.transient
            ))
            .into())
        }
        None => {}
    }
    if spec.runs > MAX_RUNS {
        return Err(ConfigError::at(
            "runs",
            format!(
                "{} runs, more than the {MAX_RUNS} a study may have",
                spec.runs
            ),
        )
        .within("montecarlo")
        .into());
    }
    spec.validate(
        t_end,
        &*scenario.plant,
        &scenario.sensors,
        &scenario.disturbances,
    )
    .map_err(|e| e.within("montecarlo"))?;
    Ok(spec)
}

/// Refuses a thread count outside `1..=MAX_THREADS`, naming the flag.
pub fn check_threads(threads: Option<usize>) -> Result<(), BatchError> {
    match threads {
        Some(t) if !(1..=MAX_THREADS).contains(&t) => Err(ConfigError::whole(format!(
            "--threads {t}: give 1 to {MAX_THREADS} worker threads"
        ))
        .into()),
        _ => Ok(()),
    }
}
