//! What a C controller is built for: [`WmrSetup`], checked against its ranges and turned into
//! the `Setup` of `wmr-controllers`.

use crate::codes::*;
use wmr_controllers::error::{in_range, positive};
use wmr_controllers::{BuildError, Field, InputKind, NominalModel, Setup};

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
pub(crate) fn kinematic_setup(s: &WmrSetup) -> Result<Setup, BuildError> {
    check_period(s)?;
    Ok(Setup {
        control_period: s.control_period,
        input: InputKind::Torque,
        nominal: None,
    })
}

/// The setup of a dynamic law: a torque-driven differential drive with its nominal model.
pub(crate) fn dynamic_setup(s: &WmrSetup) -> Result<Setup, BuildError> {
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
