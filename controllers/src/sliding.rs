//! The PI sliding surface of eq 14 and the torque structure shared by SMDC and ASMDC
//! (eqs 17-25): `s = e_c + beta z`, `z = int e_c`, `tau = E0^-1 [nu_c' + beta e_c + G o(s)]`.

use crate::controller::DynamicInput;
use crate::error::{positive, positive_each, BuildError, Field};
use crate::math;
use crate::setup::Setup;
use crate::signal::{Mat2, Vec2};
use core::f64::consts::FRAC_2_PI;
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// `sgn(x)`: 1, -1, or 0 at 0 (unlike `f64::signum`, which gives 1 at +0).
#[inline]
pub fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The boundary-layer switching function of eq 23: `o(s, eps) = (2/pi) atan(s / eps)`.
#[inline]
pub fn atan_switch(s: f64, eps: f64) -> f64 {
    FRAC_2_PI * math::atan(s / eps)
}

/// Eq 23 on both channels, `o_i = (2/pi) atan(s_i / eps_i)`: [`atan_switch`] on each, bit for
/// bit. Both quotients are formed before either `atan`, so the two divisions overlap instead
/// of the second waiting behind the first `atan` call (a few ns of the control step).
#[inline]
pub fn atan_switch_each(s: &Vec2, eps: &[f64; 2]) -> Vec2 {
    let q = [s[0] / eps[0], s[1] / eps[1]];
    Vec2::new(FRAC_2_PI * math::atan(q[0]), FRAC_2_PI * math::atan(q[1]))
}

/// The switching function `o(s)` of a sliding law.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(
        tag = "kind",
        rename_all = "snake_case",
        deny_unknown_fields,
        try_from = "RawSwitching"
    )
)]
pub enum Switching {
    /// `sgn(s)` (eq 22): exact sliding, chattering under sampling.
    Sgn,
    /// `(2/pi) atan(s / eps)` (eq 23), with a boundary-layer width per channel (m/s, rad/s).
    Atan { eps: [f64; 2] },
}

/// The table a scenario file gives for [`Switching`], before it is checked: a boundary layer
/// `eps` given with `kind = "sgn"` is refused (it would silently do nothing).
#[cfg(feature = "serde")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSwitching {
    kind: SwitchingKind,
    eps: Option<[f64; 2]>,
}

#[cfg(feature = "serde")]
#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum SwitchingKind {
    Sgn,
    Atan,
}

#[cfg(feature = "serde")]
impl TryFrom<RawSwitching> for Switching {
    type Error = &'static str;
    fn try_from(raw: RawSwitching) -> Result<Self, Self::Error> {
        match (raw.kind, raw.eps) {
            (SwitchingKind::Sgn, None) => Ok(Switching::Sgn),
            (SwitchingKind::Sgn, Some(_)) => Err(
                "`eps` has no effect with kind = \"sgn\" (eq 22 has no boundary layer); remove it, or use kind = \"atan\" (eq 23)",
            ),
            (SwitchingKind::Atan, Some(eps)) => Ok(Switching::Atan { eps }),
            (SwitchingKind::Atan, None) => {
                Err("kind = \"atan\" needs `eps = [eps_v, eps_w]`, its boundary-layer widths")
            }
        }
    }
}

impl Switching {
    /// `o(s)`, per channel.
    #[inline]
    pub fn apply(&self, s: &Vec2) -> Vec2 {
        match self {
            Switching::Sgn => Vec2::new(sgn(s[0]), sgn(s[1])),
            Switching::Atan { eps } => atan_switch_each(s, eps),
        }
    }

    /// Refuses a non-positive boundary layer, naming `eps[i]` (within `switching`).
    pub fn check(&self) -> Result<(), BuildError> {
        match self {
            Switching::Sgn => Ok(()),
            Switching::Atan { eps } => {
                positive_each("eps", eps, "the boundary-layer width eps of eq 23")
                    .map_err(|e| e.within("switching"))
            }
        }
    }
}

/// The running part shared by the sliding laws: `E0^-1`, the control period and the
/// integral `z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Surface {
    e0_inv: Mat2,
    h: f64,
    /// `z = int e_c dt`, advanced by forward Euler.
    z: Vec2,
}

/// One sample of the surface: `e_c = nu_c - nu` (eq 12) and `s = e_c + beta z` (eq 14).
pub(crate) struct Sliding {
    pub e_c: Vec2,
    pub s: Vec2,
}

