//! The one body of every step of the C ABI, whatever the law: NULL arguments refused, the
//! input checked before the controller is touched, the controller stepped with its state
//! saved, the output checked, and only then the output written and the new state kept.

use crate::codes::{WMR_ERROR_NULL_ARGUMENT, WMR_MAX_ANGLE, WMR_MAX_INPUT};
use crate::error::{arg, guarded, status, Failure, StepFault};
use crate::io::{WmrDynamicInput, WmrDynamicOutput, WmrKinematicInput, WmrKinematicOutput};

/// A C struct of a step as the flat list of its numbers, each with its path in the struct:
/// what the checks read.
pub(crate) trait Flat<const N: usize> {
    /// The paths of [`Flat::values`], in order (`input.nu[1]`).
    const PATHS: [&'static str; N];
    /// The indices of the headings among the values, bounded by `WMR_MAX_ANGLE`.
    const ANGLES: &'static [usize] = &[];
    /// The numbers, in the order of [`Flat::PATHS`].
    fn values(&self) -> [f64; N];
}

impl Flat<13> for WmrKinematicInput {
    const PATHS: [&'static str; 13] = [
        "input.t",
        "input.pose.x",
        "input.pose.y",
        "input.pose.phi",
        "input.nu[0]",
        "input.nu[1]",
        "input.reference.pose.x",
        "input.reference.pose.y",
        "input.reference.pose.phi",
        "input.reference.nu[0]",
        "input.reference.nu[1]",
        "input.reference.nu_dot[0]",
        "input.reference.nu_dot[1]",
    ];
    const ANGLES: &'static [usize] = &[3, 8];
    #[inline]
    fn values(&self) -> [f64; 13] {
        let (p, r) = (&self.pose, &self.reference);
        [
            self.t,
            p.x,
            p.y,
            p.phi,
            self.nu[0],
            self.nu[1],
            r.pose.x,
            r.pose.y,
            r.pose.phi,
            r.nu[0],
            r.nu[1],
            r.nu_dot[0],
            r.nu_dot[1],
        ]
    }
}

impl Flat<7> for WmrDynamicInput {
    const PATHS: [&'static str; 7] = [
        "input.t",
        "input.nu[0]",
        "input.nu[1]",
        "input.nu_c[0]",
        "input.nu_c[1]",
        "input.nu_c_dot[0]",
        "input.nu_c_dot[1]",
    ];
    #[inline]
    fn values(&self) -> [f64; 7] {
        [
            self.t,
            self.nu[0],
            self.nu[1],
            self.nu_c[0],
            self.nu_c[1],
            self.nu_c_dot[0],
            self.nu_c_dot[1],
        ]
    }
}

impl Flat<13> for WmrKinematicOutput {
    #[rustfmt::skip]
    const PATHS: [&'static str; 13] = [
        "output.nu_c[0]", "output.nu_c[1]", "output.nu_c_dot[0]", "output.nu_c_dot[1]",
        "output.error[0]", "output.error[1]", "output.error[2]",
        "output.channels[0]", "output.channels[1]", "output.channels[2]",
        "output.channels[3]", "output.channels[4]", "output.channels[5]",
    ];
    #[inline]
    fn values(&self) -> [f64; 13] {
        let c = &self.channels;
        [
            self.nu_c[0],
            self.nu_c[1],
            self.nu_c_dot[0],
            self.nu_c_dot[1],
            self.error[0],
            self.error[1],
            self.error[2],
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            c[5],
        ]
    }
}

impl Flat<8> for WmrDynamicOutput {
    #[rustfmt::skip]
    const PATHS: [&'static str; 8] = [
        "output.tau[0]", "output.tau[1]",
        "output.channels[0]", "output.channels[1]", "output.channels[2]",
        "output.channels[3]", "output.channels[4]", "output.channels[5]",
    ];
    #[inline]
    fn values(&self) -> [f64; 8] {
        let c = &self.channels;
        [self.tau[0], self.tau[1], c[0], c[1], c[2], c[3], c[4], c[5]]
    }
}

/// The path and value of the first non-finite number of `x`, if any.
#[inline]
pub(crate) fn first_non_finite<const N: usize, T: Flat<N>>(x: &T) -> Option<(&'static str, f64)> {
    let values = x.values();
    if all_finite(&values) {
        return None;
    }
    values
        .iter()
        .zip(T::PATHS)
        .find(|(v, _)| !v.is_finite())
        .map(|(v, path)| (path, *v))
}

/// Refuses an input with a non-finite number, a heading beyond `WMR_MAX_ANGLE` or a number
/// beyond `WMR_MAX_INPUT`: one branch-free test over the values on the way in (NaN fails it
/// too), the fault classified only when it fails.
#[inline]
pub(crate) fn check_input<const N: usize, T: Flat<N>>(input: &T) -> Result<(), StepFault> {
    let values = input.values();
    let sane = values
        .iter()
        .fold(true, |ok, v| ok & (v.abs() <= WMR_MAX_INPUT));
    let angles = T::ANGLES
        .iter()
        .fold(true, |ok, &k| ok & (values[k].abs() <= WMR_MAX_ANGLE));
    if sane & angles {
        return Ok(());
    }
    if let Some((path, value)) = first_non_finite(input) {
        return Err(StepFault::NonFiniteInput { path, value });
    }
    if let Some(&k) = T::ANGLES.iter().find(|&&k| values[k].abs() > WMR_MAX_ANGLE) {
        return Err(StepFault::AngleRange {
            path: T::PATHS[k],
            value: values[k],
        });
    }
    match (0..N).find(|&k| values[k].abs() > WMR_MAX_INPUT) {
        Some(k) => Err(StepFault::InputRange {
            path: T::PATHS[k],
            value: values[k],
        }),
        None => Ok(()),
    }
}

/// A handle as the step body sees it: its running controller, whose state (everything a step
/// changes) is saved before each step, and the failure of its last step.
pub(crate) trait Stepped {
    /// The running controller.
    type Controller;
    /// The controller's running state as numbers.
    type State: AsRef<[f64]>;
    /// The controller and the slot of the last step's failure.
    fn parts(&mut self) -> (&mut Self::Controller, &mut Option<Failure>);
    /// The controller's running state.
    fn state(controller: &Self::Controller) -> Self::State;
    /// Puts back a state `state` gave.
    fn set_state(controller: &mut Self::Controller, state: &Self::State);
}

/// Whether every number of `values` is finite: not short-circuiting, so one vector compare
/// and no branch per value.
#[inline]
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, v| ok & (v.abs() <= f64::MAX))
}

