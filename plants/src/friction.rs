//! Friction on the body's two axes: viscous and Coulomb, in the forward and yaw directions
//! (docs/model.md, "Friction").

use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative, positive, ConfigError, Field};
use wmr_core::plant::unknown_parameter;

/// The force and moment that resist the body's motion, lumped on its two axes:
///
/// ```text
/// F_f = d_v v + c_v tanh(v / v_c)      (N, against the forward motion)
/// M_f = d_w w + c_w tanh(w / w_c)      (N m, against the turning)
/// ```
///
/// `tanh` smooths the Coulomb term's sign over `v_c`, `w_c`, so the model stays a smooth ODE
/// that explicit RK4 integrates (keep `dt` well under `m v_c / c_v` and `I w_c / c_w`). Every
/// field defaults to the frictionless paper robot's (zero friction) and the smoothing speeds
/// to 0.01 m/s and 0.05 rad/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Friction {
    /// `d_v`, viscous friction on the forward axis (N s/m), >= 0.
    pub viscous_v: f64,
    /// `d_w`, viscous friction on the yaw axis (N m s/rad), >= 0.
    pub viscous_w: f64,
    /// `c_v`, Coulomb friction on the forward axis (N), >= 0.
    pub coulomb_v: f64,
    /// `c_w`, Coulomb friction on the yaw axis (N m), >= 0.
    pub coulomb_w: f64,
    /// `v_c`, the forward speed over which Coulomb friction turns on (m/s), > 0.
    pub coulomb_speed_v: f64,
    /// `w_c`, the yaw rate over which Coulomb friction turns on (rad/s), > 0.
    pub coulomb_speed_w: f64,
}

impl Default for Friction {
    fn default() -> Self {
        Self {
            viscous_v: 0.0,
            viscous_w: 0.0,
            coulomb_v: 0.0,
            coulomb_w: 0.0,
            coulomb_speed_v: 0.01,
            coulomb_speed_w: 0.05,
        }
    }
}

impl Friction {
    /// The names a Monte Carlo study may scale.
    pub const NAMES: [&'static str; 4] = ["viscous_v", "viscous_w", "coulomb_v", "coulomb_w"];

    /// `(F_f, M_f)` at the body velocity `(v, w)`: the force (N) and moment (N m) against
    /// the motion.
    #[inline]
    pub fn resist(&self, v: f64, w: f64) -> (f64, f64) {
        (
            self.viscous_v * v + self.coulomb_v * (v / self.coulomb_speed_v).tanh(),
            self.viscous_w * w + self.coulomb_w * (w / self.coulomb_speed_w).tanh(),
        )
    }

    /// Checks each field; the error names it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let k = Field::key;
        non_negative(
            k("viscous_v"),
            self.viscous_v,
            "the forward viscous friction (N s/m)",
        )?;
        non_negative(
            k("viscous_w"),
            self.viscous_w,
            "the yaw viscous friction (N m s/rad)",
        )?;
        non_negative(
            k("coulomb_v"),
            self.coulomb_v,
            "the forward Coulomb friction (N)",
        )?;
        non_negative(
            k("coulomb_w"),
            self.coulomb_w,
            "the yaw Coulomb friction (N m)",
        )?;
        positive(
            k("coulomb_speed_v"),
            self.coulomb_speed_v,
            "the speed over which forward Coulomb friction turns on (m/s)",
        )?;
        positive(
            k("coulomb_speed_w"),
            self.coulomb_speed_w,
            "the yaw rate over which yaw Coulomb friction turns on (rad/s)",
        )?;
        Ok(())
    }

    /// Multiplies the parameter `name` (one of [`Friction::NAMES`]) by `factor`.
    pub fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        let p = match name {
            "viscous_v" => &mut self.viscous_v,
            "viscous_w" => &mut self.viscous_w,
            "coulomb_v" => &mut self.coulomb_v,
            "coulomb_w" => &mut self.coulomb_w,
            _ => return Err(unknown_parameter(name, &Self::NAMES)),
        };
        *p *= factor;
        Ok(())
    }
}
