//! The actuators of an `actuated` plant ([`wmr_core::Actuator`] plug-ins, one file each):
//! [`DcMotor`], [`Lag`] and [`Saturation`]; and [`Command`], the transport delay and rate
//! limit any of them may put on the law's command. See docs/model.md, "Actuators".

mod dc_motor;
mod lag;
mod saturation;

pub use dc_motor::{Control, DcMotor};
pub use lag::Lag;
pub use saturation::Saturation;

use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative, ConfigError, Field};
use wmr_core::CommandPath;

/// The way from the law to the actuator (`[plant.actuator.command]`): a transport delay, in
/// whole control periods (`delay`) or in seconds (`delay_seconds`, refused at load unless a
/// whole number of periods), and a rate limit (input units per second). Nothing by default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Command {
    /// Whole control periods between the law's command and the actuator's receiving it.
    #[serde(skip_serializing_if = "is_zero")]
    pub delay: u32,
    /// The same delay in seconds, instead of `delay`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delay_seconds: Option<f64>,
    /// The most the delivered command may change per second, per wheel (N m/s or V/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rate_limit: Option<f64>,
}

/// Whether the command passes unchanged (left out of a written table).
fn passes(c: &Command) -> bool {
    c.path().is_identity()
}

/// Whether a count is zero (left out of a written table).
fn is_zero(n: &u32) -> bool {
    *n == 0
}

impl Command {
    /// The command path the simulator applies.
    pub fn path(&self) -> CommandPath {
        CommandPath {
            delay: self.delay,
            rate_limit: self.rate_limit,
            delay_seconds: self.delay_seconds,
        }
    }

    /// Multiplies the transport delay by `factor`, rounded to whole control periods: what a
    /// Monte Carlo study's `motor.delay` draw does. A delay given in seconds is refused (its
    /// scaled value would fall between periods): give it as `delay = N` periods to vary it.
    pub fn scale_delay(&mut self, factor: f64) -> Result<(), ConfigError> {
        if self.delay_seconds.is_some() {
            return Err(ConfigError::at(
                "delay",
                "a Monte Carlo study varies a delay given in control periods; write the \
                 actuator's `command.delay = N` instead of `delay_seconds`",
            ));
        }
        let scaled = (self.delay as f64 * factor).round();
        if !(scaled >= 0.0 && scaled <= wmr_core::command_path::MAX_COMMAND_DELAY as f64) {
            return Err(ConfigError::at(
                "delay",
                format!(
                    "{} periods times {factor} is outside 0..={} periods",
                    self.delay,
                    wmr_core::command_path::MAX_COMMAND_DELAY
                ),
            ));
        }
        self.delay = scaled as u32;
        Ok(())
    }

    /// Refuses a delay given both ways, a negative one, and a non-positive rate limit.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(s) = self.delay_seconds {
            non_negative(Field::key("delay_seconds"), s, "the transport delay (s)")?;
            if self.delay > 0 {
                return Err(ConfigError::at(
                    "delay_seconds",
                    "the delay is given twice; keep `delay` (periods) or `delay_seconds`",
                ));
            }
        }
        self.path().validate()
    }
}
