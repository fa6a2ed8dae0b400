//! The Python exceptions of Rust errors: a refused scenario or setting is `wmr.ConfigError`
//! (a `ValueError`) whose `.field` names the field, a file that cannot be read an `OSError`,
//! anything else a `RuntimeError`; the message is the Rust error's, which says the fix.

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::collections::HashMap;
use wmr_batch::BatchError;
use wmr_core::{RunError, ScenarioError};
use wmr_report::OutputError;
use wmr_scenarios::UnknownScenario;
use wmr_tuner::TuneError;

pyo3::create_exception!(
    wmr,
    ConfigError,
    PyValueError,
    "A scenario or a setting that wmr refuses. `field` is the path of the field in the \
     scenario (`dynamic.rho[1]`, `sim.t_end`), or None when the error is not about one field \
     (a flag, a malformed file without a recognisable key); the message names it and the fix."
);

/// A `ConfigError` with `message` and `.field` set to `field`.
pub fn config_error(field: Option<String>, message: String) -> PyErr {
    Python::attach(|py| {
        let e = ConfigError::new_err(message);
        let field = field.filter(|f| !f.is_empty());
        match e.value(py).setattr("field", field) {
            Ok(()) => e,
            Err(other) => other,
        }
    })
}

/// The `ConfigError` of a refused value.
pub fn config(e: &wmr_core::ConfigError) -> PyErr {
    config_error(Some(e.field()), e.to_string())
}

/// The exception of a scenario that does not load; `text` is the TOML it was parsed from,
/// which places a parse error at its field.
pub fn scenario(e: &ScenarioError, text: Option<&str>) -> PyErr {
    match e {
        ScenarioError::Io { .. } => PyOSError::new_err(e.to_string()),
        ScenarioError::Parse { source, .. } => {
            let field = text
                .zip(source.span())
                .and_then(|(t, s)| field_at(t, s.start));
            config_error(field, e.to_string())
        }
        ScenarioError::Invalid { error, .. } | ScenarioError::Field { error, .. } => {
            config_error(Some(error.field()), e.to_string())
        }
        ScenarioError::TooLarge { .. } => config_error(None, e.to_string()),
    }
}

/// Why a call into the library crates failed: their errors under one type, for the
/// bindings' closures (each keeps its own type and message).
#[derive(Debug)]
pub enum Failure {
    /// A scenario file that does not load.
    Scenario(ScenarioError),
    /// A refused scenario or setting (names the field).
    Config(wmr_core::ConfigError),
    /// A name that is neither a built-in scenario nor a file.
    Unknown(UnknownScenario),
    /// A Monte Carlo study that could not run, or parts that do not merge.
    Batch(BatchError),
    /// A tuning that could not run, or scores that do not read back.
    Tune(TuneError),
    /// A run that did not complete, or results that cannot be written.
    Output(OutputError),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Scenario(e) => e.fmt(f),
            Failure::Config(e) => e.fmt(f),
            Failure::Unknown(e) => e.fmt(f),
            Failure::Batch(e) => e.fmt(f),
            Failure::Tune(e) => e.fmt(f),
            Failure::Output(e) => e.fmt(f),
        }
    }
}

macro_rules! failure_from {
    ($($variant:ident($error:ty)),+) => {$(
        impl From<$error> for Failure {
            fn from(e: $error) -> Self {
                Failure::$variant(e)
            }
        }
    )+};
}
failure_from!(
    Scenario(ScenarioError),
    Config(wmr_core::ConfigError),
    Unknown(UnknownScenario),
    Batch(BatchError),
    Tune(TuneError),
    Output(OutputError)
);

impl From<rayon::ThreadPoolBuildError> for Failure {
    fn from(e: rayon::ThreadPoolBuildError) -> Self {
        Failure::Batch(BatchError::Threads(e))
    }
}

/// The exception of a study that could not run: a refused value is a `ConfigError` naming
/// its field, a file that cannot be written an `OSError`, anything else a `RuntimeError`.
pub fn study(e: &Failure) -> PyErr {
    match e {
        Failure::Scenario(s) | Failure::Batch(BatchError::Scenario(s)) => scenario(s, None),
        Failure::Config(c)
        | Failure::Batch(BatchError::Config(c))
        | Failure::Tune(TuneError::Config(c))
        | Failure::Output(OutputError::Run {
            error: RunError::Config(c),
            ..
        }) => config(c),
        Failure::Unknown(_) => config_error(None, e.to_string()),
        Failure::Output(OutputError::Io { .. }) => PyOSError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// The dotted path of the key whose line holds byte `offset` of the TOML `text`: the last
/// table header above it (`[dynamic]`, or `[[disturbances]]` counted as `disturbances[i]`)
/// joined with the line's key, or the table itself when the line is its header. None when
/// the line holds neither.
pub fn field_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let end = text[start..]
        .find('\n')
        .map_or(text.len(), |i| start + i + 1);
    let line = text[start..end].trim();
    let (mut header, mut counts) = (String::new(), HashMap::<String, usize>::new());
    for l in text[..end].lines().map(str::trim) {
        if let Some(name) = l.strip_prefix("[[").and_then(|r| r.split_once("]]")) {
            let name = name.0.trim().to_string();
            let i = counts.entry(name.clone()).or_insert(0);
            header = format!("{name}[{i}]");
            *i += 1;
        } else if let Some(name) = l.strip_prefix('[').and_then(|r| r.split_once(']')) {
            header = name.0.trim().to_string();
        }
    }
    if line.starts_with('[') {
        return Some(header).filter(|h| !h.is_empty());
    }
    let key = line
        .split_once('=')
        .map(|(k, _)| k.trim().trim_matches('"'))?;
    if key.is_empty() || key.starts_with('#') {
        return None;
    }
    Some(if header.is_empty() {
        key.to_string()
    } else {
        format!("{header}.{key}")
    })
}
