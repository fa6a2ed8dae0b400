//! The estimators through the C ABI: the very runtime of `wmr-controllers`
//! (`controllers/src/estimate/`) the simulator runs, behind one opaque handle
//! ([`WmrEstimator`]): `wmr_perfect_new`, `wmr_odometry_new`, `wmr_ekf_new`, then
//! `wmr_estimator_step` once per control period, before the laws' steps, with the sample's
//! measurements; its estimate is the pose and velocity the laws read.

use crate::error::{arg, clear_error, fill_error, guarded, status, Failure, StepFault};
use crate::estimator_io::*;
use crate::step::{check_input, first_non_finite, Flat};
use crate::WmrError;
use wmr_controllers::{
    Ekf, EkfEstimator, Estimator, Measurements, Odometry, OdometryEstimator, Perfect,
    PerfectEstimator,
};

/// A running estimator of any kind (static dispatch: one match per step).
// One per handle, and the handle is boxed: the EKF's history stays inline.
#[allow(clippy::large_enum_variant)]
enum Running {
    Perfect(PerfectEstimator),
    Odometry(OdometryEstimator),
    Ekf(EkfEstimator),
}

impl Running {
    #[inline]
    fn estimator(&mut self) -> &mut dyn Estimator {
        match self {
            Running::Perfect(e) => e,
            Running::Odometry(e) => e,
            Running::Ekf(e) => e,
        }
    }
}

/// A running estimator (`perfect`, `odometry` or `ekf`). Opaque: create it with
/// `wmr_perfect_new`, `wmr_odometry_new` or `wmr_ekf_new`, step it with
/// `wmr_estimator_step`, free it with `wmr_estimator_free`. It may move between threads but
/// not be used by two at once.
pub struct WmrEstimator {
    running: Running,
    /// Why the last step failed; None if it succeeded (or none was made since creation or the
    /// last reset).
    last_step: Option<Failure>,
}

/// The body of every estimator constructor: the setup read and checked, then `build`.
///
/// # Safety
/// `setup` is NULL or valid; `err` is NULL or points to a writable `WmrError`.
unsafe fn create(
    setup: *const WmrEstimatorSetup,
    err: *mut WmrError,
    build: impl FnOnce(&WmrEstimatorSetup) -> Result<Running, Failure>,
) -> *mut WmrEstimator {
    // SAFETY: the caller's contract on `err`.
    let err = unsafe { err.as_mut() };
    let made = guarded(|| {
        // SAFETY: the caller's contract on `setup`.
        let s = unsafe { arg(setup, "setup")? };
        Ok(WmrEstimator {
            running: build(s)?,
            last_step: None,
        })
    });
    match made {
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

/// Creates the pass-through estimator (`perfect`): the estimate is the last full-state
/// measurement (`has_state`), the setup's initial state until one comes. Returns the handle,
/// or NULL with `err` filled (`err` may be NULL): code `WMR_ERROR_PARAMETER` and the field
/// (`setup.pose.phi`) for a refused setup value, `WMR_ERROR_NULL_ARGUMENT` for a NULL setup.
///
/// # Safety
/// `setup` is NULL or points to a valid struct; `err` is NULL or points to a writable
/// `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_perfect_new(
    setup: *const WmrEstimatorSetup,
    err: *mut WmrError,
) -> *mut WmrEstimator {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        create(setup, err, |s| {
            let (_, _, pose, nu) = checked(s)?;
            Ok(Running::Perfect(Perfect {}.build(pose, nu)))
        })
    }
}

/// Creates a dead-reckoning estimator (`odometry`) for `setup`. Returns the handle, or NULL
/// with `err` filled as `wmr_perfect_new` does (`WMR_ERROR_NULL_ARGUMENT`, field `params`, for
/// NULL parameters).
///
/// # Safety
/// `setup` and `params` are NULL or point to valid structs; `err` is NULL or points to a
/// writable `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_odometry_new(
    setup: *const WmrEstimatorSetup,
    params: *const WmrOdometryParams,
    err: *mut WmrError,
) -> *mut WmrEstimator {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        create(setup, err, |s| {
            let p = Odometry::from(arg(params, "params")?);
            let (h, geometry, pose, nu) = checked(s)?;
            Ok(Running::Odometry(p.build(h, geometry, pose, nu)?))
        })
    }
}

/// Creates an EKF (`ekf`) for `setup`. Returns the handle, or NULL with `err` filled as
/// `wmr_odometry_new` does; a refused parameter is named as in a scenario file
/// (`pose_std[1]`).
///
/// # Safety
/// `setup` and `params` are NULL or point to valid structs; `err` is NULL or points to a
/// writable `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_ekf_new(
    setup: *const WmrEstimatorSetup,
    params: *const WmrEkfParams,
    err: *mut WmrError,
) -> *mut WmrEstimator {
    // SAFETY: forwarded from this function's contract.
    unsafe {
        create(setup, err, |s| {
            let p: Ekf = ekf(arg(params, "params")?)?;
            let (h, geometry, pose, nu) = checked(s)?;
            Ok(Running::Ekf(p.build(h, geometry, pose, nu)?))
        })
    }
}

