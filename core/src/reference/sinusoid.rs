use super::trajectory::{positive_speed, Reference};
use crate::error::{finite, positive, ConfigError, Field};
use serde::{Deserialize, Serialize};
use wmr_controllers::{CurvePoint, RefSample};

/// The paper's reference (eq 4 and section 4): `x_r = x0 + speed t`,
/// `y_r = y0 + amplitude sin(omega t + phase)`. The paper's values are the default:
/// `x_r = 0.2 t + 0.3`, `y_r = 0.5 + 0.25 sin(0.2 pi t)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sinusoid {
    /// `x_r(0)` (m).
    pub x0: f64,
    /// Forward speed along x (m/s), > 0.
    pub speed: f64,
    /// Mean of `y_r` (m).
    pub y0: f64,
    /// Amplitude of `y_r` (m).
    pub amplitude: f64,
    /// Angular frequency (rad/s).
    pub omega: f64,
    /// Phase (rad).
    #[serde(default)]
    pub phase: f64,
}

impl Default for Sinusoid {
    fn default() -> Self {
        Self {
            x0: 0.3,
            speed: 0.2,
            y0: 0.5,
            amplitude: 0.25,
            omega: 0.2 * std::f64::consts::PI,
            phase: 0.0,
        }
    }
}

#[typetag::serde(name = "sinusoid")]
impl Reference for Sinusoid {
    fn sample(&self, t: f64) -> RefSample {
        let (s, c) = (self.omega * t + self.phase).sin_cos();
        let (a, w) = (self.amplitude, self.omega);
        RefSample::from_curve(&CurvePoint {
            p: [self.x0 + self.speed * t, self.y0 + a * s],
            d1: [self.speed, a * w * c],
            d2: [0.0, -a * w * w * s],
            d3: [0.0, -a * w * w * w * c],
        })
    }

    fn validate(&self) -> Result<(), ConfigError> {
        finite(Field::key("x0"), self.x0)?;
        finite(Field::key("y0"), self.y0)?;
        finite(Field::key("amplitude"), self.amplitude)?;
        finite(Field::key("omega"), self.omega)?;
        crate::error::angle("phase", self.phase)?;
        positive(Field::key("speed"), self.speed, "the forward speed")?;
        positive_speed("speed", self.speed)
    }
}

crate::register_plugin!(Reference, "the paper's sinusoid x = x0 + speed t, y = y0 + A sin(omega t + phase) (eq 4, section 4)", "sinusoid" => Sinusoid::default());

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::derivatives::check_derivatives;

    #[test]
    fn derivatives_match_finite_differences() {
        let times: Vec<f64> = (0..60).map(|k| 0.01 + k as f64 * 0.5).collect();
        check_derivatives(&Sinusoid::default(), &times);
    }

    #[test]
    fn paper_values_at_t0() {
        let s = Sinusoid::default().sample(0.0);
        let yd = 0.25 * 0.2 * std::f64::consts::PI;
        assert_eq!(s.pose.x, 0.3);
        assert_eq!(s.pose.y, 0.5);
        assert!((s.nu[0] - (0.04 + yd * yd).sqrt()).abs() < 1e-15);
        assert!((s.pose.phi - yd.atan2(0.2)).abs() < 1e-15);
        // At t = 0 the curve is at an inflection point: w_r = 0.
        assert!(s.nu[1].abs() < 1e-15);
    }

    #[test]
    fn zero_speed_is_refused() {
        let r = Sinusoid {
            speed: 0.0,
            ..Default::default()
        };
        let e = r.validate().unwrap_err();
        assert_eq!(e.field(), "speed");
    }
}
