//! The opaque handles: one generic [`Handle`] per law kind (kinematic, dynamic), holding the
//! parameters and setup a controller was built from and the controller itself, an enum over
//! the list's laws of that kind (static dispatch: one match per step).

use crate::error::{arg, clear_error, fill_error, guarded, status, Failure, WmrError};
use crate::mirrors::*;
use crate::setup::{dynamic_setup, kinematic_setup, WmrSetup};
use crate::step::Stepped;
use std::ffi::{c_char, CStr, CString};
use std::sync::Mutex;
use wmr_controllers::{
    Build, BuildError, DynamicController, DynamicInput, DynamicOutput, DynamicState,
    KinematicController, KinematicInput, KinematicOutput, Pose, PoseError, RefSample, Setup,
    Stateful, Vec2, VelocityCommand,
};

/// One kind of law as the C ABI runs it.
pub(crate) trait Kind {
    /// The parameters of any law of the kind (an enum over the list's laws).
    type Law: Build<Controller = Self::Run>;
    /// Its running controller (the matching enum).
    type Run: Clone;
    /// The running state as numbers, saved before each step.
    type State: AsRef<[f64]>;
    /// The setup of the kind, checked.
    fn setup(s: &WmrSetup) -> Result<Setup, BuildError>;
    /// The controller's channel names (fixed per controller: read off one step of a copy).
    fn names(run: &Self::Run) -> &'static [&'static str];
    /// The running state.
    fn state(run: &Self::Run) -> Self::State;
    /// Puts back a state [`Kind::state`] gave.
    fn set_state(run: &mut Self::Run, s: &Self::State);
}

/// A running controller of kind `K`, with the parameters and setup it was built from.
pub(crate) struct Handle<K: Kind> {
    law: K::Law,
    setup: Setup,
    controller: K::Run,
    names: &'static [&'static str],
    /// Why the last step call failed; None if it succeeded (or none was made since creation
    /// or the last reset).
    last_step: Option<Failure>,
}

impl<K: Kind> Handle<K> {
    /// The controller of `law` for the C setup `setup`, checked.
    fn new(law: K::Law, setup: &WmrSetup) -> Result<Self, Failure> {
        let setup = K::setup(setup)?;
        let controller = law.build(&setup)?;
        let names = K::names(&controller);
        Ok(Self {
            law,
            setup,
            controller,
            names,
            last_step: None,
        })
    }

    /// Rebuilt from the parameters and setup it was created with.
    fn reset(&mut self) -> Result<(), Failure> {
        self.controller = self.law.build(&self.setup)?;
        self.last_step = None;
        Ok(())
    }
}

impl<K: Kind> Stepped for Handle<K> {
    type Controller = K::Run;
    type State = K::State;
    fn parts(&mut self) -> (&mut K::Run, &mut Option<Failure>) {
        (&mut self.controller, &mut self.last_step)
    }
    #[inline]
    fn state(c: &K::Run) -> K::State {
        K::state(c)
    }
    #[inline]
    fn set_state(c: &mut K::Run, s: &K::State) {
        K::set_state(c, s)
    }
}

/// A running kinematic controller (backstepping or pure pursuit). Opaque: create it with a
/// `wmr_<law>_new` function, step it with `wmr_kinematic_step`, free it with
/// `wmr_kinematic_free`. It may move between threads but not be used by two at once.
pub struct WmrKinematic(pub(crate) Handle<Kinematic>);

/// A running dynamic controller (SMDC, ASMDC, super-twisting, computed torque or the
/// torque-limited QP). Opaque: create it with a `wmr_<law>_new` function, step it with
/// `wmr_dynamic_step`, free it with `wmr_dynamic_free`. It may move between threads but not
/// be used by two at once.
pub struct WmrDynamic(pub(crate) Handle<Dynamic>);

/// The parameter and controller enums of one kind over the C mirrors `$m` of the list.
macro_rules! kind_enums {
    ($law:ident, $run:ident, $trait:ident :: $step:ident($input:ty) -> $output:ty; $($m:ident,)+) => {
        /// The parameters of a law of this kind, by its C mirror.
        // The variants are named by the C structs (`WmrAsmdcParams`), which share a prefix.
        #[allow(clippy::enum_variant_names)]
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub(crate) enum $law {
            $(
                #[doc = concat!("From [`", stringify!($m), "`].")]
                $m(<$m as Mirror>::Law),
            )+
        }

        /// The running controller of a law of this kind.
        // One per handle, and the handle is boxed: the variants stay inline for static
        // dispatch.
        #[allow(clippy::large_enum_variant, clippy::enum_variant_names)]
        #[derive(Clone, Debug, PartialEq)]
        pub(crate) enum $run {
            $(
                #[doc = concat!("Built from [`", stringify!($m), "`].")]
                $m(<<$m as Mirror>::Law as Build>::Controller),
            )+
        }

        impl Build for $law {
            type Controller = $run;
            fn build(&self, setup: &Setup) -> Result<$run, BuildError> {
                Ok(match self {
                    $($law::$m(p) => $run::$m(p.build(setup)?),)+
                })
            }
        }

        impl $trait for $run {
            #[inline]
            fn $step(&mut self, input: &$input) -> $output {
                match self {
                    $($run::$m(c) => c.$step(input),)+
                }
            }
        }
    };
}

