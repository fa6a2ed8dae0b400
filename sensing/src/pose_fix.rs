//! The `pose_fix` sensor: the absolute pose at a lower rate than the loop's, late and noisy
//! (a motion-capture system or a GNSS receiver's stand-in).

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use wmr_controllers::estimate::HISTORY;
use wmr_core::error::{non_negative, non_negative_each, positive, ConfigError, Field};
use wmr_core::plant::{unknown_parameter, UncertainParameters};
use wmr_core::sensing::{Measurements, PoseFix, Sensor, SensorKind, SensorRun, Truth};
use wmr_core::Pose;

/// Pose fixes: `[[sensors]] type = "pose_fix"`. The pose of sample `j` with `j` a multiple
/// of `n = control rate / rate`, plus `pose_std` Gaussian noise, arrives at sample `j + d`,
/// `d = latency / h`, as a [`PoseFix`] of `age = d h`. `n` and `d` must be whole numbers
/// (checked against the control period at load), `d < HISTORY` (what the EKF can reach
/// back).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseFixes {
    /// Fixes per second (Hz), > 0; must divide the control rate `1 / h`.
    pub rate: f64,
    /// How late a fix arrives (s), >= 0, whole control periods.
    #[serde(default)]
    pub latency: f64,
    /// Standard deviation of the noise on `x, y` (m) and `phi` (rad), each >= 0.
    pub pose_std: [f64; 3],
    /// Seed of the noise.
    #[serde(default, with = "wmr_core::unsigned")]
    pub seed: u64,
}

/// `value / h` if it is a whole number (to 1e-9 of it), else `None`.
fn whole_periods(value: f64, h: f64) -> Option<u64> {
    let n = value / h;
    let whole = n.round();
    ((n - whole).abs() <= 1e-9 * whole.max(1.0)).then_some(whole as u64)
}

/// The rates nearest `want` (Hz) below and above it that divide `control` (Hz): whole
/// divisors when the control rate is a whole number of Hz, else `control / n`.
fn dividing_rates(control: f64, want: f64) -> (f64, f64) {
    let whole = control.round();
    if (control - whole).abs() < 1e-9 && (1.0..=1e7).contains(&whole) {
        let c = whole as u64;
        let divisors = (1..=c).filter(|f| c.is_multiple_of(*f)).map(|f| f as f64);
        let below = divisors.clone().filter(|&f| f <= want).fold(1.0, f64::max);
        let above = divisors.filter(|&f| f >= want).fold(whole, f64::min);
        return (below, above);
    }
    let n = (control / want).floor().max(1.0);
    (control / (n + 1.0), control / n)
}

impl PoseFixes {
    /// `(n, d)`: the periods between fixes and the latency in periods, at period `h`.
    fn periods(&self, h: f64) -> Result<(u64, u64), ConfigError> {
        let rate = 1.0 / h;
        let every = whole_periods(1.0 / self.rate, h).filter(|&n| n >= 1);
        let Some(every) = every else {
            let (below, above) = dividing_rates(rate, self.rate);
            return Err(ConfigError::at(
                "rate",
                format!(
                    "{} Hz does not divide the control rate {rate} Hz (a fix every {} \
                     periods); give a rate the control rate is a whole multiple of, such \
                     as {below} Hz or {above} Hz",
                    self.rate,
                    rate / self.rate,
                ),
            ));
        };
        match whole_periods(self.latency, h) {
            Some(d) if d < HISTORY as u64 => Ok((every, d)),
            Some(_) => Err(ConfigError::at(
                "latency",
                format!(
                    "{} s is {} control periods, beyond the {} an estimator can reach back; \
                     give at most {} s",
                    self.latency,
                    self.latency / h,
                    HISTORY - 1,
                    (HISTORY - 1) as f64 * h
                ),
            )),
            None => Err(ConfigError::at(
                "latency",
                format!(
                    "{} s is not a whole number of control periods of {h} s; give a multiple \
                     of {h} s",
                    self.latency
                ),
            )),
        }
    }
}

#[typetag::serde(name = "pose_fix")]
impl Sensor for PoseFixes {
    fn kind(&self) -> SensorKind {
        SensorKind::PoseFix
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive(Field::key("rate"), self.rate, "the fix rate (Hz)")?;
        non_negative(Field::key("latency"), self.latency, "the latency (s)")?;
        non_negative_each("pose_std", &self.pose_std, "a noise standard deviation")?;
        Ok(())
    }

    fn check_period(&self, h: f64) -> Result<(), ConfigError> {
        self.periods(h).map(|_| ())
    }

