//! # wmr-laws
//!
//! The built-in control laws of `wmr` as plug-ins: for each law, the configuration that a
//! scenario file names by its `type` tag and that builds the law's controller. The
//! controllers themselves (and their parameter types) live in `wmr-controllers`, the
//! `no_std` crate that also runs on a robot; [`Law`] wraps a parameter type to make it a
//! plug-in. Laws that need std live here whole: [`LtvMpc`] and the clarabel solver option of
//! the torque-limited law.
//!
//! | `type` | configuration | equations |
//! |---|---|---|
//! | `backstepping` | `Law<`[`Backstepping`]`>` | eq 7, `L1` of eq 28 |
//! | `pure_pursuit` | `Law<`[`PurePursuit`]`>` | look-ahead arc |
//! | `ltv_mpc` | [`LtvMpc`] | LTV-MPC of the tracking error (Klancar and Skrjanc 2007) |
//! | `smdc` | `Law<`[`Smdc`]`>` | eq 22 (`sgn`), eq 23 (`atan`) |
//! | `asmdc` | `Law<`[`Asmdc`]`>` | eqs 24-25 |
//! | `super_twisting` | `Law<`[`SuperTwisting`]`>` | second-order sliding mode on eq 14's surface |
//! | `computed_torque` | `Law<`[`ComputedTorque`]`>` | `E0^-1 (nu_c' + Kp e_c + Ki int e_c)` |
//! | `torque_qp` | `Law<`[`TorqueQp`]`>` | box-QP torque limit around SMDC or ASMDC |
//! | `passthrough` | `Law<`[`Passthrough`]`>` | `u = nu_c` for a velocity plant |
//!
//! A scenario runs any pair of these laws (but `ltv_mpc`, and `torque_qp` with clarabel) as one
//! monomorphized controller, through the [`cascade`] fusion table; other pairs run as two trait
//! objects, with the same results.
//!
//! ```
//! use wmr_laws::{Asmdc, Law};
//! let law: Box<dyn wmr_core::DynamicLaw> = Box::new(Law(Asmdc { rho: [80.0; 2], ..Asmdc::PAPER }));
//! assert!(toml::to_string(&law).unwrap().contains("type = \"asmdc\""));
//! ```

#![warn(missing_docs)]

mod builtin;
pub mod cascade;
mod clarabel_qp;
pub mod mpc;
mod torque_qp;

pub use clarabel_qp::ClarabelBoxQp;
pub use mpc::{Condensed, Horizon, LtvMpc, LtvMpcController, MpcSolver, MAX_HORIZON};
pub use torque_qp::{Inner, QpSolver, TorqueQp};
pub use wmr_controllers::{
    Asmdc, Backstepping, ComputedTorque, Motor, Passthrough, PurePursuit, Smdc, SuperTwisting,
    Switching,
};

use serde::{Deserialize, Serialize};

/// A law of `wmr-controllers`, given by its parameters `P`, as a plug-in: it serializes as
/// `P` does (plus the `type` tag) and builds `P`'s controller.
///
/// `Box::new(Law(Asmdc::PAPER))` is the paper's ASMDC as a `Box<dyn DynamicLaw>`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Law<P>(pub P);
