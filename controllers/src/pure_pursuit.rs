//! Pure pursuit, the geometric baseline of path tracking.

use crate::controller::{Build, Channels, KinematicController, KinematicInput, KinematicOutput};
use crate::error::{non_negative, positive, BuildError, Field};
use crate::math;
use crate::setup::Setup;
use crate::signal::{PoseError, Vec2, VelocityCommand};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of pure pursuit: steer along the circular arc through a goal point `lookahead`
/// ahead of the reference robot on its tangent.
///
/// In the robot frame the goal is `d = (e1 + L cos e3, e2 + L sin e3)` (eq 5's errors), and
///
/// ```text
/// kappa = 2 d_y / |d|^2,   v_c = v_r cos e3 + k_s e1,   w_c = v_c kappa
/// ```
///
/// `k_s` pulls the robot along the path so that it tracks the reference in time, not only
/// its path (`k_s = 0`: speed from the reference alone). The command derivative is in closed
/// form, with the measured `(v, w)` in eq 6's error rates: `d' = (e1' - L sin(e3) e3',
/// e2' + L cos(e3) e3')`, `kappa' = 2 (d_y' |d|^2 - d_y (|d|^2)') / |d|^4`,
/// `v_c' = v_r' cos e3 - v_r sin(e3) e3' + k_s e1'`, `w_c' = v_c' kappa + v_c kappa'`.
/// Channel: `kappa` (1/m).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct PurePursuit {
    /// Look-ahead distance `L` (m), > 0.
    pub lookahead: f64,
    /// Along-track gain `k_s` (1/s), >= 0.
    pub k_s: f64,
}

impl Default for PurePursuit {
    /// `L = 0.3 m`, `k_s = 2 1/s`.
    fn default() -> Self {
        Self {
            lookahead: 0.3,
            k_s: 2.0,
        }
    }
}

impl Build for PurePursuit {
    type Controller = PurePursuitController;

    fn build(&self, _setup: &Setup) -> Result<PurePursuitController, BuildError> {
        positive(
            Field::key("lookahead"),
            self.lookahead,
            "the look-ahead distance (m)",
        )?;
        non_negative(Field::key("k_s"), self.k_s, "the along-track gain (1/s)")?;
        Ok(PurePursuitController { params: *self })
    }
}

/// The running pure-pursuit law: stateless, it holds its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PurePursuitController {
    params: PurePursuit,
}

const CHANNELS: [&str; 1] = ["kappa"];

impl KinematicController for PurePursuitController {
    #[inline]
    fn command(&mut self, input: &KinematicInput) -> KinematicOutput {
        let PoseError { e1, e2, e3 } = input.error;
        let (l, ks) = (self.params.lookahead, self.params.k_s);
        let r = input.reference;
        let (vr, wr, vr_dot) = (r.nu[0], r.nu[1], r.nu_dot[0]);
        let (v, w) = (input.nu[0], input.nu[1]);
        let (s3, c3) = math::sin_cos(e3);
        let e1_dot = -v + w * e2 + vr * c3;
        let e2_dot = -w * e1 + vr * s3;
        let e3_dot = wr - w;
        let (dx, dy) = (e1 + l * c3, e2 + l * s3);
        let (dx_dot, dy_dot) = (e1_dot - l * s3 * e3_dot, e2_dot + l * c3 * e3_dot);
        // |d| >= L - |e| stays away from 0 unless the robot sits on the goal itself.
        let n = (dx * dx + dy * dy).max(1e-12);
        let n_dot = 2.0 * (dx * dx_dot + dy * dy_dot);
        let kappa = 2.0 * dy / n;
        let kappa_dot = 2.0 * (dy_dot * n - dy * n_dot) / (n * n);
        let vc = vr * c3 + ks * e1;
        let vc_dot = vr_dot * c3 - vr * s3 * e3_dot + ks * e1_dot;
        KinematicOutput {
            command: VelocityCommand {
                nu_c: Vec2::new(vc, vc * kappa),
                nu_c_dot: Vec2::new(vc_dot, vc_dot * kappa + vc * kappa_dot),
            },
            channels: Channels::new(&CHANNELS, [kappa]),
        }
    }
}
