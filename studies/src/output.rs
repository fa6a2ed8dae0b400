//! Writing a run's results: `trace.csv` and `metrics.json` in an output folder.

use crate::error::StudyError;
use serde::Serialize;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::Path;
use wmr_core::{Metrics, RunError, Scenario, Trace, WindowMetrics};

/// What `metrics.json` holds.
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    pub scenario: &'a str,
    /// `complete`, or `diverged` when the run stopped early (the trace ends there).
    pub status: &'static str,
    /// The divergence, when there was one.
    pub error: Option<String>,
    pub samples: usize,
    pub windows: Vec<WindowMetrics>,
}

/// The outcome of one run with both observers.
pub struct Outcome {
    pub trace: Trace,
    pub metrics: Metrics,
    pub result: Result<(), RunError>,
}

/// Runs a scenario with a trace and its metric windows.
pub fn run(scenario: &Scenario) -> Outcome {
    let mut obs = (Trace::new(), Metrics::new(&scenario.windows));
    let result = scenario.run(&mut obs).map(|_| ());
    Outcome {
        trace: obs.0,
        metrics: obs.1,
        result,
    }
}

/// Writes `dir/trace.csv` and `dir/metrics.json`, creating `dir`.
pub fn write(dir: &Path, scenario: &Scenario, outcome: &Outcome) -> Result<(), StudyError> {
    fs::create_dir_all(dir).map_err(StudyError::io(dir))?;
    let trace = dir.join("trace.csv");
    File::create(&trace)
        .and_then(|f| outcome.trace.write_csv(BufWriter::new(f)))
        .map_err(StudyError::io(&trace))?;
    let report = Report {
        scenario: &scenario.name,
        status: if outcome.result.is_ok() {
            "complete"
        } else {
            "diverged"
        },
        error: outcome.result.as_ref().err().map(|e| e.to_string()),
        samples: outcome.trace.len(),
        windows: outcome.metrics.results(),
    };
    let json = serde_json::to_string_pretty(&report).expect("a report is plain data");
    let path = dir.join("metrics.json");
    fs::write(&path, json + "\n").map_err(StudyError::io(&path))
}
