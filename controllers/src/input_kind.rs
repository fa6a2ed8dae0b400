//! What a plant's input means: wheel torques, motor voltages or body velocity.

/// What a plant's input `u` means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub enum InputKind {
    /// Wheel torques `tau = (tau_r, tau_l)` (N m): the dynamic model, eq 10.
    Torque,
    /// Body velocity `(v, w)`, applied exactly (kinematic model, eq 1).
    Velocity,
    /// Motor armature voltages `u = (u_r, u_l)` (V): a plant whose DC motors the law drives
    /// directly (an `actuated` plant with `control = "voltage"`, docs/model.md "Actuators").
    Voltage,
}

impl InputKind {
    /// Trace column names of the input as commanded.
    pub fn columns(self) -> [&'static str; 2] {
        match self {
            InputKind::Torque => ["tau_r", "tau_l"],
            InputKind::Velocity => ["u_v", "u_w"],
            InputKind::Voltage => ["u_r", "u_l"],
        }
    }

    /// Trace column names of the input as the plant applies it (after its actuators).
    pub fn applied_columns(self) -> [&'static str; 2] {
        match self {
            InputKind::Torque => ["tau_applied_r", "tau_applied_l"],
            InputKind::Velocity => ["u_applied_v", "u_applied_w"],
            InputKind::Voltage => ["u_applied_r", "u_applied_l"],
        }
    }
}
