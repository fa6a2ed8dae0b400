//! Today's saturating motor as an actuator: the `torque_limit` of `differential_drive` and,
//! optionally, a DC motor's torque-speed line (the [`Motor`] of the `torque_qp` law).

use super::Command;
use serde::{Deserialize, Serialize};
use wmr_controllers::Motor;
use wmr_core::error::{positive, ConfigError, Field};
use wmr_core::plant::unknown_parameter;
use wmr_core::{Actuator, CommandPath, UncertainParameters, Vec2};

/// A saturating torque source per wheel: each sample the commanded torque is clamped to
/// `[-torque_limit, torque_limit]` (exactly `differential_drive`'s `torque_limit`: the trace's
/// applied torque is the clamped one); with a `motor` the wheel torque is further bounded by
/// the torque-speed line at the wheel's speed, `|tau_i| <= clamp(stall (1 - |omega_i| /
/// free_speed), 0, torque_limit)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Saturation {
    /// The largest torque per wheel (N m), > 0.
    pub torque_limit: f64,
    /// The torque-speed line, none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor: Option<Motor>,
    /// Transport delay and rate limit on the command.
    #[serde(default, skip_serializing_if = "super::passes")]
    pub command: Command,
}

#[typetag::serde(name = "saturation")]
impl Actuator for Saturation {
    #[inline]
    fn torque(&self, _t: f64, u: &Vec2, omega: &Vec2, _z: &[f64], _dz: &mut [f64]) -> Vec2 {
        match &self.motor {
            None => *u,
            Some(m) => Vec2::from_fn(|i, _| {
                let line = m.stall_torque * (1.0 - omega[i].abs() / m.free_speed);
                // Comparisons rather than clamp: a non-finite speed gives NaN, not a panic.
                let l = if line > self.torque_limit {
                    self.torque_limit
                } else if line > 0.0 {
                    line
                } else {
                    0.0
                };
                u[i].max(-l).min(l)
            }),
        }
    }

    fn command_path(&self) -> CommandPath {
        self.command.path()
    }

    /// `clamp(u_i, -torque_limit, torque_limit)`, as `differential_drive` does.
    #[inline]
    fn actuate(&self, u: &Vec2) -> Vec2 {
        let l = self.torque_limit;
        Vec2::new(u[0].clamp(-l, l), u[1].clamp(-l, l))
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive(
            Field::key("torque_limit"),
            self.torque_limit,
            "the actuator torque limit (N m)",
        )?;
        if let Some(m) = &self.motor {
            let at = |k| Field::key(k).within("motor");
            positive(at("stall_torque"), m.stall_torque, "the stall torque (N m)")?;
            positive(
                at("free_speed"),
                m.free_speed,
                "the no-load wheel speed (rad/s)",
            )?;
        }
        self.command.validate().map_err(|e| e.within("command"))
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for Saturation {
    fn names(&self) -> &'static [&'static str] {
        &["torque_limit"]
    }

    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "torque_limit" => self.torque_limit *= factor,
            _ => return Err(unknown_parameter(name, self.names())),
        }
        Ok(())
    }
}

wmr_core::register_plugin!(Actuator,
"a saturating torque source: clamp(tau, +-torque_limit), optionally under a motor's torque-speed line",
"saturation" => Saturation { torque_limit: 2.0, motor: None, command: Command::default() },
"saturation_motor" => Saturation {
    torque_limit: 2.0,
    motor: Some(Motor { stall_torque: 3.0, free_speed: 40.0 }),
    command: Command::default(),
});
