//! # wmr-controllers
//!
//! Control laws for `wmr`, as in Koubaa et al. (2015):
//!
//! - kinematic: [`Backstepping`] (eq 7), with its closed-form command derivative and the
//!   Lyapunov value `L1` of eq 28;
//! - dynamic: [`Smdc`] (eq 22 with `sgn`, eq 23 with the `atan` boundary layer) and [`Asmdc`]
//!   (eqs 24-25), both on the PI sliding surface of eq 14 with the NOMINAL model's `E0^-1`;
//!   [`Passthrough`] hands the velocity command to a velocity-input plant (kinematic studies).

mod asmdc;
mod backstepping;
pub mod box_qp;
mod clarabel_qp;
mod computed_torque;
pub mod mpc;
mod passthrough;
mod pure_pursuit;
mod sliding;
mod smdc;
mod super_twisting;
mod torque_qp;
mod workspace;

pub use asmdc::Asmdc;
pub use backstepping::Backstepping;
pub use clarabel_qp::ClarabelBoxQp;
pub use computed_torque::ComputedTorque;
pub use mpc::LtvMpc;
pub use passthrough::Passthrough;
pub use pure_pursuit::PurePursuit;
pub use sliding::{atan_switch, sgn, Desired, SlidingLaw, Switching};
pub use smdc::Smdc;
pub use super_twisting::SuperTwisting;
pub use torque_qp::{Inner, Motor, QpSolver, TorqueQp};

wmr_core::register_plugin!(KinematicLaw, Backstepping, "backstepping v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3 (eq 7); channel L1 (eq 28)");
wmr_core::register_plugin!(KinematicLaw, PurePursuit, "pure pursuit: w_c = v_c kappa toward a goal L ahead of the reference, v_c = v_r cos e3 + k_s e1; closed-form derivative; channel kappa");
wmr_core::register_plugin!(KinematicLaw, LtvMpc, "LTV model-predictive control of the tracking error (Klancar and Skrjanc 2007): horizon N, weights Q, R, bounds on v, w and their rates; condensed with faer, solved by clarabel; channel mpc_fallback");
wmr_core::register_plugin!(DynamicLaw, Smdc, "sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + K o(s)], o = sgn (eq 22) or atan (eq 23); channels s1, s2");
wmr_core::register_plugin!(DynamicLaw, Asmdc, "adaptive sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)], gamma_hat' = rho s o(s) (eqs 24-25); options sigma = [..] (leakage) and dead_zone = [..], off by default; channels s1, s2, gamma1, gamma2");
wmr_core::register_plugin!(DynamicLaw, ComputedTorque, "computed torque tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c), the classic baseline; channels ec1, ec2");
wmr_core::register_plugin!(DynamicLaw, SuperTwisting, "super-twisting tau = E0^-1 [nu_c' + beta e_c + k1 |s|^1/2 sgn s + v], v' = k2 sgn s: continuous second-order sliding mode; channels s1, s2");
wmr_core::register_plugin!(DynamicLaw, TorqueQp, "torque-limited law: min ||E0 tau - a_des||_W^2 + lambda ||tau||^2 s.t. |tau_i| <= limit, a_des of an inner SMDC or ASMDC; exact or clarabel solver, anti-windup by freezing; channels of the inner law + saturated");
wmr_core::register_plugin!(
    DynamicLaw,
    Passthrough,
    "u = nu_c for a velocity-input plant (perfect velocity tracking)"
);
