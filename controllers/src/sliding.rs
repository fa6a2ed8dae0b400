//! The PI sliding surface of eq 14 and the torque structure shared by SMDC and ASMDC
//! (eqs 17-25): `s = e_c + beta z`, `z = int e_c`, `tau = E0^-1 [nu_c' + beta e_c + G o(s)]`.

use crate::controller::{Channels, DynamicInput};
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

/// The boundary-layer switching function of eq 23, `o = (2/pi) atan(s / eps)`, given
/// `inv_eps = 1 / eps`: a controller computes the reciprocal once, when it is built, so that
/// its step multiplies instead of dividing on the way into `atan` (a division's latency less
/// on the step's critical path). `s * (1 / eps)` may differ from `s / eps` in the last bit.
#[inline]
pub fn atan_switch(s: f64, inv_eps: f64) -> f64 {
    FRAC_2_PI * math::atan(s * inv_eps)
}

/// Eq 23 on both channels, `o_i = (2/pi) atan(s_i / eps_i)` given `inv_eps_i = 1 / eps_i`:
/// [`atan_switch`] on each, bit for bit. Both arguments are formed before either `atan`, so
/// the second does not wait behind the first `atan` call.
#[inline]
pub fn atan_switch_each(s: &Vec2, inv_eps: &[f64; 2]) -> Vec2 {
    let q = [s[0] * inv_eps[0], s[1] * inv_eps[1]];
    Vec2::new(FRAC_2_PI * math::atan(q[0]), FRAC_2_PI * math::atan(q[1]))
}

/// The reciprocals `1 / eps_i` of boundary-layer widths, as [`atan_switch_each`] takes them.
#[inline]
pub fn reciprocals(eps: &[f64; 2]) -> [f64; 2] {
    [1.0 / eps[0], 1.0 / eps[1]]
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
    Atan {
        /// Boundary-layer width `eps_i` per channel, > 0.
        eps: [f64; 2],
    },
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

/// A [`Switching`] as a controller runs it: the boundary layer given by its reciprocals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Switch {
    Sgn,
    Atan { inv_eps: [f64; 2] },
}

impl Switch {
    /// `o(s)`, per channel.
    #[inline]
    pub fn apply(&self, s: &Vec2) -> Vec2 {
        match self {
            Switch::Sgn => Vec2::new(sgn(s[0]), sgn(s[1])),
            Switch::Atan { inv_eps } => atan_switch_each(s, inv_eps),
        }
    }
}

impl Switching {
    /// The switching function as a controller runs it (checked parameters).
    pub(crate) fn build(&self) -> Switch {
        match self {
            Switching::Sgn => Switch::Sgn,
            Switching::Atan { eps } => Switch::Atan {
                inv_eps: reciprocals(eps),
            },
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
    /// The law's channels at the sample `d` (read before [`SlidingLaw::advance`]), followed by
    /// `saturated` (1 when a limit shaped the torque): what a torque-limited law reports.
    fn limited_channels(&self, d: &Desired, saturated: f64) -> Channels;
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

    /// Sets `z` (a state saved with [`Surface::z`]).
    #[inline]
    pub fn set_z(&mut self, z: Vec2) {
        self.z = z;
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
                let inv = reciprocals(&eps);
                let o = atan_switch_each(&Vec2::new(a, b), &inv);
                assert_eq!(
                    o[0].to_bits(),
                    atan_switch(a, inv[0]).to_bits(),
                    "{a}/{eps:?}"
                );
                assert_eq!(
                    o[1].to_bits(),
                    atan_switch(b, inv[1]).to_bits(),
                    "{b}/{eps:?}"
                );
            }
        }
        // Eq 23's limits: odd, and within (-1, 1); saturating to +-1 far outside the layer.
        assert_eq!(atan_switch(0.0, 20.0), 0.0);
        assert!((atan_switch(1e9, 20.0) - 1.0).abs() < 1e-9);
        assert_eq!(atan_switch(-0.3, 20.0), -atan_switch(0.3, 20.0));
    }

    #[test]
    fn the_reciprocal_form_is_eq_23_to_the_last_bits() {
        // Against eq 23 as written, (2/pi) atan(s / eps): one rounding apart in the argument,
        // and atan's slope is at most 1, so within a few ulps of the result.
        for eps in [0.05, 0.01, 0.3, 2.0, 1e-6] {
            let inv = reciprocals(&[eps, eps])[0];
            for k in -400..=400 {
                let s = k as f64 * eps / 37.0;
                let direct = FRAC_2_PI * (s / eps).atan();
                let o = atan_switch(s, inv);
                assert!(
                    (o - direct).abs() <= 4.0 * f64::EPSILON * direct.abs().max(f64::MIN_POSITIVE),
                    "s = {s}, eps = {eps}: {o} vs {direct}"
                );
            }
        }
    }
}
