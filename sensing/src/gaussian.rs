//! The `gaussian` sensor: the full state `(pose, nu)` plus seeded Gaussian noise, optionally
//! delayed by whole samples; `wmr_core`'s [`GaussianSensor`] (the `[sim.sensor]` model) as a
//! plug-in, drawing the same noise for the same seed.

use serde::{Deserialize, Serialize};
use wmr_core::error::ConfigError;
use wmr_core::plant::{unknown_parameter, UncertainParameters};
use wmr_core::sensing::{Measurements, Sensor, SensorKind, SensorRun, Truth};
use wmr_core::sensor::GaussianState;
use wmr_core::{GaussianSensor, PlantState};

/// A full-state sensor: `[[sensors]] type = "gaussian"` with the fields of
/// [`GaussianSensor`] (`pose_std`, `velocity_std`, `delay`, `seed`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Gaussian(pub GaussianSensor);

#[typetag::serde(name = "gaussian")]
impl Sensor for Gaussian {
    fn kind(&self) -> SensorKind {
        SensorKind::State
    }

    fn validate(&self) -> Result<(), ConfigError> {
        self.0.validate()
    }

    fn start(&self, _h: f64) -> Box<dyn SensorRun> {
        Box::new(GaussianRun(GaussianState::new(&self.0)))
    }

    fn reseed(&mut self, seed: u64) {
        self.0.seed = seed;
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for Gaussian {
    fn names(&self) -> &'static [&'static str] {
        &["pose_std", "velocity_std"]
    }

    /// Scales every element of `pose_std` or of `velocity_std`.
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "pose_std" => self.0.pose_std.iter_mut().for_each(|s| *s *= factor),
            "velocity_std" => self.0.velocity_std.iter_mut().for_each(|s| *s *= factor),
            _ => return Err(unknown_parameter(name, self.names())),
        }
        Ok(())
    }
}

/// The running full-state sensor.
struct GaussianRun(GaussianState);

impl SensorRun for GaussianRun {
    #[inline]
    fn measure(&mut self, truth: &Truth, out: &mut Measurements) {
        let m = self.0.measure(&PlantState {
            pose: truth.pose,
            nu: truth.nu,
        });
        out.state = Some((m.pose, m.nu));
    }
}

wmr_core::register_plugin!(Sensor,
"the full state (pose, nu) plus seeded Gaussian noise, delayed by `delay` samples (the [sim.sensor] model)",
"gaussian" => Gaussian(GaussianSensor {
    pose_std: [0.002, 0.002, 0.01],
    velocity_std: [0.01, 0.02],
    delay: 0,
    seed: 7,
}));

#[cfg(test)]
mod tests {
    use super::*;
    use wmr_core::{Pose, Vec2};

    #[test]
    fn draws_what_the_legacy_sensor_draws_for_the_same_seed() {
        let cfg = GaussianSensor {
            pose_std: [0.1, 0.2, 0.3],
            velocity_std: [0.4, 0.5],
            delay: 2,
            seed: 3,
        };
        let mut legacy = GaussianState::new(&cfg);
        let mut run = Gaussian(cfg).start(1e-3);
        for k in 0..50u64 {
            let x = PlantState {
                pose: Pose::new(k as f64, 1.0, 2.0),
                nu: Vec2::new(0.5, -0.5),
            };
            let truth = Truth {
                k,
                pose: x.pose,
                nu: x.nu,
                ..Truth::default()
            };
            let mut out = Measurements::default();
            run.measure(&truth, &mut out);
            let want = legacy.measure(&x);
            assert_eq!(out.state, Some((want.pose, want.nu)), "sample {k}");
        }
    }

    #[test]
    fn a_bad_field_is_named() {
        let bad = Gaussian(GaussianSensor {
            velocity_std: [0.1, -1.0],
            ..GaussianSensor::default()
        });
        assert_eq!(bad.validate().unwrap_err().field(), "velocity_std[1]");
    }
}