    fn start(&self, h: f64) -> Box<dyn SensorRun> {
        // Checked at load (check_period); a fix every period, on time, otherwise.
        let (every, delay) = self.periods(h).unwrap_or((1, 0));
        Box::new(PoseFixRun {
            every,
            delay,
            age: delay as f64 * h,
            std: self.pose_std,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            taken: Box::new([Pose::default(); HISTORY]),
        })
    }

    fn reseed(&mut self, seed: u64) {
        self.seed = seed;
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for PoseFixes {
    /// The noise only: the rate and the latency are whole periods, which scaling would break.
    fn names(&self) -> &'static [&'static str] {
        &["pose_std"]
    }

    /// Scales every element of `pose_std`.
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "pose_std" => self.pose_std.iter_mut().for_each(|s| *s *= factor),
            _ => return Err(unknown_parameter(name, self.names())),
        }
        Ok(())
    }
}

/// The running pose-fix sensor: the true poses of the last [`HISTORY`] samples (allocated
/// once) and the noise generator.
struct PoseFixRun {
    every: u64,
    delay: u64,
    age: f64,
    std: [f64; 3],
    rng: ChaCha8Rng,
    taken: Box<[Pose; HISTORY]>,
}

impl SensorRun for PoseFixRun {
    #[inline]
    fn measure(&mut self, truth: &Truth, out: &mut Measurements) {
        let k = truth.k;
        self.taken[(k % HISTORY as u64) as usize] = truth.pose;
        let Some(j) = k.checked_sub(self.delay) else {
            return;
        };
        if !j.is_multiple_of(self.every) {
            return;
        }
        let p = self.taken[(j % HISTORY as u64) as usize];
        let mut n = || -> f64 { StandardNormal.sample(&mut self.rng) };
        let s = self.std;
        out.pose_fix = Some(PoseFix {
            pose: Pose::new(p.x + s[0] * n(), p.y + s[1] * n(), p.phi + s[2] * n()),
            age: self.age,
        });
    }
}

wmr_core::register_plugin!(Sensor,
    "absolute pose fixes at `rate` Hz (dividing the control rate), `latency` s late (whole periods), with Gaussian noise",
    "pose_fix" => PoseFixes { rate: 10.0, latency: 0.02, pose_std: [0.01, 0.01, 0.02], seed: 3 });

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixes_come_every_n_samples_d_samples_late() {
        let s = PoseFixes {
            rate: 250.0,
            latency: 0.003,
            pose_std: [0.0; 3],
            seed: 0,
        };
        let h = 1e-3;
        s.check_period(h).unwrap();
        let mut run = s.start(h);
        let mut got = Vec::new();
        for k in 0..20u64 {
            let truth = Truth {
                k,
                pose: Pose::new(k as f64, 0.0, 0.0),
                ..Truth::default()
            };
            let mut out = Measurements::default();
            run.measure(&truth, &mut out);
            if let Some(f) = out.pose_fix {
                got.push((k, f.pose.x, f.age));
            }
        }
        // Taken at 0, 4, 8, 12, 16; arriving 3 samples later.
        let want: Vec<_> = [0u64, 4, 8, 12, 16]
            .iter()
            .filter(|&&j| j + 3 < 20)
            .map(|&j| (j + 3, j as f64, 3.0 * h))
            .collect();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert_eq!((g.0, g.1), (w.0, w.1));
            assert!((g.2 - w.2).abs() < 1e-15);
        }
    }

    #[test]
    fn a_rate_or_latency_that_does_not_fit_the_period_is_refused_with_the_fix() {
        let s = PoseFixes {
            rate: 30.0,
            latency: 0.02,
            pose_std: [0.01; 3],
            seed: 0,
        };
        let e = s.check_period(1e-3).unwrap_err();
        assert_eq!(e.field(), "rate");
        assert!(
            e.message()
                .contains("does not divide the control rate 1000 Hz")
                && e.message().contains("such as 25 Hz or 40 Hz"),
            "{e}"
        );
        let e = PoseFixes {
            latency: 0.0025,
            rate: 10.0,
            ..s
        }
        .check_period(1e-3)
        .unwrap_err();
        assert_eq!(e.field(), "latency");
        let e = PoseFixes {
            latency: 0.3,
            rate: 10.0,
            ..s
        }
        .check_period(1e-3)
        .unwrap_err();
        assert!(e.message().contains("beyond the 127"), "{e}");
        assert!(PoseFixes { rate: 10.0, ..s }.check_period(1e-3).is_ok());
        assert_eq!(
            PoseFixes { rate: 0.0, ..s }.validate().unwrap_err().field(),
            "rate"
        );
        assert_eq!(
            PoseFixes {
                pose_std: [0.0, -1.0, 0.0],
                ..s
            }
            .validate()
            .unwrap_err()
            .field(),
            "pose_std[1]"
        );
    }
}
