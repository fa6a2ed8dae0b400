//! Super-twisting (second-order sliding-mode) control on the PI surface of eq 14.

use crate::controller::{
    Build, Channels, DynamicController, DynamicInput, DynamicOutput, DynamicState, Stateful,
};
use crate::error::{positive_each, BuildError, Field, Rule};
use crate::math;
use crate::setup::Setup;
use crate::signal::Vec2;
use crate::sliding::{check_beta, sgn, Surface};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of super-twisting control:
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
/// 1993, Moreno and Osorio 2012). `k1 > sqrt(k2)` is checked; `k2 > L` depends on the
/// unknown bound `L`. Under sampling at `h`, `|s|` settles at O(h^2).
///
/// State: `int e_c` and `v`, forward Euler per sample. Channels: `s1`, `s2`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
#[repr(C)]
pub struct SuperTwisting {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Gain `k1` of the square-root term per channel, > sqrt(k2).
    pub k1: [f64; 2],
    /// Gain `k2` of the integrated sign per channel, > 0.
    pub k2: [f64; 2],
}

impl Default for SuperTwisting {
    /// `beta = 5`, and `k1 = 1.5 sqrt(L)`, `k2 = 1.1 L` for `L = 40`: the paper's
    /// disturbance has `|delta'| = 6`, and the 50% mass and inertia error of its plant adds a
    /// `(E - E0) tau` term whose rate the measured runs put well under 40.
    fn default() -> Self {
        let l: f64 = 40.0;
        let k1 = 1.5 * math::sqrt(l);
        Self {
            beta: 5.0,
            k1: [k1; 2],
            k2: [1.1 * l; 2],
        }
    }
}

impl Build for SuperTwisting {
    type Controller = SuperTwistingController;

    fn build(&self, setup: &Setup) -> Result<SuperTwistingController, BuildError> {
        check_beta(self.beta)?;
        positive_each("k1", &self.k1, "the super-twisting gain k1")?;
        positive_each("k2", &self.k2, "the super-twisting gain k2")?;
        for i in 0..2 {
            let bound = math::sqrt(self.k2[i]);
            if self.k1[i] <= bound {
                return Err(BuildError::Parameter {
                    field: Field::element("k1", i),
                    rule: Rule::Exceeds {
                        condition: "k1 > sqrt(k2) of the super-twisting algorithm",
                        value: self.k1[i],
                        bound,
                        fix: "raise k1 or lower k2",
                    },
                });
            }
        }
        Ok(SuperTwistingController {
            params: *self,
            surface: Surface::new(setup, "super_twisting")?,
            v: Vec2::zeros(),
        })
    }
}

/// The running super-twisting law: its parameters, `int e_c` and the integrated sign `v`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SuperTwistingController {
    params: SuperTwisting,
    surface: Surface,
    v: Vec2,
}

const CHANNELS: [&str; 2] = ["s1", "s2"];

impl DynamicController for SuperTwistingController {
    // Always inlined: in a `Cascade` the command then stays in registers (see there).
    #[inline(always)]
    fn control(&mut self, input: &DynamicInput) -> DynamicOutput {
        let p = &self.params;
        let sl = self.surface.sliding(p.beta, input);
        let (s, v) = (sl.s, self.v);
        let twist = Vec2::new(
            p.k1[0] * math::sqrt(s[0].abs()) * sgn(s[0]) + v[0],
            p.k1[1] * math::sqrt(s[1].abs()) * sgn(s[1]) + v[1],
        );
        let u = self.surface.e0_inv() * (input.command.nu_c_dot + sl.e_c * p.beta + twist);
        let h = self.surface.period();
        self.v += Vec2::new(p.k2[0] * sgn(s[0]), p.k2[1] * sgn(s[1])) * h;
        self.surface.advance(&sl.e_c);
        DynamicOutput {
            u,
            channels: Channels::new(&CHANNELS, [s[0], s[1]]),
        }
    }
}

impl Stateful for SuperTwistingController {
    #[inline]
    fn state(&self) -> DynamicState {
        [self.surface.z(), self.v]
    }

    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        self.surface.set_z(s[0]);
        self.v = s[1];
    }
}
