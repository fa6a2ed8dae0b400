//! The Monte Carlo runner: draws every run of a [`MonteCarlo`] specification, spreads the
//! runs over a rayon pool, and summarizes them. Run `i` depends only on `(seed, i)`, and
//! results are kept in run order, so the same seed gives the same results whatever the
//! thread count, and a study can be cut into parts ([`run_range`], [`Shard`]) run anywhere and
//! merged back ([`Study::merge`]) into exactly the study run whole.

mod encode;
pub mod folder;
mod merge;
pub mod page;
mod shard;

pub use shard::Shard;

use crate::error::StudyError;
use crate::progress::Progress;
use crate::stats::{clopper_pearson, mean, quantile};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use wmr_core::metrics::{number, Number};
use wmr_core::{ConfigError, Metrics, MonteCarlo, RunError, Scenario, Window, WindowMetrics};
use wmr_report::ResultDir;

/// The window name of the post-transient metrics.
pub const POST: &str = "post-transient";

/// One run's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    pub run: u64,
    /// The drawn values, in [`MonteCarlo::columns`] order.
    pub values: Vec<f64>,
    /// Why the run stopped early (the simulator's divergence, as it reads: time, quantity,
    /// value), when it did.
    pub diverged: Option<String>,
    /// Metrics over `[transient, t_end]` (up to the divergence, if any).
    pub post: WindowMetrics,
    /// Metrics over the whole run.
    pub all: WindowMetrics,
}

impl RunResult {
    /// Completed, and the post-transient max position error is below `threshold`.
    pub fn success(&self, threshold: f64) -> bool {
        self.diverged.is_none() && self.post.samples > 0 && self.post.position.max < threshold
    }
}

/// The runs of one study (all of them, or a contiguous part), in run order.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The base scenario's name.
    pub scenario: String,
    /// The specification the runs were drawn from (with the flags applied).
    pub spec: MonteCarlo,
    /// The names of each run's drawn values ([`MonteCarlo::columns`]).
    pub columns: Vec<String>,
    /// The complete base scenario with `spec` as its `[montecarlo]` table, as TOML: what the
    /// runs depend on, compared by [`Study::merge`].
    pub definition: String,
    /// The run indices this study holds (`0..spec.runs` for a whole study).
    pub range: Range<u64>,
    /// The runs of `range`, in order.
    pub runs: Vec<RunResult>,
}

/// What `wmr montecarlo` reports; in `summary.json` a non-finite number is the string
/// `"NaN"`, `"inf"` or `"-inf"`, never `null`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub scenario: String,
    pub runs: u64,
    pub seed: u64,
    pub diverged: u64,
    /// Quantiles of the post-transient max position error over completed runs (m).
    #[serde(serialize_with = "number")]
    pub post_max_mean: f64,
    #[serde(serialize_with = "number")]
    pub post_max_p05: f64,
    #[serde(serialize_with = "number")]
    pub post_max_p50: f64,
    #[serde(serialize_with = "number")]
    pub post_max_p95: f64,
    #[serde(serialize_with = "number")]
    pub post_max_max: f64,
    #[serde(serialize_with = "number")]
    pub threshold: f64,
    #[serde(serialize_with = "number")]
    pub transient: f64,
    pub successes: u64,
    #[serde(serialize_with = "number")]
    pub success_probability: f64,
    /// Clopper-Pearson 95% interval of the success probability.
    #[serde(serialize_with = "pair")]
    pub ci95: (f64, f64),
}

/// A pair of `f64` as a JSON array through [`number`].
fn pair<S: serde::Serializer>(v: &(f64, f64), s: S) -> Result<S::Ok, S::Error> {
    (Number(v.0), Number(v.1)).serialize(s)
}

/// Runs every draw of `spec` on `base` with `threads` workers (rayon's default: one per
/// core), telling `progress` of each run. A draw that fails
/// validation stops the study with its error.
pub fn run(
    base: &Scenario,
    spec: &MonteCarlo,
    threads: Option<usize>,
    progress: &dyn Progress,
) -> Result<Study, StudyError> {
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
    progress: &dyn Progress,
) -> Result<Study, StudyError> {
    run_range_until(base, spec, runs, threads, progress, &AtomicBool::new(false))
}

