//! What the controller measures: the true state plus seeded Gaussian noise, optionally
//! delayed by whole control samples. Off by default (exact, immediate measurement).
//!
//! ```toml
//! [sim.sensor]
//! pose_std = [0.002, 0.002, 0.01]   # x, y (m), phi (rad)
//! velocity_std = [0.01, 0.02]       # v (m/s), w (rad/s)
//! delay = 2                          # samples
//! seed = 7
//! ```

use crate::error::{non_negative_each, ConfigError};
use crate::plant::PlantState;
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use wmr_controllers::{Pose, Vec2};

/// The longest measurement delay, in control samples.
pub const MAX_DELAY: u32 = 64;

/// GaussianSensor model of the sampled loop.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianSensor {
    /// Standard deviation of the noise on the measured `x, y` (m) and `phi` (rad).
    #[serde(default, deserialize_with = "crate::exact::array")]
    pub pose_std: [f64; 3],
    /// Standard deviation of the noise on the measured `v` (m/s) and `w` (rad/s).
    #[serde(default, deserialize_with = "crate::exact::array")]
    pub velocity_std: [f64; 2],
    /// The controller at sample k sees the measurement taken at sample `k - delay` (the
    /// first measurement until then).
    #[serde(default)]
    pub delay: u32,
    /// Seed of the noise.
    #[serde(default, with = "crate::unsigned")]
    pub seed: u64,
}

impl GaussianSensor {
    /// Whether the sensor is exact and immediate.
    pub fn is_ideal(&self) -> bool {
        !self.noisy() && self.delay == 0
    }

    fn noisy(&self) -> bool {
        self.pose_std
            .iter()
            .chain(&self.velocity_std)
            .any(|&s| s > 0.0)
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), ConfigError> {
        non_negative_each("pose_std", &self.pose_std, "a noise standard deviation")?;
        non_negative_each(
            "velocity_std",
            &self.velocity_std,
            "a noise standard deviation",
        )?;
        if self.delay > MAX_DELAY {
            return Err(ConfigError::at(
                "delay",
                format!("at most {MAX_DELAY} samples, got {}", self.delay),
            ));
        }
        Ok(())
    }
}

/// The run-time sensor: its noise generator and a fixed ring of past measurements (no
/// allocation per sample).
#[derive(Debug)]
pub struct GaussianState {
    config: GaussianSensor,
    /// `config.is_ideal()` and `config.noisy()`, decided once.
    ideal: bool,
    noisy: bool,
    rng: ChaCha8Rng,
    ring: [PlantState; MAX_DELAY as usize + 1],
    taken: u64,
}

impl GaussianState {
    /// A sensor configured by `config`, its noise seeded by `config`'s seed, nothing delayed yet.
    pub fn new(config: &GaussianSensor) -> Self {
        Self {
            config: *config,
            ideal: config.is_ideal(),
            noisy: config.noisy(),
            rng: ChaCha8Rng::seed_from_u64(config.seed),
            ring: [PlantState::default(); MAX_DELAY as usize + 1],
            taken: 0,
        }
    }

    /// Whether measurements are the true state, immediately.
    #[inline]
    pub fn is_ideal(&self) -> bool {
        self.ideal
    }

    /// Takes the measurement of sample k from the true state `x` and returns what the
    /// controller sees at k.
    #[inline]
    pub fn measure(&mut self, x: &PlantState) -> PlantState {
        if self.ideal {
            return *x;
        }
        let mut m = *x;
        if self.noisy {
            let mut n = || -> f64 { StandardNormal.sample(&mut self.rng) };
            let (p, v) = (self.config.pose_std, self.config.velocity_std);
            m.pose = Pose::new(
                x.pose.x + p[0] * n(),
                x.pose.y + p[1] * n(),
                x.pose.phi + p[2] * n(),
            );
            m.nu = x.nu + Vec2::new(v[0] * n(), v[1] * n());
        }
        let len = self.ring.len() as u64;
        if self.taken == 0 {
            self.ring = [m; MAX_DELAY as usize + 1];
        }
        self.ring[(self.taken % len) as usize] = m;
        let seen = self.taken.saturating_sub(self.config.delay as u64);
        self.taken += 1;
        self.ring[(seen % len) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(x: f64) -> PlantState {
        PlantState {
            pose: Pose::new(x, 0.0, 0.0),
            nu: Vec2::new(x, 0.0),
        }
    }

    #[test]
    fn ideal_sensor_is_the_identity() {
        let mut s = GaussianState::new(&GaussianSensor::default());
        for k in 0..5 {
            assert_eq!(s.measure(&state(k as f64)), state(k as f64));
        }
    }

    #[test]
    fn delay_shifts_by_whole_samples() {
        let mut s = GaussianState::new(&GaussianSensor {
            delay: 3,
            ..GaussianSensor::default()
        });
        let seen: Vec<f64> = (0..200)
            .map(|k| s.measure(&state(k as f64)).pose.x)
            .collect();
        assert_eq!(&seen[..5], &[0.0, 0.0, 0.0, 0.0, 1.0]);
        assert!(
            (3..200).all(|k| seen[k] == (k - 3) as f64),
            "wraps the ring"
        );
    }

    #[test]
    fn noise_has_its_standard_deviation_and_is_seeded() {
        let cfg = GaussianSensor {
            pose_std: [0.0, 0.5, 0.0],
            velocity_std: [0.0, 0.0],
            delay: 0,
            seed: 11,
        };
        let draw = |cfg: &GaussianSensor| -> Vec<f64> {
            let mut s = GaussianState::new(cfg);
            (0..20_000).map(|_| s.measure(&state(0.0)).pose.y).collect()
        };
        let y = draw(&cfg);
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / y.len() as f64).sqrt();
        // Standard errors: 0.5 / sqrt(20000) ~ 0.0035 for the mean, ~0.0025 for the sd.
        assert!(
            mean.abs() < 0.015 && (sd - 0.5).abs() < 0.012,
            "{mean} {sd}"
        );
        assert_eq!(y, draw(&cfg), "same seed, same noise");
        assert_ne!(y, draw(&GaussianSensor { seed: 12, ..cfg }));
        let mut s = GaussianState::new(&cfg);
        assert_eq!(
            s.measure(&state(0.0)).pose.x,
            0.0,
            "zero std leaves x exact"
        );
    }
}
