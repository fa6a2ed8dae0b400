//! The identification's settings: plain data, validated once before the fit.

use crate::error::IdentifyError;
use crate::model::ModelKind;
use serde::{Deserialize, Serialize};

/// How to identify: the model (by default chosen from the base plant, see
/// [`ModelKind::for_scenario`]), the confidence level of the intervals, and the output-error
/// refinement's limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// The model to fit; `None` picks it from the base plant.
    pub model: Option<ModelKind>,
    /// The intervals' confidence level, in (0, 1); 0.95 by default.
    pub confidence: f64,
    /// Whether the linear estimate is refined by output error (simulate the model on the
    /// log's inputs and minimise the velocity error); true by default.
    pub refine: bool,
    /// The refinement's iteration limit (Levenberg-Marquardt steps), 50 by default.
    pub max_iterations: usize,
    /// Parameters held at the base scenario's values instead of estimated, by estimate name
    /// (`--fix coulomb_v,viscous_v`); none by default. The model refuses a name it does not
    /// have, listing its names.
    pub fixed: Vec<String>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            model: None,
            confidence: 0.95,
            refine: true,
            max_iterations: 50,
            fixed: Vec::new(),
        }
    }
}

impl Options {
    /// Checks each field; the error names it and the fix.
    pub fn validate(&self) -> Result<(), IdentifyError> {
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return Err(IdentifyError::Option {
                option: "confidence".into(),
                message: format!(
                    "the confidence level must lie strictly between 0 and 1, got {}; use e.g. 0.95",
                    self.confidence
                ),
            });
        }
        if self.max_iterations == 0 {
            return Err(IdentifyError::Option {
                option: "max_iterations".into(),
                message: "at least one refinement step is needed; use e.g. 50, or refine = false"
                    .into(),
            });
        }
        Ok(())
    }
}
