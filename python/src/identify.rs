//! `wmr.identify`: a robot's log (a file, or named numpy columns) -> the plant's parameters
//! with confidence intervals ([`wmr_identify::identify`]), the identified scenario
//! ([`wmr_identify::identified`]) and `report.json` ([`wmr_identify::Report`]), with the GIL
//! released while Rust runs. Columns given as arrays are picked as a CSV's are
//! ([`wmr_identify::log::csv::pick`]: `wmr`'s trace names, or the `columns` map) and checked
//! and resampled by [`wmr_identify::Log::from_samples`]; a refusal is a `ConfigError` (a
//! `ValueError`) whose `.field` names the argument (`log`, `scenario`, `columns`, `model`,
//! `fix`, `confidence`), an unreadable file an `OSError`.

use crate::errors;
use crate::scenario::PyScenario;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use std::path::PathBuf;
use wmr_identify::log::resample::{Column, Stream};
use wmr_identify::log::{csv, ColumnMap};
use wmr_identify::{IdentifyError, Log, LogError, ModelKind, Options, Report};

/// One output's fit: its name, the measured samples and the identified model's simulation.
pub type Fit<'py> = (String, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// What [`identify`] returns: the identified scenario, the text of `report.json`, the
/// scenario's TOML text, the fit's times and each output's fit.
pub type IdentifyResult<'py> = (
    PyScenario,
    String,
    String,
    Bound<'py, PyArray1<f64>>,
    Vec<Fit<'py>>,
);

/// Identifies `scenario`'s plant from a log: the file at `path` (CSV or MCAP), or the named
/// 1-D float64 columns `arrays` (one of them the time, `t` or the one `columns` maps `t`
/// to). `columns` is the `--columns` map's text, `model` a model name (None: from the
/// plant), `fix` the parameters held at the scenario's values.
#[pyfunction]
#[pyo3(signature = (scenario, path=None, arrays=None, columns="", model=None, fix=Vec::new(), confidence=0.95))]
#[allow(clippy::too_many_arguments)]
pub fn identify<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    path: Option<PathBuf>,
    arrays: Option<Vec<(String, PyReadonlyArray1<'py, f64>)>>,
    columns: &str,
    model: Option<&str>,
    fix: Vec<String>,
    confidence: f64,
) -> PyResult<IdentifyResult<'py>> {
    let base = scenario.load()?;
    let map = ColumnMap::parse(columns).map_err(|e| refused("columns", &e.to_string()))?;
    let model = model
        .map(ModelKind::from_name)
        .transpose()
        .map_err(|e| refused("model", &e.to_string()))?;
    let options = Options {
        model,
        confidence,
        fixed: fix,
        ..Options::default()
    };
    let arrays = arrays
        .map(|a| {
            a.iter()
                .map(|(n, v)| Ok((n.clone(), v.as_slice()?.to_vec())))
                .collect::<PyResult<Vec<_>>>()
        })
        .transpose()?;
    let result = py.detach(|| {
        let log = match (&path, arrays) {
            (Some(p), _) => Log::read(p, &map)?,
            (None, Some(a)) => of_arrays(a, &map)?,
            (None, None) => {
                return Err(IdentifyError::Option {
                    option: "log".into(),
                    message: "give a file path or the log's columns".into(),
                })
            }
        };
        let id = wmr_identify::identify(&log, &base, &options)?;
        let identified = wmr_identify::identified(&base, &id)?;
        let report = Report::new(&base.name, &id, &identified);
        Ok((id, identified, report))
    });
    let (id, identified, report) = result.map_err(|e| error(&e))?;
    let fits = id
        .fits
        .into_iter()
        .map(|f| {
            (
                f.signal.name().to_string(),
                PyArray1::from_vec(py, f.measured),
                PyArray1::from_vec(py, f.simulated),
            )
        })
        .collect();
    Ok((
        PyScenario::of(&identified.scenario),
        report.to_json(),
        identified.toml,
        PyArray1::from_vec(py, id.time),
        fits,
    ))
}

/// The log of named columns: picked as a CSV's header is ([`csv::pick`]), then checked
/// and resampled; messages give a sample's index in its array (from 0).
fn of_arrays(arrays: Vec<(String, Vec<f64>)>, map: &ColumnMap) -> Result<Log, LogError> {
    let source = "<array>";
    let names: Vec<String> = arrays.iter().map(|(n, _)| n.clone()).collect();
    let (time, picked) = csv::pick(source, &names, map)?;
    let len = arrays[time].1.len();
    let stream = Stream {
        row_name: "index".into(),
        rows: (0..len).collect(),
        time: arrays[time].1.clone(),
        columns: picked
            .into_iter()
            .map(|(signal, j)| Column {
                signal,
                name: names[j].clone(),
                values: arrays[j].1.clone(),
            })
            .collect(),
    };
    Log::from_samples(source, vec![stream])
}

/// The argument a refusal is about.
fn argument(e: &IdentifyError) -> &'static str {
    match e {
        // The map itself, or a column it names that the log lacks.
        IdentifyError::Log(LogError::Columns {
            source_name,
            message,
        }) if source_name == "--columns" || message.starts_with("--columns") => "columns",
        IdentifyError::Log(_)
        | IdentifyError::MissingSignal { .. }
        | IdentifyError::Unidentifiable { .. }
        | IdentifyError::Fit { .. } => "log",
        IdentifyError::Scenario { .. } => "scenario",
        IdentifyError::Option { option, .. } => match option.as_str() {
            "--model" => "model",
            "--fix" | "fixed" | "fix" => "fix",
            "confidence" => "confidence",
            "log" => "log",
            _ => "options",
        },
    }
}

/// The exception of a refused identification: a file that cannot be read an `OSError`,
/// anything else a `ConfigError` naming the argument.
fn error(e: &IdentifyError) -> PyErr {
    match e {
        IdentifyError::Log(LogError::Io { .. }) => {
            PyOSError::new_err(format!("wmr.identify: log: {e}"))
        }
        _ => refused(argument(e), &e.to_string()),
    }
}

/// A `ConfigError` about the argument `name`.
fn refused(name: &str, message: &str) -> PyErr {
    errors::config_error(
        Some(name.into()),
        format!("wmr.identify: {name}: {message}"),
    )
}
