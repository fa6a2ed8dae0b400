//! `report.json`: an identification's numbers, as the CLI writes them and the Python
//! package returns them (`Identification.report`): per parameter the estimate, standard
//! error, interval and unit; the residual RMS per output; the excitation diagnostics; the
//! uncertainty set written.

use crate::identification::{Diagnostics, Identification};
use crate::scenario::Identified;
use serde::Serialize;
use std::collections::BTreeMap;

/// One parameter's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParameterRow {
    /// The parameter's name.
    pub name: String,
    /// Its SI unit.
    pub unit: String,
    /// The estimate.
    pub estimate: f64,
    /// Its standard error.
    pub std_error: f64,
    /// `std_error / |estimate|`.
    pub relative_std_error: f64,
    /// The confidence interval `[low, high]`.
    pub interval: [f64; 2],
    /// The scenario fields it was written to.
    pub fields: Vec<String>,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The model fitted (`rigid`, `dc_motor`, `slip`).
    pub model: String,
    /// The log's file (or `<array>`).
    pub log: String,
    /// The base scenario's name.
    pub base: String,
    /// The identified scenario's name.
    pub scenario: String,
    /// The intervals' confidence level.
    pub confidence: f64,
    /// The estimates.
    pub parameters: Vec<ParameterRow>,
    /// Parameters not estimated, with why.
    pub not_estimated: BTreeMap<String, String>,
    /// The RMS of measured minus simulated, per output signal (its unit).
    pub residual_rms: BTreeMap<String, f64>,
    /// Samples, condition number, excitation, method.
    pub diagnostics: Diagnostics,
    /// The `[montecarlo.parameters]` factors written, by name.
    pub uncertainty_set: BTreeMap<String, [f64; 2]>,
    /// Estimates left out of the uncertainty set, with why.
    pub not_varied: BTreeMap<String, String>,
}

impl Report {
    /// The report of `id`, written into the base `base_name` as `identified`.
    pub fn new(base_name: &str, id: &Identification, identified: &Identified) -> Report {
        Report {
            model: id.model.name().to_string(),
            log: id.source.clone(),
            base: base_name.to_string(),
            scenario: identified.scenario.name.clone(),
            confidence: id.confidence,
            parameters: id
                .estimates
                .iter()
                .map(|e| ParameterRow {
                    name: e.name.clone(),
                    unit: e.unit.clone(),
                    estimate: e.value,
                    std_error: e.std_error,
                    relative_std_error: e.std_error / e.value.abs(),
                    interval: e.interval,
                    fields: e.fields.clone(),
                })
                .collect(),
            not_estimated: id.not_estimated.iter().cloned().collect(),
            residual_rms: id
                .fits
                .iter()
                .map(|f| (f.signal.name().to_string(), f.residual_rms))
                .collect(),
            diagnostics: id.diagnostics.clone(),
            uncertainty_set: identified.varied.iter().cloned().collect(),
            not_varied: identified.not_varied.iter().cloned().collect(),
        }
    }

    /// The report as pretty JSON (the file's text).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
