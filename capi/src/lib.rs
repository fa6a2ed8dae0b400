//! # wmr-capi
//!
//! The controllers of `wmr` through a C ABI: the very controllers of `wmr-controllers` that
//! the simulator runs, behind opaque handles, so that a C or C++ program (a ROS 2 node, a
//! robot's control loop) runs the law it tuned in simulation and gets the same numbers.
//!
//! The header `capi/include/wmr.h` is generated from this file by cbindgen (config:
//! `capi/cbindgen.toml`); the test `header` checks that the committed one is current, and
//! `WMR_BLESS=1 cargo test -p wmr-capi --test header` rewrites it.
//!
//! - A kinematic handle ([`WmrKinematic`]: backstepping or pure pursuit) turns the measured
//!   pose and velocity and the reference robot into a velocity command `nu_c`, `nu_c'`; it
//!   computes the tracking error itself with `PoseError::between`, as the simulator does.
//! - A dynamic handle ([`WmrDynamic`]: SMDC, ASMDC, super-twisting, computed torque, the
//!   torque-limited QP) turns that command and the measured velocity into wheel torques.
//!
//! Every step computes the output from the input at `t_k`, then advances the controller's own
//! state (integrals, adaptive gains) by one control period: call each once per period, in
//! that order, and hold the torque until the next period. A step neither allocates nor locks.
//!
//! Errors never cross the boundary as panics: every exported function catches them. A
//! refused parameter fills a [`WmrError`] with its code, the parameter's path and the full
//! sentence with the fix, and the constructor returns NULL.
//!
//! A step never returns a non-finite number as a result: every step, of every law, checks
//! its input before touching the controller (`WMR_ERROR_NONFINITE_INPUT`,
//! `WMR_ERROR_INPUT_RANGE`) and its output before handing it over
//! (`WMR_ERROR_NONFINITE_OUTPUT`). A refused step leaves the output struct as it was and the
//! controller's state as it was before the call, so that the next good step answers bit for
//! bit as if the refused one had never been made; `wmr_*_step_error` says which field.
//!
//! Built with `wmr-controllers`' default `std` feature, so that the transcendentals are std's
//! and the results equal the simulator's bit for bit. Rust firmware without std uses
//! `wmr-controllers` directly, with `default-features = false` (it then uses `libm`).

#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

mod step;

use std::ffi::{c_char, CStr, CString};
use std::fmt::{self, Write as _};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;
use wmr_controllers::box_qp::ExactBoxQp;
use wmr_controllers::error::{in_range, positive};
use wmr_controllers::{
    Asmdc, AsmdcController, Backstepping, BacksteppingController, Build, BuildError,
    ComputedTorque, ComputedTorqueController, DynamicController, DynamicInput, DynamicState, Field,
    Inner, InputKind, KinematicController, KinematicInput, Motor, NominalModel, Pose, PoseError,
    PurePursuit, PurePursuitController, QpSolver, RefSample, Rule, Setup, Smdc, SmdcController,
    SuperTwisting, SuperTwistingController, Switching, TorqueQp, TorqueQpController, Vec2,
    VelocityCommand,
};

// ---------------------------------------------------------------------------------------------
// Constants
// ---------------------------------------------------------------------------------------------

/// Most diagnostic channels one controller reports per step: the length of the `channels`
/// arrays of the output structs.
pub const WMR_MAX_CHANNELS: usize = 6;
const _: () = assert!(WMR_MAX_CHANNELS == wmr_controllers::MAX_CHANNELS);

/// Success.
pub const WMR_OK: i32 = 0;
/// A parameter (or a setup value) is refused: `WmrError.field` names it, `message` says the
/// rule and the fix.
pub const WMR_ERROR_PARAMETER: i32 = 1;
/// The law cannot drive the plant the setup describes (reserved: every setup of this ABI is a
/// torque-driven differential drive, which every law here drives).
pub const WMR_ERROR_PLANT: i32 = 2;
/// An option this build does not provide (the clarabel QP solver); `message` says what to do.
pub const WMR_ERROR_UNSUPPORTED: i32 = 3;
/// A required pointer argument is NULL; `field` names the argument.
pub const WMR_ERROR_NULL_ARGUMENT: i32 = 4;
/// An internal error: a Rust panic, caught at the boundary (please report it).
pub const WMR_ERROR_INTERNAL: i32 = 5;
/// A step's input holds a NaN, +inf or -inf (a glitching sensor, an uninitialized field).
/// The step is refused before the controller is touched: the output struct is left as it
/// was and the controller's state is untouched, so that the next finite step answers bit for
/// bit as if this call had never been made. `wmr_*_step_error` names the field.
pub const WMR_ERROR_NONFINITE_INPUT: i32 = 6;
/// A step's input is finite but out of its range: a heading (`pose.phi` or
/// `reference.pose.phi`) with `|phi| > WMR_MAX_ANGLE`, or any number with a magnitude above
/// `WMR_MAX_INPUT` (a glitch such as `nu[0] = 1e200`, which an adaptive law would otherwise
/// take into its gains for good). Refused as `WMR_ERROR_NONFINITE_INPUT` is: output left as
/// it was, state untouched.
pub const WMR_ERROR_INPUT_RANGE: i32 = 7;
/// A step's output (a command, an error, a torque or a diagnostic channel), or the
/// controller's next state (an integral, an adaptive gain: error field `state`), would be NaN
/// or infinite: the arithmetic overflowed (huge inputs or gains). The output struct is left
/// as it was and the controller's state is restored to what it was before the call.
pub const WMR_ERROR_NONFINITE_OUTPUT: i32 = 8;

/// The largest heading magnitude a kinematic step accepts (rad), on `pose.phi` and
/// `reference.pose.phi`. The heading error is wrapped as `x - 2 pi round(x / 2 pi)`, which
/// at `|x| = 1e6` keeps about 1e-10 rad of precision and at 1e17 none; keep the headings
/// unwrapped-but-bounded, or wrap them (`atan2(sin phi, cos phi)`) before the call.
pub const WMR_MAX_ANGLE: f64 = 1e6;

/// The largest magnitude of any number of a step's input (SI units: s, m, rad, m/s, rad/s,
/// m/s^2, rad/s^2). Far beyond any wheeled robot (and it admits map coordinates such as UTM's
/// ~5e6 m northings), so that only a glitch is refused; a plausible but wrong sample still
/// reaches the law.
pub const WMR_MAX_INPUT: f64 = 1e9;

