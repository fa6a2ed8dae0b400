//! The actuator between a law and a wheel: a plug-in ([`Actuator`], `[plant.actuator]` of an
//! `actuated` plant) that turns the held command into the torque on each wheel, with its own
//! internal states (motor currents, lag states) integrated with the plant's. See
//! docs/model.md, "Actuators".

use crate::command_path::CommandPath;
use crate::error::ConfigError;
use crate::plant::{UncertainParameters, MAX_INTERNAL};
use dyn_clone::DynClone;
use std::fmt::Debug;
use wmr_controllers::{InputKind, Vec2};

/// The trace columns of the wheel torques an actuator delivers (N m), right then left.
pub const WHEEL_TORQUE_COLUMNS: [&str; 2] = ["wheel_torque_r", "wheel_torque_l"];

/// A pair of actuators, one per wheel (right, left), composable with any torque plant that
/// reports its wheel speeds ([`crate::Plant::wheel_speeds`]). Only [`Actuator::torque`] is
/// required.
///
/// At each sample the simulator passes the law's command through [`Actuator::command_path`]
/// (transport delay, rate limit), then [`Actuator::actuate`] (a driver's clamp); the result,
/// held over the period, is the `u` of [`Actuator::torque`], which the plant calls at every
/// RK4 stage with the wheel speeds there.
#[typetag::serde(tag = "type")]
pub trait Actuator: DynClone + Debug + Send + Sync {
    /// The torques `(tau_r, tau_l)` on the wheels (N m, before the torque disturbance) at
    /// time `t` for the held input `u`, the wheel speeds `omega` (rad/s) and the internal
    /// states `z`; writes `z'` into `dz` (both of the length of [`Actuator::internal_names`]).
    fn torque(&self, t: f64, u: &Vec2, omega: &Vec2, z: &[f64], dz: &mut [f64]) -> Vec2;

    /// What the law commands through this actuator: wheel torques unless it says otherwise
    /// (a DC motor driven by voltage, [`InputKind::Voltage`]).
    fn input_kind(&self) -> InputKind {
        InputKind::Torque
    }

    /// The names of the internal states (`i_r`, `i_l`, ...), in the order of `z`: trace
    /// columns, so unique among the plant's. None by default.
    fn internal_names(&self) -> Vec<&'static str> {
        Vec::new()
    }

    /// The internal states at the start of a run, the wheels turning at `omega`: zero unless
    /// the actuator says otherwise.
    fn initial_internal(&self, omega: &Vec2, z: &mut [f64]) {
        let _ = omega;
        z.fill(0.0);
    }

    /// The transport delay and rate limit on the command, none by default.
    fn command_path(&self) -> CommandPath {
        CommandPath::default()
    }

    /// What the driver delivers each sample when the law commands `u` (after the command
    /// path): `u` itself unless the actuator clamps it.
    fn actuate(&self, u: &Vec2) -> Vec2 {
        *u
    }

    /// The inertia (kg m^2) each wheel's drive train adds about its axle: `N^2 J_m` for a
    /// geared motor. None by default.
    fn rotor_inertia(&self) -> f64 {
        0.0
    }

    /// The names of the derived outputs (trace columns after the internal states): the wheel
    /// torques [`WHEEL_TORQUE_COLUMNS`] by default.
    fn output_names(&self) -> Vec<&'static str> {
        WHEEL_TORQUE_COLUMNS.to_vec()
    }

    /// The derived outputs in the order of [`Actuator::output_names`]; by default the wheel
    /// torques of [`Actuator::torque`].
    fn outputs(&self, t: f64, u: &Vec2, omega: &Vec2, z: &[f64], out: &mut [f64]) {
        let mut dz = [0.0; MAX_INTERNAL];
        let tau = self.torque(t, u, omega, z, &mut dz[..z.len()]);
        out[..2].copy_from_slice(tau.as_slice());
    }

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// The parameters a Monte Carlo study may scale (names without a prefix; the `actuated`
    /// plant lists them as `motor.NAME`). None by default.
    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        None
    }
}

dyn_clone::clone_trait_object!(Actuator);
