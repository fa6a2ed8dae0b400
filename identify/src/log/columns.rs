//! The `--columns` map: which of a file's columns (CSV) or topics (MCAP) holds each signal.

use crate::log::LogError;

/// `key=name` pairs as the user wrote them (`t=time,v=odom_v,...`; for an MCAP
/// `odom=/odom,effort=/wheel_efforts`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ColumnMap {
    entries: Vec<(String, String)>,
}

impl ColumnMap {
    /// Parses `key=name,key=name`; refused (naming the entry) when an entry has no `=`, a key
    /// repeats or is unknown.
    pub fn parse(text: &str) -> Result<ColumnMap, LogError> {
        let _ = text;
        Err(LogError::Columns {
            source_name: "--columns".into(),
            message: "not yet implemented".into(),
        })
    }

    /// The pairs, in the user's order.
    pub fn entries(&self) -> &[(String, String)] {
        &self.entries
    }
}
