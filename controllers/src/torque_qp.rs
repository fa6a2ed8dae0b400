//! The torque-limited sliding law: a sliding law's desired acceleration, shaped by a box QP
//! into torques the motors can give, with anti-windup.

use crate::asmdc::{Asmdc, AsmdcController};
use crate::box_qp::{self, BoxQpSolver, ExactBoxQp};
use crate::controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState,
};
use crate::error::{non_negative, positive, positive_each, BuildError, Field};
use crate::setup::{NominalModel, Setup};
use crate::signal::{Mat2, Vec2};
use crate::sliding::{Desired, SlidingLaw};
use crate::smdc::{Smdc, SmdcController};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// The sliding law whose desired acceleration the QP shapes.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(tag = "type", rename_all = "snake_case")
)]
pub enum Inner {
    Smdc(Smdc),
    Asmdc(Asmdc),
}

/// Which solver finds the constrained torque.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum QpSolver {
    /// The closed-form edge search of [`box_qp::solve`] (exact, ~tens of ns).
    #[default]
    Exact,
    /// clarabel's interior-point method, set up once and updated per step: a reference
    /// solver that needs std, provided by the `wmr-laws` plug-in (this crate's [`Build`]
    /// refuses it).
    Clarabel,
}

/// A DC motor's torque-speed line: `|tau_i| <= stall_torque (1 - |omega_i| / free_speed)`,
/// `omega_i` the wheel's speed from the measured body velocity and the nominal `r`, `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct Motor {
    /// Torque at zero speed (N m), > 0.
    pub stall_torque: f64,
    /// No-load wheel speed (rad/s), > 0.
    pub free_speed: f64,
}

/// Parameters of a torque-limited sliding law. Each sample it takes the inner law's desired
/// acceleration `a_des = nu_c' + beta e_c + G o(s)` (eqs 22-25) and applies
///
/// ```text
/// tau = argmin ||E0 tau - a_des||^2_W + lambda ||tau||^2   s.t.  |tau_i| <= l_i
/// l_i = tau_max, or min(tau_max, stall (1 - |omega_i| / free_speed)) with a motor
/// ```
///
/// with `W = diag(weights)`. With `lambda = 0` and the unconstrained torque inside the box,
/// `tau = E0^-1 a_des` computed exactly as the inner law does, so the law equals it bit for
/// bit while the limits are inactive. Both solvers first try that unconstrained torque and
/// only solve the QP when it leaves the box.
///
/// Anti-windup: while a limit is active, the inner law's integrators (`z = int e_c`, and
/// ASMDC's `gamma_hat`) are FROZEN (conditional integration); otherwise the adaptive gain
/// would keep growing against an error the saturated torque cannot remove. Channel
/// `saturated` is 1 on such samples.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct TorqueQp {
    /// The sliding law, e.g. `[dynamic.law] type = "asmdc" ...`.
    pub law: Inner,
    /// Torque limit per wheel (N m), > 0.
    pub tau_max: f64,
    /// Optional speed-dependent motor limit.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub motor: Option<Motor>,
    /// `W = diag(weights)` on the acceleration error, > 0.
    #[cfg_attr(feature = "serde", serde(default = "ones"))]
    pub weights: [f64; 2],
    /// Torque regularization `lambda` (>= 0; 0 keeps the unconstrained law exact).
    #[cfg_attr(feature = "serde", serde(default))]
    pub lambda: f64,
    #[cfg_attr(feature = "serde", serde(default))]
    pub solver: QpSolver,
}

#[cfg(feature = "serde")]
fn ones() -> [f64; 2] {
    [1.0; 2]
}

impl TorqueQp {
    /// `law` limited to `tau_max` per wheel, no motor line, unit weights, no
    /// regularization, the exact solver.
    pub const fn new(law: Inner, tau_max: f64) -> Self {
        Self {
            law,
            tau_max,
            motor: None,
            weights: [1.0; 2],
            lambda: 0.0,
            solver: QpSolver::Exact,
        }
    }

    /// Checks every parameter (the inner law's under `law`); the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        match &self.law {
            Inner::Smdc(l) => l.check(),
            Inner::Asmdc(l) => l.check(),
        }
        .map_err(|e| e.within("law"))?;
        positive(
            Field::key("tau_max"),
            self.tau_max,
            "the torque limit (N m)",
        )?;
        if let Some(m) = self.motor {
            positive(
                Field::key("stall_torque").within("motor"),
                m.stall_torque,
                "the stall torque (N m)",
            )?;
            positive(
                Field::key("free_speed").within("motor"),
                m.free_speed,
                "the no-load wheel speed (rad/s)",
            )?;
        }
        positive_each("weights", &self.weights, "an acceleration weight")?;
        non_negative(
            Field::key("lambda"),
            self.lambda,
            "the torque regularization",
        )
        .map(|_| ())
    }

    /// The controller with the QP solver that `solver` builds for the Hessian
    /// `H = 2 (E0' W E0 + lambda I)`.
    pub fn build_with<S>(
        &self,
        setup: &Setup,
        solver: impl FnOnce(&Mat2) -> Result<S, BuildError>,
    ) -> Result<TorqueQpController<S>, BuildError> {
        self.check()?;
        let nominal = setup.torque_model("torque_qp")?;
        let law = match &self.law {
            Inner::Smdc(l) => InnerController::Smdc(l.build(setup)?),
            Inner::Asmdc(l) => InnerController::Asmdc(l.build(setup)?),
        };
        let w = Mat2::from_diagonal(&Vec2::from(self.weights));
        let e0t_w = nominal.e.transpose() * w;
        let h = (e0t_w * nominal.e + Mat2::identity() * self.lambda) * 2.0;
        Ok(TorqueQpController {
            law,
            tau_max: self.tau_max,
            motor: self.motor,
            lambda: self.lambda,
            nominal,
            h,
            two_e0t_w: e0t_w * 2.0,
            solver: solver(&h)?,
        })
    }
}

