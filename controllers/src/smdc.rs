use crate::sliding::{validate_beta, Desired, SlidingLaw, Surface, Switching};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use wmr_core::error::{positive_each, ConfigError};
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, Setup, Vec2};

/// Sliding-mode dynamic control, eq 22 (`o = sgn`) or eq 23 (`o = (2/pi) atan(s/eps)`):
///
/// ```text
/// e_c = nu_c - nu,  s = e_c + beta int e_c,  tau = E0^-1 [nu_c' + beta e_c + K o(s)]
/// ```
///
/// `E0^-1` is the plant's NOMINAL model. State: `z = int e_c`, forward Euler per sample.
/// Channels: `s1`, `s2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Smdc {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Switching gain `K = diag(k[0], k[1])` (m/s^2, rad/s^2), > 0.
    pub k: [f64; 2],
    /// `o(s)`: `{ kind = "sgn" }` or `{ kind = "atan", eps = [..] }`.
    pub switching: Switching,
    #[serde(skip)]
    surface: Surface,
}

impl Default for Smdc {
    /// The paper's Fig. 3: beta = 5, K = diag(2, 2), `sgn`.
    fn default() -> Self {
        Self::new(5.0, [2.0, 2.0], Switching::Sgn)
    }
}

impl Smdc {
    pub fn new(beta: f64, k: [f64; 2], switching: Switching) -> Self {
        Self {
            beta,
            k,
            switching,
            surface: Surface::default(),
        }
    }
}

impl SlidingLaw for Smdc {
    #[inline]
    fn desired(&self, input: &DynamicInput) -> Desired {
        let sl = self.surface.sliding(self.beta, input);
        let o = self.switching.apply(&sl.s);
        let g_o = Vec2::new(self.k[0] * o[0], self.k[1] * o[1]);
        self.surface.desired(self.beta, input, &sl, o, &g_o)
    }

    #[inline]
    fn advance(&mut self, d: &Desired, adapt: bool) {
        if adapt {
            self.surface.advance(&d.e_c);
        }
    }

    fn channel_values(&self, d: &Desired) -> [f64; 4] {
        [d.s[0], d.s[1], 0.0, 0.0]
    }

    fn e0_inv(&self) -> &Matrix2<f64> {
        self.surface.e0_inv()
    }
}

#[typetag::serde(name = "smdc")]
impl DynamicLaw for Smdc {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let d = self.desired(input);
        let u = self.surface.e0_inv() * d.a;
        self.advance(&d, true);
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        out.channels[..2].copy_from_slice(d.s.as_slice());
        out
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        self.surface.prepare(setup, "smdc")
    }

    fn channels(&self) -> &'static [&'static str] {
        &["s1", "s2"]
    }

    fn reset(&mut self) {
        self.surface.reset();
    }

    fn validate(&self) -> Result<(), ConfigError> {
        validate_beta(self.beta)?;
        positive_each("k", &self.k, "the switching gain K of eq 22")?;
        self.switching.validate().map_err(|e| e.within("switching"))
    }
}
