//! The entry points of the C ABI: one constructor per law of the list (generated), and per
//! kind of handle its step, the error of its last step, reset, channel names and free.

use crate::codes::WMR_MAX_CHANNELS;
use crate::error::WmrError;
use crate::handle::*;
use crate::io::*;
use crate::mirrors::*;
use crate::setup::WmrSetup;
use crate::step;
use std::ffi::c_char;
use wmr_controllers::{
    DynamicController, DynamicInput, KinematicController, KinematicInput, Pose, PoseError,
    RefSample, Vec2, VelocityCommand,
};

/// One constructor of the list: `$f` builds a `$handle` from `$mirror` (a law of `$law`).
macro_rules! constructor {
    ($handle:ident, $law:ident, $mirror:ident, $f:ident, $what:literal, $for:literal) => {
        #[doc = concat!("Creates ", $what, " ", $for, ".")]
        #[doc = "Returns the handle, or NULL with `err` filled (`err` may be NULL)."]
        #[doc = ""]
        #[doc = "# Safety"]
        #[doc = "`setup` and `params` are NULL or point to valid structs; `err` is NULL or points to a"]
        #[doc = "writable `WmrError`."]
        #[no_mangle]
        pub unsafe extern "C" fn $f(
            setup: *const WmrSetup,
            params: *const $mirror,
            err: *mut WmrError,
        ) -> *mut $handle {
            // SAFETY: forwarded from this function's contract.
            unsafe {
                construct(
                    setup,
                    params,
                    err,
                    |p: &$mirror| Ok($law::$mirror(Mirror::law(p)?)),
                    $handle,
                )
            }
        }
    };
}

/// The Rust source of one constructor's prototype, with its documentation, for cbindgen (which
/// does not expand macros): what [`constructor!`] generates, body aside.
macro_rules! prototype {
    ($handle:ident, $mirror:ident, $f:ident, $what:literal, $for:literal) => {
        concat!(
            "/// Creates ", $what, " ", $for, ".\n",
            "/// Returns the handle, or NULL with `err` filled (`err` may be NULL).\n",
            "///\n/// # Safety\n",
            "/// `setup` and `params` are NULL or point to valid structs; `err` is NULL or points to a\n",
            "/// writable `WmrError`.\n",
            "#[no_mangle]\npub unsafe extern \"C\" fn ", stringify!($f),
            "(setup: *const WmrSetup, params: *const ", stringify!($mirror),
            ", err: *mut WmrError) -> *mut ", stringify!($handle), " { loop {} }\n\n"
        )
    };
}

/// Every constructor of the list ([`constructor!`]) and [`crate::generated_source`].
macro_rules! constructors {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident, c { $($kc:ident $(: $kr:ident(C))?, $kf:ident, $kw:literal)? },
                   $ks:literal, $ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident, c { $($dc:ident $(: $dr:ident(C))?, $df:ident, $dw:literal)? },
                 $ds:literal, $de:tt;)* }) => {
        $($(constructor!(WmrKinematic, KinematicLaw, $kc, $kf, $kw, "for `setup` (only `control_period` is read)");)?)*
        $($(constructor!(WmrDynamic, DynamicLaw, $dc, $df, $dw, "for the nominal model of `setup`");)?)*

        /// The C ABI's constructor prototypes as Rust source (see [`crate::generated_source`]).
        pub(crate) const GENERATED: &str = concat!(
            $($(prototype!(WmrKinematic, $kc, $kf, $kw, "for `setup` (only `control_period` is read)"),)?)*
            $($(prototype!(WmrDynamic, $dc, $df, $dw, "for the nominal model of `setup`"),)?)*
        );
    };
}

wmr_controllers::builtin_laws!(constructors);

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
            handle.as_mut().map(|h| &mut h.0),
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
        let handle = handle.as_mut().map(|h| &mut h.0);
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
    unsafe { last_step_error(handle.as_ref().map(|h| &h.0), err) }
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
    unsafe { last_step_error(handle.as_ref().map(|h| &h.0), err) }
}

/// Puts a kinematic controller back in its initial state: rebuilt from the parameters and
/// setup it was created with, so that it behaves as a freshly created one. Returns `WMR_OK`,
/// or `WMR_ERROR_NULL_ARGUMENT` on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_reset(handle: *mut WmrKinematic) -> i32 {
    // SAFETY: the caller's contract on `handle`.
    reset(unsafe { handle.as_mut() }.map(|h| &mut h.0))
}

/// Puts a dynamic controller back in its initial state: rebuilt from the parameters and setup
/// it was created with (`int e_c = 0`, `gamma_hat = gamma0`, ...), so that it behaves as a
/// freshly created one. Returns `WMR_OK`, or `WMR_ERROR_NULL_ARGUMENT` on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new` not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_reset(handle: *mut WmrDynamic) -> i32 {
    // SAFETY: the caller's contract on `handle`.
    reset(unsafe { handle.as_mut() }.map(|h| &mut h.0))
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
    channel(unsafe { handle.as_ref() }.map(|h| &h.0), index)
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
    channel(unsafe { handle.as_ref() }.map(|h| &h.0), index)
}

/// Frees a kinematic controller. NULL is allowed (nothing happens); the handle must not be
/// used afterwards.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn wmr_kinematic_free(handle: *mut WmrKinematic) {
    // SAFETY: the caller's contract on `handle`.
    unsafe { free(handle) }
}

/// Frees a dynamic controller. NULL is allowed (nothing happens); the handle must not be used
/// afterwards.
///
/// # Safety
/// `handle` is NULL or from a `wmr_<law>_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn wmr_dynamic_free(handle: *mut WmrDynamic) {
    // SAFETY: the caller's contract on `handle`.
    unsafe { free(handle) }
}
