//! The identification study (`wmr identify`): a robot's log read ([`wmr_identify::Log`]),
//! the base scenario's plant identified from it ([`wmr_identify::identify`]), the base
//! rewritten with the estimates and their uncertainty set ([`wmr_identify::identified`]) and
//! replayed on the log's inputs ([`wmr_identify::replay`]): [`run`] gives these
//! [`Results`], [`write()`] stages `identified.toml`, `report.json`, `fit.svg` and
//! `residuals.svg`, [`page`] the `index.html`. docs/identify.md is the user's page.

mod page;
mod plots;

pub use page::page;

use crate::error::StudyError;
use std::fmt::Write as _;
use std::path::Path;
use wmr_core::Scenario;
use wmr_identify::log::ColumnMap;
use wmr_identify::replay::{replay, Replay};
use wmr_identify::{identified, Identification, Identified, IdentifyError, Log, Options};
use wmr_identify::{Report, Signal};
use wmr_report::ResultDir;

/// What `wmr identify` found and writes.
pub struct Results {
    /// The base scenario.
    pub base: Scenario,
    /// The log, on its uniform time base.
    pub log: Log,
    /// The estimates, fits and diagnostics.
    pub identification: Identification,
    /// The base with the estimates and the uncertainty set (`identified.toml`).
    pub identified: Identified,
    /// The identified scenario's plant replayed on the log's inputs from the first fit
    /// sample.
    pub replay: Replay,
    /// `report.json`.
    pub report: Report,
}

/// Reads the log at `path` through `columns`, identifies `base`'s plant from it with
/// `options`, writes the estimates into `base` and replays the result on the log. Every
/// refusal names the file, row, column, field or flag (see [`IdentifyError`]).
pub fn run(
    path: &Path,
    columns: &ColumnMap,
    base: Scenario,
    options: &Options,
) -> Result<Results, StudyError> {
    let log = Log::read(path, columns).map_err(IdentifyError::from)?;
    of_log(log, base, options)
}

/// [`run`] on a log already read.
pub fn of_log(log: Log, base: Scenario, options: &Options) -> Result<Results, StudyError> {
    let identification = wmr_identify::identify(&log, &base, options)?;
    Results::new(log, base, identification)
}

/// The log's sample at time `t` (the nearest).
fn sample_of(log: &Log, t: f64) -> usize {
    ((t - log.time(0)) / log.dt()).round().max(0.0) as usize
}

impl Results {
    /// The results of `identification` (of `base`'s plant, from `log`): `base` with the
    /// estimates, replayed on `log` from the first fit sample, and the report.
    pub fn new(
        log: Log,
        base: Scenario,
        identification: Identification,
    ) -> Result<Results, StudyError> {
        let identified = identified(&base, &identification)?;
        let from = identification
            .time
            .first()
            .map_or(0, |&t| sample_of(&log, t));
        let replay = replay(&identified.scenario, &log, from)?;
        let report = Report::new(&base.name, &identification, &identified);
        Ok(Results {
            base,
            log,
            identification,
            identified,
            replay,
            report,
        })
    }

    /// The replay of `signal` at the fit's times ([`Identification::time`]), if the plant
    /// gives it.
    pub fn replayed(&self, signal: Signal) -> Option<Vec<f64>> {
        let y = self.replay.get(signal)?;
        let from = self.replay.time.first().map(|&t| sample_of(&self.log, t))?;
        self.identification
            .time
            .iter()
            .map(|&t| y.get(sample_of(&self.log, t).checked_sub(from)?).copied())
            .collect()
    }

    /// The summary the program prints: the estimates with their intervals, the residuals,
    /// the diagnostics, what was not estimated, the files written into `dir` and the commands
    /// to go on with.
    pub fn text(&self, dir: &Path) -> String {
        let (id, d) = (&self.identification, &self.identification.diagnostics);
        let mut o = String::new();
        let _ = writeln!(
            o,
            "{}: the {} model of `{}` from {} samples of {} ({} used, dt = {} s)",
            self.identified.scenario.name,
            id.model,
            self.base.name,
            d.samples,
            id.source,
            d.samples_used,
            d.dt
        );
        let level = format!("{:.0}% interval", 100.0 * id.confidence);
        let _ = writeln!(
            o,
            "{:<16} {:>14} {:>12} {:>32}  unit",
            "parameter", "estimate", "std error", level
        );
        for e in &id.estimates {
            let _ = writeln!(
                o,
                "{:<16} {:>14.6e} {:>12.3e} {:>32}  {}",
                e.name,
                e.value,
                e.std_error,
                format!("[{:.6e}, {:.6e}]", e.interval[0], e.interval[1]),
                e.unit
            );
        }
        for (name, why) in &id.not_estimated {
            let _ = writeln!(o, "not estimated: {name}: {why}");
        }
        for f in &id.fits {
            let _ = writeln!(
                o,
                "residual RMS of {}: {:.3e} {}",
                f.signal,
                f.residual_rms,
                f.signal.unit()
            );
        }
        let _ = writeln!(
            o,
            "condition number {:.3e}; {}",
            d.condition_number, d.method
        );
        let _ = writeln!(
            o,
            "wrote identified.toml, report.json, fit.svg, residuals.svg and index.html to {}",
            dir.display()
        );
        for command in self.next(dir) {
            let _ = writeln!(o, "next: {command}");
        }
        o
    }

    /// The commands to go on with the identified scenario in `dir`.
    pub fn next(&self, dir: &Path) -> Vec<String> {
        let file = dir.join("identified.toml");
        let file = file.display();
        let tune = if self.identified.scenario.tune.is_some() {
            format!("wmr tune {file}")
        } else {
            format!(
                "wmr tune {file} (after adding a [tune] table: `wmr show tune-asmdc-100hz` has one)"
            )
        };
        vec![format!("wmr montecarlo {file}"), tune]
    }
}

/// Stages `identified.toml`, `report.json`, `fit.svg` and `residuals.svg` of `r` in `dir`.
pub fn write(dir: &ResultDir, r: &Results) -> Result<(), StudyError> {
    dir.write("identified.toml", r.identified.toml.as_bytes())?;
    dir.write("report.json", r.report.to_json().as_bytes())?;
    Ok(plots::write(dir, r)?)
}