/// The body of every step function: `run` turns the checked input into the output on the
/// controller; a refused input never reaches it, and a non-finite output (or next state)
/// puts the state it had before back. The output struct is written only on success; the
/// failure is kept for `wmr_*_step_error`.
///
/// # Safety
/// Each pointer is NULL or valid: `input` readable, `output` writable (`handle`, a handle from
/// a constructor not yet freed, is the caller's to check).
#[inline]
pub(crate) unsafe fn step<H, I, O, const NI: usize, const NO: usize>(
    handle: Option<&mut H>,
    input: *const I,
    output: *mut O,
    run: impl FnOnce(&mut H::Controller, &I) -> O,
) -> i32
where
    H: Stepped,
    I: Flat<NI>,
    O: Flat<NO>,
{
    let Some(h) = handle else {
        return WMR_ERROR_NULL_ARGUMENT;
    };
    let (controller, last) = h.parts();
    let result = guarded(|| {
        // SAFETY: the caller's contract on `input` and `output`.
        let (i, o) = unsafe {
            (
                arg(input, "input")?,
                output.as_mut().ok_or(Failure::Null("output"))?,
            )
        };
        check_input(i)?;
        let before = H::state(controller);
        let out = run(controller, i);
        let fault = match first_non_finite(&out) {
            Some((path, value)) => Some(StepFault::NonFiniteOutput { path, value }),
            None if !all_finite(H::state(controller).as_ref()) => Some(StepFault::NonFiniteState),
            None => None,
        };
        if let Some(fault) = fault {
            H::set_state(controller, &before);
            return Err(fault.into());
        }
        *o = out;
        Ok(())
    });
    let code = status(&result);
    *last = result.err();
    code
}
