//! The Monte Carlo runner: draws every run of a [`MonteCarlo`] specification and spreads the
//! runs over a rayon pool. Run `i` depends only on `(seed, i)`, and results are kept in run
//! order, so the same seed gives the same results whatever the thread count, and a study can
//! be cut into parts ([`run_range`], [`Shard`](crate::Shard)) run anywhere and merged back
//! ([`Study::merge`]) into exactly the study run whole.

use crate::error::BatchError;
use crate::spec::check_threads;
use crate::study::{RunResult, Study};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use wmr_core::{Metrics, MonteCarlo, RunError, Scenario, Window};

/// The window name of the post-transient metrics.
pub const POST: &str = "post-transient";

/// Runs per worker thread in one chunk of [`run_range_until`]: a chunk takes about this many
/// runs' time (a few ms each for the paper's scenarios), the delay of a stop.
pub const CHUNK_PER_THREAD: u64 = 32;

/// Runs every draw of `spec` on `base` with `threads` workers (rayon's default: one per
/// core), calling `progress` once per finished run (from any worker; `&|| ()` to watch
/// nothing). A draw that fails validation stops the study with its error.
pub fn run(
    base: &Scenario,
    spec: &MonteCarlo,
    threads: Option<usize>,
    progress: &(dyn Fn() + Sync),
) -> Result<Study, BatchError> {
    run_range(base, spec, 0..spec.runs, threads, progress)
}

/// Runs the draws `runs` (a part of `0..spec.runs`) of `spec` on `base`, like [`run`]. Run `i`
/// depends only on `(seed, i)`, so the parts of a study, run anywhere, merge
/// ([`Study::merge`]) into the study [`run`] gives. A range outside `0..spec.runs` is refused.
pub fn run_range(
    base: &Scenario,
    spec: &MonteCarlo,
    runs: Range<u64>,
    threads: Option<usize>,
    progress: &(dyn Fn() + Sync),
) -> Result<Study, BatchError> {
    run_range_until(base, spec, runs, threads, progress, &AtomicBool::new(false))
}

/// [`run_range`] that can be stopped: the runs go to the pool in chunks of
/// [`CHUNK_PER_THREAD`] runs per thread, and once `stop` is set (by a Ctrl-C handler, say)
/// no chunk starts after the one under way. The study then holds the runs done,
/// `runs.start..k` in order (its [`Study::range`] says which; a part that merges like any
/// other), else all of `runs`. The results do not depend on the chunks.
pub fn run_range_until(
    base: &Scenario,
    spec: &MonteCarlo,
    runs: Range<u64>,
    threads: Option<usize>,
    progress: &(dyn Fn() + Sync),
    stop: &AtomicBool,
) -> Result<Study, BatchError> {
    spec.validate(
        base.sim.t_end,
        &*base.plant,
        &base.sensors,
        &base.disturbances,
    )
    .map_err(|e| e.within("montecarlo"))?;
    if runs.start > runs.end || runs.end > spec.runs {
        return Err(BatchError::Parts(format!(
            "runs {}..{} are not a part of the study's runs 0..{}; give a range inside it",
            runs.start, runs.end, spec.runs
        )));
    }
    check_threads(threads)?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;
    let chunk = CHUNK_PER_THREAD * pool.current_num_threads() as u64;
    let windows = [Window::new(POST, spec.transient, base.sim.t_end)];
    let one = |i: u64| -> Result<RunResult, BatchError> {
        let draw = base.draw(spec, i).map_err(|e| e.within("montecarlo"))?;
        let mut metrics = Metrics::new(&windows);
        let diverged = match draw.scenario.run(&mut metrics) {
            Ok(_) => None,
            Err(RunError::Diverged(e)) => Some(e.to_string()),
            Err(RunError::Config(e)) => return Err(e.into()),
        };
        progress();
        Ok(RunResult {
            run: i,
            values: draw.values,
            diverged,
            post: metrics.window(POST).unwrap_or_default(),
            all: metrics.window("all").unwrap_or_default(),
        })
    };
    let mut results = Vec::with_capacity((runs.end - runs.start) as usize);
    let mut done = runs.start;
    while done < runs.end && !stop.load(Ordering::Relaxed) {
        let next = runs.end.min(done.saturating_add(chunk));
        let part: Vec<RunResult> = pool.install(|| {
            (done..next)
                .into_par_iter()
                .map(one)
                .collect::<Result<_, _>>()
        })?;
        results.extend(part);
        done = next;
    }
    let mut full = base.clone();
    full.montecarlo = Some(spec.clone());
    Ok(Study {
        scenario: base.name.clone(),
        spec: spec.clone(),
        columns: spec.columns(),
        definition: full.to_toml(),
        range: runs.start..done,
        runs: results,
    })
}
