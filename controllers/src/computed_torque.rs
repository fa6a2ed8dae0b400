//! Computed-torque control with PI velocity feedback, the classic baseline.

use crate::controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState, Stateful,
};
use crate::error::{non_negative_each, positive_each, BuildError};
use crate::setup::Setup;
use crate::signal::Vec2;
use crate::sliding::Surface;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of computed-torque control:
///
/// ```text
/// e_c = nu_c - nu,  tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c)
/// ```
///
/// On the nominal plant the velocity error obeys `e_c'' + Kp e_c' + Ki e_c = 0` per channel:
/// exponentially stable for `Kp > 0`, `Ki >= 0`. Against a model error or a disturbance it
/// has no switching term: the integral removes constant offsets, not oscillating ones.
/// State: `int e_c`, forward Euler per sample. Channels: `ec1`, `ec2`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct ComputedTorque {
    /// Proportional gain per channel (1/s), > 0.
    pub kp: [f64; 2],
    /// Integral gain per channel (1/s^2), >= 0.
    pub ki: [f64; 2],
}

impl Default for ComputedTorque {
    /// `Kp = 10`, `Ki = 25`: a critically damped velocity loop (double pole at -5 1/s).
    fn default() -> Self {
        Self {
            kp: [10.0; 2],
            ki: [25.0; 2],
        }
    }
}

impl Build for ComputedTorque {
    type Controller = ComputedTorqueController;

    fn build(&self, setup: &Setup) -> Result<ComputedTorqueController, BuildError> {
        positive_each(
            "kp",
            &self.kp,
            "the proportional gain Kp (stability needs Kp > 0)",
        )?;
        non_negative_each(
            "ki",
            &self.ki,
            "the integral gain Ki (stability needs Ki >= 0)",
        )?;
        Ok(ComputedTorqueController {
            params: *self,
            surface: Surface::new(setup, "computed_torque")?,
        })
    }
}

/// The running computed-torque law: its gains and `int e_c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComputedTorqueController {
    params: ComputedTorque,
    surface: Surface,
}

const CHANNELS: [&str; 2] = ["ec1", "ec2"];

impl DynamicController for ComputedTorqueController {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let p = &self.params;
        let e_c = input.command.nu_c - input.nu;
        let z = self.surface.z();
        let a = input.command.nu_c_dot
            + Vec2::new(
                p.kp[0] * e_c[0] + p.ki[0] * z[0],
                p.kp[1] * e_c[1] + p.ki[1] * z[1],
            );
        let u = self.surface.e0_inv() * a;
        self.surface.advance(&e_c);
        DynamicOutput {
            u,
            channels: Channels::new(&CHANNELS, [e_c[0], e_c[1]]),
        }
    }
}

impl Stateful for ComputedTorqueController {
    #[inline]
    fn state(&self) -> DynamicState {
        [self.surface.z(), Vec2::zeros()]
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        self.surface.set_z(s[0]);
    }
}
