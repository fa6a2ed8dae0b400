//! CSV logs: `wmr`'s own `trace.csv` or any CSV with a header and a [`ColumnMap`].

use crate::log::{ColumnMap, Log, LogError};
use std::path::Path;

/// Reads the CSV at `path`.
pub fn read(path: &Path, columns: &ColumnMap) -> Result<Log, LogError> {
    let _ = columns;
    Err(LogError::Io {
        source_name: path.display().to_string(),
        message: "not yet implemented".into(),
    })
}
