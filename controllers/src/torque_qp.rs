use crate::box_qp;
use crate::clarabel_qp::ClarabelBoxQp;
use crate::sliding::SlidingLaw;
use crate::{Asmdc, Smdc};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use wmr_core::dynamic::require_nominal;
use wmr_core::error::{non_negative, positive, positive_each, ConfigError};
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, NominalModel, Setup, Vec2};

/// The sliding law whose desired acceleration the QP shapes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Inner {
    Smdc(Smdc),
    Asmdc(Asmdc),
}

/// Which solver finds the constrained torque.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpSolver {
    /// The closed-form edge search of [`box_qp::solve`] (exact, ~tens of ns).
    #[default]
    Exact,
    /// clarabel's interior-point method, set up once and updated per step.
    Clarabel,
}

/// A DC motor's torque-speed line: `|tau_i| <= stall_torque (1 - |omega_i| / free_speed)`,
/// `omega_i` the wheel's speed from the measured body velocity and the nominal `r`, `b`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// Torque at zero speed (N m), > 0.
    pub stall_torque: f64,
    /// No-load wheel speed (rad/s), > 0.
    pub free_speed: f64,
}

/// A torque-limited sliding law. Each sample it takes the inner law's desired acceleration
/// `a_des = nu_c' + beta e_c + G o(s)` (eqs 22-25) and applies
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueQp {
    /// The sliding law, e.g. `[dynamic.law] type = "asmdc" ...`.
    pub law: Inner,
    /// Torque limit per wheel (N m), > 0.
    pub tau_max: f64,
    /// Optional speed-dependent motor limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<Motor>,
    /// `W = diag(weights)` on the acceleration error, > 0.
    #[serde(default = "ones")]
    pub weights: [f64; 2],
    /// Torque regularization `lambda` (>= 0; 0 keeps the unconstrained law exact).
    #[serde(default)]
    pub lambda: f64,
    #[serde(default)]
    pub solver: QpSolver,
    #[serde(skip)]
    qp: Qp,
}

fn ones() -> [f64; 2] {
    [1.0; 2]
}

/// What `prepare` builds: the nominal model, `H = 2 (E0' W E0 + lambda I)`, `2 E0' W`, and
/// the clarabel workspace when that solver is chosen.
#[derive(Clone, Debug, Default, PartialEq)]
struct Qp {
    nominal: Option<NominalModel>,
    h: Matrix2<f64>,
    two_e0t_w: Matrix2<f64>,
    clarabel: ClarabelBoxQp,
}

impl Default for TorqueQp {
    /// The paper's ASMDC limited to 5 N m per wheel, exact solver.
    fn default() -> Self {
        Self::new(Inner::Asmdc(Asmdc::default()), 5.0)
    }
}

impl TorqueQp {
    pub fn new(law: Inner, tau_max: f64) -> Self {
        Self {
            law,
            tau_max,
            motor: None,
            weights: ones(),
            lambda: 0.0,
            solver: QpSolver::Exact,
            qp: Qp::default(),
        }
    }

    /// The per-wheel limits `l` at body velocity `nu`.
    #[inline]
    pub fn limits(&self, nu: &Vec2) -> Vec2 {
        match (self.motor, &self.qp.nominal) {
            (Some(m), Some(n)) => {
                let w = n.wheel_speeds(nu);
                let l = |wi: f64| {
                    (m.stall_torque * (1.0 - wi.abs() / m.free_speed)).clamp(0.0, self.tau_max)
                };
                Vec2::new(l(w[0]), l(w[1]))
            }
            _ => Vec2::new(self.tau_max, self.tau_max),
        }
    }
}

#[typetag::serde(name = "torque_qp")]
impl DynamicLaw for TorqueQp {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        // Static dispatch on the inner law: one match, no trait object in the hot path.
        let d = match &self.law {
            Inner::Smdc(l) => l.desired(input),
            Inner::Asmdc(l) => l.desired(input),
        };
        let l = self.limits(&input.nu);
        let free = if self.lambda == 0.0 {
            match &self.law {
                Inner::Smdc(law) => law.e0_inv() * d.a,
                Inner::Asmdc(law) => law.e0_inv() * d.a,
            }
        } else {
            box_qp::unconstrained(&self.qp.h, &(self.qp.two_e0t_w * d.a))
        };
        let (u, saturated) = if box_qp::inside(&free, &l) {
            (free, false)
        } else {
            let g = self.qp.two_e0t_w * d.a;
            let u = match self.solver {
                QpSolver::Exact => box_qp::solve(&self.qp.h, &g, &l),
                QpSolver::Clarabel => self
                    .qp
                    .clarabel
                    .solve(&g, &l)
                    // Should the interior point fail, the exact answer is still at hand.
                    .unwrap_or_else(|| box_qp::solve(&self.qp.h, &g, &l)),
            };
            (u, true)
        };
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        let n = self.channels().len() - 1;
        let values = match &self.law {
            Inner::Smdc(l) => l.channel_values(&d),
            Inner::Asmdc(l) => l.channel_values(&d),
        };
        out.channels[..n].copy_from_slice(&values[..n]);
        out.channels[n] = if saturated { 1.0 } else { 0.0 };
        match &mut self.law {
            Inner::Smdc(l) => l.advance(&d, !saturated),
            Inner::Asmdc(l) => l.advance(&d, !saturated),
        }
        out
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        let nominal = require_nominal(setup, "torque_qp")?;
        match &mut self.law {
            Inner::Smdc(l) => l.prepare(setup),
            Inner::Asmdc(l) => l.prepare(setup),
        }
        .map_err(|e| e.within("law"))?;
        let w = Matrix2::from_diagonal(&Vec2::from(self.weights));
        let e0t_w = nominal.e.transpose() * w;
        let h = (e0t_w * nominal.e + Matrix2::identity() * self.lambda) * 2.0;
        self.qp = Qp {
            nominal: Some(nominal),
            h,
            two_e0t_w: e0t_w * 2.0,
            clarabel: ClarabelBoxQp::default(),
        };
        if self.solver == QpSolver::Clarabel {
            self.qp.clarabel = ClarabelBoxQp::build(&h)
                .map_err(|e| ConfigError::new("solver", format!("clarabel setup failed: {e}")))?;
        }
        Ok(())
    }

    fn channels(&self) -> &'static [&'static str] {
        match self.law {
            Inner::Smdc(_) => &["s1", "s2", "saturated"],
            Inner::Asmdc(_) => &["s1", "s2", "gamma1", "gamma2", "saturated"],
        }
    }

    fn reset(&mut self) {
        match &mut self.law {
            Inner::Smdc(l) => l.reset(),
            Inner::Asmdc(l) => l.reset(),
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        match &self.law {
            Inner::Smdc(l) => l.validate(),
            Inner::Asmdc(l) => l.validate(),
        }
        .map_err(|e| e.within("law"))?;
        positive("tau_max", self.tau_max, "the torque limit (N m)")?;
        if let Some(m) = self.motor {
            positive(
                "motor.stall_torque",
                m.stall_torque,
                "the stall torque (N m)",
            )?;
            positive(
                "motor.free_speed",
                m.free_speed,
                "the no-load wheel speed (rad/s)",
            )?;
        }
        positive_each("weights", &self.weights, "an acceleration weight")?;
        non_negative("lambda", self.lambda, "the torque regularization").map(|_| ())
    }
}
