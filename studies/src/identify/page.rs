//! [`page`]: an identification's `index.html`.

use super::Results;
use crate::error::StudyError;
use std::time::Instant;
use wmr_report::html::{Cell, Page, Provenance};
use wmr_report::ResultDir;

/// The file every number of the page comes from.
const FILE: &str = "report.json";

/// `name` as one token of a JSON pointer (RFC 6901: `~` as `~0`, `/` as `~1`).
fn token(name: &str) -> String {
    name.replace('~', "~0").replace('/', "~1")
}

/// A number of `report.json` at `pointer`, shown in scientific notation (estimates span
/// kg to mN m s).
fn number(value: f64, pointer: String) -> Cell {
    match Cell::metric(value, 0, 1.0, FILE, &pointer) {
        Cell::Number { value, source, .. } => Cell::Number {
            value,
            shown: format!("{value:.4e}"),
            source,
        },
        text => text,
    }
}

/// Stages `index.html`: the estimates with their intervals, what was not estimated, the
/// residuals, the diagnostics and the uncertainty set (each number pointing at
/// `report.json`), the two figures (staged by [`write`](super::write) first), the commands to
/// go on and the provenance.
pub fn page(dir: &ResultDir, r: &Results, started: Instant) -> Result<(), StudyError> {
    let rep = &r.report;
    let level = format!("{:.0}%", 100.0 * rep.confidence);
    let parameters = rep
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let at = |field: &str| format!("/parameters/{i}/{field}");
            vec![
                Cell::text(&p.name),
                Cell::text(&p.unit),
                number(p.estimate, at("estimate")),
                number(p.std_error, at("std_error")),
                number(p.relative_std_error, at("relative_std_error")),
                number(p.interval[0], at("interval/0")),
                number(p.interval[1], at("interval/1")),
                Cell::text(p.fields.join(", ")),
            ]
        })
        .collect();
    let residuals = rep
        .residual_rms
        .iter()
        .map(|(signal, rms)| {
            let unit = wmr_identify::Signal::from_name(signal).map_or("", |s| s.unit());
            vec![
                Cell::text(signal),
                Cell::text(unit),
                number(*rms, format!("/residual_rms/{}", token(signal))),
            ]
        })
        .collect();
    let d = &rep.diagnostics;
    let mut diagnostics: Vec<Vec<Cell>> = [
        ("samples in the log", d.samples as f64, "samples"),
        ("samples used", d.samples_used as f64, "samples_used"),
        ("time step (s)", d.dt, "dt"),
        (
            "condition number (scaled regressors)",
            d.condition_number,
            "condition_number",
        ),
        ("output-error iterations", d.iterations as f64, "iterations"),
        (
            "covariance lag window (samples)",
            d.bandwidth as f64,
            "bandwidth",
        ),
    ]
    .into_iter()
    .map(|(label, value, key)| {
        vec![
            Cell::text(label),
            number(value, format!("/diagnostics/{key}")),
        ]
    })
    .collect();
    for (i, (name, rms)) in d.excitation.iter().enumerate() {
        diagnostics.push(vec![
            Cell::text(format!("excitation of {name} (RMS of its regressor)")),
            number(*rms, format!("/diagnostics/excitation/{i}/1")),
        ]);
    }
    let set = rep
        .uncertainty_set
        .iter()
        .map(|(name, [lo, hi])| {
            let at = |k: usize| format!("/uncertainty_set/{}/{k}", token(name));
            vec![Cell::text(name), number(*lo, at(0)), number(*hi, at(1))]
        })
        .collect();
    let reasons = |m: &std::collections::BTreeMap<String, String>| {
        m.iter()
            .map(|(name, why)| vec![Cell::text(name), Cell::text(why)])
            .collect::<Vec<_>>()
    };
    let mut page = Page::new(format!(
        "wmr identify: {} from {}",
        rep.base,
        wmr_core::error::printable(&rep.log)
    ))
    .paragraph(format!(
        "The {} model of the base scenario `{}` fitted to the log {} ({} of its {} samples, \
         dt = {} s): {}. The geometry (wheel radius, half-track) is the base's. Intervals are \
         {level} intervals from autocorrelation-consistent standard errors. identified.toml \
         is the base with every estimate written to the fields listed and a [montecarlo] \
         uncertainty set built from the intervals.",
        rep.model, rep.base, rep.log, d.samples_used, d.samples, d.dt, d.method
    ))
    .heading("Estimates")
    .table(
        Some(&format!("{level} intervals")),
        &[
            "parameter",
            "unit",
            "estimate",
            "std error",
            "relative std error",
            "interval low",
            "interval high",
            "written to",
        ],
        parameters,
    );
    if !rep.not_estimated.is_empty() {
        page = page.table(
            Some("Not estimated"),
            &["parameter", "why"],
            reasons(&rep.not_estimated),
        );
    }
    page = page
        .heading("Fit")
        .table(
            Some("RMS of measured minus simulated"),
            &["output", "unit", "residual RMS"],
            residuals,
        )
        .figure(
            "Measured, the model's output-error simulation, and wmr's own plant with the \
             estimates replayed on the log's inputs (fit.svg)",
            &dir.read("fit.svg")?,
        )
        .figure(
            "Residuals over time and their autocorrelation with the white-noise band \
             (residuals.svg)",
            &dir.read("residuals.svg")?,
        )
        .heading("Diagnostics")
        .table(None, &["", "value"], diagnostics)
        .heading("Uncertainty set")
        .table(
            Some("[montecarlo.parameters] of identified.toml: uniform factors on the estimates"),
            &["parameter", "low factor", "high factor"],
            set,
        );
    if !rep.not_varied.is_empty() {
        page = page.table(
            Some("Estimates not in the uncertainty set"),
            &["parameter", "why"],
            reasons(&rep.not_varied),
        );
    }
    let target = dir.target();
    let next = format!("To go on: {}", r.next(target).join("; "));
    page.heading("Next")
        .paragraph(next)
        .provenance(Provenance::collect("wmr identify", started).scenario(&r.identified.scenario))
        .write(dir)?;
    Ok(())
}
