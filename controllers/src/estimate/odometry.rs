//! The `odometry` estimator: dead reckoning from the encoders' wheel-angle increments, the
//! heading optionally from the gyro (Thrun et al. 2005, sec 5.4, the odometry motion model
//! without its noise).

use super::{arc, check_period, Estimate, Estimator, Geometry, Measurements};
use crate::error::BuildError;
use crate::signal::{Pose, Vec2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of dead reckoning. Over each control period `h` the wheels turned by
/// `d = theta_k - theta_{k-1}` (encoders); with the nominal `r` and `b`,
///
/// ```text
/// ds = r (d_r + d_l) / 2,     dphi = r (d_r - d_l) / (2 b)     (encoders)
///                         or  dphi = h (g_k + g_{k-1}) / 2     (gyro, trapezoid; use_gyro)
/// pose_k = arc(pose_{k-1}, ds, dphi)                           (exact circular arc)
/// nu_k = (ds / h, dphi / h)   (w = g_k with the gyro)
/// ```
///
/// The arc is exact for a constant curvature over the period: the chord
/// `ds sinc(dphi / 2)` along the mean heading `phi + dphi / 2`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Odometry {
    /// Turn the heading by the gyro's yaw rate instead of the wheels' difference (which slip
    /// and the track's uncertainty corrupt); then it needs a gyro.
    #[cfg_attr(feature = "serde", serde(default))]
    pub use_gyro: bool,
}

impl Odometry {
    /// The estimator for control period `h` (s) and the nominal `geometry`, starting at
    /// `pose` with body velocity `nu`.
    pub fn build(
        &self,
        h: f64,
        geometry: Geometry,
        pose: Pose,
        nu: Vec2,
    ) -> Result<OdometryEstimator, BuildError> {
        check_period(h)?;
        geometry.check()?;
        let initial = Estimate {
            pose,
            nu,
            pose_covariance: None,
        };
        Ok(OdometryEstimator {
            params: *self,
            h,
            geometry,
            initial,
            now: initial,
            angles: None,
            gyro: None,
        })
    }
}

/// The running dead reckoning: the pose integrated so far and the last readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OdometryEstimator {
    params: Odometry,
    h: f64,
    geometry: Geometry,
    initial: Estimate,
    now: Estimate,
    /// The previous wheel-angle reading.
    angles: Option<Vec2>,
    /// The previous gyro reading.
    gyro: Option<f64>,
}

impl Estimator for OdometryEstimator {
    #[inline]
    fn estimate(&mut self, _t: f64, measured: &Measurements) -> Estimate {
        let h = self.h;
        let turn = match (self.params.use_gyro, measured.gyro) {
            (true, Some(g)) => {
                let before = self.gyro.replace(g).unwrap_or(g);
                self.now.nu[1] = g;
                Some(0.5 * h * (g + before))
            }
            _ => None,
        };
        if let Some(theta) = measured.wheel_angles {
            if let Some(before) = self.angles.replace(theta) {
                let (ds, dphi) = self.geometry.increment(&(theta - before));
                let dphi = turn.unwrap_or(dphi);
                self.now.pose = arc(&self.now.pose, ds, dphi);
                self.now.nu[0] = ds / h;
                if turn.is_none() {
                    self.now.nu[1] = dphi / h;
                }
            }
        }
        self.now
    }

    fn reset(&mut self) {
        self.now = self.initial;
        self.angles = None;
        self.gyro = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    const GEOMETRY: Geometry = Geometry {
        wheel_radius: 0.03,
        half_track: 0.15,
    };

    fn wheels(theta: Vec2) -> Measurements {
        Measurements {
            wheel_angles: Some(theta),
            ..Measurements::default()
        }
    }

    #[test]
    fn a_quarter_turn_in_one_period_lands_on_the_circle() {
        // Right wheel turns, left still: a circle of radius b about (0, b) for the axle
        // centre; a quarter of its heading change (pi/2) ends at (b, b).
        let (r, b) = (GEOMETRY.wheel_radius, GEOMETRY.half_track);
        let d_r = PI / 2.0 * 2.0 * b / r;
        let mut e = Odometry::default()
            .build(0.01, GEOMETRY, Pose::default(), Vec2::zeros())
            .unwrap();
        e.estimate(0.0, &wheels(Vec2::zeros()));
        let p = e.estimate(0.01, &wheels(Vec2::new(d_r, 0.0))).pose;
        assert!((p.x - b).abs() < 1e-15 && (p.y - b).abs() < 1e-15, "{p:?}");
        assert!((p.phi - PI / 2.0).abs() < 1e-15);
    }

    #[test]
    fn the_gyro_turns_the_heading_by_the_trapezoid() {
        let mut e = Odometry { use_gyro: true }
            .build(0.1, GEOMETRY, Pose::default(), Vec2::zeros())
            .unwrap();
        let m = |g: f64, theta: f64| Measurements {
            gyro: Some(g),
            ..wheels(Vec2::new(theta, theta))
        };
        e.estimate(0.0, &m(1.0, 0.0));
        let got = e.estimate(0.1, &m(3.0, 1.0));
        // (1 + 3) / 2 * 0.1 = 0.2 rad, whatever the (equal) wheels say.
        assert!((got.pose.phi - 0.2).abs() < 1e-15);
        assert_eq!(got.nu, Vec2::new(0.3, 3.0));
        e.reset();
        assert_eq!(e.estimate(0.0, &m(0.0, 5.0)).pose, Pose::default());
    }

    #[test]
    fn bad_geometry_and_period_are_refused_by_name() {
        let bad = Geometry {
            half_track: -0.1,
            ..GEOMETRY
        };
        let at = |r: Result<OdometryEstimator, BuildError>| r.unwrap_err().field().unwrap();
        let o = Odometry::default();
        let (p, nu) = (Pose::default(), Vec2::zeros());
        assert_eq!(at(o.build(0.01, bad, p, nu)).keys(), ["half_track"]);
        assert_eq!(at(o.build(0.0, GEOMETRY, p, nu)).keys(), ["control_period"]);
    }
}
