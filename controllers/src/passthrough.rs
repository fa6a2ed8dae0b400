use serde::{Deserialize, Serialize};
use wmr_core::error::ConfigError;
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, InputKind, Setup};

/// `u = nu_c`: hands the kinematic law's command to a velocity-input plant (the
/// [`Unicycle`](../wmr_plants/struct.Unicycle.html)), i.e. perfect velocity tracking.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Passthrough {}

#[typetag::serde(name = "passthrough")]
impl DynamicLaw for Passthrough {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        DynamicOutput {
            u: input.command.nu_c,
            ..Default::default()
        }
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        if setup.input == InputKind::Velocity {
            Ok(())
        } else {
            Err(ConfigError::new(
                "",
                "law `passthrough` outputs a velocity, but the plant takes wheel torques; use a \
                 torque law (`smdc`, `asmdc`) or a velocity-input plant (`unicycle`)",
            ))
        }
    }
}
