//! One run's results: `trace.csv` (unless asked not to) and `metrics.json`, written into a
//! [`ResultDir`] so that a result folder is either complete or untouched.

use crate::error::OutputError;
use crate::results::ResultDir;
use serde::Serialize;
use wmr_core::trace::stream_csv;
use wmr_core::{
    CascadeController, Metrics, Observer, RunError, RunInfo, Scenario, SimError, Trace,
    WindowMetrics,
};

/// A run is `degraded` when more than this fraction of its samples fell back to a degraded
/// controller output (a solver without a solution, say).
pub const MAX_FALLBACK_FRACTION: f64 = 0.01;

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// Every sample up to `t_end`, with at most [`MAX_FALLBACK_FRACTION`] of fallbacks.
    Complete,
    /// Stopped early: the trace ends at the divergence.
    Diverged(SimError),
    /// Reached `t_end`, but controllers fell back at `fallbacks` of `samples` samples.
    Degraded {
        /// Samples at which a controller fell back.
        fallbacks: u64,
        /// Samples in all.
        samples: u64,
    },
}

impl Status {
    /// `complete`, `diverged` or `degraded`, as in `metrics.json`.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Complete => "complete",
            Status::Diverged(_) => "diverged",
            Status::Degraded { .. } => "degraded",
        }
    }

    /// Whether the run is a success.
    pub fn is_complete(&self) -> bool {
        *self == Status::Complete
    }
}

/// The outcome of one run with its observers.
pub struct RunOutput {
    /// Every sample, unless the run was asked for metrics only.
    pub trace: Option<Trace>,
    /// The metrics of the scenario's windows.
    pub metrics: Metrics,
    /// How the run ended: its info, or why it stopped or never started.
    pub result: Result<RunInfo, RunError>,
}

impl RunOutput {
    /// Samples seen.
    pub fn samples(&self) -> u64 {
        self.metrics
            .window(wmr_core::metrics::ALL)
            .map_or(0, |w| w.samples)
    }

    /// How the run ended; `Err` if it never started (a refused configuration).
    pub fn status(&self) -> Result<Status, &RunError> {
        match &self.result {
            Ok(info) if info.fallbacks as f64 > MAX_FALLBACK_FRACTION * self.samples() as f64 => {
                Ok(Status::Degraded {
                    fallbacks: info.fallbacks,
                    samples: self.samples(),
                })
            }
            Ok(_) => Ok(Status::Complete),
            Err(RunError::Diverged(e)) => Ok(Status::Diverged(e.clone())),
            Err(e @ RunError::Config(_)) => Err(e),
        }
    }

    /// Steps at which a controller fell back (0 when the run did not complete).
    pub fn fallbacks(&self) -> u64 {
        self.result.as_ref().map_or(0, |i| i.fallbacks)
    }
}

/// What `metrics.json` holds.
#[derive(Debug, Serialize)]
pub struct MetricsFile<'a> {
    /// The scenario's name.
    pub scenario: &'a str,
    /// `complete`, `diverged` (the run stopped early; the trace ends there) or `degraded`.
    pub status: &'static str,
    /// The divergence or the degradation, in words, when there was one.
    pub error: Option<String>,
    /// Samples at which a controller fell back to a degraded output.
    pub fallbacks: u64,
    /// Samples seen.
    pub samples: u64,
    /// The metrics of every window, `all` included.
    pub windows: Vec<WindowMetrics>,
}

/// Runs a scenario with its metric windows and, if `trace`, a trace.
pub fn run(scenario: &Scenario, trace: bool) -> RunOutput {
    observe(scenario, trace, |o| scenario.run(o))
}

/// Runs a scenario's plant, reference and disturbances with the given cascade (built for
/// [`Scenario::setup`], laws written elsewhere: in Python, say), with its metric windows and,
/// if `trace`, a trace.
pub fn run_with(
    scenario: &Scenario,
    controller: &mut dyn CascadeController,
    trace: bool,
) -> RunOutput {
    observe(scenario, trace, |o| scenario.run_with(controller, o))
}

/// Feeds `go`'s run to the scenario's metrics and, if `trace`, a trace.
fn observe(
    scenario: &Scenario,
    trace: bool,
    go: impl FnOnce(&mut dyn Observer) -> Result<RunInfo, RunError>,
) -> RunOutput {
    let mut metrics = Metrics::new(&scenario.windows);
    let (trace, result) = if trace {
        let mut t = Trace::new();
        let r = go(&mut (&mut t, &mut metrics));
        (Some(t), r)
    } else {
        (None, go(&mut metrics))
    };
    RunOutput {
        trace,
        metrics,
        result,
    }
}

/// Runs a scenario with its metric windows, writing `prefix/trace.csv` into `dir` while it
/// runs (formatting overlaps the simulation; see [`wmr_core::trace::stream_csv`]). The
/// outcome holds no trace: [`write`](fn@write) then writes `metrics.json` only.
pub fn run_streaming(
    dir: &ResultDir,
    prefix: &str,
    scenario: &Scenario,
) -> Result<RunOutput, OutputError> {
    let name = staged_name(prefix, "trace.csv");
    let file = dir.create(&name)?;
    let path = file.path().to_path_buf();
    let mut metrics = Metrics::new(&scenario.windows);
    let (result, file) = stream_csv(file, |trace| scenario.run(&mut (trace, &mut metrics)));
    file.map_err(OutputError::io(path))?.finish()?;
    Ok(RunOutput {
        trace: None,
        metrics,
        result,
    })
}

/// The path of `file` under `prefix` in a result folder (`prefix` empty for the folder itself).
fn staged_name(prefix: &str, file: &str) -> String {
    if prefix.is_empty() {
        file.to_string()
    } else {
        format!("{prefix}/{file}")
    }
}

/// Stages `prefix/trace.csv` (if traced) and then `prefix/metrics.json` into `dir` (`prefix`
/// empty for the folder itself).
pub fn write(
    dir: &ResultDir,
    prefix: &str,
    scenario: &Scenario,
    outcome: &RunOutput,
) -> Result<(), OutputError> {
    let name = |file: &str| staged_name(prefix, file);
    if let Some(trace) = &outcome.trace {
        let mut f = dir.create(&name("trace.csv"))?;
        trace
            .write_csv(&mut f)
            .map_err(OutputError::io(f.path().to_path_buf()))?;
        f.finish()?;
    }
    let file = metrics_file(scenario, outcome)?;
    let json = serde_json::to_string_pretty(&file).expect("a metrics file is plain data");
    dir.write(&name("metrics.json"), (json + "\n").as_bytes())
}

/// What `metrics.json` says about `outcome`; refused when the run never started.
pub fn metrics_file<'a>(
    scenario: &'a Scenario,
    outcome: &RunOutput,
) -> Result<MetricsFile<'a>, OutputError> {
    let status = outcome.status().map_err(|e| OutputError::Run {
        what: scenario.name.clone(),
        error: e.clone(),
    })?;
    let error = match &status {
        Status::Complete => None,
        Status::Diverged(e) => Some(e.to_string()),
        Status::Degraded { fallbacks, samples } => Some(format!(
            "controllers fell back to a degraded output at {fallbacks} of {samples} samples \
             (more than {:.0}%)",
            MAX_FALLBACK_FRACTION * 100.0
        )),
    };
    Ok(MetricsFile {
        scenario: &scenario.name,
        status: status.name(),
        error,
        fallbacks: outcome.fallbacks(),
        samples: outcome.samples(),
        windows: outcome.metrics.results(),
    })
}
