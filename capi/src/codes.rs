//! The constants of the C ABI: status codes, the ranges a constructor accepts, and the values
//! of the kind fields of the parameter structs.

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
