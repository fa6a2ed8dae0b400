//! The named quantities a log may hold, on one time base.

use std::fmt;

/// A quantity of a robot's log, by its canonical name (the name of `wmr`'s trace column and
/// of a `--columns` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Signal {
    /// `x`, position (m).
    X,
    /// `y`, position (m).
    Y,
    /// `phi`, heading (rad).
    Phi,
    /// `v`, forward velocity of the axle centre (m/s).
    V,
    /// `w`, yaw rate (rad/s).
    W,
    /// `tau_r`, torque applied to the right wheel (N m).
    TauR,
    /// `tau_l`, torque applied to the left wheel (N m).
    TauL,
    /// `voltage_r`, right motor's armature voltage (V).
    VoltageR,
    /// `voltage_l`, left motor's armature voltage (V).
    VoltageL,
    /// `i_r`, right motor's armature current (A).
    CurrentR,
    /// `i_l`, left motor's armature current (A).
    CurrentL,
    /// `omega_r`, right wheel's speed (rad/s).
    OmegaR,
    /// `omega_l`, left wheel's speed (rad/s).
    OmegaL,
    /// `v_cmd`, commanded forward velocity (m/s), from a `geometry_msgs/Twist` command.
    VCmd,
    /// `w_cmd`, commanded yaw rate (rad/s), from a `geometry_msgs/Twist` command.
    WCmd,
}

impl Signal {
    /// Every signal, in a fixed order (the order logs list them in).
    pub const ALL: [Signal; 15] = [
        Signal::X,
        Signal::Y,
        Signal::Phi,
        Signal::V,
        Signal::W,
        Signal::TauR,
        Signal::TauL,
        Signal::VoltageR,
        Signal::VoltageL,
        Signal::CurrentR,
        Signal::CurrentL,
        Signal::OmegaR,
        Signal::OmegaL,
        Signal::VCmd,
        Signal::WCmd,
    ];

    /// The canonical name: `wmr`'s trace column, the key of a `--columns` map.
    pub fn name(self) -> &'static str {
        match self {
            Signal::X => "x",
            Signal::Y => "y",
            Signal::Phi => "phi",
            Signal::V => "v",
            Signal::W => "w",
            Signal::TauR => "tau_r",
            Signal::TauL => "tau_l",
            Signal::VoltageR => "voltage_r",
            Signal::VoltageL => "voltage_l",
            Signal::CurrentR => "i_r",
            Signal::CurrentL => "i_l",
            Signal::OmegaR => "omega_r",
            Signal::OmegaL => "omega_l",
            Signal::VCmd => "v_cmd",
            Signal::WCmd => "w_cmd",
        }
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Signal::X | Signal::Y => "m",
            Signal::Phi => "rad",
            Signal::V | Signal::VCmd => "m/s",
            Signal::W | Signal::WCmd | Signal::OmegaR | Signal::OmegaL => "rad/s",
            Signal::TauR | Signal::TauL => "N m",
            Signal::VoltageR | Signal::VoltageL => "V",
            Signal::CurrentR | Signal::CurrentL => "A",
        }
    }

    /// Whether it is an input the robot was given (held between samples, resampled by
    /// zero-order hold) rather than a measurement (resampled by linear interpolation).
    pub fn is_command(self) -> bool {
        matches!(
            self,
            Signal::TauR
                | Signal::TauL
                | Signal::VoltageR
                | Signal::VoltageL
                | Signal::VCmd
                | Signal::WCmd
        )
    }

    /// The signal of canonical name `name`.
    pub fn from_name(name: &str) -> Option<Signal> {
        Signal::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for Signal {
    /// As its canonical name.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}
