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
//! Estimators ([`Estimator`]: the sensors' [`Measurements`] -> the [`Estimate`] of the pose and
//! `nu` the laws see), in [`estimate`]:
//! - [`Perfect`]: the full-state measurement passed through;
//! - [`Odometry`]: dead reckoning from encoder increments (exact arcs), heading optionally from
//!   the gyro;
//! - [`Ekf`]: an extended Kalman filter over pose, velocity and gyro bias fusing encoders, gyro
//!   and late pose fixes (re-propagated from a fixed history).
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
pub mod error;
pub mod estimate;
mod input_kind;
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
pub use estimate::{
    Ekf, EkfEstimator, Estimate, Estimator, Geometry, Measurements, Odometry, OdometryEstimator,
    Perfect, PerfectEstimator, PoseFix,
};
pub use input_kind::InputKind;
pub use passthrough::{Passthrough, PassthroughController};
pub use pure_pursuit::{PurePursuit, PurePursuitController};
pub use setup::{NominalModel, Setup};
pub use signal::{wrap_angle, CurvePoint, Mat2, Pose, PoseError, RefSample, Vec2, VelocityCommand};
pub use sliding::{
    atan_switch, atan_switch_each, reciprocals, sgn, Desired, SlidingLaw, Switching,
};
pub use smdc::{Smdc, SmdcController};
pub use super_twisting::{SuperTwisting, SuperTwistingController};
pub use torque_qp::{Exact, InnerLaw, Motor, TorqueQp, TorqueQpController};

// The one list of the built-in laws of this crate, as an X-macro. The plug-in registrations
// of `wmr-laws` (typetag tag, catalog entry with its examples and tunable ranges), its fusion
// table, and the C ABI of `wmr-capi` (one constructor per law, the handles' dispatch, the
// header's prototypes) are generated from it, and tests check the catalog and the C header
// against it. Adding a law: its file, its `mod` and `pub use` above, its entry here (see
// CONTRIBUTING.md).

/// Calls `$then! { kinematic { .. } dynamic { .. } }` with one entry per built-in law:
///
/// ```text
/// "tag": Params, plugin, c { CStruct, wmr_tag_new, "what the constructor creates" },
///     "catalog summary", { "example" => expr; tune ["path": log(low, high), ..], .. };
/// ```
///
/// - `"tag"`: the law's `type` in a scenario file, its catalog name and its C name;
/// - `Params`: its parameter type in this crate (it [`Build`](crate::Build)s the controller);
/// - `plugin`: `built` when `wmr-laws`' plug-in is `Law<Params>` building `Params`' own
///   controller (registered and fused from this list), `own` when `wmr-laws` has its own
///   configuration (the torque QP: inner law by tag, std-side solver);
/// - `c { .. }`: the C parameter struct of `wmr-capi` and the constructor, or `c {}` for a law
///   without a C handle (the passthrough drives velocity plants, which the C ABI has none of);
///   `c { WmrFooParams: repr(C), wmr_foo_new, ".." }` exposes a `#[repr(C)]` parameter type
///   of plain `f64` and `[f64; 2]` fields directly, under that C name (no mirror in
///   `wmr-capi`: the header declares the type as its file here writes it);
/// - the summary and the examples (with their tunable ranges) of the catalog, as
///   `wmr_core::register_plugin!` takes them; the examples are expressions of `wmr-laws`
///   (where `TorqueQp` is its configuration), each wrapped in `Law(..)` there.
#[macro_export]
macro_rules! builtin_laws {
    ($then:ident) => {
        $then! {
            kinematic {
                "backstepping": $crate::Backstepping, built,
                    c { WmrBacksteppingParams, wmr_backstepping_new,
                        "a backstepping kinematic controller (eq 7)" },
                    "backstepping v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3 (eq 7); channel L1 (eq 28)",
                    { "backstepping" => Backstepping::PAPER };
                "pure_pursuit": $crate::PurePursuit, built,
                    c { WmrPurePursuitParams, wmr_pure_pursuit_new,
                        "a pure-pursuit kinematic controller" },
                    "pure pursuit: w_c = v_c kappa toward a goal L ahead of the reference, v_c = v_r cos e3 + k_s e1; closed-form derivative; channel kappa",
                    { "pure_pursuit" => PurePursuit::default() };
            }
            dynamic {
                "smdc": $crate::Smdc, built,
                    c { WmrSmdcParams, wmr_smdc_new,
                        "a sliding-mode dynamic controller (SMDC, eq 22 or 23)" },
                    "sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + K o(s)], o = sgn (eq 22) or atan (eq 23); channels s1, s2",
                    { "smdc" => Smdc::PAPER; tune ["k": log(0.5, 20.0), "beta": log(0.5, 50.0)],
                      "smdc_atan" => Smdc::PAPER_ATAN;
                        tune ["k": log(0.5, 20.0), "beta": log(0.5, 50.0), "switching.eps": log(0.005, 1.0)] };
                "asmdc": $crate::Asmdc, built,
                    c { WmrAsmdcParams, wmr_asmdc_new,
                        "an adaptive sliding-mode dynamic controller (ASMDC, eqs 24-25)" },
                    "adaptive sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)], gamma_hat' = rho s o(s) (eqs 24-25); options sigma = [..] (leakage) and dead_zone = [..], off by default; channels s1, s2, gamma1, gamma2",
                    { "asmdc" => Asmdc::PAPER; tune ["beta": log(0.5, 50.0), "eps": log(0.005, 1.0), "rho": log(1.0, 500.0)] };
                "super_twisting": $crate::SuperTwisting, built,
                    c { WmrSuperTwistingParams, wmr_super_twisting_new,
                        "a super-twisting dynamic controller" },
                    "super-twisting tau = E0^-1 [nu_c' + beta e_c + k1 |s|^1/2 sgn s + v], v' = k2 sgn s: continuous second-order sliding mode; channels s1, s2",
                    { "super_twisting" => SuperTwisting::default();
                        tune ["beta": log(0.5, 50.0), "k1": log(9.0, 60.0), "k2": log(1.0, 80.0)] };
                "computed_torque": $crate::ComputedTorque, built,
                    c { WmrComputedTorqueParams, wmr_computed_torque_new,
                        "a computed-torque dynamic controller" },
                    "computed torque tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c), the classic baseline; channels ec1, ec2",
                    { "computed_torque" => ComputedTorque::default();
                        tune ["kp": log(1.0, 100.0), "ki": log(0.1, 1000.0)] };
                "torque_qp": $crate::TorqueQp, own,
                    c { WmrTorqueQpParams, wmr_torque_qp_new,
                        "a torque-limited sliding controller (an SMDC or ASMDC shaped by the exact box QP)" },
                    "torque-limited law: min ||E0 tau - a_des||_W^2 + lambda ||tau||^2 s.t. |tau_i| <= limit, a_des of an inner SMDC or ASMDC; exact or clarabel solver, anti-windup by freezing; channels of the inner law + saturated",
                    { "torque_qp" => TorqueQp::default();
                        tune ["law.beta": log(0.5, 50.0), "law.eps": log(0.005, 1.0), "law.rho": log(1.0, 500.0)] };
                "passthrough": $crate::Passthrough, built,
                    c {},
                    "u = nu_c for a velocity-input plant (perfect velocity tracking)",
                    { "passthrough" => Passthrough {} };
            }
        }
    };
}
