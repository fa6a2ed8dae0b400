//! Kinematic laws: from the tracking error to a body-velocity command `nu_c` (eq 7) and its
//! time derivative `nu_c'`, which the dynamic laws need.

use crate::error::ConfigError;
use crate::reference::RefSample;
use crate::types::{Channels, Pose, PoseError, Vec2};
use dyn_clone::DynClone;
use std::fmt::Debug;

/// What a kinematic law reads at a sample.
#[derive(Clone, Copy, Debug)]
pub struct KinematicInput<'a> {
    /// Sample time `t_k` (s).
    pub t: f64,
    /// Measured pose.
    pub pose: Pose,
    /// Measured body velocity `nu = (v, w)`.
    pub nu: Vec2,
    /// The reference robot at `t_k`.
    pub reference: &'a RefSample,
    /// Posture error of eq 5, computed once by the simulator from `pose` and `reference`.
    pub error: PoseError,
}

/// A velocity command and its time derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VelocityCommand {
    /// `nu_c = (v_c, w_c)`.
    pub nu_c: Vec2,
    /// `nu_c' = (v_c', w_c')`.
    pub nu_c_dot: Vec2,
}

/// A kinematic law's answer at one sample: the command and its diagnostic channels (named by
/// [`KinematicLaw::channels`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KinematicOutput {
    pub command: VelocityCommand,
    pub channels: Channels,
}

/// A kinematic (outer-loop) law. Only [`KinematicLaw::command`] is required.
///
/// A law with internal state keeps it in its own fields, restores it in
/// [`KinematicLaw::reset`], and does not serialize it. `command` is the hot path: it must not
/// allocate.
#[typetag::serde(tag = "type")]
pub trait KinematicLaw: DynClone + Debug + Send + Sync {
    /// The command at sample `t_k`; advances any internal state by one control period.
    fn command(&mut self, input: &KinematicInput) -> KinematicOutput;

    /// Names of the diagnostic channels this law fills, in order (at most
    /// [`crate::MAX_CHANNELS`]).
    fn channels(&self) -> &'static [&'static str] {
        &[]
    }

    /// Called once before a run with the control period (s): precompute, reset state.
    fn prepare(&mut self, control_period: f64) -> Result<(), ConfigError> {
        let _ = control_period;
        self.reset();
        Ok(())
    }

    /// Restores the initial internal state.
    fn reset(&mut self) {}

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

dyn_clone::clone_trait_object!(KinematicLaw);
