use crate::sliding::{atan_switch, validate_beta, Desired, SlidingLaw, Surface};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative_each, positive_each, ConfigError};
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, Setup, Vec2};

/// Adaptive sliding-mode dynamic control, eqs 24-25:
///
/// ```text
/// e_c = nu_c - nu,  s = e_c + beta int e_c,  o_i = (2/pi) atan(s_i / eps_i)
/// tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)]      (eq 25, elementwise product)
/// gamma_hat_i' = rho_i s_i o_i                          (eq 24, never decreasing)
/// ```
///
/// `E0^-1` is the plant's NOMINAL model. State: `z = int e_c` and `gamma_hat`, both advanced
/// by forward Euler after the torque of the sample is computed. Channels: `s1`, `s2`,
/// `gamma1`, `gamma2` (the `gamma_hat` used at the sample, before its update).
///
/// Against gain drift (eq 24 only ever increases `gamma_hat`, so noise or a persistent
/// disturbance makes it grow without bound), two standard options, both off by default so
/// that the paper's law is unchanged:
/// - leakage (sigma-modification): `gamma_hat_i' = rho_i s_i o_i - sigma_i gamma_hat_i`,
///   which bounds `gamma_hat` at the cost of a residual error;
/// - dead zone: no adaptation while `|s_i| <= dead_zone_i`, so that noise inside the band
///   does not pump the gain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Asmdc {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Boundary-layer width `eps_i` of `o(s, eps)`, > 0.
    pub eps: [f64; 2],
    /// Adaptation gain `rho_i` of eq 24, > 0.
    pub rho: [f64; 2],
    /// `gamma_hat(0)`, >= 0.
    pub gamma0: [f64; 2],
    /// Leakage rate `sigma_i` (1/s), >= 0; 0 (the paper) disables it.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub sigma: [f64; 2],
    /// Dead-zone half-width on `|s_i|`, >= 0; 0 (the paper) disables it.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub dead_zone: [f64; 2],
    #[serde(skip)]
    surface: Surface,
    #[serde(skip)]
    gamma_hat: Vec2,
}

impl Default for Asmdc {
    /// The paper's Fig. 4 as pinned by MODEL.md: beta = 5, eps = 0.05, rho = 50, gamma(0) = 0.
    fn default() -> Self {
        Self::new(5.0, [0.05, 0.05], [50.0, 50.0], [0.0, 0.0])
    }
}

impl Asmdc {
    pub fn new(beta: f64, eps: [f64; 2], rho: [f64; 2], gamma0: [f64; 2]) -> Self {
        Self {
            beta,
            eps,
            rho,
            gamma0,
            sigma: [0.0; 2],
            dead_zone: [0.0; 2],
            surface: Surface::default(),
            gamma_hat: Vec2::from(gamma0),
        }
    }

    /// The current adaptive gains `gamma_hat`.
    pub fn gamma_hat(&self) -> Vec2 {
        self.gamma_hat
    }
}

fn is_zero(v: &[f64; 2]) -> bool {
    *v == [0.0; 2]
}

impl SlidingLaw for Asmdc {
    #[inline]
    fn desired(&self, input: &DynamicInput) -> Desired {
        let sl = self.surface.sliding(self.beta, input);
        let o = Vec2::new(
            atan_switch(sl.s[0], self.eps[0]),
            atan_switch(sl.s[1], self.eps[1]),
        );
        self.surface
            .desired(self.beta, input, &sl, o, &self.gamma_hat.component_mul(&o))
    }

    #[inline]
    fn advance(&mut self, d: &Desired, adapt: bool) {
        if !adapt {
            return;
        }
        self.surface.advance(&d.e_c);
        let h = self.surface.period();
        for i in 0..2 {
            if d.s[i].abs() > self.dead_zone[i] {
                self.gamma_hat[i] += self.rho[i] * d.s[i] * d.o[i] * h;
            }
            if self.sigma[i] != 0.0 {
                self.gamma_hat[i] -= self.sigma[i] * self.gamma_hat[i] * h;
            }
        }
    }

    fn channel_values(&self, d: &Desired) -> [f64; 4] {
        [d.s[0], d.s[1], self.gamma_hat[0], self.gamma_hat[1]]
    }

    fn e0_inv(&self) -> &Matrix2<f64> {
        self.surface.e0_inv()
    }
}

#[typetag::serde(name = "asmdc")]
impl DynamicLaw for Asmdc {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let d = self.desired(input);
        let u = self.surface.e0_inv() * d.a;
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        out.channels[..4].copy_from_slice(&self.channel_values(&d));
        self.advance(&d, true);
        out
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        self.surface.prepare(setup, "asmdc")?;
        self.reset();
        Ok(())
    }

    fn channels(&self) -> &'static [&'static str] {
        &["s1", "s2", "gamma1", "gamma2"]
    }

    fn reset(&mut self) {
        self.surface.reset();
        self.gamma_hat = Vec2::from(self.gamma0);
    }

    fn validate(&self) -> Result<(), ConfigError> {
        validate_beta(self.beta)?;
        positive_each("eps", &self.eps, "the boundary-layer width eps of eq 23")?;
        positive_each("rho", &self.rho, "the adaptation gain rho of eq 24")?;
        non_negative_each(
            "gamma0",
            &self.gamma0,
            "the initial adaptive gain gamma_hat(0)",
        )?;
        non_negative_each("sigma", &self.sigma, "the leakage rate sigma (1/s)")?;
        non_negative_each(
            "dead_zone",
            &self.dead_zone,
            "the dead-zone half-width on |s|",
        )
    }
}
