//! The paper's sliding-mode torque laws as plug-ins: SMDC (eqs 22, 23) and ASMDC (eqs 24-25).

use wmr_controllers::{Asmdc, Smdc};

crate::law_plugin!(DynamicLaw -> DynamicController, Smdc, "smdc",
    "sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + K o(s)], o = sgn (eq 22) or atan (eq 23); channels s1, s2",
    "smdc" => Smdc::PAPER,
    "smdc_atan" => Smdc::PAPER_ATAN);

crate::law_plugin!(DynamicLaw -> DynamicController, Asmdc, "asmdc",
    "adaptive sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)], gamma_hat' = rho s o(s) (eqs 24-25); options sigma = [..] (leakage) and dead_zone = [..], off by default; channels s1, s2, gamma1, gamma2",
    "asmdc" => Asmdc::PAPER);
