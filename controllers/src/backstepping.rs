//! The backstepping kinematic law of eq 7 (Kanayama et al.), the paper's outer loop.

use crate::controller::{Build, Channels, KinematicController, KinematicInput, KinematicOutput};
use crate::error::{positive, BuildError, Field};
use crate::math;
use crate::setup::Setup;
use crate::signal::{PoseError, Vec2, VelocityCommand};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Gains of the backstepping law of eq 7:
///
/// ```text
/// v_c = v_r cos e3 + k1 e1
/// w_c = w_r + k2 v_r e2 + k3 v_r sin e3
/// ```
///
/// Its controller also gives the derivative in closed form, using the MEASURED `(v, w)` in
/// the error dynamics of eq 6: `e1' = -v + w e2 + v_r cos e3`, `e2' = -w e1 + v_r sin e3`,
/// `e3' = w_r - w`, `v_c' = v_r' cos e3 - v_r sin(e3) e3' + k1 e1'`,
/// `w_c' = w_r' + k2 (v_r' e2 + v_r e2') + k3 (v_r' sin e3 + v_r cos(e3) e3')`.
///
/// Channel `L1` is the Lyapunov function of eq 28, `(e1^2 + e2^2)/2 + (1 - cos e3)/k2`, whose
/// derivative is `-k1 e1^2 - (k3/k2) v_r sin^2 e3 <= 0` (eq 30) when `nu = nu_c`, `v_r >= 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct Backstepping {
    /// Gain on the longitudinal error `e1` (1/s), > 0.
    pub k1: f64,
    /// Gain on the lateral error `e2` (1/m^2), > 0.
    pub k2: f64,
    /// Gain on the heading error `e3` (1/m), > 0.
    pub k3: f64,
}

impl Backstepping {
    /// The paper's gains (section 4): k1 = 10, k2 = 25, k3 = 10.
    pub const PAPER: Self = Self {
        k1: 10.0,
        k2: 25.0,
        k3: 10.0,
    };

    /// `L1` of eq 28 for the tracking error `e`.
    pub fn lyapunov(&self, e: &PoseError) -> f64 {
        0.5 * (e.e1 * e.e1 + e.e2 * e.e2) + (1.0 - math::cos(e.e3)) / self.k2
    }
}

impl Default for Backstepping {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Build for Backstepping {
    type Controller = BacksteppingController;

    fn build(&self, _setup: &Setup) -> Result<BacksteppingController, BuildError> {
        positive(Field::key("k1"), self.k1, "the gain k1 of eq 7")?;
        positive(Field::key("k2"), self.k2, "the gain k2 of eq 7")?;
        positive(Field::key("k3"), self.k3, "the gain k3 of eq 7")?;
        Ok(BacksteppingController { gains: *self })
    }
}

/// The running backstepping law: stateless, it holds its gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BacksteppingController {
    gains: Backstepping,
}

const CHANNELS: [&str; 1] = ["L1"];

impl KinematicController for BacksteppingController {
    #[inline]
    fn command(&mut self, input: &KinematicInput) -> KinematicOutput {
        // `sin_cos` first: the inputs are then read after the call, not held across it.
        let (s3, c3) = math::sin_cos(input.error.e3);
        let PoseError { e1, e2, .. } = input.error;
        let Backstepping { k1, k2, k3 } = self.gains;
        let r = input.reference;
        let (vr, wr) = (r.nu[0], r.nu[1]);
        let (vr_dot, wr_dot) = (r.nu_dot[0], r.nu_dot[1]);
        let (v, w) = (input.nu[0], input.nu[1]);
        let e1_dot = -v + w * e2 + vr * c3;
        let e2_dot = -w * e1 + vr * s3;
        let e3_dot = wr - w;
        let nu_c = Vec2::new(vr * c3 + k1 * e1, wr + k2 * vr * e2 + k3 * vr * s3);
        let nu_c_dot = Vec2::new(
            vr_dot * c3 - vr * s3 * e3_dot + k1 * e1_dot,
            wr_dot + k2 * (vr_dot * e2 + vr * e2_dot) + k3 * (vr_dot * s3 + vr * c3 * e3_dot),
        );
        KinematicOutput {
            command: VelocityCommand { nu_c, nu_c_dot },
            channels: Channels::new(&CHANNELS, [0.5 * (e1 * e1 + e2 * e2) + (1.0 - c3) / k2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input_kind::InputKind;
    use crate::signal::{Pose, RefSample};

    const SETUP: Setup = Setup {
        control_period: 1e-3,
        input: InputKind::Velocity,
        nominal: None,
    };

    #[test]
    fn zero_error_commands_the_reference() {
        let r = RefSample {
            pose: Pose::new(1.0, 2.0, 0.3),
            nu: Vec2::new(0.4, 0.1),
            nu_dot: Vec2::new(0.01, -0.02),
        };
        let input = KinematicInput {
            t: 0.0,
            pose: r.pose,
            nu: r.nu,
            reference: &r,
            error: PoseError::default(),
        };
        let out = Backstepping::PAPER.build(&SETUP).unwrap().command(&input);
        assert_eq!(out.command.nu_c, r.nu);
        // With nu = nu_r and zero error, the error stays zero, so nu_c' = nu_r'.
        assert!((out.command.nu_c_dot - r.nu_dot).abs().max() < 1e-15);
        assert_eq!(out.channels.values(), &[0.0]);
        assert_eq!(out.channels.names(), &["L1"]);
    }

    #[test]
    fn gains_must_be_positive() {
        let law = Backstepping {
            k2: 0.0,
            ..Backstepping::PAPER
        };
        let e = law.build(&SETUP).unwrap_err();
        assert_eq!(e.field(), Some(Field::key("k2")));
    }
}