impl Default for TorqueQp {
    /// The paper's ASMDC limited to 5 N m per wheel, exact solver.
    fn default() -> Self {
        Self::new(Inner::Asmdc(Asmdc::PAPER), 5.0)
    }
}

impl Build for TorqueQp {
    type Controller = TorqueQpController<ExactBoxQp>;

    fn build(&self, setup: &Setup) -> Result<Self::Controller, BuildError> {
        if self.solver != QpSolver::Exact {
            return Err(BuildError::Unsupported {
                field: Field::key("solver"),
                reason: "only the exact solver is built without std; clarabel is built by the \
                         wmr-laws plug-in",
            });
        }
        self.build_with(setup, |h| Ok(ExactBoxQp { h: *h }))
    }
}

/// The running inner law.
#[derive(Clone, Copy, Debug, PartialEq)]
enum InnerController {
    Smdc(SmdcController),
    Asmdc(AsmdcController),
}

/// The running torque-limited law, generic over its QP solver (static dispatch).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueQpController<S = ExactBoxQp> {
    law: InnerController,
    tau_max: f64,
    motor: Option<Motor>,
    lambda: f64,
    nominal: NominalModel,
    /// `H = 2 (E0' W E0 + lambda I)`.
    h: Mat2,
    /// `2 E0' W`, so that the QP's linear term is `g = 2 E0' W a_des`.
    two_e0t_w: Mat2,
    solver: S,
}

const SMDC_CHANNELS: [&str; 3] = ["s1", "s2", "saturated"];
const ASMDC_CHANNELS: [&str; 5] = ["s1", "s2", "gamma1", "gamma2", "saturated"];

impl<S> TorqueQpController<S> {
    /// The per-wheel limits `l` at body velocity `nu`.
    #[inline]
    pub fn limits(&self, nu: &Vec2) -> Vec2 {
        match self.motor {
            Some(m) => {
                let w = self.nominal.wheel_speeds(nu);
                let l = |wi: f64| {
                    (m.stall_torque * (1.0 - wi.abs() / m.free_speed)).clamp(0.0, self.tau_max)
                };
                Vec2::new(l(w[0]), l(w[1]))
            }
            None => Vec2::new(self.tau_max, self.tau_max),
        }
    }

    /// The running state, the inner law's: everything a step changes (see [`DynamicState`]).
    #[inline]
    pub fn state(&self) -> DynamicState {
        match &self.law {
            InnerController::Smdc(l) => l.state(),
            InnerController::Asmdc(l) => l.state(),
        }
    }

    /// Puts back a state [`Self::state`] gave: the controller then steps as it did then.
    #[inline]
    pub fn set_state(&mut self, s: &DynamicState) {
        match &mut self.law {
            InnerController::Smdc(l) => l.set_state(s),
            InnerController::Asmdc(l) => l.set_state(s),
        }
    }
}

impl<S: BoxQpSolver> DynamicController for TorqueQpController<S> {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        // Static dispatch on the inner law: one match, no trait object in the hot path.
        let (d, e0_inv): (Desired, &Mat2) = match &self.law {
            InnerController::Smdc(l) => (l.desired(input), l.e0_inv()),
            InnerController::Asmdc(l) => (l.desired(input), l.e0_inv()),
        };
        let l = self.limits(&input.nu);
        let free = if self.lambda == 0.0 {
            e0_inv * d.a
        } else {
            box_qp::unconstrained(&self.h, &(self.two_e0t_w * d.a))
        };
        let (u, saturated) = if box_qp::inside(&free, &l) {
            (free, false)
        } else {
            (self.solver.solve(&(self.two_e0t_w * d.a), &l), true)
        };
        let flag = if saturated { 1.0 } else { 0.0 };
        let channels = match &mut self.law {
            InnerController::Smdc(law) => {
                law.advance(&d, !saturated);
                Channels::new(&SMDC_CHANNELS, [d.s[0], d.s[1], flag])
            }
            InnerController::Asmdc(law) => {
                let g = law.gamma_hat();
                law.advance(&d, !saturated);
                Channels::new(&ASMDC_CHANNELS, [d.s[0], d.s[1], g[0], g[1], flag])
            }
        };
        DynamicOutput { u, channels }
    }
}
