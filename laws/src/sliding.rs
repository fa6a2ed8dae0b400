//! The paper's sliding-mode torque laws as plug-ins: SMDC (eqs 22, 23) and ASMDC (eqs 24-25).

use wmr_controllers::{Asmdc, Smdc};

crate::law_plugin!(DynamicLaw -> DynamicController, Smdc, "smdc",
    "sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + K o(s)], o = sgn (eq 22) or atan (eq 23); channels s1, s2",
    "smdc" => Smdc::PAPER; tune ["k": log(0.5, 20.0), "beta": log(0.5, 50.0)],
    "smdc_atan" => Smdc::PAPER_ATAN;
        tune ["k": log(0.5, 20.0), "beta": log(0.5, 50.0), "switching.eps": log(0.005, 1.0)]);

crate::law_plugin!(DynamicLaw -> DynamicController, Asmdc, "asmdc",
    "adaptive sliding-mode torque law tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)], gamma_hat' = rho s o(s) (eqs 24-25); options sigma = [..] (leakage) and dead_zone = [..], off by default; channels s1, s2, gamma1, gamma2",
    "asmdc" => Asmdc::PAPER; tune ["beta": log(0.5, 50.0), "eps": log(0.005, 1.0), "rho": log(1.0, 500.0)]);
