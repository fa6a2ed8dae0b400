//! The `gyro` sensor: the yaw rate with white noise and a bias that walks (the standard
//! rate-gyro model: angle random walk plus rate random walk, IEEE Std 952; Thrun et al.
//! 2005 for its use in localization).

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use wmr_core::error::{finite, non_negative, ConfigError, Field};
use wmr_core::plant::{unknown_parameter, UncertainParameters};
use wmr_core::sensing::{Measurements, Sensor, SensorKind, SensorRun, Truth};

/// A rate gyro about the vertical axis: `[[sensors]] type = "gyro"`. At sample `k`
///
/// ```text
/// g_k = w_k + b_k + noise_std n_k,      b_{k+1} = b_k + bias_walk sqrt(h) m_k,   b_0 = bias
/// ```
///
/// with `n_k, m_k` independent standard normal draws, seeded by `seed`: the bias's variance
/// grows as `bias_walk^2 t`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gyro {
    /// Standard deviation of the white noise per sample (rad/s), >= 0.
    pub noise_std: f64,
    /// The bias's random walk (rad/s per sqrt(s)), >= 0.
    pub bias_walk: f64,
    /// The bias at the start (rad/s).
    #[serde(default)]
    pub bias: f64,
    /// Seed of the noise.
    #[serde(default, with = "wmr_core::unsigned")]
    pub seed: u64,
}

#[typetag::serde(name = "gyro")]
impl Sensor for Gyro {
    fn kind(&self) -> SensorKind {
        SensorKind::Gyro
    }

    fn validate(&self) -> Result<(), ConfigError> {
        non_negative(
            Field::key("noise_std"),
            self.noise_std,
            "a noise standard deviation",
        )?;
        non_negative(
            Field::key("bias_walk"),
            self.bias_walk,
            "a random walk (rad/s per sqrt(s))",
        )?;
        finite(Field::key("bias"), self.bias)?;
        Ok(())
    }

    fn start(&self, h: f64) -> Box<dyn SensorRun> {
        Box::new(GyroRun {
            noise_std: self.noise_std,
            walk: self.bias_walk * h.sqrt(),
            bias: self.bias,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
        })
    }

    fn reseed(&mut self, seed: u64) {
        self.seed = seed;
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for Gyro {
    fn names(&self) -> &'static [&'static str] {
        &["noise_std", "bias_walk", "bias"]
    }

    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "noise_std" => self.noise_std *= factor,
            "bias_walk" => self.bias_walk *= factor,
            "bias" => self.bias *= factor,
            _ => return Err(unknown_parameter(name, self.names())),
        }
        Ok(())
    }
}

/// The running gyro: its bias now and its noise generator.
struct GyroRun {
    noise_std: f64,
    /// `bias_walk sqrt(h)`: the bias's step per sample.
    walk: f64,
    bias: f64,
    rng: ChaCha8Rng,
}

impl SensorRun for GyroRun {
    #[inline]
    fn measure(&mut self, truth: &Truth, out: &mut Measurements) {
        let n: f64 = StandardNormal.sample(&mut self.rng);
        let m: f64 = StandardNormal.sample(&mut self.rng);
        out.gyro = Some(truth.nu[1] + self.bias + self.noise_std * n);
        self.bias += self.walk * m;
    }
}

wmr_core::register_plugin!(Sensor,
    "a yaw-rate gyro: g = w + b + noise_std n, the bias b walking by bias_walk (rad/s per sqrt(s))",
    "gyro" => Gyro { noise_std: 0.01, bias_walk: 1e-3, bias: 0.0, seed: 5 });

#[cfg(test)]
mod tests {
    use super::*;
    use wmr_core::Vec2;

    /// `n` readings of a gyro turning at `w` rad/s, sampled every `h` s.
    fn readings(g: &Gyro, h: f64, w: f64, n: usize) -> Vec<f64> {
        let mut run = g.start(h);
        let truth = Truth {
            nu: Vec2::new(0.0, w),
            ..Truth::default()
        };
        (0..n)
            .map(|_| {
                let mut out = Measurements::default();
                run.measure(&truth, &mut out);
                out.gyro.unwrap()
            })
            .collect()
    }

    fn mean_var(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        (
            mean,
            x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0),
        )
    }

    #[test]
    fn white_noise_has_its_standard_deviation_about_rate_and_bias() {
        let g = Gyro {
            noise_std: 0.02,
            bias_walk: 0.0,
            bias: 0.1,
            seed: 9,
        };
        let n = 40_000;
        let (mean, var) = mean_var(&readings(&g, 1e-3, 0.5, n));
        // Standard errors: 0.02 / sqrt(n) = 1e-4 for the mean; the sd's is 0.02 / sqrt(2n)
        // = 7.1e-5. Five of each.
        assert!((mean - 0.6).abs() < 5e-4, "{mean}");
        assert!((var.sqrt() - 0.02).abs() < 3.6e-4, "{}", var.sqrt());
    }

    #[test]
    fn the_bias_variance_grows_as_walk_squared_times_time() {
        // Var b(t) = bias_walk^2 t: across 1000 seeds, at t = 0.25 s and t = 1 s.
        let (h, walk, seeds) = (1e-3, 0.05, 1000);
        let mut at = [Vec::new(), Vec::new()];
        for seed in 0..seeds {
            let g = Gyro {
                noise_std: 0.0,
                bias_walk: walk,
                bias: 0.0,
                seed,
            };
            let r = readings(&g, h, 0.0, 1001);
            // Reading k holds b_k, which has taken k steps: t = k h.
            at[0].push(r[250]);
            at[1].push(r[1000]);
        }
        for (x, t) in at.iter().zip([0.25, 1.0]) {
            let want = walk * walk * t;
            let (_, var) = mean_var(x);
            // The sample variance's standard error is want sqrt(2 / (seeds - 1)) = 4.5%;
            // four of them.
            assert!(
                (var - want).abs() < 4.0 * want * (2.0f64 / 999.0).sqrt(),
                "{var} vs {want} at {t}"
            );
        }
    }

    #[test]
    fn seeded_and_validated() {
        let g = Gyro {
            noise_std: 0.01,
            bias_walk: 0.01,
            bias: 0.0,
            seed: 1,
        };
        assert_eq!(readings(&g, 1e-3, 0.2, 100), readings(&g, 1e-3, 0.2, 100));
        assert_ne!(
            readings(&g, 1e-3, 0.2, 100),
            readings(&Gyro { seed: 2, ..g }, 1e-3, 0.2, 100)
        );
        let mut other = g;
        other.reseed(2);
        assert_eq!(other.seed, 2);
        other.uncertain().unwrap().scale("noise_std", 3.0).unwrap();
        assert!((other.noise_std - 0.03).abs() < 1e-15);
        let e = other.uncertain().unwrap().scale("noise", 3.0).unwrap_err();
        assert!(e.message().contains("noise_std, bias_walk, bias"), "{e}");
        let bad = Gyro {
            bias_walk: -1.0,
            ..g
        };
        assert_eq!(bad.validate().unwrap_err().field(), "bias_walk");
        let bad = Gyro {
            bias: f64::NAN,
            ..g
        };
        assert_eq!(bad.validate().unwrap_err().field(), "bias");
    }
}
