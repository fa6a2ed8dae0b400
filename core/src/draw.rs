//! One run of an uncertainty study: a scenario with one seeded draw of its Monte Carlo
//! specification applied. The only place where a [`MonteCarlo`] and a [`Scenario`] meet.

use crate::error::ConfigError;
use crate::montecarlo::MonteCarlo;
use crate::scenario::Scenario;
use crate::uncertain;

/// One run's draw: the drawn scenario and the drawn values, in [`MonteCarlo::columns`] order.
#[derive(Clone, Debug)]
pub struct Draw {
    /// The scenario with the drawn values in place.
    pub scenario: Scenario,
    /// The drawn values, one per column of [`MonteCarlo::columns`].
    pub values: Vec<f64>,
}

impl Scenario {
    /// This scenario with the draw of run `run` of `spec` applied: actual plant parameters
    /// and sensor parameters
    /// scaled (the controller's nominal model unchanged), initial pose offset, disturbances
    /// varied, and the run's own sensor-noise seed; validated. The same `(spec.seed, run)`
    /// always gives the same scenario.
    pub fn draw(&self, spec: &MonteCarlo, run: u64) -> Result<Draw, ConfigError> {
        let drawn = spec.sample(run);
        let mut s = self.clone();
        s.name = format!("{}-run{run}", self.name);
        for (name, factor) in &drawn.factors {
            uncertain::scale(&mut *s.plant, &mut s.sensors, name, *factor)?;
        }
        let [dx, dy, dphi] = drawn.initial;
        s.initial.x += dx;
        s.initial.y += dy;
        s.initial.phi += dphi;
        if spec.varies_disturbances() {
            for (i, d) in s.disturbances.iter_mut().enumerate() {
                match d.variable() {
                    Some(v) => v.vary(&drawn.variation),
                    None => {
                        return Err(ConfigError::at(
                            "disturbance",
                            format!("disturbances[{i}] cannot be varied by a Monte Carlo study"),
                        ))
                    }
                }
            }
        }
        s.sim.sensor.seed = drawn.sensor_seed;
        // Each sensor its own stream of the run's seed (SplitMix64 steps apart).
        for (i, sensor) in s.sensors.iter_mut().enumerate() {
            let offset = (i as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            sensor.reseed(drawn.sensor_seed.wrapping_add(offset));
        }
        s.validate().map_err(|e| {
            let field = e.field();
            ConfigError::at(&field, format!("{} (in run {run})", e.message()))
        })?;
        Ok(Draw {
            scenario: s,
            values: drawn.values(),
        })
    }
}