/// `WmrSetup.control_period`: the shortest control period accepted (s).
pub const WMR_CONTROL_PERIOD_MIN: f64 = 1e-6;
/// `WmrSetup.control_period`: the longest control period accepted (s).
pub const WMR_CONTROL_PERIOD_MAX: f64 = 10.0;
/// `WmrSetup.mass`: the smallest nominal mass accepted (kg).
pub const WMR_MASS_MIN: f64 = 1e-3;
/// `WmrSetup.mass`: the largest nominal mass accepted (kg).
pub const WMR_MASS_MAX: f64 = 1e6;
/// `WmrSetup.inertia`: the smallest nominal moment of inertia accepted (kg m^2).
pub const WMR_INERTIA_MIN: f64 = 1e-6;
/// `WmrSetup.inertia`: the largest nominal moment of inertia accepted (kg m^2).
pub const WMR_INERTIA_MAX: f64 = 1e7;
/// `WmrSetup.wheel_radius` and `WmrSetup.half_track`: the smallest length accepted (m).
pub const WMR_LENGTH_MIN: f64 = 1e-3;
/// `WmrSetup.wheel_radius` and `WmrSetup.half_track`: the largest length accepted (m).
pub const WMR_LENGTH_MAX: f64 = 100.0;
/// `WmrTorqueQpParams.tau_max` and `motor.stall_torque`: the smallest torque accepted (N m).
pub const WMR_TORQUE_MIN: f64 = 1e-6;
/// `WmrTorqueQpParams.tau_max` and `motor.stall_torque`: the largest torque accepted (N m).
pub const WMR_TORQUE_MAX: f64 = 1e7;
/// `WmrTorqueQpParams.motor.free_speed`: the smallest no-load wheel speed accepted (rad/s).
pub const WMR_FREE_SPEED_MIN: f64 = 1e-3;
/// `WmrTorqueQpParams.motor.free_speed`: the largest no-load wheel speed accepted (rad/s).
pub const WMR_FREE_SPEED_MAX: f64 = 1e6;
/// `WmrTorqueQpParams.weights[i]`: the smallest weight accepted.
pub const WMR_WEIGHT_MIN: f64 = 1e-6;
/// `WmrTorqueQpParams.weights[i]`: the largest weight accepted.
pub const WMR_WEIGHT_MAX: f64 = 1e6;
/// `WmrTorqueQpParams.lambda`: the largest torque regularization accepted (the smallest is 0).
pub const WMR_LAMBDA_MAX: f64 = 1e6;

/// `WmrSmdcParams.switching`: `o(s) = sgn(s)` (eq 22); `eps` is ignored.
pub const WMR_SWITCHING_SGN: u32 = 0;
/// `WmrSmdcParams.switching`: `o(s) = (2/pi) atan(s / eps)` (eq 23), with `eps` per channel.
pub const WMR_SWITCHING_ATAN: u32 = 1;

/// `WmrTorqueQpParams.inner`: the QP shapes the SMDC in `WmrTorqueQpParams.smdc`.
pub const WMR_INNER_SMDC: u32 = 0;
/// `WmrTorqueQpParams.inner`: the QP shapes the ASMDC in `WmrTorqueQpParams.asmdc`.
pub const WMR_INNER_ASMDC: u32 = 1;

/// `WmrTorqueQpParams.solver`: the exact closed-form box-QP solver (the only one built here).
pub const WMR_QP_SOLVER_EXACT: u32 = 0;
/// `WmrTorqueQpParams.solver`: clarabel; refused with `WMR_ERROR_UNSUPPORTED` (it is provided
/// by the wmr-laws plug-in in simulation only).
pub const WMR_QP_SOLVER_CLARABEL: u32 = 1;

// ---------------------------------------------------------------------------------------------
// Plain structs of the C side
// ---------------------------------------------------------------------------------------------

/// What a controller is built for: the control period and the robot's NOMINAL model (the
/// differential drive of docs/model.md, `E0` of eq 11), which the dynamic laws use through
/// `E0^-1` (eq 17). Kinematic laws read only `control_period`.
///
/// Each value has a range, checked at creation (error `WMR_ERROR_PARAMETER`, field
/// `setup.<name>`): far beyond any wheeled robot, so that a value outside is a unit or typing
/// mistake, and narrow enough that `E0`, `E0^-1` and the Euler steps cannot overflow.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrSetup {
    /// Control period `h` (s), in [`WMR_CONTROL_PERIOD_MIN`, `WMR_CONTROL_PERIOD_MAX`] =
    /// [1e-6, 10]: the step of the controllers' own forward-Euler updates. Call the step
    /// functions once per period.
    pub control_period: f64,
    /// Nominal mass `m` (kg), in [`WMR_MASS_MIN`, `WMR_MASS_MAX`] = [1e-3, 1e6].
    pub mass: f64,
    /// Nominal moment of inertia `I` about the vertical axis through the axle centre
    /// (kg m^2), in [`WMR_INERTIA_MIN`, `WMR_INERTIA_MAX`] = [1e-6, 1e7].
    pub inertia: f64,
    /// Nominal wheel radius `r` (m), in [`WMR_LENGTH_MIN`, `WMR_LENGTH_MAX`] = [1e-3, 100].
    pub wheel_radius: f64,
    /// Nominal half-track `b` (m), in [`WMR_LENGTH_MIN`, `WMR_LENGTH_MAX`] = [1e-3, 100]:
    /// HALF the distance between the wheels.
    pub half_track: f64,
}

/// Gains of the backstepping kinematic law of eq 7:
/// `v_c = v_r cos e3 + k1 e1`, `w_c = w_r + k2 v_r e2 + k3 v_r sin e3`.
/// The paper's: k1 = 10, k2 = 25, k3 = 10. Channel: `L1` (eq 28).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrBacksteppingParams {
    /// Gain on the longitudinal error `e1` (1/s), > 0.
    pub k1: f64,
    /// Gain on the lateral error `e2` (1/m^2), > 0.
    pub k2: f64,
    /// Gain on the heading error `e3` (1/m), > 0.
    pub k3: f64,
}

/// Parameters of pure pursuit: steer along the arc through a goal point `lookahead` ahead of
/// the reference robot. Channel: `kappa`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrPurePursuitParams {
    /// Look-ahead distance `L` (m), > 0.
    pub lookahead: f64,
    /// Along-track gain `k_s` (1/s), >= 0.
    pub k_s: f64,
}

/// Parameters of sliding-mode dynamic control, eq 22 (sgn) or eq 23 (atan boundary layer):
/// `s = e_c + beta int e_c`, `tau = E0^-1 [nu_c' + beta e_c + K o(s)]`.
/// The paper's Fig. 3: beta = 5, k = (2, 2), sgn. Channels: `s1`, `s2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrSmdcParams {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Switching gain `K = diag(k[0], k[1])` (m/s^2, rad/s^2), > 0.
    pub k: [f64; 2],
    /// `WMR_SWITCHING_SGN` or `WMR_SWITCHING_ATAN` (error field `switching`).
    pub switching: u32,
    /// Boundary-layer width per channel (m/s, rad/s), > 0, read with `WMR_SWITCHING_ATAN`
    /// only (error field `switching.eps[i]`).
    pub eps: [f64; 2],
}

/// Parameters of adaptive sliding-mode dynamic control, eqs 24-25 (the paper's proposal):
/// `tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)]`, `gamma_hat_i' = rho_i s_i o_i`.
/// The paper's Fig. 4: beta = 5, eps = 0.05, rho = 50, gamma0 = 0, sigma = dead_zone = 0.
/// Channels: `s1`, `s2`, `gamma1`, `gamma2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrAsmdcParams {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Boundary-layer width `eps_i` (m/s, rad/s), > 0.
    pub eps: [f64; 2],
    /// Adaptation gain `rho_i` of eq 24, > 0.
    pub rho: [f64; 2],
    /// Initial adaptive gain `gamma_hat(0)` (m/s^2, rad/s^2), >= 0.
    pub gamma0: [f64; 2],
    /// Leakage rate `sigma_i` (1/s), >= 0; 0 (the paper) disables it.
    pub sigma: [f64; 2],
    /// Dead-zone half-width on `|s_i|`, >= 0; 0 (the paper) disables it.
    pub dead_zone: [f64; 2],
}

