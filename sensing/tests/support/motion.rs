//! A test harness of its own: a differential-drive robot's true motion (pose by exact arcs,
//! written with `sin` differences, independent of the estimators' chord form), its velocity a
//! random walk (white-noise accelerations), its wheels' angles; and the measurements of the
//! `encoders`, `gyro` and `pose_fix` sensors at each sample.

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use wmr_controllers::{Geometry, Measurements, Pose, Vec2};
use wmr_core::sensing::{Sensor, SensorRun, Truth};
use wmr_sensing::{Encoders, Gyro, PoseFixes};

/// The true robot and its motion's randomness.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    /// Control period (s).
    pub h: f64,
    /// True wheel radius and half-track (m).
    pub r: f64,
    pub b: f64,
    /// Starting body velocity.
    pub nu0: Vec2,
    /// White-noise accelerations (m/s^2, rad/s^2 per sqrt(Hz)).
    pub accel: [f64; 2],
}

impl Motion {
    /// The true geometry, as the estimators' nominal one.
    pub fn geometry(&self) -> Geometry {
        Geometry {
            wheel_radius: self.r,
            half_track: self.b,
        }
    }

    /// `n` samples of the truth: sample 0 at the origin, then over each period the robot
    /// drives the arc of the velocity it had at its start, which then steps by
    /// `accel sqrt(h) N(0, 1)`.
    pub fn truths(&self, seed: u64, n: usize) -> Vec<Truth> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut t = Truth {
            nu: self.nu0,
            ..Truth::default()
        };
        let mut out = Vec::with_capacity(n);
        for k in 0..n as u64 {
            t.k = k;
            t.t = k as f64 * self.h;
            out.push(t);
            let (v, w, h) = (t.nu[0], t.nu[1], self.h);
            let p = t.pose;
            let phi = p.phi + w * h;
            t.pose = if (w * h).abs() > 1e-9 {
                Pose::new(
                    p.x + v / w * (phi.sin() - p.phi.sin()),
                    p.y - v / w * (phi.cos() - p.phi.cos()),
                    phi,
                )
            } else {
                Pose::new(p.x + v * h * p.phi.cos(), p.y + v * h * p.phi.sin(), phi)
            };
            t.wheel_speeds = Vec2::new((v + self.b * w) / self.r, (v - self.b * w) / self.r);
            t.wheel_angles += t.wheel_speeds * h;
            let mut n = || -> f64 { StandardNormal.sample(&mut rng) };
            t.nu += Vec2::new(self.accel[0] * n(), self.accel[1] * n()) * h.sqrt();
        }
        out
    }
}

/// The sensors of an EKF run.
#[derive(Clone, Copy, Debug)]
pub struct Suite {
    pub encoders: Encoders,
    pub gyro: Gyro,
    pub fixes: PoseFixes,
}

impl Suite {
    /// Each sample's measurements of `truths`, the sensors started at period `h`.
    pub fn measure(&self, h: f64, truths: &[Truth]) -> Vec<Measurements> {
        self.fixes.check_period(h).unwrap();
        let mut runs: Vec<Box<dyn SensorRun>> =
            [&self.encoders as &dyn Sensor, &self.gyro, &self.fixes]
                .iter()
                .map(|s| {
                    s.validate().unwrap();
                    s.start(h)
                })
                .collect();
        truths
            .iter()
            .map(|t| {
                let mut m = Measurements::default();
                for r in &mut runs {
                    r.measure(t, &mut m);
                }
                m
            })
            .collect()
    }
}
