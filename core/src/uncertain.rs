//! Where a Monte Carlo parameter name leads: `[montecarlo.parameters]` scales the plant's
//! actual parameters by their names (`mass`, `motor.resistance`), and a sensor's by
//! `sensors.<kind>.<name>` (`sensors.gyro.noise_std`), every sensor of that kind.

use crate::error::ConfigError;
use crate::plant::{unknown_parameter, Plant};
use crate::sensing::Sensor;

/// Multiplies the parameter `name` by `factor`; refuses an unknown name, listing the known.
pub fn scale(
    plant: &mut dyn Plant,
    sensors: &mut [Box<dyn Sensor>],
    name: &str,
    factor: f64,
) -> Result<(), ConfigError> {
    let Some(rest) = name.strip_prefix("sensors.") else {
        return match plant.uncertain() {
            Some(u) => u.scale(name, factor),
            None => Err(unknown_parameter(name, &[])),
        };
    };
    let (kind, parameter) = rest.split_once('.').unwrap_or((rest, ""));
    let mut found = false;
    for s in sensors.iter_mut().filter(|s| s.kind().tag() == kind) {
        found = true;
        match s.uncertain() {
            Some(u) if u.names().contains(&parameter) => u.scale(parameter, factor)?,
            Some(u) => {
                let known: Vec<String> = u
                    .names()
                    .iter()
                    .map(|n| format!("sensors.{kind}.{n}"))
                    .collect();
                return Err(ConfigError::at(
                    name,
                    format!(
                        "not a parameter of the `{kind}` sensor a Monte Carlo study may scale \
                         (known: {})",
                        known.join(", ")
                    ),
                ));
            }
            None => {
                return Err(ConfigError::at(
                    name,
                    format!("the `{kind}` sensor has no parameter a Monte Carlo study may scale"),
                ))
            }
        }
    }
    if found {
        Ok(())
    } else {
        let kinds: Vec<&str> = sensors.iter().map(|s| s.kind().tag()).collect();
        Err(ConfigError::at(
            name,
            format!(
                "the scenario has no `{kind}` sensor (its sensors: {}); name a parameter as \
                 `sensors.<kind>.<name>`",
                if kinds.is_empty() {
                    "none".to_string()
                } else {
                    kinds.join(", ")
                }
            ),
        ))
    }
}