/// Parameters of super-twisting control on the PI surface of eq 14:
/// `tau = E0^-1 [nu_c' + beta e_c + k1 |s|^(1/2) sgn(s) + v]`, `v' = k2 sgn(s)`.
/// Channels: `s1`, `s2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrSuperTwistingParams {
    /// Sliding-surface gain `beta` (1/s), > 0.
    pub beta: f64,
    /// Gain of the square-root term per channel, > sqrt(k2).
    pub k1: [f64; 2],
    /// Gain of the integrated sign per channel, > 0.
    pub k2: [f64; 2],
}

/// Parameters of computed-torque control with PI velocity feedback:
/// `tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c)`. Channels: `ec1`, `ec2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrComputedTorqueParams {
    /// Proportional gain per channel (1/s), > 0.
    pub kp: [f64; 2],
    /// Integral gain per channel (1/s^2), >= 0.
    pub ki: [f64; 2],
}

/// The optional speed-dependent motor limit of the torque QP:
/// `|tau_i| <= stall_torque (1 - |omega_i| / free_speed)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrMotorParams {
    /// Non-zero: the motor line applies; 0: only `tau_max` limits the torque.
    pub enabled: i32,
    /// Torque at zero speed (N m), in [`WMR_TORQUE_MIN`, `WMR_TORQUE_MAX`] = [1e-6, 1e7] when
    /// enabled (error field `motor.stall_torque`).
    pub stall_torque: f64,
    /// No-load wheel speed (rad/s), in [`WMR_FREE_SPEED_MIN`, `WMR_FREE_SPEED_MAX`] =
    /// [1e-3, 1e6] when enabled (error field `motor.free_speed`).
    pub free_speed: f64,
}

/// Parameters of the torque-limited sliding law: the inner law's desired acceleration
/// `a_des`, shaped by the exact box QP
/// `min ||E0 tau - a_des||^2_W + lambda ||tau||^2` s.t. `|tau_i| <= l_i`, with anti-windup
/// (the inner law's integrators freeze while a limit is active). Channels: the inner law's
/// then `saturated`. Errors in the inner law's parameters name them under `law.`
/// (`law.rho[1]`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrTorqueQpParams {
    /// `WMR_INNER_SMDC` or `WMR_INNER_ASMDC` (error field `inner`).
    pub inner: u32,
    /// The inner SMDC, read when `inner == WMR_INNER_SMDC`.
    pub smdc: WmrSmdcParams,
    /// The inner ASMDC, read when `inner == WMR_INNER_ASMDC`.
    pub asmdc: WmrAsmdcParams,
    /// Torque limit per wheel (N m), in [`WMR_TORQUE_MIN`, `WMR_TORQUE_MAX`] = [1e-6, 1e7].
    pub tau_max: f64,
    /// Optional motor torque-speed line.
    pub motor: WmrMotorParams,
    /// `W = diag(weights)` on the acceleration error, each in [`WMR_WEIGHT_MIN`,
    /// `WMR_WEIGHT_MAX`] = [1e-6, 1e6] (1, 1 is the usual choice).
    pub weights: [f64; 2],
    /// Torque regularization `lambda`, in [0, `WMR_LAMBDA_MAX`] = [0, 1e6]; 0 keeps the law
    /// exact while no limit is active.
    pub lambda: f64,
    /// `WMR_QP_SOLVER_EXACT` (error field `solver`).
    pub solver: u32,
}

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

/// Why a call failed. Filled by the constructors on failure (and cleared, `code = WMR_OK`
/// and empty strings, on success), and by `wmr_*_step_error` for the last step; both strings
/// are always NUL-terminated, truncated at a UTF-8 character boundary if too long.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WmrError {
    /// `WMR_OK` or one of the `WMR_ERROR_*` codes.
    pub code: i32,
    /// The parameter's path, as wmr-controllers and scenario files name it (`rho[1]`;
    /// `law.rho[1]` for the torque QP's inner law; `setup.mass`), or the NULL argument's
    /// name; empty when the error is about no single field.
    pub field: [c_char; 64],
    /// The full sentence with the fix, e.g. "`rho[1]`: the adaptation gain rho of eq 24 must
    /// be > 0, got -50; give a positive value".
    pub message: [c_char; 256],
}

impl Default for WmrError {
    fn default() -> Self {
        Self {
            code: WMR_OK,
            field: [0; 64],
            message: [0; 256],
        }
    }
}

impl WmrError {
    /// `field` as a Rust string (for tests and Rust callers).
    pub fn field_str(&self) -> String {
        c_array_string(&self.field)
    }

    /// `message` as a Rust string.
    pub fn message_str(&self) -> String {
        c_array_string(&self.message)
    }
}

