//! The torque-limited sliding law: a sliding law's desired acceleration, shaped by a box QP
//! into torques the motors can give, with anti-windup.

use crate::asmdc::Asmdc;
use crate::box_qp::{self, BoxQpSolver, ExactBoxQp};
use crate::controller::{
    Build, DynamicController, DynamicInput, DynamicOutput, DynamicState, Stateful,
};
use crate::error::{non_negative, positive, positive_each, BuildError, Field};
use crate::setup::{NominalModel, Setup};
use crate::signal::{Mat2, Vec2};
use crate::sliding::{Desired, SlidingLaw};
use crate::smdc::Smdc;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// The parameters of a sliding law a [`TorqueQp`] shapes: checked on their own first (so that
/// the QP's refusals come in the order of its table), then built into a [`SlidingLaw`].
pub trait InnerLaw: Build<Controller: SlidingLaw + Stateful> {
    /// Checks every parameter; the error names the field.
    fn check(&self) -> Result<(), BuildError>;
}

impl InnerLaw for Smdc {
    fn check(&self) -> Result<(), BuildError> {
        Smdc::check(self)
    }
}

impl InnerLaw for Asmdc {
    fn check(&self) -> Result<(), BuildError> {
        Asmdc::check(self)
    }
}

/// The one QP solver of this crate, the closed-form edge search of [`box_qp::solve`] (exact,
/// ~tens of ns), as the value of [`TorqueQp::solver`]: `solver = "exact"` in a scenario file.
/// A std-side configuration puts its own choice there instead (wmr-laws' `QpSolver`, which
/// adds clarabel).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Exact {
    /// [`box_qp::solve`].
    #[default]
    Exact,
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

/// Parameters of a torque-limited sliding law around the inner law `L` (any [`InnerLaw`]:
/// [`Smdc`], [`Asmdc`]), with the solver choice `S`. Each sample it takes the inner law's desired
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
pub struct TorqueQp<L, S = Exact> {
    /// The sliding law, e.g. `[dynamic.law] type = "asmdc" ...`.
    pub law: L,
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
    /// The QP solver (this crate builds [`Exact`]; see [`TorqueQp::build_with`] for others).
    #[cfg_attr(feature = "serde", serde(default))]
    pub solver: S,
}

#[cfg(feature = "serde")]
fn ones() -> [f64; 2] {
    [1.0; 2]
}

impl<L, S: Default> TorqueQp<L, S> {
    /// `law` limited to `tau_max` per wheel, no motor line, unit weights, no
    /// regularization, the default solver.
    pub fn new(law: L, tau_max: f64) -> Self {
        Self {
            law,
            tau_max,
            motor: None,
            weights: [1.0; 2],
            lambda: 0.0,
            solver: S::default(),
        }
    }
}

impl<L, S> TorqueQp<L, S> {
    /// The same limits, weights and regularization around the inner law `law`, with the
    /// solver choice `solver` (how a std-side configuration picks a built [`TorqueQp`]).
    pub fn with<M, T>(&self, law: M, solver: T) -> TorqueQp<M, T> {
        TorqueQp {
            law,
            tau_max: self.tau_max,
            motor: self.motor,
            weights: self.weights,
            lambda: self.lambda,
            solver,
        }
    }
}

impl<L: InnerLaw, S> TorqueQp<L, S> {
    /// Checks every parameter (the inner law's under `law`); the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        self.law.check().map_err(|e| e.within("law"))?;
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
    /// `H = 2 (E0' W E0 + lambda I)`, whatever [`TorqueQp::solver`] says.
    pub fn build_with<Q>(
        &self,
        setup: &Setup,
        solver: impl FnOnce(&Mat2) -> Result<Q, BuildError>,
    ) -> Result<TorqueQpController<L::Controller, Q>, BuildError> {
        self.check()?;
        let nominal = setup.torque_model("torque_qp")?;
        let law = self.law.build(setup)?;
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

impl<L: Default, S: Default> Default for TorqueQp<L, S> {
    /// The default inner law (the paper's ASMDC for wmr-laws' configuration) limited to 5 N m
    /// per wheel, the default (exact) solver.
    fn default() -> Self {
        Self::new(L::default(), 5.0)
    }
}

impl<L: InnerLaw> Build for TorqueQp<L, Exact> {
    type Controller = TorqueQpController<L::Controller, ExactBoxQp>;

    fn build(&self, setup: &Setup) -> Result<Self::Controller, BuildError> {
        self.build_with(setup, |h| Ok(ExactBoxQp { h: *h }))
    }
}

/// The running torque-limited law, generic over its inner law `C` and its QP solver `S`
/// (static dispatch on both).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueQpController<C, S = ExactBoxQp> {
    law: C,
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

impl<C, S> TorqueQpController<C, S> {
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
}

/// The running state is the inner law's: everything a step changes.
impl<C: Stateful, S> Stateful for TorqueQpController<C, S> {
    #[inline]
    fn state(&self) -> DynamicState {
        self.law.state()
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        self.law.set_state(s)
    }
}

impl<C: SlidingLaw, S: BoxQpSolver> DynamicController for TorqueQpController<C, S> {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        // Static dispatch on the inner law: no trait object in the hot path.
        let d: Desired = self.law.desired(input);
        let e0_inv = self.law.e0_inv();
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
        let channels = self.law.limited_channels(&d, flag);
        self.law.advance(&d, !saturated);
        DynamicOutput { u, channels }
    }
}
