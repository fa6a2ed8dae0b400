//! A Monte Carlo study's specification, plain data: what varies between runs (the plant's
//! actual parameters, the disturbances, the initial state), how a run is judged a success,
//! and the seeded values of one run. Applying them to a scenario is
//! [`Scenario::draw`](crate::Scenario::draw); the runner that spreads runs over cores lives in
//! `wmr-studies`.
//!
//! In a scenario file, the `[montecarlo]` table:
//!
//! ```toml
//! [montecarlo]
//! runs = 200
//! seed = 7
//! threshold = 0.01        # m: success if the max position error after `transient` is below
//! transient = 15.0        # s
//! [montecarlo.parameters] # factors on the plant's ACTUAL parameters (a sensor's: sensors.gyro.noise_std)
//! mass = { uniform = [0.5, 1.5] }
//! inertia = { normal = [1.0, 0.1] }
//! [montecarlo.initial]    # offsets added to the initial state
//! x = { uniform = [-0.2, 0.2] }
//! [montecarlo.disturbance] # applied to every disturbance
//! amplitude = { uniform = [0.0, 1.5] }
//! onset = { uniform = [-5.0, 5.0] }
//! ```

use crate::disturbance::{Disturbance, Variation};
use crate::error::{finite, positive, ConfigError, Field, Shown};
use crate::plant::Plant;
use crate::sensing::Sensor;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A scalar distribution.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Spread {
    /// Always this value.
    Fixed(f64),
    /// Uniform on `[low, high]`.
    Uniform(#[serde(deserialize_with = "crate::exact::array")] [f64; 2]),
    /// Gaussian with `[mean, standard deviation]`.
    Normal(#[serde(deserialize_with = "crate::exact::array")] [f64; 2]),
}

impl Spread {
    /// One draw.
    pub fn sample(&self, rng: &mut ChaCha8Rng) -> f64 {
        match *self {
            Spread::Fixed(v) => v,
            Spread::Uniform([lo, hi]) if lo == hi => lo,
            Spread::Uniform([lo, hi]) => rng.random_range(lo..=hi),
            Spread::Normal([mean, std]) => {
                let z: f64 = StandardNormal.sample(rng);
                mean + std * z
            }
        }
    }

    /// The smallest value a draw can practically take (six standard deviations for a normal).
    fn practical_min(&self) -> f64 {
        match *self {
            Spread::Fixed(v) => v,
            Spread::Uniform([lo, _]) => lo,
            Spread::Normal([mean, std]) => mean - 6.0 * std,
        }
    }

    fn validate(&self, field: &str) -> Result<(), ConfigError> {
        match *self {
            Spread::Fixed(v) if !v.is_finite() => Err(ConfigError::at(
                field,
                format!("must be a finite number, got {v}"),
            )),
            Spread::Fixed(_) => Ok(()),
            Spread::Uniform([lo, hi]) => {
                finite_at(field, "uniform", 0, lo)?;
                finite_at(field, "uniform", 1, hi)?;
                if !(hi - lo).is_finite() {
                    return Err(ConfigError::at(
                        field,
                        format!(
                            "uniform = [{lo:?}, {hi:?}] is wider than a number can hold; narrow it"
                        ),
                    ));
                }
                if lo > hi {
                    return Err(ConfigError::at(
                        field,
                        format!(
                            "uniform = [low, high] needs low <= high, got [{}, {}]",
                            Shown(lo),
                            Shown(hi)
                        ),
                    ));
                }
                Ok(())
            }
            Spread::Normal([mean, std]) => {
                finite_at(field, "normal", 0, mean)?;
                finite_at(field, "normal", 1, std)?;
                if std < 0.0 {
                    return Err(ConfigError::at(
                        field,
                        format!("normal = [mean, std] needs std >= 0, got {}", Shown(std)),
                    ));
                }
                Ok(())
            }
        }
    }

    /// The largest value a draw can practically take (six standard deviations for a normal).
    fn practical_max(&self) -> f64 {
        match *self {
            Spread::Fixed(v) => v,
            Spread::Uniform([_, hi]) => hi,
            Spread::Normal([mean, std]) => mean + 6.0 * std,
        }
    }

    /// An angle offset must stay within [`crate::error::MAX_ANGLE`] over every practical draw.
    fn validate_angle(&self, field: &str) -> Result<(), ConfigError> {
        self.validate(field)?;
        crate::error::angle(field, self.practical_min())?;
        crate::error::angle(field, self.practical_max())
    }

    /// A factor must stay positive over every practical draw.
    fn validate_factor(&self, field: &str) -> Result<(), ConfigError> {
        self.validate(field)?;
        if self.practical_min() <= 0.0 {
            return Err(ConfigError::at(
                field,
                format!(
                    "a factor must stay > 0, but this spread reaches {} (narrow it)",
                    self.practical_min()
                ),
            ));
        }
        Ok(())
    }
}

/// Refuses a non-finite bound of a spread, naming `field.kind[i]`.
fn finite_at(field: &str, kind: &str, i: usize, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(
            ConfigError::at_element(kind, i, format!("must be a finite number, got {v}"))
                .within(field),
        )
    }
}

fn zero() -> Spread {
    Spread::Fixed(0.0)
}

fn one() -> Spread {
    Spread::Fixed(1.0)
}

/// Offsets added to the scenario's initial state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpread {
    /// m.
    #[serde(default = "zero")]
    pub x: Spread,
    /// m.
    #[serde(default = "zero")]
    pub y: Spread,
    /// rad.
    #[serde(default = "zero")]
    pub phi: Spread,
}

