//! The torque-limited law of a C caller: [`WmrTorqueQpParams`] (its inner law chosen by a
//! kind field, the exact solver) as [`QpLaw`], which builds one of the monomorphized
//! controllers of `wmr-controllers` behind a single match.

use crate::codes::*;
use crate::mirrors::{unknown_kind, Mirror, WmrTorqueQpParams};
use wmr_controllers::error::in_range;
use wmr_controllers::{
    Asmdc, AsmdcController, Build, BuildError, DynamicController, DynamicInput, DynamicOutput,
    DynamicState, Exact, Field, Motor, Setup, Smdc, SmdcController, Stateful, TorqueQp,
    TorqueQpController,
};

/// The inner law a [`WmrTorqueQpParams`] selects with `inner`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum QpLaw {
    /// `WMR_INNER_SMDC`.
    Smdc(TorqueQp<Smdc>),
    /// `WMR_INNER_ASMDC`.
    Asmdc(TorqueQp<Asmdc>),
    /// `WMR_QP_SOLVER_CLARABEL`, refused when built (as `WMR_ERROR_UNSUPPORTED`).
    Clarabel,
}

/// The running controller of a [`QpLaw`].
// One per handle, and the handle is boxed: the variants stay inline for static dispatch.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum QpRun {
    /// Around an SMDC.
    Smdc(TorqueQpController<SmdcController>),
    /// Around an ASMDC.
    Asmdc(TorqueQpController<AsmdcController>),
}

impl Build for QpLaw {
    type Controller = QpRun;

    fn build(&self, setup: &Setup) -> Result<QpRun, BuildError> {
        match self {
            QpLaw::Smdc(qp) => Ok(QpRun::Smdc(qp.build(setup)?)),
            QpLaw::Asmdc(qp) => Ok(QpRun::Asmdc(qp.build(setup)?)),
            QpLaw::Clarabel => Err(BuildError::Unsupported {
                field: Field::key("solver"),
                reason: "only the exact solver is built without std; clarabel is built by the \
                         wmr-laws plug-in",
            }),
        }
    }
}

impl DynamicController for QpRun {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        match self {
            QpRun::Smdc(c) => c.control(input),
            QpRun::Asmdc(c) => c.control(input),
        }
    }
}

impl Stateful for QpRun {
    #[inline]
    fn state(&self) -> DynamicState {
        match self {
            QpRun::Smdc(c) => c.state(),
            QpRun::Asmdc(c) => c.state(),
        }
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        match self {
            QpRun::Smdc(c) => c.set_state(s),
            QpRun::Asmdc(c) => c.set_state(s),
        }
    }
}

impl Mirror for WmrTorqueQpParams {
    type Law = QpLaw;

    fn law(&self) -> Result<QpLaw, BuildError> {
        let p = self;
        // The kind fields first, in the order of the struct, then wmr-controllers' rules
        // (their messages), then the C ABI's ranges on the limits.
        let smdc = match p.inner {
            WMR_INNER_SMDC => Some(Smdc::try_from(&p.smdc).map_err(|e| e.within("law"))?),
            WMR_INNER_ASMDC => None,
            other => {
                return Err(unknown_kind(
                    Field::key("inner"),
                    "the inner-law kind (WMR_INNER_SMDC = 0, WMR_INNER_ASMDC = 1)",
                    other,
                    1,
                ))
            }
        };
        let clarabel = match p.solver {
            WMR_QP_SOLVER_EXACT => false,
            WMR_QP_SOLVER_CLARABEL => true,
            other => {
                return Err(unknown_kind(
                    Field::key("solver"),
                    "the QP solver (WMR_QP_SOLVER_EXACT = 0, WMR_QP_SOLVER_CLARABEL = 1)",
                    other,
                    1,
                ))
            }
        };
        let qp = TorqueQp {
            law: (),
            tau_max: p.tau_max,
            motor: (p.motor.enabled != 0).then_some(Motor {
                stall_torque: p.motor.stall_torque,
                free_speed: p.motor.free_speed,
            }),
            weights: p.weights,
            lambda: p.lambda,
            solver: Exact::Exact,
        };
        let law = match smdc {
            Some(l) => {
                let qp = qp.with(l, Exact::Exact);
                qp.check()?;
                QpLaw::Smdc(qp)
            }
            None => {
                let qp = qp.with(Asmdc::from(&p.asmdc), Exact::Exact);
                qp.check()?;
                QpLaw::Asmdc(qp)
            }
        };
        qp_ranges(&qp)?;
        Ok(if clarabel { QpLaw::Clarabel } else { law })
    }
}

/// The ranges of the torque QP's limits, weights and regularization (`WMR_TORQUE_MIN`...).
fn qp_ranges<L, S>(qp: &TorqueQp<L, S>) -> Result<(), BuildError> {
    let torque = |field, value, what| in_range(field, value, what, WMR_TORQUE_MIN, WMR_TORQUE_MAX);
    torque(Field::key("tau_max"), qp.tau_max, "the torque limit (N m)")?;
    if let Some(m) = qp.motor {
        torque(
            Field::key("stall_torque").within("motor"),
            m.stall_torque,
            "the stall torque (N m)",
        )?;
        in_range(
            Field::key("free_speed").within("motor"),
            m.free_speed,
            "the no-load wheel speed (rad/s)",
            WMR_FREE_SPEED_MIN,
            WMR_FREE_SPEED_MAX,
        )?;
    }
    for (i, w) in qp.weights.iter().enumerate() {
        in_range(
            Field::element("weights", i),
            *w,
            "an acceleration weight",
            WMR_WEIGHT_MIN,
            WMR_WEIGHT_MAX,
        )?;
    }
    in_range(
        Field::key("lambda"),
        qp.lambda,
        "the torque regularization",
        0.0,
        WMR_LAMBDA_MAX,
    )
    .map(|_| ())
}
