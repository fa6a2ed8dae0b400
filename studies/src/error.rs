//! What can stop a study: a refused scenario or setting, a failed write, a plot that cannot
//! be drawn. Causes keep their types (`#[from]`), so callers can tell them apart.

use std::path::PathBuf;
use thiserror::Error;
use wmr_batch::BatchError;
use wmr_core::{ConfigError, RunError, ScenarioError};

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
    #[error("no built-in scenario or file `{name}`; the built-ins are {known} (or give a path to a .toml file)")]
    UnknownScenario { name: String, known: String },
    /// A run that a study needs complete did not complete.
    #[error("{what}: {error}")]
    Run {
        what: String,
        #[source]
        error: RunError,
    },
    /// A file or folder that cannot be written.
    #[error("cannot write {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// An output folder the program may not write or replace: not a folder's name, the
    /// current or home folder, a folder holding an input, one holding files wmr did not write,
    /// a lock that is not a regular file. Says why and what to do.
    #[error("refusing --out {}: {why}", path.display())]
    Refused { path: PathBuf, why: String },
    /// Another process is writing the same output folder.
    #[error("{} is being written by another run; wait for it or choose another --out", path.display())]
    Busy { path: PathBuf },
    /// A figure that cannot be drawn.
    #[error("cannot draw {}: {message}", path.display())]
    Plot { path: PathBuf, message: String },
    /// Parts of a study (shards, chunks) that do not fit together, or a part that does not
    /// read back; says which part and what to do.
    #[error("{0}")]
    Parts(String),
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
    /// An I/O error about `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> StudyError {
        let path = path.into();
        move |source| StudyError::Io { path, source }
    }
}