impl Default for InitialSpread {
    fn default() -> Self {
        Self {
            x: zero(),
            y: zero(),
            phi: zero(),
        }
    }
}

/// Variation applied to every disturbance of the scenario (see [`Variation`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSpread {
    /// Factor on amplitudes.
    #[serde(default = "one")]
    pub amplitude: Spread,
    /// Factor on frequencies.
    #[serde(default = "one")]
    pub frequency: Spread,
    /// Shift of the onset time (s).
    #[serde(default = "zero")]
    pub onset: Spread,
}

impl Default for DisturbanceSpread {
    fn default() -> Self {
        Self {
            amplitude: one(),
            frequency: one(),
            onset: zero(),
        }
    }
}

/// What a Monte Carlo study varies and how it judges a run. Run `i` of seed `s` draws from
/// ChaCha8 seeded with `s` on stream `i`, so a run's draw does not depend on which thread
/// ran it or on how many runs there are.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarlo {
    /// Number of runs.
    #[serde(
        default = "MonteCarlo::default_runs",
        serialize_with = "crate::unsigned::serialize"
    )]
    pub runs: u64,
    /// Seed of every draw.
    #[serde(default, with = "crate::unsigned")]
    pub seed: u64,
    /// A run succeeds when it completes and its max position error after `transient` is
    /// below this (m).
    #[serde(default = "MonteCarlo::default_threshold")]
    pub threshold: f64,
    /// Start of the post-transient window (s).
    #[serde(default = "MonteCarlo::default_transient")]
    pub transient: f64,
    /// Factors on the plant's actual parameters, by name (the plant's
    /// [`crate::UncertainParameters::names`]: `mass`, `inertia`, `wheel_radius`, `half_track` for the
    /// differential drive).
    #[serde(default)]
    pub parameters: BTreeMap<String, Spread>,
    #[serde(default)]
    /// Spreads of the initial state's fields.
    pub initial: InitialSpread,
    #[serde(default)]
    /// Spreads of the disturbances' amplitudes.
    pub disturbance: DisturbanceSpread,
}

impl Default for MonteCarlo {
    /// The uncertainty set used for a scenario without a `[montecarlo]` table: actual mass and
    /// inertia within +-50%, initial pose offsets up to 0.2 m and 0.5 rad, disturbance
    /// amplitude 0 to 1.5 times and frequency 0.5 to 1.5 times the scenario's, onset moved by
    /// up to 5 s; 100 runs, seed 0, success below 1 cm after 15 s.
    fn default() -> Self {
        let u = |lo: f64, hi: f64| Spread::Uniform([lo, hi]);
        Self {
            runs: Self::default_runs(),
            seed: 0,
            threshold: Self::default_threshold(),
            transient: Self::default_transient(),
            parameters: [("mass", u(0.5, 1.5)), ("inertia", u(0.5, 1.5))]
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
            initial: InitialSpread {
                x: u(-0.2, 0.2),
                y: u(-0.2, 0.2),
                phi: u(-0.5, 0.5),
            },
            disturbance: DisturbanceSpread {
                amplitude: u(0.0, 1.5),
                frequency: u(0.5, 1.5),
                onset: u(-5.0, 5.0),
            },
        }
    }
}

/// The values drawn for one run, before they are applied to a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawn {
    /// A factor per actual parameter, in [`MonteCarlo::parameters`] order.
    pub factors: Vec<(String, f64)>,
    /// Offsets `(x, y, phi)` added to the initial pose (m, m, rad).
    pub initial: [f64; 3],
    /// The variation applied to every disturbance.
    pub variation: Variation,
    /// Seed of the run's own sensor noise.
    pub sensor_seed: u64,
}

