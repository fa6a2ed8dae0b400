use crate::sliding::{atan_switch, validate_beta, Surface};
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
            surface: Surface::default(),
            gamma_hat: Vec2::from(gamma0),
        }
    }

    /// The current adaptive gains `gamma_hat`.
    pub fn gamma_hat(&self) -> Vec2 {
        self.gamma_hat
    }
}

#[typetag::serde(name = "asmdc")]
impl DynamicLaw for Asmdc {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let sl = self.surface.sliding(self.beta, input);
        let o = Vec2::new(
            atan_switch(sl.s[0], self.eps[0]),
            atan_switch(sl.s[1], self.eps[1]),
        );
        let gamma = self.gamma_hat;
        let u = self
            .surface
            .torque(self.beta, input, &sl.e_c, &gamma.component_mul(&o));
        self.surface.advance(&sl.e_c);
        let h = self.surface.period();
        self.gamma_hat += Vec2::new(self.rho[0] * sl.s[0] * o[0], self.rho[1] * sl.s[1] * o[1]) * h;
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        out.channels[..4].copy_from_slice(&[sl.s[0], sl.s[1], gamma[0], gamma[1]]);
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
        )
    }
}
