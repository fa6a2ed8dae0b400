//! The dynamic "law" of a kinematic study: hand the velocity command to a velocity-input plant.

use crate::controller::{Build, Channels, DynamicController, DynamicInput, DynamicOutput};
use crate::error::BuildError;
use crate::setup::Setup;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// `u = nu_c`: hands the kinematic law's command to a velocity-input plant (the unicycle),
/// i.e. perfect velocity tracking. No parameters; refuses a torque plant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Passthrough {}

impl Build for Passthrough {
    type Controller = PassthroughController;

    fn build(&self, setup: &Setup) -> Result<PassthroughController, BuildError> {
        setup.velocity_input("passthrough")?;
        Ok(PassthroughController)
    }
}

/// The running passthrough: `u = nu_c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassthroughController;

impl DynamicController for PassthroughController {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        DynamicOutput {
            u: input.command.nu_c,
            channels: Channels::NONE,
        }
    }
}
