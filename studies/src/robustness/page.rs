//! The page of the robustness study: the Monte Carlo page of its two studies with the verdict.

use crate::montecarlo::page::McEntry;
use std::path::PathBuf;
use std::time::Instant;
use wmr_batch::Study;
use wmr_core::Scenario;
use wmr_report::{OutputError, ResultDir};

/// `dir/index.html` of the robustness study: each study's files are in `dir/<scenario name>/`.
pub fn page(
    dir: &ResultDir,
    scenarios: &[Scenario],
    studies: &[Study],
    verdict: &str,
    started: Instant,
) -> Result<PathBuf, OutputError> {
    let entries: Vec<McEntry> = scenarios
        .iter()
        .zip(studies)
        .map(|(scenario, study)| McEntry {
            scenario,
            study,
            subdir: &study.scenario,
        })
        .collect();
    let verdict = format!("verdict: {verdict}");
    crate::montecarlo::page::page(dir, "robustness", &entries, Some(&verdict), started)
}
