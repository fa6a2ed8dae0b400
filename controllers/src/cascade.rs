//! The cascade of the paper's figure 2 as one controller: the kinematic (outer-loop)
//! controller's velocity command feeds the dynamic (inner-loop) controller at the same sample.
//! Built once from two controllers, a [`Cascade`] of concrete types runs both laws in one call
//! with nothing in between through memory; the simulator steps a cascade.

use crate::controller::{
    forward_through_pointer, DynamicController, DynamicInput, DynamicOutput, KinematicController,
    KinematicInput, KinematicOutput,
};

/// Both controllers' answers at one sample: the velocity command (eq 7) and the plant input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CascadeOutput {
    /// The kinematic law's command and channels.
    pub kinematic: KinematicOutput,
    /// The dynamic law's plant input and channels.
    pub dynamic: DynamicOutput,
}

/// A running kinematic and dynamic controller in cascade, as one controller.
///
/// [`CascadeController::control`] reads the measurement at `t_k`, computes the command and
/// then the plant input from it, and advances both controllers' states by one control
/// period. It is the hot path: it must not allocate or lock.
pub trait CascadeController {
    /// The command and the plant input at sample `t_k`; then one control period of both
    /// controllers' states. The dynamic controller reads the time and the measured velocity
    /// `nu` of `input`.
    fn control(&mut self, input: &KinematicInput) -> CascadeOutput;

    /// How many steps so far either controller fell back to a degraded output.
    fn fallbacks(&self) -> u64;
}

/// A kinematic controller `K` feeding a dynamic controller `D`. Of concrete types, one call
/// steps both with static dispatch; of trait objects (`&mut dyn ..`, or `Box<dyn ..>` with
/// the `std` feature), it pairs any two.
///
/// ```
/// use wmr_controllers::*;
/// let setup = Setup {
///     control_period: 1e-3,
///     input: InputKind::Torque,
///     nominal: Some(NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
/// };
/// let mut paper = Cascade {
///     kinematic: Backstepping::PAPER.build(&setup)?,
///     dynamic: Asmdc::PAPER.build(&setup)?,
/// };
/// // The reference drives straight along x at 0.2 m/s; the robot is 0.1 m behind it.
/// let reference = RefSample { pose: Pose::new(0.0, 0.0, 0.0), nu: Vec2::new(0.2, 0.0), nu_dot: Vec2::zeros() };
/// let pose = Pose::new(-0.1, 0.0, 0.0);
/// let out = paper.control(&KinematicInput {
///     t: 0.0,
///     pose,
///     nu: Vec2::zeros(),
///     reference: &reference,
///     error: PoseError::between(&reference.pose, &pose),
/// });
/// // Faster than the reference to catch up, straight: both wheels alike.
/// assert!(out.kinematic.command.nu_c[0] > 0.2 && out.kinematic.command.nu_c[1] == 0.0);
/// assert!(out.dynamic.u[0] > 0.0 && (out.dynamic.u[0] - out.dynamic.u[1]).abs() < 1e-12);
/// # Ok::<(), BuildError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cascade<K, D> {
    /// The kinematic (outer-loop) part.
    pub kinematic: K,
    /// The dynamic (inner-loop) part, fed the kinematic part's command.
    pub dynamic: D,
}

// The built-in dynamic controllers' `control` is `#[inline(always)]`: inlined here, the
// command goes from one law to the other in registers. Called out of line, it would go through
// a `DynamicInput` in memory, written as 8-byte words and read back as 16-byte ones, and the
// failed store-to-load forward cost the step more than an indirect call (measured: PERFORMANCE.md).
impl<K: KinematicController, D: DynamicController> CascadeController for Cascade<K, D> {
    #[inline]
    fn control(&mut self, input: &KinematicInput) -> CascadeOutput {
        let kinematic = self.kinematic.command(input);
        let dynamic = self.dynamic.control(&DynamicInput {
            t: input.t,
            nu: input.nu,
            command: kinematic.command,
        });
        CascadeOutput { kinematic, dynamic }
    }

    fn fallbacks(&self) -> u64 {
        self.kinematic.fallbacks() + self.dynamic.fallbacks()
    }
}

forward_through_pointer!(CascadeController::control(KinematicInput) -> CascadeOutput, C => &mut C);
#[cfg(feature = "std")]
forward_through_pointer!(CascadeController::control(KinematicInput) -> CascadeOutput, C => std::boxed::Box<C>);
