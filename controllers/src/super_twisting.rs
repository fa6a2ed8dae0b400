use crate::sliding::{sgn, validate_beta, Surface};
use serde::{Deserialize, Serialize};
use wmr_core::error::{positive_each, ConfigError};
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, Setup, Vec2};

/// Super-twisting (second-order sliding-mode) control on the PI surface of eq 14:
///
/// ```text
/// e_c = nu_c - nu,  s = e_c + beta int e_c
/// tau = E0^-1 [nu_c' + beta e_c + k1 |s|^(1/2) sgn(s) + v],   v' = k2 sgn(s)
/// ```
///
/// With the lumped uncertainty `Delta` (model error and disturbance, `nu' = E0 tau + Delta`)
/// this gives per channel `s' = -k1 |s|^(1/2) sgn(s) + w - Delta`, `w' = -k2 sgn(s)` with
/// `w = -v`: the super-twisting algorithm, whose torque is continuous (the discontinuity is
/// integrated) and which reaches `s = s' = 0` in finite time when `|Delta'| <= L` and, e.g.,
/// `k2 > L`, `k1 > sqrt(k2)` (a common choice is `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L`; Levant
/// 1993, Moreno and Osorio 2012). Under sampling at `h`, `|s|` settles at O(h^2).
///
/// State: `int e_c` and `v`, forward Euler per sample. Channels: `s1`, `s2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuperTwisting {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Gain `k1` of the square-root term per channel, > 0.
    pub k1: [f64; 2],
    /// Gain `k2` of the integrated sign per channel, > 0.
    pub k2: [f64; 2],
    #[serde(skip)]
    surface: Surface,
    #[serde(skip)]
    v: Vec2,
}

impl Default for SuperTwisting {
    /// `beta = 5`, and `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` for `L = 40`: the paper's
    /// disturbance has `|delta'| = 6`, and the 50% mass and inertia error of its plant adds a
    /// `(E - E0) tau` term whose rate the measured runs put well under 40.
    fn default() -> Self {
        let l: f64 = 40.0;
        Self::new(5.0, [1.5 * l.sqrt(); 2], [1.1 * l; 2])
    }
}

impl SuperTwisting {
    pub fn new(beta: f64, k1: [f64; 2], k2: [f64; 2]) -> Self {
        Self {
            beta,
            k1,
            k2,
            surface: Surface::default(),
            v: Vec2::zeros(),
        }
    }
}

#[typetag::serde(name = "super_twisting")]
impl DynamicLaw for SuperTwisting {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let sl = self.surface.sliding(self.beta, input);
        let (s, v) = (sl.s, self.v);
        let twist = Vec2::new(
            self.k1[0] * s[0].abs().sqrt() * sgn(s[0]) + v[0],
            self.k1[1] * s[1].abs().sqrt() * sgn(s[1]) + v[1],
        );
        let u = self.surface.e0_inv() * (input.command.nu_c_dot + sl.e_c * self.beta + twist);
        self.surface.advance(&sl.e_c);
        let h = self.surface.period();
        self.v += Vec2::new(self.k2[0] * sgn(s[0]), self.k2[1] * sgn(s[1])) * h;
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        out.channels[..2].copy_from_slice(s.as_slice());
        out
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        self.surface.prepare(setup, "super_twisting")?;
        self.reset();
        Ok(())
    }

    fn channels(&self) -> &'static [&'static str] {
        &["s1", "s2"]
    }

    fn reset(&mut self) {
        self.surface.reset();
        self.v = Vec2::zeros();
    }

    fn validate(&self) -> Result<(), ConfigError> {
        validate_beta(self.beta)?;
        positive_each("k1", &self.k1, "the super-twisting gain k1")?;
        positive_each("k2", &self.k2, "the super-twisting gain k2")?;
        for i in 0..2 {
            if self.k1[i] <= self.k2[i].sqrt() {
                return Err(ConfigError::new(
                    format!("k1[{i}]"),
                    format!(
                        "the super-twisting condition k1 > sqrt(k2) fails: k1 = {}, sqrt(k2) = {:.4}; raise k1 or lower k2",
                        self.k1[i],
                        self.k2[i].sqrt()
                    ),
                ));
            }
        }
        Ok(())
    }
}