/// Refuses a step's time or measurement: non-finite, out of range, or a negative fix age.
#[inline]
fn check_measured(input: &StepInput) -> Result<Measurements, StepFault> {
    check_input(input)?;
    let m = input.measured;
    if m.has_pose_fix != 0 && m.pose_fix_age < 0.0 {
        return Err(StepFault::NegativeAge {
            path: StepInput::PATHS[12],
            value: m.pose_fix_age,
        });
    }
    Ok(m.runtime())
}

/// One control sample of an estimator: the estimate at sample time `t` (s) from the
/// measurements taken at `t`, into `estimate`. Call it once per control period, in time
/// order, before the laws' steps.
///
/// Returns `WMR_OK`, or: `WMR_ERROR_NULL_ARGUMENT` if an argument is NULL;
/// `WMR_ERROR_NONFINITE_INPUT` if `t` or a number of a present measurement is NaN or
/// infinite; `WMR_ERROR_INPUT_RANGE` if one exceeds `WMR_MAX_INPUT`, a heading
/// `WMR_MAX_ANGLE`, or the fix's age is negative (these three leave `estimate` as it was and
/// the estimator untouched: skip the sample or pass the last good one);
/// `WMR_ERROR_NONFINITE_OUTPUT` if the estimate would be NaN or infinite (the arithmetic
/// overflowed): `estimate` is left as it was, but the estimator has taken the sample, so call
/// `wmr_estimator_reset`. `wmr_estimator_step_error` names the field.
///
/// # Safety
/// Each pointer is NULL or valid: `handle` from a constructor not yet freed, `measurements`
/// readable, `estimate` writable.
#[no_mangle]
pub unsafe extern "C" fn wmr_estimator_step(
    handle: *mut WmrEstimator,
    t: f64,
    measurements: *const WmrMeasurements,
    estimate: *mut WmrEstimate,
) -> i32 {
    // SAFETY: the caller's contract on `handle`.
    let Some(h) = (unsafe { handle.as_mut() }) else {
        return crate::WMR_ERROR_NULL_ARGUMENT;
    };
    let running = &mut h.running;
    let result = guarded(|| {
        // SAFETY: the caller's contract on `measurements` and `estimate`.
        let (m, out) = unsafe {
            (
                arg(measurements, "measurements")?,
                estimate.as_mut().ok_or(Failure::Null("estimate"))?,
            )
        };
        let measured = check_measured(&StepInput { t, measured: m })?;
        let e = WmrEstimate::from(&running.estimator().estimate(t, &measured));
        if let Some((path, value)) = first_non_finite(&e) {
            return Err(StepFault::NonFiniteOutput { path, value }.into());
        }
        *out = e;
        Ok(())
    });
    let code = status(&result);
    h.last_step = result.err();
    code
}

/// Fills `err` with why the last `wmr_estimator_step` on `handle` failed: the code it
/// returned, the field (`measurements.gyro`, `estimate.pose.x`) and the sentence with the fix;
/// `code = WMR_OK` and empty strings if it succeeded, or if no step was made since creation or
/// the last reset. Returns `WMR_OK`, or `WMR_ERROR_NULL_ARGUMENT` if an argument is NULL.
///
/// # Safety
/// `handle` is NULL or from a constructor not yet freed; `err` is NULL or points to a
/// writable `WmrError`.
#[no_mangle]
pub unsafe extern "C" fn wmr_estimator_step_error(
    handle: *const WmrEstimator,
    err: *mut WmrError,
) -> i32 {
    // SAFETY: the caller's contract on both pointers.
    unsafe { crate::error::step_error(handle.as_ref().map(|h| &h.last_step), err) }
}

/// Puts an estimator back in its initial state: the setup's pose and velocity, no reading
/// seen, the initial covariance; it then behaves as a freshly created one. Returns `WMR_OK`,
/// or `WMR_ERROR_NULL_ARGUMENT` on a NULL handle.
///
/// # Safety
/// `handle` is NULL or from a constructor not yet freed.
#[no_mangle]
pub unsafe extern "C" fn wmr_estimator_reset(handle: *mut WmrEstimator) -> i32 {
    // SAFETY: the caller's contract on `handle`.
    let h = unsafe { handle.as_mut() };
    status(&guarded(|| {
        let h = h.ok_or(Failure::Null("handle"))?;
        h.running.estimator().reset();
        h.last_step = None;
        Ok(())
    }))
}

/// Frees an estimator. NULL is allowed (nothing happens); the handle must not be used
/// afterwards.
///
/// # Safety
/// `handle` is NULL or from a constructor, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn wmr_estimator_free(handle: *mut WmrEstimator) {
    // SAFETY: the caller's contract on `handle`.
    unsafe { crate::handle::free(handle) }
}
