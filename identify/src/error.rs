//! Why an identification was refused: the log, the base scenario, or what the log cannot
//! determine. Every message names what the user gave (file, row, column, parameter) and the fix.

use crate::log::LogError;
use thiserror::Error;

/// A refused identification.
#[derive(Debug, Error)]
pub enum IdentifyError {
    /// The log could not be read or is unfit (names the file, row and column).
    #[error(transparent)]
    Log(#[from] LogError),
    /// The base scenario cannot be identified with the chosen model (names the scenario and
    /// the plant part).
    #[error("{scenario}: {message}")]
    Scenario {
        /// The base scenario's name or file.
        scenario: String,
        /// What is wrong and the fix.
        message: String,
    },
    /// The model needs a signal the log does not hold.
    #[error(
        "{source_name}: the {model} model needs the column `{signal}` ({why}); the log has {present}. \
         Map it with --columns {signal}=YOUR_COLUMN, or choose another --model"
    )]
    MissingSignal {
        /// The log's file (or `<array>`).
        source_name: String,
        /// The model's name.
        model: String,
        /// The canonical signal name.
        signal: String,
        /// What the model uses it for.
        why: String,
        /// The signals the log has, comma separated.
        present: String,
    },
    /// Parameters the log does not determine (too little excitation).
    #[error("{source_name}: the log does not determine {parameters}: {reason}. Fix: {fix}")]
    Unidentifiable {
        /// The log's file (or `<array>`).
        source_name: String,
        /// The parameters' names, comma separated.
        parameters: String,
        /// Why (e.g. the excitation's condition number, the range of a signal).
        reason: String,
        /// The motion that would determine them.
        fix: String,
    },
    /// An option of the identification is out of range (names it).
    #[error("{option}: {message}")]
    Option {
        /// The option or flag (`--model`, `confidence`, ...).
        option: String,
        /// What is wrong and the fix.
        message: String,
    },
    /// The numerical refinement failed (the output-error fit diverged or left the positive
    /// parameters' domain); names the log and what to try.
    #[error("{source_name}: {message}")]
    Fit {
        /// The log's file (or `<array>`).
        source_name: String,
        /// What failed and the fix.
        message: String,
    },
}