/// The text of a NUL-terminated C array (all of it if it has no NUL).
fn c_array_string(a: &[c_char]) -> String {
    let bytes: Vec<u8> = a
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

// ---------------------------------------------------------------------------------------------
// Opaque handles: an enum over the concrete controllers (static dispatch), with the
// parameters and setup they were built from
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
enum KinematicLaw {
    Backstepping(Backstepping),
    PurePursuit(PurePursuit),
}

#[derive(Clone, Debug, PartialEq)]
enum KinematicRun {
    Backstepping(BacksteppingController),
    PurePursuit(PurePursuitController),
}

impl KinematicLaw {
    fn build(&self, setup: &Setup) -> Result<KinematicRun, BuildError> {
        Ok(match self {
            KinematicLaw::Backstepping(p) => KinematicRun::Backstepping(p.build(setup)?),
            KinematicLaw::PurePursuit(p) => KinematicRun::PurePursuit(p.build(setup)?),
        })
    }
}

impl KinematicController for KinematicRun {
    #[inline]
    fn command(&mut self, input: &KinematicInput) -> wmr_controllers::KinematicOutput {
        match self {
            KinematicRun::Backstepping(c) => c.command(input),
            KinematicRun::PurePursuit(c) => c.command(input),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum DynamicLaw {
    Smdc(Smdc),
    Asmdc(Asmdc),
    SuperTwisting(SuperTwisting),
    ComputedTorque(ComputedTorque),
    TorqueQp(TorqueQp),
}

// One per handle, and the handle is boxed: the variants stay inline for static dispatch.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
enum DynamicRun {
    Smdc(SmdcController),
    Asmdc(AsmdcController),
    SuperTwisting(SuperTwistingController),
    ComputedTorque(ComputedTorqueController),
    TorqueQp(TorqueQpController<ExactBoxQp>),
}

impl DynamicLaw {
    fn build(&self, setup: &Setup) -> Result<DynamicRun, BuildError> {
        Ok(match self {
            DynamicLaw::Smdc(p) => DynamicRun::Smdc(p.build(setup)?),
            DynamicLaw::Asmdc(p) => DynamicRun::Asmdc(p.build(setup)?),
            DynamicLaw::SuperTwisting(p) => DynamicRun::SuperTwisting(p.build(setup)?),
            DynamicLaw::ComputedTorque(p) => DynamicRun::ComputedTorque(p.build(setup)?),
            DynamicLaw::TorqueQp(p) => DynamicRun::TorqueQp(p.build(setup)?),
        })
    }
}

impl DynamicRun {
    /// The running state: everything a step changes.
    #[inline]
    fn state(&self) -> DynamicState {
        match self {
            DynamicRun::Smdc(c) => c.state(),
            DynamicRun::Asmdc(c) => c.state(),
            DynamicRun::SuperTwisting(c) => c.state(),
            DynamicRun::ComputedTorque(c) => c.state(),
            DynamicRun::TorqueQp(c) => c.state(),
        }
    }

    /// Puts back a state [`DynamicRun::state`] gave.
    #[inline]
    fn set_state(&mut self, s: &DynamicState) {
        match self {
            DynamicRun::Smdc(c) => c.set_state(s),
            DynamicRun::Asmdc(c) => c.set_state(s),
            DynamicRun::SuperTwisting(c) => c.set_state(s),
            DynamicRun::ComputedTorque(c) => c.set_state(s),
            DynamicRun::TorqueQp(c) => c.set_state(s),
        }
    }
}

impl DynamicController for DynamicRun {
    #[inline]
    fn control(&mut self, input: &DynamicInput) -> wmr_controllers::DynamicOutput {
        match self {
            DynamicRun::Smdc(c) => c.control(input),
            DynamicRun::Asmdc(c) => c.control(input),
            DynamicRun::SuperTwisting(c) => c.control(input),
            DynamicRun::ComputedTorque(c) => c.control(input),
            DynamicRun::TorqueQp(c) => c.control(input),
        }
    }
}

/// A running kinematic controller (backstepping or pure pursuit). Opaque: create it with a
/// `wmr_<law>_new` function, step it with `wmr_kinematic_step`, free it with
/// `wmr_kinematic_free`. It may move between threads but not be used by two at once.
pub struct WmrKinematic {
    law: KinematicLaw,
    setup: Setup,
    controller: KinematicRun,
    names: &'static [&'static str],
    /// Why the last step call failed; None if it succeeded (or none was made since creation
    /// or the last reset).
    last_step: Option<Failure>,
}

/// A running dynamic controller (SMDC, ASMDC, super-twisting, computed torque or the
/// torque-limited QP). Opaque: create it with a `wmr_<law>_new` function, step it with
/// `wmr_dynamic_step`, free it with `wmr_dynamic_free`. It may move between threads but not
/// be used by two at once.
pub struct WmrDynamic {
    law: DynamicLaw,
    setup: Setup,
    controller: DynamicRun,
    names: &'static [&'static str],
    /// As `WmrKinematic::last_step`.
    last_step: Option<Failure>,
}

impl WmrKinematic {
    fn new(law: KinematicLaw, setup: Setup) -> Result<Self, BuildError> {
        let controller = law.build(&setup)?;
        // The channel names are fixed per controller: read them off one step of a copy.
        let reference = RefSample::default();
        let names = controller
            .clone()
            .command(&KinematicInput {
                t: 0.0,
                pose: Pose::default(),
                nu: Vec2::zeros(),
                reference: &reference,
                error: PoseError::default(),
            })
            .channels
            .names();
        Ok(Self {
            law,
            setup,
            controller,
            names,
            last_step: None,
        })
    }
}

impl WmrDynamic {
    fn new(law: DynamicLaw, setup: Setup) -> Result<Self, BuildError> {
        let controller = law.build(&setup)?;
        let names = controller
            .clone()
            .control(&DynamicInput {
                t: 0.0,
                nu: Vec2::zeros(),
                command: VelocityCommand::default(),
            })
            .channels
            .names();
        Ok(Self {
            law,
            setup,
            controller,
            names,
            last_step: None,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Conversions from the C structs, with the checks only the C side needs
// ---------------------------------------------------------------------------------------------

/// Why a call failed, before it is written into a `WmrError`.
enum Failure {
    Build(BuildError),
    Null(&'static str),
    Panic(String),
    Step(StepFault),
}

/// Why a step refused its input or its output: the field's path in the C struct
/// (`input.nu[1]`, `output.tau[0]`) and its value.
#[derive(Clone, Copy, Debug)]
enum StepFault {
    /// An input number is NaN or infinite.
    NonFiniteInput { path: &'static str, value: f64 },
    /// A heading beyond `WMR_MAX_ANGLE`.
    AngleRange { path: &'static str, value: f64 },
    /// A number beyond `WMR_MAX_INPUT`.
    InputRange { path: &'static str, value: f64 },
    /// An output number would be NaN or infinite.
    NonFiniteOutput { path: &'static str, value: f64 },
    /// The output was finite, but the controller's next state would not be.
    NonFiniteState,
}

impl From<StepFault> for Failure {
    fn from(f: StepFault) -> Self {
        Failure::Step(f)
    }
}

impl StepFault {
    fn path(&self) -> &'static str {
        match *self {
            StepFault::NonFiniteInput { path, .. }
            | StepFault::AngleRange { path, .. }
            | StepFault::InputRange { path, .. }
            | StepFault::NonFiniteOutput { path, .. } => path,
            StepFault::NonFiniteState => "state",
        }
    }
}

impl fmt::Display for StepFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StepFault::NonFiniteInput { path, value } => write!(
                f,
                "`{path}` is {value:?}: a step needs finite inputs (a glitching sensor, an unset \
                 field?); the step was refused, the output left as it was and the controller's \
                 state untouched; pass a finite value, e.g. the last good sample"
            ),
            StepFault::AngleRange { path, value } => write!(
                f,
                "`{path}` is {value:?} rad, beyond WMR_MAX_ANGLE = {WMR_MAX_ANGLE:e} rad, where \
                 wrapping the heading error loses its precision; the step was refused, the \
                 output left as it was and the controller's state untouched; wrap the heading \
                 (atan2(sin phi, cos phi)) before the call"
            ),
            StepFault::InputRange { path, value } => write!(
                f,
                "`{path}` is {value:e}, beyond WMR_MAX_INPUT = {WMR_MAX_INPUT:e} (SI units), \
                 which no wheeled robot reaches: a glitch; the step was refused, the output left \
                 as it was and the controller's state untouched; pass a sane value, e.g. the \
                 last good sample"
            ),
            StepFault::NonFiniteOutput { path, value } => write!(
                f,
                "`{path}` would be {value:?}: the step overflowed (huge inputs or gains); the \
                 step was refused, the output left as it was and the controller's state \
                 restored to before the call; check the inputs and the gains"
            ),
            StepFault::NonFiniteState => f.write_str(
                "the controller's state (an integral, an adaptive gain) would become infinite \
                 or NaN: the step overflowed (huge inputs or gains); the step was refused, the \
                 output left as it was and the state restored to before the call; check the \
                 inputs and the gains",
            ),
        }
    }
}

impl From<BuildError> for Failure {
    fn from(e: BuildError) -> Self {
        Failure::Build(e)
    }
}

impl Failure {
    fn code(&self) -> i32 {
        match self {
            Failure::Build(BuildError::Parameter { .. }) => WMR_ERROR_PARAMETER,
            Failure::Build(BuildError::Plant { .. }) => WMR_ERROR_PLANT,
            Failure::Build(BuildError::Unsupported { .. }) => WMR_ERROR_UNSUPPORTED,
            Failure::Null(_) => WMR_ERROR_NULL_ARGUMENT,
            Failure::Panic(_) => WMR_ERROR_INTERNAL,
            Failure::Step(StepFault::NonFiniteInput { .. }) => WMR_ERROR_NONFINITE_INPUT,
            Failure::Step(StepFault::AngleRange { .. } | StepFault::InputRange { .. }) => {
                WMR_ERROR_INPUT_RANGE
            }
            Failure::Step(StepFault::NonFiniteOutput { .. } | StepFault::NonFiniteState) => {
                WMR_ERROR_NONFINITE_OUTPUT
            }
        }
    }
}

/// A kind value outside `0..=max`, refused like a parameter.
fn unknown_kind(field: Field, what: &'static str, value: u32, max: u64) -> BuildError {
    BuildError::Parameter {
        field,
        rule: Rule::Count {
            what,
            value: u64::from(value),
            min: 0,
            max,
        },
    }
}

/// Refuses a setup value that is not finite and > 0 (the rule wmr-controllers states), then
/// one outside the C ABI's `[min, max]`.
fn bounded(
    field: Field,
    value: f64,
    what: &'static str,
    min: f64,
    max: f64,
) -> Result<(), BuildError> {
    positive(field, value, what)?;
    in_range(field, value, what, min, max).map(|_| ())
}

fn check_period(s: &WmrSetup) -> Result<(), BuildError> {
    bounded(
        Field::key("control_period").within("setup"),
        s.control_period,
        "the control period (s)",
        WMR_CONTROL_PERIOD_MIN,
        WMR_CONTROL_PERIOD_MAX,
    )
}

/// The setup of a kinematic law: only the control period is read.
fn kinematic_setup(s: &WmrSetup) -> Result<Setup, BuildError> {
    check_period(s)?;
    Ok(Setup {
        control_period: s.control_period,
        input: InputKind::Torque,
        nominal: None,
    })
}

/// The setup of a dynamic law: a torque-driven differential drive with its nominal model.
fn dynamic_setup(s: &WmrSetup) -> Result<Setup, BuildError> {
    check_period(s)?;
    for (key, value, what, min, max) in [
        (
            "mass",
            s.mass,
            "the nominal mass m (kg)",
            WMR_MASS_MIN,
            WMR_MASS_MAX,
        ),
        (
            "inertia",
            s.inertia,
            "the nominal moment of inertia I (kg m^2)",
            WMR_INERTIA_MIN,
            WMR_INERTIA_MAX,
        ),
        (
            "wheel_radius",
            s.wheel_radius,
            "the nominal wheel radius r (m)",
            WMR_LENGTH_MIN,
            WMR_LENGTH_MAX,
        ),
        (
            "half_track",
            s.half_track,
            "the nominal half-track b (m, half the wheel separation)",
            WMR_LENGTH_MIN,
            WMR_LENGTH_MAX,
        ),
    ] {
        bounded(Field::key(key).within("setup"), value, what, min, max)?;
    }
    Ok(Setup {
        control_period: s.control_period,
        input: InputKind::Torque,
        nominal: Some(NominalModel::differential_drive(
            s.mass,
            s.inertia,
            s.wheel_radius,
            s.half_track,
        )),
    })
}

fn smdc(p: &WmrSmdcParams) -> Result<Smdc, BuildError> {
    let switching = match p.switching {
        WMR_SWITCHING_SGN => Switching::Sgn,
        WMR_SWITCHING_ATAN => Switching::Atan { eps: p.eps },
        other => {
            return Err(unknown_kind(
                Field::key("switching"),
                "the switching kind (WMR_SWITCHING_SGN = 0, WMR_SWITCHING_ATAN = 1)",
                other,
                1,
            ))
        }
    };
    Ok(Smdc {
        beta: p.beta,
        k: p.k,
        switching,
    })
}

fn asmdc(p: &WmrAsmdcParams) -> Asmdc {
    Asmdc {
        beta: p.beta,
        eps: p.eps,
        rho: p.rho,
        gamma0: p.gamma0,
        sigma: p.sigma,
        dead_zone: p.dead_zone,
    }
}

fn torque_qp(p: &WmrTorqueQpParams) -> Result<TorqueQp, BuildError> {
    let law = match p.inner {
        WMR_INNER_SMDC => Inner::Smdc(smdc(&p.smdc).map_err(|e| e.within("law"))?),
        WMR_INNER_ASMDC => Inner::Asmdc(asmdc(&p.asmdc)),
        other => {
            return Err(unknown_kind(
                Field::key("inner"),
                "the inner-law kind (WMR_INNER_SMDC = 0, WMR_INNER_ASMDC = 1)",
                other,
                1,
            ))
        }
    };
    let solver = match p.solver {
        WMR_QP_SOLVER_EXACT => QpSolver::Exact,
        WMR_QP_SOLVER_CLARABEL => QpSolver::Clarabel,
        other => {
            return Err(unknown_kind(
                Field::key("solver"),
                "the QP solver (WMR_QP_SOLVER_EXACT = 0, WMR_QP_SOLVER_CLARABEL = 1)",
                other,
                1,
            ))
        }
    };
    let qp = TorqueQp {
        law,
        tau_max: p.tau_max,
        motor: (p.motor.enabled != 0).then_some(Motor {
            stall_torque: p.motor.stall_torque,
            free_speed: p.motor.free_speed,
        }),
        weights: p.weights,
        lambda: p.lambda,
        solver,
    };
    // wmr-controllers' rules first (their messages), then the C ABI's ranges on the limits.
    qp.check()?;
    qp_ranges(&qp)?;
    Ok(qp)
}

/// The ranges of the torque QP's limits, weights and regularization (`WMR_TORQUE_MIN`...).
fn qp_ranges(qp: &TorqueQp) -> Result<(), BuildError> {
    let torque = |field, value, what| in_range(field, value, what, WMR_TORQUE_MIN, WMR_TORQUE_MAX);
    torque(Field::key("tau_max"), qp.tau_max, "the torque limit (N m)")?;
    if let Some(m) = qp.motor {
        torque(
            Field::key("stall_torque").within("motor"),
            m.stall_torque,
            "the stall torque (N m)",
        )?;
        in_range(
            Field::key("free_speed").within("motor"),
            m.free_speed,
            "the no-load wheel speed (rad/s)",
            WMR_FREE_SPEED_MIN,
            WMR_FREE_SPEED_MAX,
        )?;
    }
    for (i, w) in qp.weights.iter().enumerate() {
        in_range(
            Field::element("weights", i),
            *w,
            "an acceleration weight",
            WMR_WEIGHT_MIN,
            WMR_WEIGHT_MAX,
        )?;
    }
    in_range(
        Field::key("lambda"),
        qp.lambda,
        "the torque regularization",
        0.0,
        WMR_LAMBDA_MAX,
    )
    .map(|_| ())
}

// ---------------------------------------------------------------------------------------------
// The boundary: panics caught, errors written
// ---------------------------------------------------------------------------------------------

/// Writes UTF-8 into a fixed C buffer, always leaving room for the NUL, truncating at a
/// character boundary. Never allocates.
struct CBuf<'a> {
    buf: &'a mut [c_char],
    len: usize,
}

impl fmt::Write for CBuf<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.buf.len().saturating_sub(1).saturating_sub(self.len);
        let mut cut = s.len().min(room);
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        for (dst, &b) in self.buf[self.len..self.len + cut]
            .iter_mut()
            .zip(s.as_bytes())
        {
            *dst = b as c_char;
        }
        self.len += cut;
        // Keep formatting (into nothing) rather than abort it: the text is truncated.
        Ok(())
    }
}

fn write_c(buf: &mut [c_char], args: fmt::Arguments) {
    let mut w = CBuf { buf, len: 0 };
    let _ = w.write_fmt(args);
    let end = w.len;
    if let Some(nul) = w.buf.get_mut(end) {
        *nul = 0;
    }
}

fn clear_error(err: Option<&mut WmrError>) {
    if let Some(e) = err {
        e.code = WMR_OK;
        e.field[0] = 0;
        e.message[0] = 0;
    }
}

fn fill_error(err: Option<&mut WmrError>, f: &Failure) {
    let Some(e) = err else { return };
    e.code = f.code();
    match f {
        Failure::Build(b) => {
            match b.field() {
                Some(field) => write_c(&mut e.field, format_args!("{field}")),
                None => e.field[0] = 0,
            }
            write_c(&mut e.message, format_args!("{b}"));
        }
        Failure::Null(arg) => {
            write_c(&mut e.field, format_args!("{arg}"));
            write_c(
                &mut e.message,
                format_args!("the argument `{arg}` is NULL; pass a pointer to a filled struct"),
            );
        }
        Failure::Step(fault) => {
            write_c(&mut e.field, format_args!("{}", fault.path()));
            write_c(&mut e.message, format_args!("{fault}"));
        }
        Failure::Panic(what) => {
            e.field[0] = 0;
            write_c(
                &mut e.message,
                format_args!(
                    "internal error in wmr-capi (a caught Rust panic: {what}); please report it"
                ),
            );
        }
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "no message".to_string()
    }
}

/// Runs `f` with panics caught: a value, or the failure.
fn guarded<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(Failure::Panic(panic_text(&*p))))
}

/// The body of every constructor: the handle, or NULL with `err` filled.
fn create<T>(err: *mut WmrError, f: impl FnOnce() -> Result<T, Failure>) -> *mut T {
    // SAFETY: the caller passes NULL or a pointer to a writable WmrError (the contract of
    // every constructor); `as_mut` maps NULL to None.
    let err = unsafe { err.as_mut() };
    match guarded(f) {
        Ok(handle) => {
            clear_error(err);
            Box::into_raw(Box::new(handle))
        }
        Err(failure) => {
            fill_error(err, &failure);
            std::ptr::null_mut()
        }
    }
}

/// Reads a constructor's argument, or the NULL failure naming it.
///
/// # Safety
/// `p` is NULL or points to a valid, readable `T` (any bit pattern of the plain C structs of
/// this crate is a valid value: they hold only floats and integers).
unsafe fn arg<'a, T>(p: *const T, name: &'static str) -> Result<&'a T, Failure> {
    // SAFETY: forwarded from the caller's contract.
    unsafe { p.as_ref() }.ok_or(Failure::Null(name))
}

