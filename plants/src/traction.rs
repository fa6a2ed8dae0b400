//! The traction model: the force the ground puts on a wheel from the wheel's slip velocity,
//! linear in the slip and saturated at `mu N` by a friction circle (docs/model.md, "Wheel
//! slip").
//!
//! The slip is measured by the slip VELOCITY `V_s = V_c - r omega e_x` of the wheel's contact
//! point over the ground (Pacejka, "Tire and Vehicle Dynamics", 3rd ed. 2012, sections 1.2
//! and 2.2: `V_c` the velocity of the wheel centre, `omega r` the rim speed along the wheel's
//! heading `e_x`). The force is
//!
//! ```text
//! F_lin = -(C_x V_sx, C_y V_sy)                      (N; C in N/(m/s))
//! F     = F_lin                   if |F_lin| <= mu N
//!       = F_lin mu N / |F_lin|    otherwise            (the friction circle)
//! ```
//!
//! the linear range of the brush model (Pacejka, section 3.2) with its combined-slip limit
//! `|F| <= mu N` (Pacejka, section 3.2.3; Rajamani, "Vehicle Dynamics and Control", 2nd ed.
//! 2012, section 13.3). The slip-velocity form is the brush model's slip ratio
//! `kappa = -V_sx / V_ref` regularised at a fixed reference speed: `C_x = C_kappa / V_ref`.
//! Unlike the ratio `V_sx / |V_x|` it stays finite at zero speed, so a robot can start from
//! rest and stop. Because `F . V_s = -(C_x V_sx^2 + C_y V_sy^2) s <= 0` (with `s` in (0, 1]
//! the saturation factor), friction only ever removes energy.

use serde::{Deserialize, Serialize};
use wmr_core::error::{positive, ConfigError, Field};
use wmr_core::Vec2;

/// Standard gravity `g` (m/s^2), for the wheels' normal loads.
pub const GRAVITY: f64 = 9.80665;

/// The contact between one wheel and the floor: slip stiffnesses and the friction coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Traction {
    /// `C_x`, the longitudinal slip stiffness (N per m/s of slip velocity).
    pub slip_stiffness: f64,
    /// `C_y`, the lateral (cornering) stiffness (N per m/s of lateral slip velocity).
    pub lateral_stiffness: f64,
    /// `mu`, the friction coefficient: the radius of the friction circle is `mu N`.
    pub friction: f64,
}

impl Traction {
    /// A rubber wheel of a small indoor robot on a dry floor: `C_x = C_y = 500 N/(m/s)`
    /// (a slip-ratio stiffness of 100 N at a reference speed of 0.2 m/s), `mu = 0.8`.
    pub const RUBBER_ON_FLOOR: Self = Self {
        slip_stiffness: 500.0,
        lateral_stiffness: 500.0,
        friction: 0.8,
    };

    /// The force (N) the ground puts on the wheel, in the wheel's frame (along its heading,
    /// then to its left), for the slip velocity `slip` (m/s, same frame) of its contact point
    /// over the ground and the normal load `normal` (N).
    #[inline]
    pub fn force(&self, slip: Vec2, normal: f64) -> Vec2 {
        let linear = Vec2::new(
            -self.slip_stiffness * slip[0],
            -self.lateral_stiffness * slip[1],
        );
        let limit = self.friction * normal;
        let size = linear.norm();
        if size > limit {
            linear * (limit / size)
        } else {
            linear
        }
    }

    /// Checks each field; the error names it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive(
            Field::key("slip_stiffness"),
            self.slip_stiffness,
            "the longitudinal slip stiffness (N per m/s)",
        )?;
        positive(
            Field::key("lateral_stiffness"),
            self.lateral_stiffness,
            "the lateral slip stiffness (N per m/s)",
        )?;
        positive(
            Field::key("friction"),
            self.friction,
            "the friction coefficient mu",
        )?;
        Ok(())
    }

    /// Multiplies the parameter `name` (`slip_stiffness`, `lateral_stiffness`, `friction`)
    /// by `factor`; `false` for another name.
    pub fn scale(&mut self, name: &str, factor: f64) -> bool {
        let p = match name {
            "slip_stiffness" => &mut self.slip_stiffness,
            "lateral_stiffness" => &mut self.lateral_stiffness,
            "friction" => &mut self.friction,
            _ => return false,
        };
        *p *= factor;
        true
    }
}

/// The power (W, >= 0) a contact force `force` dissipates at the slip velocity `slip`:
/// `-F . V_s`.
#[inline]
pub fn dissipation(force: Vec2, slip: Vec2) -> f64 {
    -force.dot(&slip)
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Traction = Traction {
        slip_stiffness: 200.0,
        lateral_stiffness: 100.0,
        friction: 0.5,
    };

    #[test]
    fn small_slip_is_linear_and_opposes_the_slip() {
        // mu N = 10 N; |F_lin| = |(-2, 1)| = 2.24 N is inside the circle.
        let f = T.force(Vec2::new(0.01, -0.01), 20.0);
        assert_eq!(f, Vec2::new(-2.0, 1.0));
        assert!(dissipation(f, Vec2::new(0.01, -0.01)) > 0.0);
        assert_eq!(T.force(Vec2::zeros(), 20.0), Vec2::zeros());
    }

    #[test]
    fn large_slip_saturates_on_the_friction_circle_in_the_linear_direction() {
        // F_lin = (-60, -80), |F_lin| = 100 N > mu N = 10 N: scaled to (-6, -8).
        let f = T.force(Vec2::new(0.3, 0.8), 20.0);
        assert!((f - Vec2::new(-6.0, -8.0)).norm() < 1e-12, "{f}");
        assert!((f.norm() - 10.0).abs() < 1e-12);
    }

    #[test]
    fn non_physical_values_are_refused_by_name() {
        let mut t = T;
        t.friction = 0.0;
        assert_eq!(t.validate().unwrap_err().field(), "friction");
        let mut t = T;
        t.lateral_stiffness = f64::NAN;
        assert_eq!(t.validate().unwrap_err().field(), "lateral_stiffness");
        let mut t = T;
        assert!(t.scale("friction", 2.0) && t.friction == 1.0);
        assert!(!t.scale("mass", 2.0));
    }
}
