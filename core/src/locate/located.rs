//! A refused value of a scenario file with its place: what [`crate::catalog::PluginInfo::locate`]
//! returns.

use crate::error::ConfigError;
use std::ops::Range;

/// A refused value: its place in the file (a byte range) and the error naming its field.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// Where the refused value is in the file: a byte range of its text.
    pub span: Range<usize>,
    /// The refusal, naming the field from the section's header on.
    pub error: ConfigError,
}

impl Located {
    /// The same refusal one level out (see [`ConfigError::within`]).
    pub(super) fn within(mut self, segment: &str) -> Self {
        self.error = self.error.within(segment);
        self
    }
}
