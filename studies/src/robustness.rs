//! The robustness study: the paper's two torque laws (SMDC with sgn, ASMDC) over the same
//! Monte Carlo uncertainty set (the same draws, run for run), and which is more robust: the
//! one whose Clopper-Pearson 95% interval of the success probability lies entirely above the
//! other's, if either. [`run()`] gives the [`Results`], [`write()`] stages each law's folder,
//! [`page`] the study's `index.html`.

mod page;

use crate::error::StudyError;
use crate::progress::Progress;
use crate::{builtin, montecarlo};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use wmr_batch::{Flags, Study};
use wmr_core::Scenario;
use wmr_report::ResultDir;

/// The built-in scenarios compared, SMDC first: the paper's two laws on its robot.
pub const LAWS: [&str; 2] = ["paper-smdc", "paper-asmdc"];

/// The two laws' scenarios and studies, in [`LAWS`] order.
pub struct Results {
    /// The base scenarios, in [`LAWS`] order.
    pub scenarios: [Scenario; 2],
    /// Their Monte Carlo studies over the same draws, in [`LAWS`] order.
    pub studies: [Study; 2],
}

/// Runs both laws' studies with `flags` (the same runs and seed, so the same draws) on
/// `threads` workers, telling `progress` of each run.
pub fn run(
    flags: &Flags,
    threads: Option<usize>,
    progress: &dyn Progress,
) -> Result<Results, StudyError> {
    wmr_batch::check_threads(threads)?;
    let one = |name: &str| -> Result<(Scenario, Study), StudyError> {
        let s = builtin::builtin(name).expect("the paper's scenarios are built in");
        let spec = wmr_batch::spec_with(&s, flags)?;
        let study = montecarlo::run(&s, &spec, 0..spec.runs, threads, progress)?;
        Ok((s, study))
    };
    let (smdc, smdc_study) = one(LAWS[0])?;
    let (asmdc, asmdc_study) = one(LAWS[1])?;
    Ok(Results {
        scenarios: [smdc, asmdc],
        studies: [smdc_study, asmdc_study],
    })
}

impl Results {
    /// The draws on which ASMDC completed with a smaller post-transient max position error
    /// than SMDC on the same draw.
    pub fn asmdc_better(&self) -> usize {
        let [smdc, asmdc] = &self.studies;
        smdc.runs
            .iter()
            .zip(&asmdc.runs)
            .filter(|(a, b)| b.diverged.is_none() && b.post.position.max < a.post.position.max)
            .count()
    }

    /// Which law is more robust at 95%, in words: the one whose success interval lies
    /// entirely above the other's, else neither.
    pub fn verdict(&self) -> &'static str {
        let [s, t] = [self.studies[0].summary(), self.studies[1].summary()];
        if t.ci95.0 > s.ci95.1 {
            "ASMDC is more robust: its success interval lies entirely above SMDC's"
        } else if s.ci95.0 > t.ci95.1 {
            "SMDC is more robust: its success interval lies entirely above ASMDC's"
        } else {
            "the success intervals overlap: neither law is more robust at 95% on this threshold"
        }
    }

    /// The lines for the terminal: each law's summary, the paired comparison and the verdict.
    pub fn text(&self) -> String {
        let [s, t] = [self.studies[0].summary(), self.studies[1].summary()];
        let mut text = s.text() + &t.text();
        let _ = writeln!(
            text,
            "paired: ASMDC has the smaller post-transient max error in {} of {} identical draws",
            self.asmdc_better(),
            self.studies[0].spec.runs
        );
        let _ = writeln!(
            text,
            "verdict: {} (SMDC {:.3} [{:.3}, {:.3}], ASMDC {:.3} [{:.3}, {:.3}])",
            self.verdict(),
            s.success_probability,
            s.ci95.0,
            s.ci95.1,
            t.success_probability,
            t.ci95.0,
            t.ci95.1
        );
        text
    }
}

/// Stages each law's `runs.csv`, `summary.json` and `histogram.svg` into `dir/<law>/`.
pub fn write(dir: &ResultDir, results: &Results) -> Result<(), StudyError> {
    for (name, study) in LAWS.iter().zip(&results.studies) {
        montecarlo::write(dir, name, study)?;
    }
    Ok(())
}

/// Stages the study's `index.html` into `dir` (after [`write()`]: it shows the histograms).
pub fn page(dir: &ResultDir, results: &Results, started: Instant) -> Result<PathBuf, StudyError> {
    Ok(page::page(
        dir,
        &results.scenarios,
        &results.studies,
        results.verdict(),
        started,
    )?)
}
