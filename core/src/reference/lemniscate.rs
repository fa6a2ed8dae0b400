use super::trajectory::{positive_speed, Reference};
use crate::error::{finite, positive, ConfigError, Field};
use serde::{Deserialize, Serialize};
use wmr_controllers::{CurvePoint, RefSample};

/// A figure-eight (lemniscate of Gerono): `x = c_x + a sin(omega t)`,
/// `y = c_y + (a/2) sin(2 omega t)`. Its speed never vanishes (see
/// [`Lemniscate::min_speed`]), so `phi_r` is defined everywhere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lemniscate {
    /// Centre (crossing point) `(x, y)` (m).
    pub center: [f64; 2],
    /// Half-width `a` (m), > 0.
    pub half_width: f64,
    /// Angular frequency `omega` (rad/s), > 0; one loop takes `2 pi / omega`.
    pub omega: f64,
}

impl Default for Lemniscate {
    fn default() -> Self {
        Self {
            center: [0.0, 0.0],
            half_width: 1.0,
            omega: 0.2,
        }
    }
}

impl Lemniscate {
    /// Smallest speed along the curve. With `u = omega t` and `c = cos^2 u`,
    /// `|p'|^2 = (a omega)^2 (c + (2c - 1)^2)`, least at `c = 3/8` where it is
    /// `(7/16) (a omega)^2`.
    pub fn min_speed(&self) -> f64 {
        self.half_width * self.omega.abs() * (7.0f64 / 16.0).sqrt()
    }
}

#[typetag::serde(name = "lemniscate")]
impl Reference for Lemniscate {
    fn sample(&self, t: f64) -> RefSample {
        let (a, w) = (self.half_width, self.omega);
        let (s1, c1) = (w * t).sin_cos();
        let (s2, c2) = (2.0 * w * t).sin_cos();
        RefSample::from_curve(&CurvePoint {
            p: [self.center[0] + a * s1, self.center[1] + 0.5 * a * s2],
            d1: [a * w * c1, a * w * c2],
            d2: [-a * w * w * s1, -2.0 * a * w * w * s2],
            d3: [-a * w * w * w * c1, -4.0 * a * w * w * w * c2],
        })
    }

    fn validate(&self) -> Result<(), ConfigError> {
        finite(Field::element("center", 0), self.center[0])?;
        finite(Field::element("center", 1), self.center[1])?;
        positive(Field::key("half_width"), self.half_width, "the half-width")?;
        positive(Field::key("omega"), self.omega, "the angular frequency")?;
        positive_speed("omega", self.min_speed())
    }
}

crate::register_plugin!(Reference, "figure-eight (lemniscate of Gerono)", "lemniscate" => Lemniscate::default());

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::derivatives::check_derivatives;

    #[test]
    fn derivatives_match_finite_differences() {
        let r = Lemniscate {
            center: [0.5, -0.5],
            half_width: 1.5,
            omega: 0.4,
        };
        let times: Vec<f64> = (0..40).map(|k| 0.03 + k as f64 * 0.41).collect();
        check_derivatives(&r, &times);
    }

    #[test]
    fn min_speed_is_the_minimum_over_a_loop() {
        let r = Lemniscate {
            center: [0.0, 0.0],
            half_width: 2.0,
            omega: 0.5,
        };
        let sampled = (0..20000)
            .map(|k| {
                r.sample(k as f64 * 1e-3 * 2.0 * std::f64::consts::PI / 0.5 / 20.0)
                    .nu[0]
            })
            .fold(f64::INFINITY, f64::min);
        assert!(sampled >= r.min_speed() - 1e-12);
        assert!(
            (sampled - r.min_speed()).abs() < 1e-4,
            "{sampled} vs {}",
            r.min_speed()
        );
    }
}
