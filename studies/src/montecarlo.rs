//! The Monte Carlo study: runs a scenario's `[montecarlo]` uncertainty set with the runner of
//! `wmr-batch` behind a progress bar ([`run`]), and writes its folder: `runs.csv`,
//! `histogram.svg` and `summary.json` ([`write()`]), or a shard's folder ([`folder`]). Its page
//! is [`page::page`].

pub mod folder;
pub mod page;

use crate::error::StudyError;
use crate::progress::Progress;
use std::ops::Range;
use wmr_batch::Study;
use wmr_core::{MonteCarlo, Scenario};
use wmr_report::ResultDir;

/// Runs the draws `runs` (a part of `0..spec.runs`, all of them for a whole study) of `spec`
/// on `base` with `threads` workers ([`wmr_batch::run_range`]), telling `progress` of each
/// run.
pub fn run(
    base: &Scenario,
    spec: &MonteCarlo,
    runs: Range<u64>,
    threads: Option<usize>,
    progress: &dyn Progress,
) -> Result<Study, StudyError> {
    progress.start(runs.end.saturating_sub(runs.start), "runs");
    let study = wmr_batch::run_range(base, spec, runs, threads, &|| progress.advance(1));
    progress.finish();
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
    Ok(dir.write(&name("summary.json"), study.summary().json().as_bytes())?)
}
