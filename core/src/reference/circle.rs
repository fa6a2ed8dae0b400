use super::trajectory::{positive_speed, Reference};
use crate::error::{finite, positive, ConfigError, Field};
use serde::{Deserialize, Serialize};
use wmr_controllers::{CurvePoint, RefSample};

/// A circle at constant speed: `p(t) = c + R (cos theta, sin theta)`, `theta = omega t + phase`.
/// `omega > 0` turns counter-clockwise (`w_r = omega`), `omega < 0` clockwise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre `(x, y)` (m).
    pub center: [f64; 2],
    /// Radius `R` (m), > 0.
    pub radius: f64,
    /// Angular rate about the centre (rad/s), non-zero.
    pub omega: f64,
    /// Polar angle of the start point (rad).
    #[serde(default)]
    pub phase: f64,
}

impl Default for Circle {
    fn default() -> Self {
        Self {
            center: [0.0, 1.0],
            radius: 1.0,
            omega: 0.2,
            phase: -std::f64::consts::FRAC_PI_2,
        }
    }
}

#[typetag::serde(name = "circle")]
impl Reference for Circle {
    fn sample(&self, t: f64) -> RefSample {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let (r, w) = (self.radius, self.omega);
        RefSample::from_curve(&CurvePoint {
            p: [self.center[0] + r * c, self.center[1] + r * s],
            d1: [-r * w * s, r * w * c],
            d2: [-r * w * w * c, -r * w * w * s],
            d3: [r * w * w * w * s, -r * w * w * w * c],
        })
    }

    fn validate(&self) -> Result<(), ConfigError> {
        finite(Field::element("center", 0), self.center[0])?;
        finite(Field::element("center", 1), self.center[1])?;
        crate::error::angle("phase", self.phase)?;
        positive(Field::key("radius"), self.radius, "the radius")?;
        finite(Field::key("omega"), self.omega)?;
        positive_speed("omega", self.radius * self.omega.abs())
    }
}

crate::register_plugin!(Reference, "circle at constant speed and turn rate", "circle" => Circle::default());

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::derivatives::check_derivatives;

    #[test]
    fn constant_speed_and_turn_rate() {
        let r = Circle {
            center: [1.0, 2.0],
            radius: 2.0,
            omega: -0.3,
            phase: 0.4,
        };
        check_derivatives(&r, &[0.2, 1.0, 5.0, 11.0]);
        for t in [0.0, 1.3, 7.7] {
            let s = r.sample(t);
            assert!((s.nu[0] - 0.6).abs() < 1e-12);
            assert!((s.nu[1] + 0.3).abs() < 1e-12);
            assert!(s.nu_dot.norm() < 1e-12);
        }
    }

    #[test]
    fn zero_rate_is_refused() {
        let r = Circle {
            omega: 0.0,
            ..Default::default()
        };
        assert_eq!(r.validate().unwrap_err().field(), "omega");
    }
}
