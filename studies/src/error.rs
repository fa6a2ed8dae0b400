//! What can stop a study: a refused scenario or setting, an unknown scenario name, results
//! that cannot be written, parts that do not fit together. Causes keep their types
//! (`#[from]`), so callers can tell them apart.

use thiserror::Error;
use wmr_batch::BatchError;
use wmr_core::{ConfigError, ScenarioError};
use wmr_report::OutputError;
use wmr_scenarios::{LoadError, UnknownScenario};

/// Why a study could not run or write its results.
#[derive(Debug, Error)]
pub enum StudyError {
    /// A scenario file that does not load.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A scenario or setting refused by validation (names the field).
    #[error("{0}")]
    Config(#[from] ConfigError),
    /// A name that is neither a built-in scenario nor a file.
    #[error(transparent)]
    UnknownScenario(#[from] UnknownScenario),
    /// Results that cannot be written, an output folder refused or busy, a run that did not
    /// complete.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Parts of a study (shards, chunks) that do not fit together, or a part that does not
    /// read back; says which part and what to do.
    #[error("{0}")]
    Parts(String),
    /// An identification refused (its log, base scenario, options or fit; names them).
    #[error(transparent)]
    Identify(#[from] wmr_identify::IdentifyError),
    /// The worker threads could not start.
    #[error("cannot start worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

impl From<BatchError> for StudyError {
    /// The batch study's error as the same kind of study error, with the same message.
    fn from(e: BatchError) -> Self {
        match e {
            BatchError::Scenario(e) => StudyError::Scenario(e),
            BatchError::Config(e) => StudyError::Config(e),
            BatchError::Parts(m) => StudyError::Parts(m),
            BatchError::Threads(e) => StudyError::Threads(e),
        }
    }
}

impl StudyError {
    /// An I/O error about `path` ([`OutputError::Io`]).
    pub fn io(path: impl Into<std::path::PathBuf>) -> impl FnOnce(std::io::Error) -> StudyError {
        let io = OutputError::io(path);
        move |source| StudyError::Output(io(source))
    }
}

impl From<LoadError> for StudyError {
    fn from(e: LoadError) -> Self {
        match e {
            LoadError::File(e) => StudyError::Scenario(e),
            LoadError::Unknown(e) => StudyError::UnknownScenario(e),
        }
    }
}
