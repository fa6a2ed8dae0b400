//! # wmr-controllers
//!
//! The controllers of `wmr` as they run on a robot. Each built-in law has two parts here:
//! its **parameters**, plain validated data (what a scenario file or a C caller gives), and
//! its **controller**, which the parameters [`Build`] for a [`Setup`] (control period, plant
//! input, nominal model) and which owns every runtime state (integrals, `gamma_hat`). The
//! simulator of `wmr-core` runs exactly these controllers; `wmr-capi` exposes them to C.
//!
//! `#![no_std]` without the `std` feature, and no allocator in any case: every controller is
//! a fixed-size value, and a step neither allocates nor locks. Transcendentals go through std
//! with the `std` feature (the default, and the simulator's build) and through `libm`
//! otherwise. The `serde` feature derives `Serialize` and `Deserialize` on every parameter
//! type (the scenario-file format).
//!
//! Kinematic laws ([`KinematicController`]: tracking error -> velocity command `nu_c`, `nu_c'`):
//! - [`Backstepping`]: the paper's law, eq 7 (Kanayama et al.), with `L1` of eq 28;
//! - [`PurePursuit`]: the geometric baseline, steering toward a look-ahead point.
//!
//! Dynamic laws ([`DynamicController`]: velocity command -> wheel torques, all through the
//! NOMINAL `E0^-1` of eq 17):
//! - [`Smdc`]: sliding-mode control on the PI surface of eq 14, `sgn` (eq 22) or the `atan`
//!   boundary layer (eq 23);
//! - [`Asmdc`]: the paper's adaptive sliding-mode control, eqs 24-25 (optional leakage and
//!   dead zone against gain drift);
//! - [`SuperTwisting`]: a continuous second-order sliding mode on the same surface;
//! - [`ComputedTorque`]: feedback linearization with PI velocity feedback;
//! - [`TorqueQp`]: any [`SlidingLaw`] (SMDC, ASMDC) whose torque a box QP keeps within motor
//!   limits, with anti-windup;
//! - [`Passthrough`]: `u = nu_c`, for a velocity-input plant (kinematic studies).
//!
//! A [`Cascade`] of one of each is one [`CascadeController`]: the command feeds the torque law
//! at the same sample, both in one call (what the simulator steps, and a firmware loop too).
//!
//! ```
//! use wmr_controllers::*;
//! // The paper's robot at 1 kHz, and its ASMDC.
//! let setup = Setup {
//!     control_period: 1e-3,
//!     input: InputKind::Torque,
//!     nominal: Some(NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
//! };
//! let mut asmdc = Asmdc::PAPER.build(&setup)?;
//! let out = asmdc.control(&DynamicInput {
//!     t: 0.0,
//!     nu: Vec2::zeros(),
//!     command: VelocityCommand { nu_c: Vec2::new(0.2, 0.0), nu_c_dot: Vec2::zeros() },
//! });
//! assert_eq!(out.channels.names(), &["s1", "s2", "gamma1", "gamma2"]);
//! // A refused parameter names its field and the fix.
//! let bad = Asmdc { rho: [50.0, -1.0], ..Asmdc::PAPER };
//! let e = bad.build(&setup).unwrap_err();
//! assert!(e.to_string().starts_with("`rho[1]`: the adaptation gain rho of eq 24 must be > 0"));
//! # Ok::<(), BuildError>(())
//! ```

#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod asmdc;
mod backstepping;
pub mod box_qp;
mod cascade;
mod computed_torque;
mod controller;
mod input_kind;
pub mod error;
pub mod math;
mod passthrough;
mod pure_pursuit;
mod setup;
mod signal;
mod sliding;
mod smdc;
mod super_twisting;
mod torque_qp;

pub use asmdc::{Asmdc, AsmdcController};
pub use backstepping::{Backstepping, BacksteppingController};
pub use cascade::{Cascade, CascadeController, CascadeOutput};
pub use computed_torque::{ComputedTorque, ComputedTorqueController};
pub use controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState,
    KinematicController, KinematicInput, KinematicOutput, Stateful, MAX_CHANNELS,
};
pub use error::{BuildError, Field, PlantOffer, Rule};
pub use passthrough::{Passthrough, PassthroughController};
pub use pure_pursuit::{PurePursuit, PurePursuitController};
pub use input_kind::InputKind;
pub use setup::{NominalModel, Setup};
pub use signal::{wrap_angle, CurvePoint, Mat2, Pose, PoseError, RefSample, Vec2, VelocityCommand};
pub use sliding::{
    atan_switch, atan_switch_each, reciprocals, sgn, Desired, SlidingLaw, Switching,
};
pub use smdc::{Smdc, SmdcController};
pub use super_twisting::{SuperTwisting, SuperTwistingController};
pub use torque_qp::{Exact, InnerLaw, Motor, TorqueQp, TorqueQpController};
