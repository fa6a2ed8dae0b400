//! What the DC-motor and slip models share about a log's wheels: the signals a model needs
//! (refused by name when the log lacks one), the drive train's inertia about each axle, and
//! the wheel speeds, measured or, for a body that rolls without slip, from `v`, `w` and the
//! geometry (docs/model.md, "Identification of DC motors and slip").

use crate::error::IdentifyError;
use crate::log::Log;
use crate::method::rms;
use crate::model::Known;
use crate::signal::Signal;

/// The samples of `signal`, or the refusal naming it, what `model` uses it for (`why`) and
/// the signals the log has.
pub fn require<'a>(
    log: &'a Log,
    known: &Known,
    signal: Signal,
    why: &str,
) -> Result<&'a [f64], IdentifyError> {
    log.get(signal).ok_or_else(|| IdentifyError::MissingSignal {
        source_name: log.source().to_string(),
        model: known.kind.name().to_string(),
        signal: signal.name().to_string(),
        why: why.to_string(),
        present: log.signal_list(),
    })
}

/// Whether the base's body is a `slip_drive`, whose wheel speeds are states of their own.
pub fn body_slips(known: &Known) -> bool {
    let path = format!("{}.type", known.body_path);
    known.value(&path).and_then(toml::Value::as_str) == Some("slip_drive")
}

/// `J`, the inertia (kg m^2) of one side's drive train about its axle: the body's
/// `wheel_inertia` plus a geared motor's rotor reflected through its gear, `N^2 J_m`
/// (docs/model.md, "Actuators", "Rotor inertia"), both known from the base.
pub fn drive_inertia(known: &Known) -> f64 {
    let rotor = match (
        known.number("plant.actuator.rotor_inertia"),
        known.number("plant.actuator.gear_ratio"),
    ) {
        (Ok(j_m), Ok(n)) if known.body_path == "plant.body" => n * n * j_m,
        _ => 0.0,
    };
    known.wheel_inertia + rotor
}

/// The right and left wheel speeds (rad/s): the log's `omega_r`, `omega_l`, or, when it has
/// neither and the body rolls without slip, `(v +- b w) / r` (docs/model.md, "Actuators").
/// Refused, naming `omega_r`, for a slipping body without them; `why` says what the model
/// uses them for.
pub fn speeds(log: &Log, known: &Known, why: &str) -> Result<[Vec<f64>; 2], IdentifyError> {
    if let (Some(r), Some(l)) = (log.get(Signal::OmegaR), log.get(Signal::OmegaL)) {
        return Ok([r.to_vec(), l.to_vec()]);
    }
    let slips = body_slips(known);
    if slips || log.get(Signal::OmegaR).is_some() || log.get(Signal::OmegaL).is_some() {
        let missing = if log.get(Signal::OmegaR).is_none() {
            Signal::OmegaR
        } else {
            Signal::OmegaL
        };
        let rolled = if slips {
            "; the body is a slip_drive, whose wheels do not roll at (v +- b w) / r"
        } else {
            ""
        };
        require(log, known, missing, &format!("{why}{rolled}"))?;
    }
    let need = format!("{why}, as (v +- b w) / r without wheel-speed columns");
    let v = require(log, known, Signal::V, &need)?;
    let w = require(log, known, Signal::W, &need)?;
    let (r, b) = (known.wheel_radius, known.half_track);
    let side = |sign: f64| {
        v.iter()
            .zip(w)
            .map(|(v, w)| (v + sign * b * w) / r)
            .collect()
    };
    Ok([side(1.0), side(-1.0)])
}

/// Each wheel's slip `r omega_s - (v +- b w)` (m/s, right then left): minus the longitudinal
/// slip velocity of its contact point (docs/model.md, "Wheel slip").
pub fn slip(known: &Known, omega: [&[f64]; 2], v: &[f64], w: &[f64]) -> [Vec<f64>; 2] {
    let (r, b) = (known.wheel_radius, known.half_track);
    let side = |o: &[f64], sign: f64| -> Vec<f64> {
        (0..v.len())
            .map(|k| r * o[k] - v[k] - sign * b * w[k])
            .collect()
    };
    [side(omega[0], 1.0), side(omega[1], -1.0)]
}

/// Why the log's `v`, `w` are the wheels' own odometry, if they are: the slip is zero to
/// rounding (below `1e-9` of the speeds), as `v = r (omega_r + omega_l) / 2`, `w = r (omega_r
/// - omega_l) / (2 b)` make it.
pub fn odometry(known: &Known, slip: &[Vec<f64>; 2], v: &[f64], w: &[f64]) -> Option<String> {
    let size = rms(&slip[0]).max(rms(&slip[1]));
    let speed = rms(v).max(rms(w) * known.half_track);
    (size <= 1e-9 * speed).then(|| {
        format!(
            "the slip r omega - (v +- b w) is zero to rounding (RMS {size:.3e} m/s against \
             speeds of {speed:.3e} m/s): the log's v and w were computed from the wheel speeds \
             (odometry), so they carry the wheels' motion, not the slipping body's"
        )
    })
}