/// A controller handle, built from its law and the C setup.
trait Handle: Sized {
    type Law;
    fn build(law: Self::Law, setup: &WmrSetup) -> Result<Self, Failure>;
}

impl Handle for WmrKinematic {
    type Law = KinematicLaw;
    fn build(law: KinematicLaw, setup: &WmrSetup) -> Result<Self, Failure> {
        Ok(Self::new(law, kinematic_setup(setup)?)?)
    }
}

impl Handle for WmrDynamic {
    type Law = DynamicLaw;
    fn build(law: DynamicLaw, setup: &WmrSetup) -> Result<Self, Failure> {
        Ok(Self::new(law, dynamic_setup(setup)?)?)
    }
}

/// The body of every `wmr_<law>_new`: reads both arguments (NULL named), builds the law from
/// its parameters, then the controller for the setup.
///
/// # Safety
/// As [`arg`] for `setup` and `params`; `err` is NULL or points to a writable `WmrError`.
unsafe fn construct<P, H: Handle>(
    setup: *const WmrSetup,
    params: *const P,
    err: *mut WmrError,
    law: impl FnOnce(&P) -> Result<H::Law, BuildError>,
) -> *mut H {
    create(err, || {
        // SAFETY: the caller's contract on `setup` and `params`.
        let (s, p) = unsafe { (arg(setup, "setup")?, arg(params, "params")?) };
        H::build(law(p)?, s)
    })
}