/// One sample of a sliding law at acceleration level, before `E0^-1` is applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired {
    /// `e_c = nu_c - nu` (eq 12).
    pub e_c: Vec2,
    /// `s = e_c + beta z` (eq 14).
    pub s: Vec2,
    /// `o(s)`, the switching function's value.
    pub o: Vec2,
    /// The desired acceleration `a_des = nu_c' + beta e_c + G o(s)`: the law's torque is
    /// `E0^-1 a_des` (eqs 22, 23, 25).
    pub a: Vec2,
}

/// A running sliding law split at acceleration level, so that another law can shape its
/// torque (the torque-limited QP law): `desired` computes the sample, `advance` steps the
/// law's state.
pub trait SlidingLaw {
    /// The sample at `input`, from the current state; changes nothing.
    fn desired(&self, input: &DynamicInput) -> Desired;
    /// One forward-Euler step of the law's state after the sample. `adapt = false` freezes
    /// every integrator (`z` and any adaptive gain): the anti-windup of a saturated torque.
    fn advance(&mut self, d: &Desired, adapt: bool);
    /// `E0^-1`.
    fn e0_inv(&self) -> &Mat2;
}

impl Surface {
    /// The surface of a torque law `law` on the setup's plant, with `z = 0`.
    pub fn new(setup: &Setup, law: &'static str) -> Result<Self, BuildError> {
        Ok(Self {
            e0_inv: setup.torque_model(law)?.e_inv,
            h: setup.control_period,
            z: Vec2::zeros(),
        })
    }

    #[inline]
    pub fn sliding(&self, beta: f64, input: &DynamicInput) -> Sliding {
        let e_c = input.command.nu_c - input.nu;
        Sliding {
            e_c,
            s: e_c + self.z * beta,
        }
    }

    /// `a_des = nu_c' + beta e_c + g_o` with `g_o = G o(s)` (eqs 22, 23, 25); the torque is
    /// `E0^-1 a_des`.
    #[inline]
    pub fn desired(
        &self,
        beta: f64,
        input: &DynamicInput,
        sl: &Sliding,
        o: Vec2,
        g_o: &Vec2,
    ) -> Desired {
        Desired {
            e_c: sl.e_c,
            s: sl.s,
            o,
            a: input.command.nu_c_dot + sl.e_c * beta + g_o,
        }
    }

    /// `z = int e_c dt`.
    #[inline]
    pub fn z(&self) -> Vec2 {
        self.z
    }

    /// `E0^-1`.
    #[inline]
    pub fn e0_inv(&self) -> &Mat2 {
        &self.e0_inv
    }

    /// `z += h e_c`.
    #[inline]
    pub fn advance(&mut self, e_c: &Vec2) {
        self.z += e_c * self.h;
    }

    /// The control period `h` (s).
    #[inline]
    pub fn period(&self) -> f64 {
        self.h
    }
}

/// A sliding surface gain `beta` must be positive (eq 14).
pub(crate) fn check_beta(beta: f64) -> Result<(), BuildError> {
    positive(
        Field::key("beta"),
        beta,
        "the sliding-surface gain beta of eq 14",
    )
    .map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_channels_at_once_equal_each_alone_bit_for_bit() {
        let values = [
            0.0, -0.0, 1e-300, -3.7e-9, 0.013, -0.049, 0.05, 0.5, -7.0, 1e6, 1e300,
        ];
        for (i, &a) in values.iter().enumerate() {
            let b = values[(i * 7 + 3) % values.len()];
            for eps in [[0.05, 0.05], [0.01, 2.0], [1e-9, 1e9]] {
                let o = atan_switch_each(&Vec2::new(a, b), &eps);
                assert_eq!(
                    o[0].to_bits(),
                    atan_switch(a, eps[0]).to_bits(),
                    "{a}/{eps:?}"
                );
                assert_eq!(
                    o[1].to_bits(),
                    atan_switch(b, eps[1]).to_bits(),
                    "{b}/{eps:?}"
                );
            }
        }
        // Eq 23's limits: odd, and within (-1, 1); saturating to +-1 far outside the layer.
        assert_eq!(atan_switch(0.0, 0.05), 0.0);
        assert!((atan_switch(1e9, 0.05) - 1.0).abs() < 1e-9);
        assert_eq!(atan_switch(-0.3, 0.05), -atan_switch(0.3, 0.05));
    }
}