impl Drawn {
    /// The drawn values in [`MonteCarlo::columns`] order.
    pub fn values(&self) -> Vec<f64> {
        let v = &self.variation;
        self.factors
            .iter()
            .map(|(_, f)| *f)
            .chain(self.initial)
            .chain([v.amplitude, v.frequency, v.onset_shift])
            .collect()
    }
}

impl MonteCarlo {
    fn default_runs() -> u64 {
        100
    }
    fn default_threshold() -> f64 {
        0.01
    }
    fn default_transient() -> f64 {
        15.0
    }

    /// Names of the drawn values: each parameter factor, then `x0, y0, phi0` offsets, then
    /// the disturbance `amplitude`, `frequency` factors and `onset_shift`.
    pub fn columns(&self) -> Vec<String> {
        self.parameters
            .keys()
            .cloned()
            .chain(["x0", "y0", "phi0", "amplitude", "frequency", "onset_shift"].map(String::from))
            .collect()
    }

    /// Checks the spreads against the scenario they apply to (its final time `t_end`, its
    /// plant's uncertain parameters, its disturbances); the error names the field.
    pub fn validate(
        &self,
        t_end: f64,
        plant: &dyn Plant,
        sensors: &[Box<dyn Sensor>],
        disturbances: &[Box<dyn Disturbance>],
    ) -> Result<(), ConfigError> {
        if self.runs == 0 {
            return Err(ConfigError::at("runs", "must be >= 1"));
        }
        positive(
            Field::key("threshold"),
            self.threshold,
            "the success threshold (m)",
        )?;
        finite(Field::key("transient"), self.transient)?;
        if !(self.transient >= 0.0 && self.transient < t_end) {
            return Err(ConfigError::at(
                "transient",
                format!(
                    "must lie in [0, t_end = {}), got {}",
                    Shown(t_end),
                    Shown(self.transient)
                ),
            ));
        }
        let mut plant = dyn_clone::clone_box(plant);
        let mut sensors = sensors.to_vec();
        for (name, spread) in &self.parameters {
            let field = format!("parameters.{name}");
            spread.validate_factor(&field)?;
            crate::uncertain::scale(&mut *plant, &mut sensors, name, 1.0)
                .map_err(|e| e.within("parameters"))?;
        }
        self.initial.x.validate("initial.x")?;
        self.initial.y.validate("initial.y")?;
        self.initial.phi.validate_angle("initial.phi")?;
        let d = &self.disturbance;
        d.amplitude.validate("disturbance.amplitude")?;
        if d.amplitude.practical_min() < 0.0 {
            return Err(ConfigError::at(
                "disturbance.amplitude",
                "an amplitude factor must stay >= 0",
            ));
        }
        d.frequency.validate("disturbance.frequency")?;
        if d.frequency.practical_min() < 0.0 {
            return Err(ConfigError::at(
                "disturbance.frequency",
                "a frequency factor must stay >= 0",
            ));
        }
        d.onset.validate("disturbance.onset")?;
        if self.varies_disturbances() {
            for (i, dist) in disturbances.iter().enumerate() {
                if dyn_clone::clone_box(&**dist).variable().is_none() {
                    return Err(ConfigError::at(
                        "disturbance",
                        format!(
                            "disturbances[{i}] cannot be varied by a Monte Carlo study;                              remove [montecarlo.disturbance] or that disturbance"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether the study varies the disturbances at all.
    pub fn varies_disturbances(&self) -> bool {
        self.disturbance != DisturbanceSpread::default()
    }

    /// The values of run `run`, drawn from ChaCha8 seeded with [`MonteCarlo::seed`] on stream
    /// `run`: the same `(seed, run)` always gives the same values.
    pub fn sample(&self, run: u64) -> Drawn {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(run);
        let factors = self
            .parameters
            .iter()
            .map(|(name, spread)| (name.clone(), spread.sample(&mut rng)))
            .collect();
        let initial = [
            self.initial.x.sample(&mut rng),
            self.initial.y.sample(&mut rng),
            self.initial.phi.sample(&mut rng),
        ];
        let d = &self.disturbance;
        let variation = Variation {
            amplitude: d.amplitude.sample(&mut rng),
            frequency: d.frequency.sample(&mut rng),
            onset_shift: d.onset.sample(&mut rng),
        };
        Drawn {
            factors,
            initial,
            variation,
            sensor_seed: rng.random(),
        }
    }
}
