//! A scenario by built-in name or by file, and the error for a name that is neither.

use crate::builtin::{builtin, NAMES};
use std::path::{Path, PathBuf};
use thiserror::Error;
use wmr_core::{Scenario, ScenarioError};

/// A name that is neither a built-in scenario nor a file; the message lists the built-ins.
#[derive(Debug, Error)]
#[error("no built-in scenario or file `{name}`; the built-ins are {known} (or give a path to a .toml file)")]
pub struct UnknownScenario {
    /// The name as given.
    pub name: String,
    /// The built-in names, quoted and comma-separated.
    pub known: String,
}

impl UnknownScenario {
    /// The error for `name`.
    pub fn new(name: &str) -> Self {
        UnknownScenario {
            name: name.to_string(),
            known: NAMES.map(|n| format!("`{n}`")).join(", "),
        }
    }
}

/// Why [`load`] found no scenario.
#[derive(Debug, Error)]
pub enum LoadError {
    /// A scenario file that does not load.
    #[error(transparent)]
    File(#[from] ScenarioError),
    /// Neither a built-in nor a file.
    #[error(transparent)]
    Unknown(#[from] UnknownScenario),
}

/// A built-in by name, or a scenario file by path; the error says which names exist.
pub fn load(arg: &str) -> Result<Scenario, LoadError> {
    if let Some(s) = builtin(arg) {
        return Ok(s);
    }
    let path = Path::new(arg);
    if path.exists() || arg.ends_with(".toml") {
        return Ok(Scenario::from_file(path)?);
    }
    Err(UnknownScenario::new(arg).into())
}

/// The scenario file `arg` names, if it names a file rather than a built-in (an input that
/// no output folder may replace).
pub fn scenario_file(arg: &str) -> Option<PathBuf> {
    builtin(arg).is_none().then(|| PathBuf::from(arg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_built_in_a_file_and_neither_are_told_apart() {
        assert_eq!(load("paper-smdc").unwrap().name, "paper-smdc");
        assert!(scenario_file("paper-smdc").is_none());
        assert_eq!(scenario_file("mine.toml"), Some(PathBuf::from("mine.toml")));
        // A `.toml` name that is not there is a file that does not load, not an unknown name.
        match load("/nonexistent/mine.toml") {
            Err(LoadError::File(ScenarioError::Io { .. })) => {}
            other => panic!("{other:?}"),
        }
        let e = load("paper-asdmc").unwrap_err();
        assert!(matches!(e, LoadError::Unknown(_)), "{e:?}");
        assert_eq!(
            e.to_string(),
            "no built-in scenario or file `paper-asdmc`; the built-ins are `paper-smdc`, \
             `paper-smdc-atan`, `paper-asmdc`, `tune-smdc`, `tune-asmdc-100hz`, \
             `realistic-asmdc`, `realistic-smdc`, `skid-steer-asmdc` (or give a path to a \
             .toml file)"
        );
    }
}
