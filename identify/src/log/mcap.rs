//! MCAP logs (the ROS 2 bag format): `nav_msgs/Odometry` and the command topic.

use crate::log::{ColumnMap, Log, LogError};
use std::path::Path;

/// Whether the file at `path` is an MCAP file.
pub fn is_mcap(path: &Path) -> Result<bool, LogError> {
    Ok(path.extension().is_some_and(|e| e == "mcap"))
}

/// Reads the MCAP at `path`.
pub fn read(path: &Path, columns: &ColumnMap) -> Result<Log, LogError> {
    let _ = columns;
    Err(LogError::Io {
        source_name: path.display().to_string(),
        message: "not yet implemented".into(),
    })
}