/// The status code of a call's result.
fn status(r: &Result<(), Failure>) -> i32 {
    r.as_ref().err().map_or(WMR_OK, Failure::code)
}

/// The body of `wmr_*_step_error`: `last` is the handle's last step failure (None for a NULL
/// handle).
///
/// # Safety
/// `err` is NULL or points to a writable `WmrError`.
unsafe fn step_error(last: Option<&Option<Failure>>, err: *mut WmrError) -> i32 {
    // SAFETY: the caller's contract on `err`.
    let Some(e) = (unsafe { err.as_mut() }) else {
        return WMR_ERROR_NULL_ARGUMENT;
    };
    match last {
        None => {
            fill_error(Some(e), &Failure::Null("handle"));
            WMR_ERROR_NULL_ARGUMENT
        }
        Some(None) => {
            clear_error(Some(e));
            WMR_OK
        }
        Some(Some(f)) => {
            fill_error(Some(e), f);
            WMR_OK
        }
    }
}

/// Both kinematic laws are stateless: nothing to save, nothing to check.
impl step::Stepped for WmrKinematic {
    type Controller = KinematicRun;
    type State = [f64; 0];
    fn parts(&mut self) -> (&mut KinematicRun, &mut Option<Failure>) {
        (&mut self.controller, &mut self.last_step)
    }
    fn state(_: &KinematicRun) -> [f64; 0] {
        []
    }
    fn set_state(_: &mut KinematicRun, _: &[f64; 0]) {}
}

impl step::Stepped for WmrDynamic {
    type Controller = DynamicRun;
    type State = [f64; 4];
    fn parts(&mut self) -> (&mut DynamicRun, &mut Option<Failure>) {
        (&mut self.controller, &mut self.last_step)
    }
    #[inline]
    fn state(c: &DynamicRun) -> [f64; 4] {
        let [a, b] = c.state();
        [a[0], a[1], b[0], b[1]]
    }
    #[inline]
    fn set_state(c: &mut DynamicRun, s: &[f64; 4]) {
        c.set_state(&[Vec2::new(s[0], s[1]), Vec2::new(s[2], s[3])]);
    }
}

