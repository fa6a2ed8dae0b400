//! The Monte Carlo study: runs a scenario's `[montecarlo]` uncertainty set with the runner of
//! `wmr-batch` behind a progress bar ([`run`]), and writes its folder: `runs.csv`,
//! `histogram.svg` and `summary.json` ([`write`]), or a shard's folder ([`folder`]). Its page
//! is [`crate::report::montecarlo`].

pub mod folder;

use crate::error::StudyError;
use crate::results::ResultDir;
use std::ops::Range;
// The report pages name the results by this path.
pub use wmr_batch::Study;
use wmr_core::{MonteCarlo, Scenario};

/// Runs the draws `runs` (a part of `0..spec.runs`, all of them for a whole study) of `spec`
/// on `base` with `threads` workers ([`wmr_batch::run_range`]); `progress` shows a bar on
/// stderr when it is a terminal.
pub fn run(
    base: &Scenario,
    spec: &MonteCarlo,
    runs: Range<u64>,
    threads: Option<usize>,
    progress: bool,
) -> Result<Study, StudyError> {
    let bar = crate::progress::bar(runs.end.saturating_sub(runs.start), "runs", progress);
    let study = wmr_batch::run_range(base, spec, runs, threads, &|| bar.inc(1));
    bar.finish_and_clear();
    Ok(study?)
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
    crate::plot::render_histogram(
        &crate::plot::Histogram {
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
    dir.write(&name("summary.json"), study.summary().json().as_bytes())
}
