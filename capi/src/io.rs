//! What a step reads and writes: the plain C structs of a kinematic and a dynamic sample.

use crate::codes::WMR_MAX_CHANNELS;

/// A planar pose: axle-centre position (m) and heading (rad, not wrapped).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrPose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading `phi` (rad).
    pub phi: f64,
}

/// The reference robot at one sample (eq 4).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrReference {
    /// `q_r = (x_r, y_r, phi_r)`.
    pub pose: WmrPose,
    /// `nu_r = (v_r, w_r)` (m/s, rad/s).
    pub nu: [f64; 2],
    /// `nu_r' = (v_r', w_r')` (m/s^2, rad/s^2).
    pub nu_dot: [f64; 2],
}

/// What a kinematic controller reads at sample `t_k`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrKinematicInput {
    /// Sample time `t_k` (s).
    pub t: f64,
    /// Measured pose.
    pub pose: WmrPose,
    /// Measured body velocity `nu = (v, w)` (m/s, rad/s).
    pub nu: [f64; 2],
    /// The reference robot at `t_k`.
    pub reference: WmrReference,
}

/// A kinematic controller's answer at one sample.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrKinematicOutput {
    /// Velocity command `nu_c = (v_c, w_c)` (m/s, rad/s).
    pub nu_c: [f64; 2],
    /// Its time derivative `nu_c'` (m/s^2, rad/s^2), which the dynamic laws need.
    pub nu_c_dot: [f64; 2],
    /// The tracking error `(e1, e2, e3)` of eq 5 the command was computed from (m, m, rad);
    /// the position error is `hypot(e1, e2)`.
    pub error: [f64; 3],
    /// Diagnostic channel values; `wmr_kinematic_channel_name` names them.
    pub channels: [f64; WMR_MAX_CHANNELS],
    /// How many of `channels` are meaningful.
    pub n_channels: u32,
}

/// What a dynamic controller reads at sample `t_k`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrDynamicInput {
    /// Sample time `t_k` (s).
    pub t: f64,
    /// Measured body velocity `nu = (v, w)` (m/s, rad/s).
    pub nu: [f64; 2],
    /// The kinematic controller's command `nu_c`.
    pub nu_c: [f64; 2],
    /// Its derivative `nu_c'`.
    pub nu_c_dot: [f64; 2],
}

/// A dynamic controller's answer at one sample.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrDynamicOutput {
    /// Wheel torques `(tau_r, tau_l)` (N m), to hold until the next sample.
    pub tau: [f64; 2],
    /// Diagnostic channel values; `wmr_dynamic_channel_name` names them.
    pub channels: [f64; WMR_MAX_CHANNELS],
    /// How many of `channels` are meaningful.
    pub n_channels: u32,
}
