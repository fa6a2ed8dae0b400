//! The torque-limited sliding law as a plug-in: the configuration a scenario file gives
//! (`[dynamic] type = "torque_qp"`, its inner law in `[dynamic.law]`), which adds to the
//! `no_std` law the std-side choices: the inner law by its `type` tag and the solver, exact
//! (from `wmr-controllers`) or clarabel. Its catalog entry comes from the list of built-in
//! laws, as every built-in's does.

use crate::clarabel_qp::ClarabelBoxQp;
use crate::Law;
use serde::{Deserialize, Serialize};
use wmr_controllers::{Asmdc, Build, Exact, Smdc};
use wmr_core::{ConfigError, DynamicController, DynamicLaw, Setup};

/// The sliding law whose desired acceleration the QP shapes, by its `type` tag.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Inner {
    /// SMDC, eqs 22-23.
    Smdc(Smdc),
    /// ASMDC, eqs 24-25.
    Asmdc(Asmdc),
}

impl Default for Inner {
    /// The paper's ASMDC.
    fn default() -> Self {
        Inner::Asmdc(Asmdc::PAPER)
    }
}

/// Which solver finds the constrained torque.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QpSolver {
    /// The closed-form edge search of `wmr_controllers::box_qp::solve` (exact, ~tens of ns).
    #[default]
    Exact,
    /// clarabel's interior-point method, set up once and updated per step: a reference solver
    /// (see [`ClarabelBoxQp`]).
    Clarabel,
}

/// The configuration of the torque-limited law: [`wmr_controllers::TorqueQp`] around an
/// [`Inner`] law, with a [`QpSolver`].
pub type TorqueQp = wmr_controllers::TorqueQp<Inner, QpSolver>;

/// Builds `$qp` (a `TorqueQp<Inner, QpSolver>`) with its inner law `l` and its solver.
macro_rules! build_inner {
    ($qp:expr, $setup:expr, $l:expr) => {
        match $qp.solver {
            QpSolver::Exact => Box::new($qp.with(*$l, Exact::Exact).build($setup)?),
            QpSolver::Clarabel => {
                Box::new($qp.with(*$l, ()).build_with($setup, ClarabelBoxQp::new)?)
            }
        }
    };
}

#[typetag::serde(name = "torque_qp")]
impl DynamicLaw for Law<TorqueQp> {
    fn build(&self, setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
        Ok(match &self.0.law {
            Inner::Smdc(l) => build_inner!(self.0, setup, l),
            Inner::Asmdc(l) => build_inner!(self.0, setup, l),
        })
    }
}
