//! Sliding-mode dynamic control, eqs 22 and 23.

use crate::controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState, Stateful,
};
use crate::error::{positive_each, BuildError};
use crate::setup::Setup;
use crate::signal::{Mat2, Vec2};
use crate::sliding::{check_beta, Desired, SlidingLaw, Surface, Switch, Switching};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of sliding-mode dynamic control, eq 22 (`o = sgn`) or eq 23
/// (`o = (2/pi) atan(s/eps)`):
///
/// ```text
/// e_c = nu_c - nu,  s = e_c + beta int e_c,  tau = E0^-1 [nu_c' + beta e_c + K o(s)]
/// ```
///
/// `E0^-1` is the plant's NOMINAL model. `K` must dominate the lumped uncertainty (model
/// error and disturbance) reaching `nu'`, which is unknown and so cannot be checked here.
/// State: `z = int e_c`, forward Euler per sample. Channels: `s1`, `s2`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Smdc {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Switching gain `K = diag(k[0], k[1])` (m/s^2, rad/s^2), > 0.
    pub k: [f64; 2],
    /// `o(s)`: `{ kind = "sgn" }` or `{ kind = "atan", eps = [..] }`.
    pub switching: Switching,
}

impl Smdc {
    /// The paper's Fig. 3: beta = 5, K = diag(2, 2), `sgn`.
    pub const PAPER: Self = Self {
        beta: 5.0,
        k: [2.0, 2.0],
        switching: Switching::Sgn,
    };

    /// The paper's SMDC with the boundary layer of eq 23, eps = 0.05 per channel.
    pub const PAPER_ATAN: Self = Self {
        beta: 5.0,
        k: [2.0, 2.0],
        switching: Switching::Atan { eps: [0.05, 0.05] },
    };

    /// Checks every parameter; the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        check_beta(self.beta)?;
        positive_each("k", &self.k, "the switching gain K of eq 22")?;
        self.switching.check()
    }
}

impl Default for Smdc {
    fn default() -> Self {
        Self::PAPER
    }
}

impl Build for Smdc {
    type Controller = SmdcController;

    fn build(&self, setup: &Setup) -> Result<SmdcController, BuildError> {
        self.check()?;
        Ok(SmdcController {
            params: *self,
            switch: self.switching.build(),
            surface: Surface::new(setup, "smdc")?,
        })
    }
}

/// The running SMDC: its parameters and the integral `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmdcController {
    params: Smdc,
    /// `params.switching` as it runs (`1 / eps` precomputed).
    switch: Switch,
    surface: Surface,
}

const CHANNELS: [&str; 2] = ["s1", "s2"];

impl SlidingLaw for SmdcController {
    #[inline]
    fn desired(&self, input: &DynamicInput) -> Desired {
        let p = &self.params;
        let sl = self.surface.sliding(p.beta, input);
        let o = self.switch.apply(&sl.s);
        let g_o = Vec2::new(p.k[0] * o[0], p.k[1] * o[1]);
        self.surface.desired(p.beta, input, &sl, o, &g_o)
    }

    #[inline]
    fn advance(&mut self, d: &Desired, adapt: bool) {
        if adapt {
            self.surface.advance(&d.e_c);
        }
    }

    fn e0_inv(&self) -> &Mat2 {
        self.surface.e0_inv()
    }

    #[inline]
    fn limited_channels(&self, d: &Desired, saturated: f64) -> Channels {
        Channels::new(&["s1", "s2", "saturated"], [d.s[0], d.s[1], saturated])
    }
}

impl DynamicController for SmdcController {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let d = self.desired(input);
        let u = self.surface.e0_inv() * d.a;
        self.advance(&d, true);
        DynamicOutput {
            u,
            channels: Channels::new(&CHANNELS, [d.s[0], d.s[1]]),
        }
    }
}

impl Stateful for SmdcController {
    #[inline]
    fn state(&self) -> DynamicState {
        [self.surface.z(), Vec2::zeros()]
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        self.surface.set_z(s[0]);
    }
}
