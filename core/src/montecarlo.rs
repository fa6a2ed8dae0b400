//! A Monte Carlo study's specification: what varies between runs (the plant's actual
//! parameters, the disturbances, the initial state), how a run is judged a success, and one
//! seeded draw of a scenario from it. The runner that spreads runs over cores lives in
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
//! [montecarlo.parameters] # factors on the plant's ACTUAL parameters
//! mass = { uniform = [0.5, 1.5] }
//! inertia = { normal = [1.0, 0.1] }
//! [montecarlo.initial]    # offsets added to the initial state
//! x = { uniform = [-0.2, 0.2] }
//! [montecarlo.disturbance] # applied to every disturbance
//! amplitude = { uniform = [0.0, 1.5] }
//! onset = { uniform = [-5.0, 5.0] }
//! ```

use crate::disturbance::Variation;
use crate::error::{finite, positive, ConfigError};
use crate::scenario::Scenario;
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
    Uniform([f64; 2]),
    /// Gaussian with `[mean, standard deviation]`.
    Normal([f64; 2]),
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
            Spread::Fixed(v) => finite(field, v).map(|_| ()),
            Spread::Uniform([lo, hi]) => {
                finite(&format!("{field}.uniform[0]"), lo)?;
                finite(&format!("{field}.uniform[1]"), hi)?;
                if lo > hi {
                    return Err(ConfigError::new(
                        field,
                        format!("uniform = [low, high] needs low <= high, got [{lo}, {hi}]"),
                    ));
                }
                Ok(())
            }
            Spread::Normal([mean, std]) => {
                finite(&format!("{field}.normal[0]"), mean)?;
                finite(&format!("{field}.normal[1]"), std)?;
                if std < 0.0 {
                    return Err(ConfigError::new(
                        field,
                        format!("normal = [mean, std] needs std >= 0, got {std}"),
                    ));
                }
                Ok(())
            }
        }
    }

    /// A factor must stay positive over every practical draw.
    fn validate_factor(&self, field: &str) -> Result<(), ConfigError> {
        self.validate(field)?;
        if self.practical_min() <= 0.0 {
            return Err(ConfigError::new(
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
    #[serde(default = "MonteCarlo::default_runs")]
    pub runs: u64,
    /// Seed of every draw.
    #[serde(default)]
    pub seed: u64,
    /// A run succeeds when it completes and its max position error after `transient` is
    /// below this (m).
    #[serde(default = "MonteCarlo::default_threshold")]
    pub threshold: f64,
    /// Start of the post-transient window (s).
    #[serde(default = "MonteCarlo::default_transient")]
    pub transient: f64,
    /// Factors on the plant's actual parameters, by name (the plant's
    /// `uncertain_parameters`: `mass`, `inertia`, `wheel_radius`, `half_track` for the
    /// differential drive).
    #[serde(default)]
    pub parameters: BTreeMap<String, Spread>,
    #[serde(default)]
    pub initial: InitialSpread,
    #[serde(default)]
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

/// One run's draw: the drawn scenario and the drawn values, in [`MonteCarlo::columns`] order.
#[derive(Clone, Debug)]
pub struct Draw {
    pub scenario: Scenario,
    pub values: Vec<f64>,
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

    /// Checks the spreads against `base` (names the plant knows, positive factors, a
    /// transient inside the run); the error names the field.
    pub fn validate(&self, base: &Scenario) -> Result<(), ConfigError> {
        if self.runs == 0 {
            return Err(ConfigError::new("runs", "must be >= 1"));
        }
        positive("threshold", self.threshold, "the success threshold (m)")?;
        finite("transient", self.transient)?;
        if !(self.transient >= 0.0 && self.transient < base.sim.t_end) {
            return Err(ConfigError::new(
                "transient",
                format!(
                    "must lie in [0, t_end = {}), got {}",
                    base.sim.t_end, self.transient
                ),
            ));
        }
        let mut plant = base.plant.clone();
        for (name, spread) in &self.parameters {
            let field = format!("parameters.{name}");
            spread.validate_factor(&field)?;
            plant
                .scale_actual(name, 1.0)
                .map_err(|e| e.within("parameters"))?;
        }
        self.initial.x.validate("initial.x")?;
        self.initial.y.validate("initial.y")?;
        self.initial.phi.validate("initial.phi")?;
        let d = &self.disturbance;
        d.amplitude.validate("disturbance.amplitude")?;
        if d.amplitude.practical_min() < 0.0 {
            return Err(ConfigError::new(
                "disturbance.amplitude",
                "an amplitude factor must stay >= 0",
            ));
        }
        d.frequency.validate("disturbance.frequency")?;
        d.onset.validate("disturbance.onset")?;
        let varies = *d != DisturbanceSpread::default();
        if varies {
            let unit = Variation {
                amplitude: 1.0,
                frequency: 1.0,
                onset_shift: 0.0,
            };
            for (i, dist) in base.disturbances.iter().enumerate() {
                dist.clone()
                    .vary(&unit)
                    .map_err(|e| e.within(&format!("disturbances[{i}]")))?;
            }
        }
        Ok(())
    }

    /// The scenario of run `run`: `base` with one draw applied, validated. The same
    /// `(seed, run)` always gives the same draw.
    pub fn draw(&self, base: &Scenario, run: u64) -> Result<Draw, ConfigError> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(run);
        let mut s = base.clone();
        s.montecarlo = None;
        s.name = format!("{}#{run}", base.name);
        let mut values = Vec::with_capacity(self.parameters.len() + 6);
        for (name, spread) in &self.parameters {
            let f = spread.sample(&mut rng);
            s.plant.scale_actual(name, f)?;
            values.push(f);
        }
        let (dx, dy, dphi) = (
            self.initial.x.sample(&mut rng),
            self.initial.y.sample(&mut rng),
            self.initial.phi.sample(&mut rng),
        );
        s.initial.x += dx;
        s.initial.y += dy;
        s.initial.phi += dphi;
        let d = &self.disturbance;
        let v = Variation {
            amplitude: d.amplitude.sample(&mut rng),
            frequency: d.frequency.sample(&mut rng),
            onset_shift: d.onset.sample(&mut rng),
        };
        if *d != DisturbanceSpread::default() {
            for dist in &mut s.disturbances {
                dist.vary(&v)?;
            }
        }
        values.extend([dx, dy, dphi, v.amplitude, v.frequency, v.onset_shift]);
        // Each run's sensor noise is its own, drawn from the run's stream.
        s.sim.sensor.seed = rng.random();
        s.validate()
            .map_err(|e| ConfigError::new(e.field, format!("{} (in run {run})", e.message)))?;
        Ok(Draw {
            scenario: s,
            values,
        })
    }
}
