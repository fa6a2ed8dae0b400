//! Kinematic laws as plug-ins: the configuration in a scenario file's `[kinematic]` section,
//! which builds the running [`KinematicController`] for a setup.

use crate::error::ConfigError;
use dyn_clone::DynClone;
use std::any::Any;
use std::fmt::Debug;
pub use wmr_controllers::{KinematicController, KinematicInput, KinematicOutput, Setup};

/// A kinematic (outer-loop) law's configuration: plain, serializable, validated data, named
/// in scenario files by its `type` tag. Its one method builds the controller that runs it.
///
/// See [`crate::DynamicLaw`] for a complete plug-in; a kinematic law has the same shape with
/// [`KinematicController::command`] as its step.
#[typetag::serde(tag = "type")]
pub trait KinematicLaw: Any + DynClone + Debug + Send + Sync {
    /// Checks every parameter (the error names the field), precomputes for `setup`, and
    /// returns the controller in its initial state.
    fn build(&self, setup: &Setup) -> Result<Box<dyn KinematicController>, ConfigError>;
}

dyn_clone::clone_trait_object!(KinematicLaw);