/// Interns a channel name as a static NUL-terminated string (each distinct name is leaked
/// once; the set is the fixed one of the built-in controllers).
fn c_name(name: &'static str) -> *const c_char {
    static NAMES: Mutex<Vec<(&'static str, &'static CStr)>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, c)) = names.iter().find(|(n, _)| *n == name) {
        return c.as_ptr();
    }
    match CString::new(name) {
        Ok(c) => {
            let c: &'static CStr = Box::leak(c.into_boxed_c_str());
            names.push((name, c));
            c.as_ptr()
        }
        Err(_) => std::ptr::null(),
    }
}

fn channel_name(names: &'static [&'static str], index: u32) -> *const c_char {
    match guarded(|| Ok(names.get(index as usize).map(|n| c_name(n)))) {
        Ok(Some(p)) => p,
        _ => std::ptr::null(),
    }
}

// ---------------------------------------------------------------------------------------------
// Constructors
// ---------------------------------------------------------------------------------------------

/// Creates a backstepping kinematic controller (eq 7) for `setup` (only `control_period` is
/// read). Returns the handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// `setup` and `params` are NULL or point to valid structs; `err` is NULL or points to a
/// writable `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_backstepping_new(
    setup: *const WmrSetup,
    params: *const WmrBacksteppingParams,
    err: *mut WmrError,
) -> *mut WmrKinematic {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        construct(setup, params, err, |p: &WmrBacksteppingParams| {
            Ok(KinematicLaw::Backstepping(Backstepping {
                k1: p.k1,
                k2: p.k2,
                k3: p.k3,
            }))
        })
    }
}

/// Creates a pure-pursuit kinematic controller for `setup` (only `control_period` is read).
/// Returns the handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_pure_pursuit_new(
    setup: *const WmrSetup,
    params: *const WmrPurePursuitParams,
    err: *mut WmrError,
) -> *mut WmrKinematic {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        construct(setup, params, err, |p: &WmrPurePursuitParams| {
            Ok(KinematicLaw::PurePursuit(PurePursuit {
                lookahead: p.lookahead,
                k_s: p.k_s,
            }))
        })
    }
}

/// Creates a sliding-mode dynamic controller (SMDC, eq 22 or 23) for the nominal model of
/// `setup`. Returns the handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_smdc_new(
    setup: *const WmrSetup,
    params: *const WmrSmdcParams,
    err: *mut WmrError,
) -> *mut WmrDynamic {
    // SAFETY: forwarded from this function's contract.
    unsafe { construct(setup, params, err, |p| Ok(DynamicLaw::Smdc(smdc(p)?))) }
}

/// Creates an adaptive sliding-mode dynamic controller (ASMDC, eqs 24-25) for the nominal
/// model of `setup`. Returns the handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_asmdc_new(
    setup: *const WmrSetup,
    params: *const WmrAsmdcParams,
    err: *mut WmrError,
) -> *mut WmrDynamic {
    // SAFETY: forwarded from this function's contract.
    unsafe { construct(setup, params, err, |p| Ok(DynamicLaw::Asmdc(asmdc(p)))) }
}

/// Creates a super-twisting dynamic controller for the nominal model of `setup`. Returns the
/// handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_super_twisting_new(
    setup: *const WmrSetup,
    params: *const WmrSuperTwistingParams,
    err: *mut WmrError,
) -> *mut WmrDynamic {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        construct(setup, params, err, |p: &WmrSuperTwistingParams| {
            Ok(DynamicLaw::SuperTwisting(SuperTwisting {
                beta: p.beta,
                k1: p.k1,
                k2: p.k2,
            }))
        })
    }
}

/// Creates a computed-torque dynamic controller for the nominal model of `setup`. Returns the
/// handle, or NULL with `err` filled (`err` may be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_computed_torque_new(
    setup: *const WmrSetup,
    params: *const WmrComputedTorqueParams,
    err: *mut WmrError,
) -> *mut WmrDynamic {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        construct(setup, params, err, |p: &WmrComputedTorqueParams| {
            Ok(DynamicLaw::ComputedTorque(ComputedTorque {
                kp: p.kp,
                ki: p.ki,
            }))
        })
    }
}

/// Creates a torque-limited sliding controller (an SMDC or ASMDC shaped by the exact box QP)
/// for the nominal model of `setup`. Returns the handle, or NULL with `err` filled (`err` may
/// be NULL).
///
/// # Safety
/// As `wmr_backstepping_new`.
#[no_mangle]
pub unsafe extern "C" fn wmr_torque_qp_new(
    setup: *const WmrSetup,
    params: *const WmrTorqueQpParams,
    err: *mut WmrError,
) -> *mut WmrDynamic {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        construct(setup, params, err, |p| {
            Ok(DynamicLaw::TorqueQp(torque_qp(p)?))
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Steps, resets, names, free
// ---------------------------------------------------------------------------------------------

fn vec2(a: [f64; 2]) -> Vec2 {
    Vec2::new(a[0], a[1])
}

fn pose(p: &WmrPose) -> Pose {
    Pose::new(p.x, p.y, p.phi)
}

fn channels(values: &[f64]) -> ([f64; WMR_MAX_CHANNELS], u32) {
    let mut all = [0.0; WMR_MAX_CHANNELS];
    let n = values.len().min(WMR_MAX_CHANNELS);
    all[..n].copy_from_slice(&values[..n]);
    (all, n as u32)
}

/// One sample of a kinematic controller: computes the tracking error `e` (eq 5) between
/// `input->reference.pose` and `input->pose` (`PoseError::between`, as the simulator does),
/// then the command `nu_c`, `nu_c'` into `output`, then advances the controller's own state
/// by one control period.
///
/// Returns `WMR_OK`, or (with `output` left as it was and the controller's state as it was
/// before the call, so that the next good step answers as if this one had not been made):
/// `WMR_ERROR_NULL_ARGUMENT` if an argument is NULL; `WMR_ERROR_NONFINITE_INPUT` if a field of
/// `input` is NaN or infinite; `WMR_ERROR_INPUT_RANGE` if `|pose.phi|` or
/// `|reference.pose.phi|` exceeds `WMR_MAX_ANGLE`; `WMR_ERROR_NONFINITE_OUTPUT` if a number of
/// the output would be NaN or infinite. `wmr_kinematic_step_error` names the field.
///
/// # Safety
/// Each pointer is NULL or valid: `handle` from a `wmr_<law>_new` not yet freed, `input`
/// readable, `output` writable.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_step(
    handle: *mut WmrKinematic,
    input: *const WmrKinematicInput,
    output: *mut WmrKinematicOutput,
) -> i32 {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        step::step(
            handle,
            input,
            output,
            |controller, i: &WmrKinematicInput| {
                let reference = RefSample {
                    pose: pose(&i.reference.pose),
                    nu: vec2(i.reference.nu),
                    nu_dot: vec2(i.reference.nu_dot),
                };
                let measured = pose(&i.pose);
                let error = PoseError::between(&reference.pose, &measured);
                let out = controller.command(&KinematicInput {
                    t: i.t,
                    pose: measured,
                    nu: vec2(i.nu),
                    reference: &reference,
                    error,
                });
                let (values, n) = channels(out.channels.values());
                let c = out.command;
                WmrKinematicOutput {
                    nu_c: [c.nu_c[0], c.nu_c[1]],
                    nu_c_dot: [c.nu_c_dot[0], c.nu_c_dot[1]],
                    error: [error.e1, error.e2, error.e3],
                    channels: values,
                    n_channels: n,
                }
            },
        )
    }
}

/// One sample of a dynamic controller: computes the wheel torques from the command and the
/// measured velocity into `output`, then advances the controller's own state (`int e_c`,
/// `gamma_hat`, ...) by one forward-Euler step of the control period. Hold the torques until
/// the next sample.
///
/// Returns `WMR_OK`, or (with `output` left as it was and the controller's state as it was
/// before the call): `WMR_ERROR_NULL_ARGUMENT` if an argument is NULL;
/// `WMR_ERROR_NONFINITE_INPUT` if a field of `input` is NaN or infinite;
/// `WMR_ERROR_NONFINITE_OUTPUT` if a torque or a channel, or the controller's next state
/// (field `state`), would be NaN or infinite. Keep the previous torque (or stop the robot)
/// and carry on: the next good step answers as if the refused one had not been made.
/// `wmr_dynamic_step_error` names the field.
///
/// # Safety
/// As `wmr_kinematic_step`.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_step(
    handle: *mut WmrDynamic,
    input: *const WmrDynamicInput,
    output: *mut WmrDynamicOutput,
) -> i32 {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        step::step(handle, input, output, |controller, i: &WmrDynamicInput| {
            let out = controller.control(&DynamicInput {
                t: i.t,
                nu: vec2(i.nu),
                command: VelocityCommand {
                    nu_c: vec2(i.nu_c),
                    nu_c_dot: vec2(i.nu_c_dot),
                },
            });
            let (values, n) = channels(out.channels.values());
            WmrDynamicOutput {
                tau: [out.u[0], out.u[1]],
                channels: values,
                n_channels: n,
            }
        })
    }
}

