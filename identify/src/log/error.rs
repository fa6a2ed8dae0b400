//! Why a log was refused: each names the file, the row and the column, and the fix.

use thiserror::Error;

/// A refused log. [`LogError::Column`] and [`LogError::Time`] give the row of an array from 0
/// (a log built in memory); [`LogError::Value`] and [`LogError::Step`] give the place in a
/// file as the user finds it there: a CSV's line (the header is line 1, the first data row
/// line 2), an MCAP message's index on its topic (from 1, in log-time order).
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
    /// A value of a file is unfit (not a number, NaN, infinite).
    #[error("{source_name}: {place}, column `{column}` {message}")]
    Value {
        /// The file.
        source_name: String,
        /// Where, as the messages say it: `line 17` (a CSV), `` `/odom` message 17 `` (an MCAP).
        place: String,
        /// The column (or message field) as the user named it.
        column: String,
        /// What is wrong and the fix.
        message: String,
    },
    /// The time of a file is unfit (not finite, not increasing, a gap).
    #[error("{source_name}: {place}, time: {message}")]
    Step {
        /// The file.
        source_name: String,
        /// Where, as the messages say it: `line 17` (a CSV), `` `/odom` message 17 `` (an MCAP).
        place: String,
        /// What is wrong and the fix.
        message: String,
    },
}
