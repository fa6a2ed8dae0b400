//! Adaptive sliding-mode dynamic control, eqs 24-25: the paper's proposal.

use crate::controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState, Stateful,
};
use crate::error::{non_negative_each, positive_each, BuildError};
use crate::setup::Setup;
use crate::signal::{Mat2, Vec2};
use crate::sliding::{atan_switch_each, check_beta, reciprocals, Desired, SlidingLaw, Surface};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of adaptive sliding-mode dynamic control, eqs 24-25:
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
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct Asmdc {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Boundary-layer width `eps_i` of `o(s, eps)` (m/s, rad/s), > 0.
    pub eps: [f64; 2],
    /// Adaptation gain `rho_i` of eq 24, > 0.
    pub rho: [f64; 2],
    /// `gamma_hat(0)` (m/s^2, rad/s^2), >= 0.
    pub gamma0: [f64; 2],
    /// Leakage rate `sigma_i` (1/s), >= 0; 0 (the paper) disables it.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub sigma: [f64; 2],
    /// Dead-zone half-width on `|s_i|`, >= 0; 0 (the paper) disables it.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub dead_zone: [f64; 2],
}

#[cfg(feature = "serde")]
fn is_zero(v: &[f64; 2]) -> bool {
    *v == [0.0; 2]
}

impl Asmdc {
    /// The paper's Fig. 4: beta = 5, eps = 0.05, rho = 50, gamma_hat(0) = 0, no leakage, no
    /// dead zone.
    pub const PAPER: Self = Self {
        beta: 5.0,
        eps: [0.05, 0.05],
        rho: [50.0, 50.0],
        gamma0: [0.0, 0.0],
        sigma: [0.0, 0.0],
        dead_zone: [0.0, 0.0],
    };

    /// Checks every parameter; the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        check_beta(self.beta)?;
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

impl Default for Asmdc {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Build for Asmdc {
    type Controller = AsmdcController;

    fn build(&self, setup: &Setup) -> Result<AsmdcController, BuildError> {
        self.check()?;
        Ok(AsmdcController {
            params: *self,
            inv_eps: reciprocals(&self.eps),
            surface: Surface::new(setup, "asmdc")?,
            gamma_hat: Vec2::from(self.gamma0),
        })
    }
}

/// The running ASMDC: its parameters, the integral `z` and the adaptive gains `gamma_hat`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AsmdcController {
    params: Asmdc,
    /// `1 / eps`, per channel.
    inv_eps: [f64; 2],
    surface: Surface,
    gamma_hat: Vec2,
}

impl AsmdcController {
    /// The current adaptive gains `gamma_hat`.
    pub fn gamma_hat(&self) -> Vec2 {
        self.gamma_hat
    }
}

const CHANNELS: [&str; 4] = ["s1", "s2", "gamma1", "gamma2"];

impl SlidingLaw for AsmdcController {
    #[inline]
    fn desired(&self, input: &DynamicInput) -> Desired {
        let p = &self.params;
        let sl = self.surface.sliding(p.beta, input);
        let o = atan_switch_each(&sl.s, &self.inv_eps);
        self.surface
            .desired(p.beta, input, &sl, o, &self.gamma_hat.component_mul(&o))
    }

    #[inline]
    fn advance(&mut self, d: &Desired, adapt: bool) {
        if !adapt {
            return;
        }
        self.surface.advance(&d.e_c);
        let (p, h) = (&self.params, self.surface.period());
        for i in 0..2 {
            if d.s[i].abs() > p.dead_zone[i] {
                self.gamma_hat[i] += p.rho[i] * d.s[i] * d.o[i] * h;
            }
            if p.sigma[i] != 0.0 {
                self.gamma_hat[i] -= p.sigma[i] * self.gamma_hat[i] * h;
            }
        }
    }

    fn e0_inv(&self) -> &Mat2 {
        self.surface.e0_inv()
    }

    #[inline]
    fn limited_channels(&self, d: &Desired, saturated: f64) -> Channels {
        let g = self.gamma_hat;
        Channels::new(
            &["s1", "s2", "gamma1", "gamma2", "saturated"],
            [d.s[0], d.s[1], g[0], g[1], saturated],
        )
    }
}

impl DynamicController for AsmdcController {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let d = self.desired(input);
        let u = self.surface.e0_inv() * d.a;
        let g = self.gamma_hat;
        self.advance(&d, true);
        DynamicOutput {
            u,
            channels: Channels::new(&CHANNELS, [d.s[0], d.s[1], g[0], g[1]]),
        }
    }
}

impl Stateful for AsmdcController {
    #[inline]
    fn state(&self) -> DynamicState {
        [self.surface.z(), self.gamma_hat]
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        self.surface.set_z(s[0]);
        self.gamma_hat = s[1];
    }
}
