//! The slip drive: a `slip_drive` body (docs/model.md, "Wheel slip"; "Identification of DC
//! motors and slip", eqs S1-S3). Each wheel's torque balance `J omega' = tau - r F_x` with
//! the floor's linear pull `F_x = C_x (r omega - v -+ b w)` gives the longitudinal slip
//! stiffness `C_x` (eq S1, both wheels alike); the sum and difference of the wheels' balances
//! with the body's `m v' = F_rx + F_lx`, `I w' = b (F_rx - F_lx)` give the mass and the
//! inertia (eqs S2). The drive train's inertia `J` and the geometry are the base's. The
//! lateral stiffness and the friction coefficient do not enter a log that stays in the linear
//! range without side slip: they are reported, not estimated.

use crate::error::IdentifyError;
use crate::identification::Identification;
use crate::log::Log;
use crate::method::filter::Hold;
use crate::method::regression::rms;
use crate::model::dc_motor::replay::{Body, Replay};
use crate::model::dc_motor::stage::{check_fixed, describe, filter, held, Found, Stage, Unknown};
use crate::model::dc_motor::{stage, wheels};
use crate::model::{Known, ModelKind};
use crate::options::Options;
use crate::signal::Signal;

/// The names `--fix` accepts, in the estimates' order.
pub const NAMES: [&str; 3] = ["slip_stiffness", "mass", "inertia"];

/// What would make the log determine the slip stiffness.
pub const FIX: &str = "drive harder accelerations and braking (the slip velocity grows with the \
                   floor's pull, F / C_x), or log on a slipperier floor; v and w must be \
                   measured apart from the wheels (motion capture, an IMU-fused estimate): \
                   odometry's v = r (omega_r + omega_l) / 2 has no slip in it";

