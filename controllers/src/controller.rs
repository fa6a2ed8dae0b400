//! The two controller interfaces of the cascade and what flows through them: a kinematic
//! (outer-loop) controller turns the tracking error into a velocity command `nu_c` and its
//! derivative (eq 7); a dynamic (inner-loop) controller turns the command into the plant
//! input, wheel torques for a torque plant (eqs 12-25). A law's parameters [`Build`] its
//! controller; the controller owns all runtime state.

use crate::error::BuildError;
use crate::setup::Setup;
use crate::signal::{Pose, PoseError, RefSample, Vec2, VelocityCommand};

/// Most diagnostic channels one controller may report per step.
pub const MAX_CHANNELS: usize = 6;

/// A controller's diagnostic values at one step (`s1`, `s2`, `gamma1`, `L1`...) with their
/// names. Built with [`Channels::new`], which takes the names and the values together, so
/// that the two cannot disagree in length (checked at compile time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channels {
    names: &'static [&'static str],
    values: [f64; MAX_CHANNELS],
}

impl Channels {
    /// No channels.
    pub const NONE: Channels = Channels {
        names: &[],
        values: [0.0; MAX_CHANNELS],
    };

    /// `values[i]` is the channel called `names[i]`; at most [`MAX_CHANNELS`] of them.
    #[inline]
    pub fn new<const N: usize>(names: &'static [&'static str; N], values: [f64; N]) -> Self {
        const {
            assert!(
                N <= MAX_CHANNELS,
                "at most MAX_CHANNELS diagnostic channels"
            )
        };
        let mut all = [0.0; MAX_CHANNELS];
        all[..N].copy_from_slice(&values);
        Self { names, values: all }
    }

    /// The channel names, in order.
    #[inline]
    pub fn names(&self) -> &'static [&'static str] {
        self.names
    }

    /// The values, in the order of [`Channels::names`].
    #[inline]
    pub fn values(&self) -> &[f64] {
        &self.values[..self.names.len()]
    }
}

impl Default for Channels {
    fn default() -> Self {
        Self::NONE
    }
}

/// What a kinematic controller reads at a sample.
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
    /// Posture error of eq 5 between `reference` and `pose`, computed once by the caller.
    pub error: PoseError,
}

/// A kinematic controller's answer at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KinematicOutput {
    /// The velocity command `nu_c` and its derivative.
    pub command: VelocityCommand,
    /// The law's diagnostic channels at the sample.
    pub channels: Channels,
}

/// What a dynamic controller reads at a sample.
#[derive(Clone, Copy, Debug)]
pub struct DynamicInput {
    /// Sample time `t_k` (s).
    pub t: f64,
    /// Measured body velocity `nu = (v, w)`.
    pub nu: Vec2,
    /// The kinematic controller's command and its derivative.
    pub command: VelocityCommand,
}

/// A dynamic controller's answer at one sample: the plant input `u` (wheel torques for a
/// torque plant, N m) and its diagnostic channels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DynamicOutput {
    /// The plant input (wheel torques, N m, or a body velocity).
    pub u: Vec2,
    /// The law's diagnostic channels at the sample.
    pub channels: Channels,
}

/// The running state of a built-in dynamic controller as plain numbers, per channel: the
/// integral `z = int e_c`, then the ASMDC's `gamma_hat` or the super-twisting `v` (zero for a
/// law without). Everything a step changes, so that a caller can save it before a step and put
/// it back to undo the step (the C ABI does, for a step whose result it refuses).
pub type DynamicState = [Vec2; 2];

/// A dynamic controller whose running state is a [`DynamicState`]: saved before a step and
/// put back to undo it (the C ABI does, for a step whose result it refuses).
pub trait Stateful {
    /// The running state: everything a step changes.
    fn state(&self) -> DynamicState;
    /// Puts back a state [`Stateful::state`] gave: the controller then steps as it did then.
    fn set_state(&mut self, s: &DynamicState);
}

/// A running kinematic (outer-loop) controller.
///
/// Sampled, as on a real robot: [`KinematicController::command`] computes the command from
/// the measurement at `t_k`, then advances the controller's own state (if any) by one control
/// period. It is the hot path: it must not allocate or lock. A controller starts in its
/// initial state when built; to restart, build it again.
pub trait KinematicController {
    /// The command at sample `t_k`; then one control period of the controller's own state.
    fn command(&mut self, input: &KinematicInput) -> KinematicOutput;

    /// How many steps so far fell back to a degraded output (a solver without a solution,
    /// say); the run reports it. None unless the controller says otherwise.
    fn fallbacks(&self) -> u64 {
        0
    }
}

/// A running dynamic (inner-loop) controller.
///
/// Sampled: [`DynamicController::control`] computes the plant input from the measurement at
/// `t_k`, then advances the controller's own state (integral of `e_c`, `gamma_hat`) by one
/// forward-Euler step of the control period. It must not allocate or lock.
pub trait DynamicController {
    /// The plant input at sample `t_k`; then one forward-Euler step of the controller's state.
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput;

    /// How many steps so far fell back to a degraded output; the run reports it. None unless
    /// the controller says otherwise.
    fn fallbacks(&self) -> u64 {
        0
    }
}

/// Implements a controller trait for a pointer (`&mut C`, `Box<C>`) to any implementor, by
/// forwarding its step and its fallback count.
macro_rules! forward_through_pointer {
    ($trait:ident :: $step:ident($input:ty) -> $output:ty, $c:ident => $ptr:ty) => {
        impl<$c: $trait + ?Sized> $trait for $ptr {
            #[inline]
            fn $step(&mut self, input: &$input) -> $output {
                (**self).$step(input)
            }
            fn fallbacks(&self) -> u64 {
                (**self).fallbacks()
            }
        }
    };
}
pub(crate) use forward_through_pointer;

forward_through_pointer!(KinematicController::command(KinematicInput) -> KinematicOutput, K => &mut K);
forward_through_pointer!(DynamicController::control(DynamicInput) -> DynamicOutput, D => &mut D);
#[cfg(feature = "std")]
forward_through_pointer!(KinematicController::command(KinematicInput) -> KinematicOutput, K => std::boxed::Box<K>);
#[cfg(feature = "std")]
forward_through_pointer!(DynamicController::control(DynamicInput) -> DynamicOutput, D => std::boxed::Box<D>);

/// A law's parameters: plain data that, for a given [`Setup`], validates itself once and
/// builds the controller that runs it, in its initial state.
pub trait Build {
    /// The runtime controller.
    type Controller;
    /// Checks every parameter against the law's conditions and the setup (the error names
    /// the field), precomputes, and returns the controller in its initial state.
    fn build(&self, setup: &Setup) -> Result<Self::Controller, BuildError>;
}
