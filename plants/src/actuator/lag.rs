//! A first-order lag on the wheel torque, with an optional transport delay and rate limit: a
//! heavy robot's slow drive, or a PLC loop's latency.

use super::Command;
use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative, ConfigError, Field};
use wmr_core::plant::unknown_parameter;
use wmr_core::{Actuator, CommandPath, UncertainParameters, Vec2};

/// The wheel torque `tau_i` follows the held command `u_i` through a first-order lag,
/// `tau_c tau_i' = u_i - tau_i` (states `lag_r`, `lag_l`, N m, at rest at the start); with
/// `tau_c = 0` the torque is the command itself (no state), leaving the `command` path (a
/// transport delay, a rate limit) as the only actuator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lag {
    /// `tau_c`, the lag's time constant (s), >= 0.
    pub tau_c: f64,
    /// Transport delay and rate limit on the command.
    #[serde(default, skip_serializing_if = "super::passes")]
    pub command: Command,
}

#[typetag::serde(name = "lag")]
impl Actuator for Lag {
    #[inline]
    fn torque(&self, _t: f64, u: &Vec2, _omega: &Vec2, z: &[f64], dz: &mut [f64]) -> Vec2 {
        if self.tau_c == 0.0 {
            return *u;
        }
        for i in 0..2 {
            dz[i] = (u[i] - z[i]) / self.tau_c;
        }
        Vec2::new(z[0], z[1])
    }

    fn internal_names(&self) -> Vec<&'static str> {
        if self.tau_c == 0.0 {
            Vec::new()
        } else {
            vec!["lag_r", "lag_l"]
        }
    }

    fn command_path(&self) -> CommandPath {
        self.command.path()
    }

    fn validate(&self) -> Result<(), ConfigError> {
        non_negative(
            Field::key("tau_c"),
            self.tau_c,
            "the lag's time constant (s)",
        )?;
        self.command.validate().map_err(|e| e.within("command"))
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for Lag {
    fn names(&self) -> &'static [&'static str] {
        &["tau_c", "delay"]
    }

    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "tau_c" => self.tau_c *= factor,
            "delay" => return self.command.scale_delay(factor),
            _ => return Err(unknown_parameter(name, self.names())),
        }
        Ok(())
    }
}

wmr_core::register_plugin!(Actuator,
"a first-order lag tau_c tau' = u - tau on each wheel's torque, with an optional transport delay and rate limit",
"lag" => Lag { tau_c: 0.02, command: Command::default() },
"lag_delayed" => Lag {
    tau_c: 0.02,
    command: Command { delay: 20, ..Command::default() },
});
