//! Why a log was refused: each names the file, the row and the column, and the fix.

use thiserror::Error;

/// A refused log. Rows count data samples from 1 (a CSV's header is line 1, its first data
/// row line 2: messages give the line); for an MCAP, the message's index on its topic.
#[derive(Debug, Error)]
pub enum LogError {
    /// The file could not be opened or read.
    #[error("{source_name}: {message}")]
    Io {
        /// The file.
        source_name: String,
        /// What failed.
        message: String,
    },
    /// A value of a column is unfit (NaN, not a number, lengths differ).
    #[error("{source_name}: row {row}, column `{column}` {message}")]
    Column {
        /// The file.
        source_name: String,
        /// The column as the user named it.
        column: String,
        /// The row.
        row: usize,
        /// What is wrong and the fix.
        message: String,
    },
    /// The time column is unfit (not increasing, a gap).
    #[error("{source_name}: row {row}, time: {message}")]
    Time {
        /// The file.
        source_name: String,
        /// The row.
        row: usize,
        /// What is wrong and the fix.
        message: String,
    },
    /// Too few samples to identify from.
    #[error("{source_name}: {samples} samples, too few to identify from; log at least {needed}")]
    TooFew {
        /// The file.
        source_name: String,
        /// Samples found.
        samples: usize,
        /// Samples needed.
        needed: usize,
    },
    /// The column map or the file's columns do not fit together.
    #[error("{source_name}: {message}")]
    Columns {
        /// The file (or `--columns`).
        source_name: String,
        /// What is wrong and the fix.
        message: String,
    },
}
