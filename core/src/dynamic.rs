//! Dynamic laws: from the velocity command to the plant input (wheel torques, eqs 12-25).

use crate::error::ConfigError;
use crate::kinematic::VelocityCommand;
use crate::plant::{InputKind, NominalModel};
use crate::types::{Channels, Vec2};
use dyn_clone::DynClone;
use std::fmt::Debug;

/// What a dynamic law reads at a sample.
#[derive(Clone, Copy, Debug)]
pub struct DynamicInput {
    /// Sample time `t_k` (s).
    pub t: f64,
    /// Measured body velocity `nu = (v, w)`.
    pub nu: Vec2,
    /// The kinematic law's command and its derivative.
    pub command: VelocityCommand,
}

/// A dynamic law's answer at one sample: the plant input `u` (wheel torques for a torque plant)
/// and its diagnostic channels (named by [`DynamicLaw::channels`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DynamicOutput {
    pub u: Vec2,
    pub channels: Channels,
}

/// What the simulator tells a dynamic law once before a run.
#[derive(Clone, Copy, Debug)]
pub struct Setup {
    /// Control period (s): the step of the law's own forward-Euler state updates.
    pub control_period: f64,
    /// What the plant's input means.
    pub input: InputKind,
    /// The plant's nominal model `E0`, `E0^-1`, if it has one.
    pub nominal: Option<NominalModel>,
}

/// A dynamic (inner-loop) law. Only [`DynamicLaw::control`] and [`DynamicLaw::prepare`] are
/// required.
///
/// Sampled, as on a real robot: `control` computes the output from the state at `t_k`, then
/// advances the law's own state (integral of `e_c`, `gamma_hat`) by one forward-Euler step of
/// the control period. The state lives in the law's fields, is restored by
/// [`DynamicLaw::reset`] and is not serialized. `control` must not allocate.
#[typetag::serde(tag = "type")]
pub trait DynamicLaw: DynClone + Debug + Send + Sync {
    /// The plant input at sample `t_k`; then one forward-Euler step of the law's state.
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput;

    /// Called once before a run: takes what it needs from the setup (the nominal model, the
    /// control period), refuses a plant it cannot drive, and resets its state.
    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError>;

    /// Names of the diagnostic channels this law fills, in order.
    fn channels(&self) -> &'static [&'static str] {
        &[]
    }

    /// Restores the initial internal state.
    fn reset(&mut self) {}

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

dyn_clone::clone_trait_object!(DynamicLaw);

/// The nominal model from a setup, or the error a torque law gives when there is none.
pub fn require_nominal(setup: &Setup, law: &str) -> Result<NominalModel, ConfigError> {
    match (setup.input, setup.nominal) {
        (InputKind::Torque, Some(m)) => Ok(m),
        _ => Err(ConfigError::new(
            "",
            format!(
                "law `{law}` computes wheel torques from the plant's nominal model E0, but the \
                 plant has {}; use a torque plant such as `differential_drive`",
                if setup.input == InputKind::Velocity {
                    "velocity input"
                } else {
                    "no nominal model"
                }
            ),
        )),
    }
}
