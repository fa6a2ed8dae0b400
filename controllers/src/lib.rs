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
mod passthrough;
mod sliding;
mod smdc;

pub use asmdc::Asmdc;
pub use backstepping::Backstepping;
pub use passthrough::Passthrough;
pub use sliding::{atan_switch, sgn, Switching};
pub use smdc::Smdc;

wmr_core::register_plugin!(KinematicLaw, Backstepping, "backstepping v_c = v_r cos e3 + k1 e1, w_c = w_r + k2 v_r e2 + k3 v_r sin e3 (eq 7); channel L1 (eq 28)");
wmr_core::register_plugin!(DynamicLaw, Smdc, "sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + K o(s)], o = sgn (eq 22) or atan (eq 23); channels s1, s2");
wmr_core::register_plugin!(DynamicLaw, Asmdc, "adaptive sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)], gamma_hat' = rho s o(s) (eqs 24-25); channels s1, s2, gamma1, gamma2");
wmr_core::register_plugin!(
    DynamicLaw,
    Passthrough,
    "u = nu_c for a velocity-input plant (perfect velocity tracking)"
);
