//! The [`Reference`] trait: a reference trajectory in closed form (eq 4).

use crate::error::ConfigError;
use dyn_clone::DynClone;
use std::fmt::Debug;
use wmr_controllers::RefSample;

/// A reference trajectory: the state of the reference robot at any time `t >= 0`, in closed
/// form. Named in scenario files by its `type` tag.
///
/// Only [`Reference::sample`] is required. Implementors register with
/// `#[typetag::serde(name = "...")]` and [`register_plugin!`](crate::register_plugin), like
/// the laws (see [`crate::DynamicLaw`]).
#[typetag::serde(tag = "type")]
pub trait Reference: DynClone + Debug + Send + Sync {
    /// The reference robot at time `t` (s).
    fn sample(&self, t: f64) -> RefSample;

    /// Checks every parameter; the error names the field. Called once, before a run.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

dyn_clone::clone_trait_object!(Reference);

/// Refuses a curve whose speed `|p'|` can reach zero: `phi_r` and `w_r` are undefined there.
pub(crate) fn positive_speed(field: &str, min_speed: f64) -> Result<(), ConfigError> {
    if min_speed.is_finite() && min_speed > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::at(
            field,
            format!(
                "the reference speed must stay > 0 (phi_r and w_r are undefined where it is 0), \
                 but its minimum is {min_speed}; change the parameters so the curve never stops"
            ),
        ))
    }
}
