use super::trajectory::{positive_speed, Reference};
use crate::error::{finite, positive, ConfigError, Field};
use serde::{Deserialize, Serialize};
use wmr_controllers::{CurvePoint, RefSample};

/// A straight line at constant speed: `p(t) = p0 + speed t (cos heading, sin heading)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// Start point `(x, y)` (m).
    pub start: [f64; 2],
    /// Direction of travel (rad).
    pub heading: f64,
    /// Speed (m/s), > 0.
    pub speed: f64,
}

impl Default for Line {
    fn default() -> Self {
        Self {
            start: [0.3, 0.5],
            heading: 0.0,
            speed: 0.2,
        }
    }
}

#[typetag::serde(name = "line")]
impl Reference for Line {
    fn sample(&self, t: f64) -> RefSample {
        let (s, c) = self.heading.sin_cos();
        RefSample::from_curve(&CurvePoint {
            p: [
                self.start[0] + self.speed * c * t,
                self.start[1] + self.speed * s * t,
            ],
            d1: [self.speed * c, self.speed * s],
            d2: [0.0; 2],
            d3: [0.0; 2],
        })
    }

    fn validate(&self) -> Result<(), ConfigError> {
        finite(Field::element("start", 0), self.start[0])?;
        finite(Field::element("start", 1), self.start[1])?;
        crate::error::angle("heading", self.heading)?;
        positive(Field::key("speed"), self.speed, "the speed")?;
        positive_speed("speed", self.speed)
    }
}

crate::register_plugin!(Reference, "straight line at constant speed", "line" => Line::default());

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::derivatives::check_derivatives;

    #[test]
    fn derivatives_match_finite_differences() {
        let r = Line {
            start: [1.0, -2.0],
            heading: 2.5,
            speed: 0.7,
        };
        check_derivatives(&r, &[0.1, 3.0, 17.0]);
        let s = r.sample(2.0);
        assert!((s.pose.phi - 2.5).abs() < 1e-12);
        assert!(s.nu[1] == 0.0 && s.nu_dot == wmr_controllers::Vec2::zeros());
    }
}