/// Runs per worker thread in one chunk of [`run_range_until`]: a chunk takes about this many
/// runs' time (a few ms each for the paper's scenarios), the delay of a stop.
pub const CHUNK_PER_THREAD: u64 = 32;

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
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<Study, StudyError> {
    spec.validate(base.sim.t_end, &*base.plant, &base.disturbances)
        .map_err(|e| e.within("montecarlo"))?;
    if runs.start > runs.end || runs.end > spec.runs {
        return Err(StudyError::Parts(format!(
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
    progress.start(runs.end - runs.start, "runs");
    let windows = [Window::new(POST, spec.transient, base.sim.t_end)];
    let one = |i: u64| -> Result<RunResult, StudyError> {
        let draw = base.draw(spec, i).map_err(|e| e.within("montecarlo"))?;
        let mut metrics = Metrics::new(&windows);
        let diverged = match draw.scenario.run(&mut metrics) {
            Ok(_) => None,
            Err(RunError::Diverged(e)) => Some(e.to_string()),
            Err(RunError::Config(e)) => return Err(e.into()),
        };
        progress.advance(1);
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
    let mut chunks = || -> Result<(), StudyError> {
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
        Ok(())
    };
    let ran = chunks();
    progress.finish();
    ran?;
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

impl Study {
    /// The base scenario the runs were drawn on, with the study's specification as its
    /// `[montecarlo]` table (read back from [`Study::definition`]).
    pub fn base(&self) -> Result<Scenario, StudyError> {
        Ok(Scenario::from_toml(
            &self.definition,
            &format!("the study of `{}`", self.scenario),
        )?)
    }

    /// Mean and quantiles of the post-transient error, divergences, and the success
    /// probability with its Clopper-Pearson 95% interval (of the runs this study holds).
    pub fn summary(&self) -> Summary {
        let mut post: Vec<f64> = self
            .runs
            .iter()
            .filter(|r| r.diverged.is_none())
            .map(|r| r.post.position.max)
            .collect();
        post.sort_by(f64::total_cmp);
        let n = self.runs.len() as u64;
        let successes = self
            .runs
            .iter()
            .filter(|r| r.success(self.spec.threshold))
            .count() as u64;
        Summary {
            scenario: self.scenario.clone(),
            runs: n,
            seed: self.spec.seed,
            diverged: n - post.len() as u64,
            post_max_mean: mean(&post),
            post_max_p05: quantile(&post, 0.05),
            post_max_p50: quantile(&post, 0.5),
            post_max_p95: quantile(&post, 0.95),
            post_max_max: quantile(&post, 1.0),
            threshold: self.spec.threshold,
            transient: self.spec.transient,
            successes,
            success_probability: successes as f64 / n as f64,
            // An empty part (a shard of no runs) knows nothing: the whole interval.
            ci95: if n == 0 {
                (0.0, 1.0)
            } else {
                clopper_pearson(successes, n, 0.95)
            },
        }
    }

    /// The per-run CSV: run, the drawn values, status and metrics.
    pub fn write_csv<W: Write>(&self, out: W) -> std::io::Result<()> {
        let mut w = csv::Writer::from_writer(out);
        let mut header = vec!["run".to_string()];
        header.extend(self.columns.iter().cloned());
        header.extend(
            [
                "status",
                "success",
                "post_rms_position",
                "post_max_position",
                "post_max_heading",
                "max_position",
                "applied_torque_tv",
                "applied_peak_torque",
                "applied_energy",
            ]
            .map(String::from),
        );
        w.write_record(&header)?;
        for r in &self.runs {
            let mut row = vec![r.run.to_string()];
            row.extend(r.values.iter().map(|v| v.to_string()));
            row.push(
                if r.diverged.is_some() {
                    "diverged"
                } else {
                    "complete"
                }
                .to_string(),
            );
            row.push(r.success(self.spec.threshold).to_string());
            // A metric without samples (a run that diverged before the transient ended) is
            // an empty cell, never a 0.
            row.extend(
                [
                    r.post.position.rms,
                    r.post.position.max,
                    r.post.heading.max,
                    r.all.position.max,
                    r.all.applied.tv,
                    r.all.applied.peak,
                    r.all.applied.energy,
                ]
                .map(|v| {
                    if v.is_nan() {
                        String::new()
                    } else {
                        v.to_string()
                    }
                }),
            );
            w.write_record(&row)?;
        }
        w.flush()
    }
}

impl Summary {
    /// A few lines for the terminal.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let mm = |v: f64| v * 1e3;
        let _ = writeln!(
            s,
            "{}: {} runs (seed {}), {} diverged",
            self.scenario, self.runs, self.seed, self.diverged
        );
        let _ = writeln!(
            s,
            "max position error after {} s (mm): mean {:.3}, p5 {:.3}, median {:.3}, p95 {:.3}, max {:.3}",
            self.transient,
            mm(self.post_max_mean),
            mm(self.post_max_p05),
            mm(self.post_max_p50),
            mm(self.post_max_p95),
            mm(self.post_max_max)
        );
        let _ = writeln!(
            s,
            "P(max error after {} s < {} mm) = {}/{} = {:.3}, 95% Clopper-Pearson [{:.3}, {:.3}]",
            self.transient,
            mm(self.threshold),
            self.successes,
            self.runs,
            self.success_probability,
            self.ci95.0,
            self.ci95.1
        );
        s
    }
}

/// The most runs one study may have (the results of a million runs take ~300 MB).
pub const MAX_RUNS: u64 = 1_000_000;

/// The most worker threads a study may ask for.
pub const MAX_THREADS: usize = 256;

/// Overrides of a scenario's `[montecarlo]` table from the command line.
#[derive(Clone, Copy, Debug, Default)]
pub struct Flags {
    pub runs: Option<u64>,
    pub seed: Option<u64>,
    pub threshold: Option<f64>,
    pub transient: Option<f64>,
}

/// The spec of `scenario`'s `[montecarlo]` table (or [`MonteCarlo::default`]) with the flags
/// applied, checked against the scenario. A refused value names what the user wrote: the
/// flag (`--runs`), the file's field (`montecarlo.runs`), or the default it came from.
pub fn spec_with(scenario: &Scenario, flags: &Flags) -> Result<MonteCarlo, StudyError> {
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
    spec.validate(t_end, &*scenario.plant, &scenario.disturbances)
        .map_err(|e| e.within("montecarlo"))?;
    Ok(spec)
}

/// Refuses a thread count outside `1..=MAX_THREADS`, naming the flag.
pub fn check_threads(threads: Option<usize>) -> Result<(), StudyError> {
    match threads {
        Some(t) if !(1..=MAX_THREADS).contains(&t) => Err(ConfigError::whole(format!(
            "--threads {t}: give 1 to {MAX_THREADS} worker threads"
        ))
        .into()),
        _ => Ok(()),
    }
}

/// Stages `prefix/runs.csv`, `prefix/histogram.svg` and `prefix/summary.json` into `dir`
/// (`prefix` empty for the folder itself).
pub fn write(dir: &ResultDir, prefix: &str, study: &Study) -> Result<(), StudyError> {
    let name = |file: &str| {
        if prefix.is_empty() {
            file.to_string()
        } else {
            format!("{prefix}/{file}")
        }
    };
    let mut f = dir.create(&name("runs.csv"))?;
    study
        .write_csv(&mut f)
        .map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let post: Vec<f64> = study
        .runs
        .iter()
        .filter(|r| r.diverged.is_none())
        .map(|r| r.post.position.max * 1e3)
        .collect();
    wmr_report::plot::render_histogram(
        &wmr_report::plot::Histogram {
            title: format!(
                "{}: max position error after {} s ({} runs)",
                study.scenario, study.spec.transient, study.spec.runs
            ),
            x_label: "max position error (mm)".to_string(),
            values: &post,
            bins: 30,
            markers: vec![(
                study.spec.threshold * 1e3,
                format!("success threshold ({} mm)", study.spec.threshold * 1e3),
            )],
        },
        dir,
        &name("histogram.svg"),
        (900, 500),
    )?;
    let json = serde_json::to_string_pretty(&study.summary())
        .expect("a summary is plain numbers and strings");
    Ok(dir.write(&name("summary.json"), (json + "\n").as_bytes())?)
}
