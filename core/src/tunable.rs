//! What a plug-in's registration may say about tuning it: which of its fields a search may
//! vary, between which bounds, on which scale ([`Range`]). `compare --tuned` tunes every
//! catalog example that has ranges (and skips, with a note, one that has none), so a plug-in
//! from outside this workspace joins the tuned comparison through its own
//! [`register_plugin!`](crate::register_plugin).

use serde::{Deserialize, Serialize};

/// How a parameter is searched between its bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Uniformly in the value.
    #[default]
    Linear,
    /// Uniformly in the logarithm of the value (needs `low > 0`).
    Log,
}

/// One tunable field of a plug-in's table: its path inside the table (`beta`,
/// `switching.eps`, `law.rho`; an array field ties its elements), `[low, high]` and the scale.
/// The bounds should keep the plug-in valid over the whole box and hold its example's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The field's path inside the plug-in's table.
    pub path: &'static str,
    /// The lower bound.
    pub low: f64,
    /// The upper bound.
    pub high: f64,
    /// How the search spreads between the bounds.
    pub scale: Scale,
}

impl Range {
    /// A range searched in the logarithm of the value (`0 < low < high`).
    pub const fn log(path: &'static str, low: f64, high: f64) -> Self {
        Self {
            path,
            low,
            high,
            scale: Scale::Log,
        }
    }

    /// A range searched uniformly in the value.
    pub const fn linear(path: &'static str, low: f64, high: f64) -> Self {
        Self {
            path,
            low,
            high,
            scale: Scale::Linear,
        }
    }
}
