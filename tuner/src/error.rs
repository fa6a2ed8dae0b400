//! Why a tuning was refused: a `[tune]` table or setting that does not validate, an ask/tell
//! exchange out of order, scores text that does not read back, worker threads that do not
//! start.

use thiserror::Error;
use wmr_core::ConfigError;

/// A refused tuning, with what to do about it.
#[derive(Debug, Error)]
pub enum TuneError {
    /// A `[tune]` table, Monte Carlo set or setting (population, budget) refused by
    /// validation; names the field.
    #[error("{0}")]
    Config(#[from] ConfigError),
    /// [`Search::tell`](crate::Search::tell) before any [`Search::ask`](crate::Search::ask).
    #[error("tell without candidates: ask for them first")]
    NotAsked,
    /// [`Search::tell`](crate::Search::tell) with another number of scores than candidates
    /// asked.
    #[error(
        "{told} scores for the {asked} candidates asked; give one per candidate, in their order"
    )]
    ScoreCount {
        /// The candidates of the last ask.
        asked: usize,
        /// The scores told.
        told: usize,
    },
    /// Text that is not scores of [`Scores::encode`](crate::Scores::encode).
    #[error("not scores written by this wmr ({0}); score the candidate again with the same wmr")]
    Unreadable(String),
    /// Scores of another format version.
    #[error(
        "scores of format `{found}`, this wmr reads `{expected}`; score the candidate again \
         with the same wmr"
    )]
    Format {
        /// The format tag of the text.
        found: String,
        /// The format tag this version reads.
        expected: &'static str,
    },
    /// The worker threads could not start.
    #[error("cannot start worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
}