/// Every law of the list with a C mirror, by kind: [`kind_enums!`], the dynamic laws' state.
macro_rules! kinds {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident, c { $($kc:ident $(: $kr:ident(C))?, $kf:ident, $kw:literal)? },
                   $ks:literal, $ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident, c { $($dc:ident $(: $dr:ident(C))?, $df:ident, $dw:literal)? },
                 $ds:literal, $de:tt;)* }) => {
        kind_enums!(KinematicLaw, KinematicRun,
            KinematicController::command(KinematicInput) -> KinematicOutput; $($($kc,)?)*);
        kind_enums!(DynamicLaw, DynamicRun,
            DynamicController::control(DynamicInput) -> DynamicOutput; $($($dc,)?)*);

        impl Stateful for DynamicRun {
            #[inline]
            fn state(&self) -> DynamicState {
                match self {
                    $($(DynamicRun::$dc(c) => c.state(),)?)*
                }
            }
            #[inline]
            fn set_state(&mut self, s: &DynamicState) {
                match self {
                    $($(DynamicRun::$dc(c) => c.set_state(s),)?)*
                }
            }
        }
    };
}

wmr_controllers::builtin_laws!(kinds);

/// The kinematic laws: stateless, so nothing to save and nothing to check.
pub(crate) struct Kinematic;

impl Kind for Kinematic {
    type Law = KinematicLaw;
    type Run = KinematicRun;
    type State = [f64; 0];
    fn setup(s: &WmrSetup) -> Result<Setup, BuildError> {
        kinematic_setup(s)
    }
    fn names(run: &KinematicRun) -> &'static [&'static str] {
        let reference = RefSample::default();
        run.clone()
            .command(&KinematicInput {
                t: 0.0,
                pose: Pose::default(),
                nu: Vec2::zeros(),
                reference: &reference,
                error: PoseError::default(),
            })
            .channels
            .names()
    }
    fn state(_: &KinematicRun) -> [f64; 0] {
        []
    }
    fn set_state(_: &mut KinematicRun, _: &[f64; 0]) {}
}

/// The dynamic laws, whose state is `int e_c` and an adaptive gain or integral.
pub(crate) struct Dynamic;

impl Kind for Dynamic {
    type Law = DynamicLaw;
    type Run = DynamicRun;
    type State = [f64; 4];
    fn setup(s: &WmrSetup) -> Result<Setup, BuildError> {
        dynamic_setup(s)
    }
    fn names(run: &DynamicRun) -> &'static [&'static str] {
        run.clone()
            .control(&DynamicInput {
                t: 0.0,
                nu: Vec2::zeros(),
                command: VelocityCommand::default(),
            })
            .channels
            .names()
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

/// The body of every `wmr_<law>_new`: reads both arguments (NULL named), converts the C
/// parameters (`law`), then builds the controller for the setup.
///
/// # Safety
/// As [`arg`] for `setup` and `params`; `err` is NULL or points to a writable `WmrError`.
pub(crate) unsafe fn construct<P, K: Kind, H>(
    setup: *const WmrSetup,
    params: *const P,
    err: *mut WmrError,
    law: impl FnOnce(&P) -> Result<K::Law, BuildError>,
    wrap: impl FnOnce(Handle<K>) -> H,
) -> *mut H {
    create(err, || {
        // SAFETY: the caller's contract on `setup` and `params`.
        let (s, p) = unsafe { (arg(setup, "setup")?, arg(params, "params")?) };
        Ok(wrap(Handle::new(law(p)?, s)?))
    })
}

/// The body of `wmr_*_reset`.
pub(crate) fn reset<K: Kind>(handle: Option<&mut Handle<K>>) -> i32 {
    status(&guarded(|| handle.ok_or(Failure::Null("handle"))?.reset()))
}

/// The body of `wmr_*_step_error`.
///
/// # Safety
/// `err` is NULL or points to a writable `WmrError`.
pub(crate) unsafe fn last_step_error<K: Kind>(
    handle: Option<&Handle<K>>,
    err: *mut WmrError,
) -> i32 {
    // SAFETY: the caller's contract on `err`.
    unsafe { crate::error::step_error(handle.map(|h| &h.last_step), err) }
}

/// The body of `wmr_*_channel_name`: NULL past the last channel or on a NULL handle.
pub(crate) fn channel<K: Kind>(handle: Option<&Handle<K>>, index: u32) -> *const c_char {
    match handle {
        Some(h) => channel_name(h.names, index),
        None => std::ptr::null(),
    }
}

/// The body of `wmr_*_free`.
///
/// # Safety
/// `handle` is NULL or from `create`, freed at most once.
pub(crate) unsafe fn free<H>(handle: *mut H) {
    if !handle.is_null() {
        // SAFETY: the handle came from `Box::into_raw` in `create` and is freed once.
        drop(unsafe { Box::from_raw(handle) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_names_are_interned_once() {
        let a = c_name("s1");
        let b = c_name("s1");
        assert_eq!(a, b);
        // SAFETY: `c_name` returns a static NUL-terminated string.
        assert_eq!(unsafe { CStr::from_ptr(a) }.to_str(), Ok("s1"));
    }
}
