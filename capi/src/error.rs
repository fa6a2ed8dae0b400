//! Why a call failed, and how it crosses the boundary: [`WmrError`] (code, field, sentence),
//! the failures behind it, panics caught, and fixed C buffers written without allocating.

use crate::codes::*;
use std::ffi::c_char;
use std::fmt::{self, Write as _};
use std::panic::{catch_unwind, AssertUnwindSafe};
use wmr_controllers::BuildError;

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

/// Why a call failed, before it is written into a `WmrError`.
pub(crate) enum Failure {
    Build(BuildError),
    Null(&'static str),
    Panic(String),
    Step(StepFault),
}

/// Why a step refused its input or its output: the field's path in the C struct
/// (`input.nu[1]`, `output.tau[0]`) and its value.
#[derive(Clone, Copy, Debug)]
pub(crate) enum StepFault {
    /// An input number is NaN or infinite.
    NonFiniteInput { path: &'static str, value: f64 },
    /// A heading beyond `WMR_MAX_ANGLE`.
    AngleRange { path: &'static str, value: f64 },
    /// A number beyond `WMR_MAX_INPUT`.
    InputRange { path: &'static str, value: f64 },
    /// A pose fix's age below zero (a fix from the future).
    NegativeAge { path: &'static str, value: f64 },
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
            | StepFault::NegativeAge { path, .. }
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
            StepFault::NegativeAge { path, value } => write!(
                f,
                "`{path}` is {value:?} s: a fix's age is how long before the sample it was \
                 taken, >= 0; the step was refused, the output left as it was and the \
                 estimator's state untouched; pass the fix's latency (0 for a fresh one)"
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
    pub(crate) fn code(&self) -> i32 {
        match self {
            Failure::Build(BuildError::Parameter { .. }) => WMR_ERROR_PARAMETER,
            Failure::Build(BuildError::Plant { .. }) => WMR_ERROR_PLANT,
            Failure::Build(BuildError::Unsupported { .. }) => WMR_ERROR_UNSUPPORTED,
            Failure::Null(_) => WMR_ERROR_NULL_ARGUMENT,
            Failure::Panic(_) => WMR_ERROR_INTERNAL,
            Failure::Step(StepFault::NonFiniteInput { .. }) => WMR_ERROR_NONFINITE_INPUT,
            Failure::Step(
                StepFault::AngleRange { .. }
                | StepFault::InputRange { .. }
                | StepFault::NegativeAge { .. },
            ) => WMR_ERROR_INPUT_RANGE,
            Failure::Step(StepFault::NonFiniteOutput { .. } | StepFault::NonFiniteState) => {
                WMR_ERROR_NONFINITE_OUTPUT
            }
        }
    }
}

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

pub(crate) fn write_c(buf: &mut [c_char], args: fmt::Arguments) {
    let mut w = CBuf { buf, len: 0 };
    let _ = w.write_fmt(args);
    let end = w.len;
    if let Some(nul) = w.buf.get_mut(end) {
        *nul = 0;
    }
}

pub(crate) fn clear_error(err: Option<&mut WmrError>) {
    if let Some(e) = err {
        e.code = WMR_OK;
        e.field[0] = 0;
        e.message[0] = 0;
    }
}

pub(crate) fn fill_error(err: Option<&mut WmrError>, f: &Failure) {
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
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T, Failure>) -> Result<T, Failure> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(Failure::Panic(panic_text(&*p))))
}

/// Reads a constructor's argument, or the NULL failure naming it.
///
/// # Safety
/// `p` is NULL or points to a valid, readable `T` (any bit pattern of the plain C structs of
/// this crate is a valid value: they hold only floats and integers).
pub(crate) unsafe fn arg<'a, T>(p: *const T, name: &'static str) -> Result<&'a T, Failure> {
    // SAFETY: forwarded from the caller's contract.
    unsafe { p.as_ref() }.ok_or(Failure::Null(name))
}

/// The status code of a call's result.
pub(crate) fn status(r: &Result<(), Failure>) -> i32 {
    r.as_ref().err().map_or(WMR_OK, Failure::code)
}

/// The body of `wmr_*_step_error`: `last` is the handle's last step failure (None for a NULL
/// handle).
///
/// # Safety
/// `err` is NULL or points to a writable `WmrError`.
pub(crate) unsafe fn step_error(last: Option<&Option<Failure>>, err: *mut WmrError) -> i32 {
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
}
