//! What the slipping plants ([`crate::SlipDrive`], [`crate::SkidSteer`]) share: a rigid body
//! moving in the plane with a lateral velocity, pushed by the floor's forces at its wheels,
//! and its right and left drive trains, each an inertia spun by its torque against the
//! floor's pull at the rim (docs/model.md, "Wheel slip").

use crate::traction::Traction;
use crate::{ActualParameters, DifferentialDrive, NominalParameters};
use wmr_core::error::{non_negative, positive, ConfigError, Field};
use wmr_core::plant::unknown_parameter;
use wmr_core::{Perturbation, Plant, PlantState, Pose, UncertainParameters, Vec2};

/// The internal states: the right and left drive trains' speeds (rad/s) and the body's
/// lateral velocity (m/s).
pub(crate) const INTERNAL: [&str; 3] = ["omega_r", "omega_l", "v_lat"];

/// The rigid body's equations in its frame, at its centre of mass, for the state `x`, the
/// lateral velocity `v_y` (`z[2]`), the floor's total force `force` (N) and moment `moment`
/// (N m), mass `m` and inertia `i`; the acceleration disturbance adds to `nu'`. Writes
/// `v_y'` into `dz[2]`:
///
/// ```text
/// x' = v cos(phi) - v_y sin(phi),  y' = v sin(phi) + v_y cos(phi),  phi' = w
/// m (v' - w v_y) = F_x,  m (v_y' + w v) = F_y,  I w' = M
/// ```
#[inline]
pub(crate) fn motion(
    x: &PlantState,
    z: &[f64],
    (force, moment): (Vec2, f64),
    (m, i): (f64, f64),
    d: &Perturbation,
    dz: &mut [f64],
) -> PlantState {
    let (v, w, v_y) = (x.nu[0], x.nu[1], z[2]);
    dz[2] = force[1] / m - w * v;
    let (s, c) = x.pose.phi.sin_cos();
    PlantState {
        pose: Pose::new(v * c - v_y * s, v * s + v_y * c, w),
        nu: Vec2::new(force[0] / m + w * v_y, moment / i) + d.accel,
    }
}

/// The drive trains: `J omega_s' = tau_s + tau_d,s - r F_s` for the applied torques `u`, the
/// floor's forces `rim` (N) at each side's rims of radius `r`, and the inertia `j` of a side.
/// Writes `omega_r', omega_l'` into `dz[0..2]`.
#[inline]
pub(crate) fn drive(u: &Vec2, d: &Perturbation, rim: [f64; 2], r: f64, j: f64, dz: &mut [f64]) {
    let tau = u + d.torque;
    dz[0] = (tau[0] - r * rim[0]) / j;
    dz[1] = (tau[1] - r * rim[1]) / j;
}

/// Rolling without slip at the start: `r omega = v +- b w` for the half track `b`, no lateral
/// velocity.
pub(crate) fn rolling(actual: &ActualParameters, x: &PlantState, z: &mut [f64]) {
    let (r, b) = (actual.wheel_radius.at(0.0), actual.half_track.at(0.0));
    z[0] = (x.nu[0] + b * x.nu[1]) / r;
    z[1] = (x.nu[0] - b * x.nu[1]) / r;
    z[2] = 0.0;
}

/// `inertia += j`: a motor's rotor turns with the drive train.
pub(crate) fn add_inertia(inertia: &mut f64, j: f64) -> Result<(), ConfigError> {
    non_negative(
        Field::key("rotor_inertia"),
        j,
        "the rotor inertia at the wheel",
    )?;
    *inertia += j;
    Ok(())
}

/// Checks the parameters of a slipping plant: nominal and actual as the differential drive
/// checks them, the drive-train inertia (`field`, with `what` it is) and the traction.
pub(crate) fn validate(
    nominal: &NominalParameters,
    actual: &ActualParameters,
    (field, inertia, what): (&'static str, f64, &'static str),
    traction: &Traction,
) -> Result<(), ConfigError> {
    DifferentialDrive {
        nominal: *nominal,
        actual: *actual,
        ..DifferentialDrive::default()
    }
    .validate()?;
    positive(Field::key(field), inertia, what)?;
    traction.validate().map_err(|e| e.within("traction"))
}

/// Scales a traction or actual parameter `name` by `factor`; refuses another name, listing
/// `known`, all the plant's names.
pub(crate) fn scale(
    actual: &mut ActualParameters,
    traction: &mut Traction,
    (name, factor): (&str, f64),
    known: &[&str],
) -> Result<(), ConfigError> {
    if traction.scale(name, factor) {
        return Ok(());
    }
    actual
        .scale(name, factor)
        .map_err(|_| unknown_parameter(name, known))
}
