//! What can stop a batch study: a refused scenario or setting, parts that do not fit
//! together, worker threads that cannot start. Causes keep their types (`#[from]`), so
//! callers can tell them apart.

use thiserror::Error;
use wmr_core::{ConfigError, ScenarioError};

/// Why a batch study could not run, encode, decode or merge.
#[derive(Debug, Error)]
pub enum BatchError {
    /// A scenario (a study's definition) that does not load.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A scenario or setting refused by validation (names the field or the flag).
    #[error("{0}")]
    Config(#[from] ConfigError),
    /// Parts of a study (shards, chunks) that do not fit together, or a part that does not
    /// read back; says which part and what to do.
    #[error("{0}")]
    Parts(String),
    /// The worker threads could not start.
    #[error("cannot start worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}
