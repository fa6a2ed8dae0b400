use crate::sliding::Surface;
use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative_each, positive_each, ConfigError};
use wmr_core::{DynamicInput, DynamicLaw, DynamicOutput, Setup, Vec2};

/// Computed-torque control with PI velocity feedback, the classic baseline:
///
/// ```text
/// e_c = nu_c - nu,  tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c)
/// ```
///
/// On the nominal plant the velocity error obeys `e_c'' + Kp e_c' + Ki e_c = 0` per channel:
/// exponentially stable for `Kp > 0`, `Ki >= 0`. Against a model error or a disturbance it
/// has no switching term: the integral removes constant offsets, not oscillating ones.
/// State: `int e_c`, forward Euler per sample. Channels: `ec1`, `ec2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComputedTorque {
    /// Proportional gain per channel (1/s), > 0.
    pub kp: [f64; 2],
    /// Integral gain per channel (1/s^2), >= 0.
    pub ki: [f64; 2],
    #[serde(skip)]
    surface: Surface,
}

impl Default for ComputedTorque {
    /// `Kp = 10`, `Ki = 25`: a critically damped velocity loop (double pole at -5 1/s).
    fn default() -> Self {
        Self::new([10.0; 2], [25.0; 2])
    }
}

impl ComputedTorque {
    pub fn new(kp: [f64; 2], ki: [f64; 2]) -> Self {
        Self {
            kp,
            ki,
            surface: Surface::default(),
        }
    }
}

#[typetag::serde(name = "computed_torque")]
impl DynamicLaw for ComputedTorque {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let e_c = input.command.nu_c - input.nu;
        let z = self.surface.z();
        let a = input.command.nu_c_dot
            + Vec2::new(
                self.kp[0] * e_c[0] + self.ki[0] * z[0],
                self.kp[1] * e_c[1] + self.ki[1] * z[1],
            );
        let u = self.surface.e0_inv() * a;
        self.surface.advance(&e_c);
        let mut out = DynamicOutput {
            u,
            ..Default::default()
        };
        out.channels[..2].copy_from_slice(e_c.as_slice());
        out
    }

    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        self.surface.prepare(setup, "computed_torque")
    }

    fn channels(&self) -> &'static [&'static str] {
        &["ec1", "ec2"]
    }

    fn reset(&mut self) {
        self.surface.reset();
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive_each(
            "kp",
            &self.kp,
            "the proportional gain Kp (stability needs Kp > 0)",
        )?;
        non_negative_each(
            "ki",
            &self.ki,
            "the integral gain Ki (stability needs Ki >= 0)",
        )
    }
}
