//! The torque-limited sliding law as a plug-in: the exact solver from `wmr-controllers`, or
//! clarabel.

use crate::clarabel_qp::ClarabelBoxQp;
use crate::Law;
use wmr_controllers::{Build, QpSolver, TorqueQp};
use wmr_core::{ConfigError, DynamicController, DynamicLaw, Setup};

#[typetag::serde(name = "torque_qp")]
impl DynamicLaw for Law<TorqueQp> {
    fn build(&self, setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
        Ok(match self.0.solver {
            QpSolver::Exact => Box::new(self.0.build(setup)?),
            QpSolver::Clarabel => Box::new(self.0.build_with(setup, ClarabelBoxQp::new)?),
        })
    }
}

wmr_core::register_plugin!(DynamicLaw,
    "torque-limited law: min ||E0 tau - a_des||_W^2 + lambda ||tau||^2 s.t. |tau_i| <= limit, a_des of an inner SMDC or ASMDC; exact or clarabel solver, anti-windup by freezing; channels of the inner law + saturated",
    "torque_qp" => Law(TorqueQp::default());
        tune ["law.beta": log(0.5, 50.0), "law.eps": log(0.005, 1.0), "law.rho": log(1.0, 500.0)]);