/// Identifies the slip drive's parameters from `log` (eqs S1-S3).
pub fn identify(
    log: &Log,
    known: &Known,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    check_fixed(options, &NAMES, ModelKind::Slip.name())?;
    let wheel = "the wheel speed, for the slip velocity r omega - v -+ b w";
    let torque = "the torque on the wheel (for an actuated plant the actuator's output: \
                  --columns tau_r=wheel_torque_r,tau_l=wheel_torque_l)";
    let body = "the body's velocity, measured apart from the wheels, for the slip velocity";
    let omega = [
        wheels::require(log, known, Signal::OmegaR, wheel)?,
        wheels::require(log, known, Signal::OmegaL, wheel)?,
    ];
    let tau = [
        wheels::require(log, known, Signal::TauR, torque)?,
        wheels::require(log, known, Signal::TauL, torque)?,
    ];
    let v = wheels::require(log, known, Signal::V, body)?;
    let w = wheels::require(log, known, Signal::W, body)?;
    let svf = filter(log.dt());
    let start = stage::start(&svf, log, &NAMES)?;
    let used = log.len() - start;
    let (r, b, j) = (
        known.wheel_radius,
        known.half_track,
        wheels::drive_inertia(known),
    );
    let hold = Hold::of(Signal::TauR);

    // Eq S1 per wheel, eqs S2 for the sum and the difference: 4 equations per sample.
    let slip = wheels::slip(known, omega, v, w);
    let combine = |a: &[f64], c: &[f64], sign: f64| -> Vec<f64> {
        a.iter().zip(c).map(|(a, c)| a + sign * c).collect()
    };
    let (fv, fw) = (svf.apply(v, Hold::Linear), svf.apply(w, Hold::Linear));
    let mut target = Vec::with_capacity(4 * used);
    let mut cols: [Vec<f64>; 3] = Default::default();
    for eq in 0..4 {
        let (t, o) = match eq {
            0 | 1 => (tau[eq].to_vec(), omega[eq].to_vec()),
            2 => (
                combine(tau[0], tau[1], 1.0),
                combine(omega[0], omega[1], 1.0),
            ),
            _ => (
                combine(tau[0], tau[1], -1.0),
                combine(omega[0], omega[1], -1.0),
            ),
        };
        let (t, o) = (svf.apply(&t, hold), svf.apply(&o, Hold::Linear));
        let s = (eq < 2).then(|| svf.apply(&slip[eq], Hold::Linear));
        for k in start..log.len() {
            target.push(t.value[k] - j * o.derivative[k]);
            let x = match (eq, &s) {
                (0 | 1, Some(s)) => [r * s.value[k], 0.0, 0.0],
                (2, _) => [0.0, r * fv.derivative[k], 0.0],
                _ => [0.0, 0.0, r / b * fw.derivative[k]],
            };
            for (c, x) in cols.iter_mut().zip(x) {
                c.push(x);
            }
        }
    }
    let [c_x, c_m, c_i] = cols;
    let slip_rms = rms(&c_x[..2 * used]) / r;
    let stage = Stage {
        target,
        unknowns: vec![
            Unknown::slip_stiffness(known, c_x),
            Unknown::body(known, "mass", "kg", c_m),
            Unknown::body(known, "inertia", "kg m^2", c_i),
        ],
        equations: 4,
        fix: FIX,
    };
    if !options.fixed.iter().any(|f| f == "slip_stiffness") {
        if let Some(why) = wheels::odometry(known, &slip, v, w) {
            return Err(refusal(log, why));
        }
    }
    let solved = stage.solve(log, known, options)?;
    if let Err(why) = stage::determined(&solved, 0) {
        return Err(refusal(
            log,
            format!(
                "the filtered slip velocity's RMS is {slip_rms:.3e} m/s, at the level of its \
                 noise: {why}"
            ),
        ));
    }
    let estimates = solved.estimates(&stage, used as f64 - 3.0, options);
    let replay = Replay {
        body: Body::Traction {
            omega: [&omega[0][start..], &omega[1][start..]],
        },
        geometry: (r, b, j),
        v: &v[start..],
        w: &w[start..],
        dt: log.dt(),
    };
    let fits = replay.fits(&solved.value);
    let mut not_estimated = held(&stage, &solved);
    not_estimated.extend(unestimated(known, j));
    let found = Found {
        estimates,
        fits,
        not_estimated,
        condition_number: solved.fit.condition_number,
        excitation: solved.excitation.clone(),
        method: format!(
            "filtered regression ({}) of each wheel's torque balance (eq S1) and of their sum \
             and difference (eqs S2); Newey-West covariance, bandwidth {}",
            describe(&svf),
            solved.covariance.bandwidth
        ),
        bandwidth: solved.covariance.bandwidth,
    };
    Ok(found.identification(ModelKind::Slip, log, start, options))
}

/// The refusal of a log that does not determine the slip stiffness.
fn refusal(log: &Log, reason: String) -> IdentifyError {
    IdentifyError::Unidentifiable {
        source_name: log.source().to_string(),
        parameters: "slip_stiffness".into(),
        reason,
        fix: FIX.into(),
    }
}

/// What the model takes from the base, and why the log does not give it.
fn unestimated(known: &Known, j: f64) -> Vec<(String, String)> {
    let traction = |key: &str| {
        known
            .number(&format!("{}.traction.{key}", known.body_path))
            .map_or(String::new(), |x| format!(" (the base's {x})"))
    };
    vec![
        (
            "lateral_stiffness".into(),
            format!(
                "the log has no lateral velocity: C_y acts only on v_y, which neither v, w nor \
                 the wheel speeds measure{}",
                traction("lateral_stiffness")
            ),
        ),
        (
            "friction".into(),
            format!(
                "mu only caps the floor's force at mu m g / 2 per wheel; a log in the linear \
                 range of the traction never reaches the cap, so it does not determine mu{}",
                traction("friction")
            ),
        ),
        (
            "wheel_inertia".into(),
            format!(
                "the base's: J = {j:e} kg m^2 per side (the wheel's, with a motor's rotor \
                 through its gear) is held, J omega' moved to the torque's side"
            ),
        ),
    ]
}