/// Fills `err` with why the last `wmr_kinematic_step` on `handle` failed: the code it
/// returned, the field (`input.reference.pose.phi`, `output.nu_c_dot[1]`) and the sentence
/// with the fix; `code = WMR_OK` and empty strings if it succeeded, or if no step was made
/// since creation or the last reset. Returns `WMR_OK`, or `WMR_ERROR_NULL_ARGUMENT` if an
/// argument is NULL.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed; `err` is NULL or points to a
/// writable `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_step_error(
    handle: *const WmrKinematic,
    err: *mut WmrError,
) -> i32 {
    // SAFETY: the caller's contract on both pointers.
    unsafe { step_error(handle.as_ref().map(|h| &h.last_step), err) }
}

/// Fills `err` with why the last `wmr_dynamic_step` on `handle` failed (`input.nu[0]`,
/// `output.tau[1]`), as `wmr_kinematic_step_error` does.
///
/// # Safety
/// As `wmr_kinematic_step_error`.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_step_error(
    handle: *const WmrDynamic,
    err: *mut WmrError,
) -> i32 {
    // SAFETY: the caller's contract on both pointers.
    unsafe { step_error(handle.as_ref().map(|h| &h.last_step), err) }
}

/// Puts a kinematic controller back in its initial state: rebuilt from the parameters and
/// setup it was created with, so that it behaves as a freshly created one. Returns `WMR_OK`,
/// or `WMR_ERROR_NULL_ARGUMENT` on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_reset(handle: *mut WmrKinematic) -> i32 {
    status(&guarded(|| {
        // SAFETY: the caller's contract on `handle`.
        let h = unsafe { handle.as_mut() }.ok_or(Failure::Null("handle"))?;
        h.controller = h.law.build(&h.setup)?;
        h.last_step = None;
        Ok(())
    }))
}

/// Puts a dynamic controller back in its initial state: rebuilt from the parameters and setup
/// it was created with (`int e_c = 0`, `gamma_hat = gamma0`, ...), so that it behaves as a
/// freshly created one. Returns `WMR_OK`, or `WMR_ERROR_NULL_ARGUMENT` on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_reset(handle: *mut WmrDynamic) -> i32 {
    status(&guarded(|| {
        // SAFETY: the caller's contract on `handle`.
        let h = unsafe { handle.as_mut() }.ok_or(Failure::Null("handle"))?;
        h.controller = h.law.build(&h.setup)?;
        h.last_step = None;
        Ok(())
    }))
}

/// The name of diagnostic channel `index` of a kinematic controller (`L1`, `kappa`): a
/// static NUL-terminated string, valid for the life of the program; NULL past the last
/// channel or on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_channel_name(
    handle: *const WmrKinematic,
    index: u32,
) -> *const c_char {
    // SAFETY: the caller's contract on `handle`.
    match unsafe { handle.as_ref() } {
        Some(h) => channel_name(h.names, index),
        None => std::ptr::null(),
    }
}

/// The name of diagnostic channel `index` of a dynamic controller (`s1`, `gamma1`,
/// `saturated`...): a static NUL-terminated string, valid for the life of the program; NULL
/// past the last channel or on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_channel_name(
    handle: *const WmrDynamic,
    index: u32,
) -> *const c_char {
    // SAFETY: the caller's contract on `handle`.
    match unsafe { handle.as_ref() } {
        Some(h) => channel_name(h.names, index),
        None => std::ptr::null(),
    }
}

/// Frees a kinematic controller. NULL is allowed (nothing happens); the handle must not be
/// used afterwards.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_free(handle: *mut WmrKinematic) {
    if !handle.is_null() {
        // SAFETY: the handle came from `Box::into_raw` in `create` and is freed once.
        drop(unsafe { Box::from_raw(handle) });
    }
}

/// Frees a dynamic controller. NULL is allowed (nothing happens); the handle must not be used
/// afterwards.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_free(handle: *mut WmrDynamic) {
    if !handle.is_null() {
        // SAFETY: the handle came from `Box::into_raw` in `create` and is freed once.
        drop(unsafe { Box::from_raw(handle) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_buffers_truncate_at_a_char_boundary_and_stay_terminated() {
        let mut buf: [c_char; 8] = [1; 8];
        write_c(&mut buf, format_args!("abcdeé€xyz"));
        // 7 bytes of room: "abcde" (5) + "é" (2) fits, "€" (3) does not.
        assert_eq!(c_array_string(&buf), "abcdeé");
        assert_eq!(buf[7], 0);
        let mut buf: [c_char; 4] = [1; 4];
        write_c(&mut buf, format_args!("{}{}", "ab", "cdef"));
        assert_eq!(c_array_string(&buf), "abc");
        let mut one: [c_char; 1] = [1];
        write_c(&mut one, format_args!("xyz"));
        assert_eq!(one[0], 0);
    }

    #[test]
    fn channel_names_are_interned_once() {
        let a = c_name("s1");
        let b = c_name("s1");
        assert_eq!(a, b);
        // SAFETY: `c_name` returns a static NUL-terminated string.
        assert_eq!(unsafe { CStr::from_ptr(a) }.to_str(), Ok("s1"));
    }
}
