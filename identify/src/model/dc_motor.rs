//! The DC-motor drive: an `actuated` plant with a `dc_motor` actuator (docs/model.md,
//! "Identification of DC motors and slip", eqs D1-D4). From the armature voltages and
//! currents and the wheel speeds, the motors' resistance `R` and back-EMF constant `k_e`
//! (eq D1, both motors alike); with `k_t = k_e` (SI units, the ideal motor: what fixes the
//! scale that the mass would otherwise share with `k_t`), the motors' viscous and Coulomb
//! friction at the wheel and the body's mass and inertia from the wheel torques the currents
//! give (eqs D2), and for a `slip_drive` body the floor's slip stiffness from each wheel's
//! balance (eq D4). The gear ratio, the inductance, the drive train's inertia, the Coulomb
//! speed and the body's own friction are the base's.

pub mod replay;
pub mod stage;
pub mod wheels;

use crate::error::IdentifyError;
use crate::identification::Identification;
use crate::log::Log;
use crate::method::filter::{Filtered, Hold};
use crate::model::{Known, ModelKind};
use crate::options::Options;
use crate::signal::Signal;
use replay::{Body, Replay};
use stage::{check_fixed, estimate, held, output_fit, Found, Stage, Unknown};

/// The names `--fix` accepts, in the estimates' order.
pub const NAMES: [&str; 7] = [
    "resistance",
    "back_emf_constant",
    "torque_constant",
    "viscous_friction",
    "coulomb_friction",
    "mass",
    "inertia",
];

/// What the base fixes about the motors.
struct Motor {
    /// `N`, the gear ratio.
    gear: f64,
    /// `L`, the armature inductance (H), `None` under ideal current control (no armature
    /// dynamics: the current follows the command at once).
    inductance: Option<f64>,
    /// Whether the current follows a held command (ideal control), so it is held between
    /// samples.
    held_current: bool,
    /// Whether the law commands the voltage (`control = "voltage"`), so it is held between
    /// samples; otherwise it moves with the current loop or the speed.
    held_voltage: bool,
    /// `omega_c`, the Coulomb friction's speed scale (rad/s).
    coulomb_speed: f64,
}

impl Motor {
    /// Reads the motor's known constants; refused when the base has no `dc_motor` actuator.
    fn of(known: &Known) -> Result<Motor, IdentifyError> {
        let ty = known
            .value("plant.actuator.type")
            .and_then(toml::Value::as_str);
        if known.body_path != "plant.body" || ty != Some("dc_motor") {
            return Err(IdentifyError::Scenario {
                scenario: known.scenario.clone(),
                message: "the dc_motor model needs an `actuated` plant with a `dc_motor` \
                          actuator ([plant.actuator] type = \"dc_motor\"); for a plant driven \
                          by wheel torques use --model rigid"
                    .into(),
            });
        }
        let control = known
            .value("plant.actuator.control")
            .and_then(toml::Value::as_str)
            .unwrap_or("ideal");
        let ideal = control == "ideal";
        Ok(Motor {
            gear: known.number("plant.actuator.gear_ratio")?,
            inductance: if ideal {
                None
            } else {
                Some(known.number("plant.actuator.inductance")?)
            },
            held_current: ideal,
            held_voltage: control == "voltage",
            coulomb_speed: known.number("plant.actuator.coulomb_speed")?,
        })
    }
}

/// The log's signals the model reads.
struct Signals<'a> {
    voltage: [&'a [f64]; 2],
    current: [&'a [f64]; 2],
    omega: [Vec<f64>; 2],
    v: &'a [f64],
    w: &'a [f64],
}

impl<'a> Signals<'a> {
    /// Gathers them; refused, naming the first missing column and what works instead.
    fn of(log: &'a Log, known: &Known) -> Result<Signals<'a>, IdentifyError> {
        let other = "without voltage and current columns, identify the body from the wheel \
                     torques with --model rigid (columns tau_r, tau_l)";
        let volt =
            format!("the armature voltage, for the resistance and back-EMF constant; {other}");
        let amp = format!("the armature current, for the resistance and the motor torque; {other}");
        let body = "the body's velocity, for its mass and inertia";
        Ok(Signals {
            voltage: [
                wheels::require(log, known, Signal::VoltageR, &volt)?,
                wheels::require(log, known, Signal::VoltageL, &volt)?,
            ],
            current: [
                wheels::require(log, known, Signal::CurrentR, &amp)?,
                wheels::require(log, known, Signal::CurrentL, &amp)?,
            ],
            omega: wheels::speeds(log, known, "the wheel speed, for the back-EMF")?,
            v: wheels::require(log, known, Signal::V, body)?,
            w: wheels::require(log, known, Signal::W, body)?,
        })
    }
}

/// Identifies the DC-motor drive's parameters from `log` (eqs D1-D3).
pub fn identify(
    log: &Log,
    known: &Known,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    check_fixed(options, &NAMES, ModelKind::DcMotor.name())?;
    let motor = Motor::of(known)?;
    let s = Signals::of(log, known)?;
    let svf = stage::filter(log.dt());
    let start = stage::start(&svf, log, &NAMES)?;
    let f = |x: &[f64], hold: Hold| -> Filtered { svf.apply(x, hold) };
    let used = log.len() - start;
    let (n, r, b) = (motor.gear, known.wheel_radius, known.half_track);
    let actuator = |key: &str| format!("plant.actuator.{key}");
    let unknown = |name, unit, key: &str, montecarlo: Option<&str>, column| Unknown {
        name,
        unit,
        fields: vec![actuator(key)],
        montecarlo: montecarlo.map(str::to_string),
        base: actuator(key),
        column,
    };

    // Eq D1, both sides stacked: F u - L sF i = R F i + k_e N F omega.
    let voltage_hold = if motor.held_voltage {
        Hold::Zero
    } else {
        Hold::Linear
    };
    let mut target = Vec::with_capacity(2 * used);
    let (mut col_r, mut col_k) = (Vec::with_capacity(2 * used), Vec::with_capacity(2 * used));
    for side in 0..2 {
        let u = f(s.voltage[side], voltage_hold);
        let i = f(s.current[side], Hold::Linear);
        let w = f(&s.omega[side], Hold::Linear);
        let l = motor.inductance.unwrap_or(0.0);
        target.extend((start..log.len()).map(|k| u.value[k] - l * i.derivative[k]));
        col_r.extend_from_slice(&i.value[start..]);
        col_k.extend(w.value[start..].iter().map(|w| n * w));
    }
    let electrical = Stage {
        target,
        unknowns: vec![
            unknown(
                "resistance",
                "ohm",
                "resistance",
                Some("motor.resistance"),
                col_r,
            ),
            unknown(
                "back_emf_constant",
                "V s/rad",
                "back_emf_constant",
                Some("motor.back_emf_constant"),
                col_k,
            ),
        ],
        equations: 2,
        fix: "vary the voltage at a given speed: accelerate and brake hard at several speeds, \
              and reverse",
    };
    let e = electrical.solve(log, known, options)?;
    let k_e = e.value[1];
    let kt_fixed = options.fixed.iter().any(|x| x == "torque_constant");
    let k_t = if kt_fixed {
        known.number("plant.actuator.torque_constant")?
    } else {
        k_e
    };

    // Eqs D2, the sum and difference of the wheels' torques, stacked.
    let j = wheels::drive_inertia(known);
    let current_hold = if motor.held_current {
        Hold::Zero
    } else {
        Hold::Linear
    };
    let combine = |a: &[f64], c: &[f64], sign: f64| -> Vec<f64> {
        a.iter().zip(c).map(|(a, c)| a + sign * c).collect()
    };
    let friction = crate::model::rigid::friction(known)?;
    let tanh =
        |w: &[f64]| -> Vec<f64> { w.iter().map(|w| (w / motor.coulomb_speed).tanh()).collect() };
    let (t_r, t_l) = (tanh(&s.omega[0]), tanh(&s.omega[1]));
    let fv = f(s.v, Hold::Linear);
    let fw = f(s.w, Hold::Linear);
    let resist_v: Vec<f64> = s.v.iter().map(|v| r * friction.resist(*v, 0.0).0).collect();
    let resist_w: Vec<f64> =
        s.w.iter()
            .map(|w| r / b * friction.resist(0.0, *w).1)
            .collect();
    // For a slipping body, each wheel's balance with the floor's pull too (eq D4).
    let slips = wheels::body_slips(known);
    let slip = wheels::slip(known, [&s.omega[0], &s.omega[1]], s.v, s.w);
    if slips {
        if let Some(why) = wheels::odometry(known, &slip, s.v, s.w) {
            return Err(IdentifyError::Unidentifiable {
                source_name: log.source().to_string(),
                parameters: "viscous_friction, coulomb_friction, mass, inertia, slip_stiffness"
                    .into(),
                reason: format!(
                    "the body is a slip_drive, whose equations need its own velocity, but {why}"
                ),
                fix: crate::model::slip::FIX.into(),
            });
        }
    }
    let build = |with_slip: bool| -> (Stage, Vec<f64>) {
        let rows = if with_slip { 4 } else { 2 };
        let (mut target, mut amps) = (
            Vec::with_capacity(rows * used),
            Vec::with_capacity(rows * used),
        );
        let mut cols: [Vec<f64>; 5] = Default::default();
        for eq in 0..rows {
            let (i, w, t, body) = match eq {
                0 | 1 => {
                    let sign = if eq == 0 { 1.0 } else { -1.0 };
                    let body = if eq == 0 { &resist_v } else { &resist_w };
                    (
                        combine(s.current[0], s.current[1], sign),
                        combine(&s.omega[0], &s.omega[1], sign),
                        combine(&t_r, &t_l, sign),
                        Some(f(body, Hold::Linear)),
                    )
                }
                _ => {
                    let side = eq - 2;
                    let t = if side == 0 { &t_r } else { &t_l };
                    (
                        s.current[side].to_vec(),
                        s.omega[side].clone(),
                        t.clone(),
                        None,
                    )
                }
            };
            let (i, w, t) = (
                f(&i, current_hold),
                f(&w, Hold::Linear),
                f(&t, Hold::Linear),
            );
            let pull = (eq >= 2).then(|| f(&slip[eq - 2], Hold::Linear));
            for k in start..log.len() {
                amps.push(n * i.value[k]);
                let resist = body.as_ref().map_or(0.0, |x| x.value[k]);
                target.push(n * k_t * i.value[k] - j * w.derivative[k] - resist);
                let (mass, inertia, c_x) = match (eq, &pull) {
                    (0, _) => (r * fv.derivative[k], 0.0, 0.0),
                    (1, _) => (0.0, r / b * fw.derivative[k], 0.0),
                    (_, Some(p)) => (0.0, 0.0, r * p.value[k]),
                    _ => (0.0, 0.0, 0.0),
                };
                let row = [w.value[k], t.value[k], mass, inertia, c_x];
                for (c, x) in cols.iter_mut().zip(row) {
                    c.push(x);
                }
            }
        }
        let [c_b, c_c, c_m, c_i, c_x] = cols;
        let mut unknowns = vec![
            unknown(
                "viscous_friction",
                "N m s/rad",
                "viscous_friction",
                Some("motor.viscous_friction"),
                c_b,
            ),
            unknown(
                "coulomb_friction",
                "N m",
                "coulomb_friction",
                Some("motor.coulomb_friction"),
                c_c,
            ),
            Unknown::body(known, "mass", "kg", c_m),
            Unknown::body(known, "inertia", "kg m^2", c_i),
        ];
        if with_slip {
            unknowns.push(Unknown::slip_stiffness(known, c_x));
        }
        let stage = Stage {
            target,
            unknowns,
            equations: rows,
            fix: "drive with accelerations and turns at several speeds, and reverse (the \
                  Coulomb friction needs the wheels to change direction)",
        };
        (stage, amps)
    };
    let fix_slip = options.fixed.iter().any(|x| x == "slip_stiffness");
    let mut dropped = None;
    let with_slip = if slips && !fix_slip {
        let (stage, amps) = build(true);
        match stage.solve(log, known, options) {
            Ok(m) => match stage::determined(&m, 4) {
                Ok(()) => Some((stage, amps, m)),
                Err(why) => {
                    dropped = Some(why);
                    None
                }
            },
            Err(IdentifyError::Unidentifiable { reason, .. }) => {
                dropped = Some(reason);
                None
            }
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let (mechanical, amps, m) = match with_slip {
        Some(fit) => fit,
        None => {
            let (stage, amps) = build(false);
            let m = stage.solve(log, known, options)?;
            (stage, amps, m)
        }
    };

    // The mechanical estimates inherit k_t's error (the delta method): d theta / d k_t is the
    // least-squares fit of N F i on the free columns.
    let free_cols: Vec<_> = mechanical
        .unknowns
        .iter()
        .zip(&m.free)
        .filter(|(_, f)| **f)
        .map(|(u, _)| crate::method::regression::Regressor {
            name: u.name,
            values: &u.column,
        })
        .collect();
    let slope = crate::method::regression::least_squares(&free_cols, &amps)
        .map(|fit| fit.theta)
        .unwrap_or_default();
    let var_k = match e.free_index(1) {
        Some(i) if !kt_fixed => e.covariance.matrix[(i, i)],
        _ => 0.0,
    };
    let dof = used as f64;
    let mut estimates = e.estimates(&electrical, dof - 2.0, options);
    if !kt_fixed {
        if let Some(fi) = e.free_index(1) {
            let kt = Unknown {
                name: "torque_constant",
                unit: "N m/A",
                fields: vec![actuator("torque_constant")],
                montecarlo: Some("motor.torque_constant".into()),
                base: actuator("torque_constant"),
                column: Vec::new(),
            };
            estimates.push(estimate(
                &kt,
                k_t,
                e.covariance.std_error(fi),
                dof - 2.0,
                options,
            ));
        }
    }
    for (i, u) in mechanical.unknowns.iter().enumerate() {
        if let Some(fi) = m.free_index(i) {
            let g = slope.get(fi).copied().unwrap_or(0.0);
            let se = (m.covariance.matrix[(fi, fi)] + g * g * var_k)
                .max(0.0)
                .sqrt();
            estimates.push(estimate(u, m.value[i], se, dof - 4.0, options));
        }
    }

    // The fits: the filtered voltage (eq D1) and the body replayed on the currents (eq D3).
    let mut fits = Vec::new();
    for (side, signal) in [(0, Signal::VoltageR), (1, Signal::VoltageL)] {
        let rows = side * used..(side + 1) * used;
        let measured: Vec<f64> = rows.clone().map(|row| electrical.target[row]).collect();
        let simulated = rows
            .map(|row| {
                e.value[0] * electrical.unknowns[0].column[row]
                    + e.value[1] * electrical.unknowns[1].column[row]
            })
            .collect();
        fits.push(output_fit(signal, &measured, simulated));
    }
    let replay = Replay {
        body: Body::Motors {
            torque_per_amp: n * k_t,
            current: [&s.current[0][start..], &s.current[1][start..]],
            coulomb_speed: motor.coulomb_speed,
            friction: &friction,
        },
        geometry: (r, b, j),
        v: &s.v[start..],
        w: &s.w[start..],
        dt: log.dt(),
    };
    fits.extend(replay.fits(&[m.value[2], m.value[3], m.value[0], m.value[1]]));

    let mut not_estimated = held(&electrical, &e);
    not_estimated.extend(held(&mechanical, &m));
    if kt_fixed {
        not_estimated.push((
            "torque_constant".into(),
            format!("held at the base's plant.actuator.torque_constant = {k_t:e} N m/A (--fix)"),
        ));
    }
    not_estimated.extend(unestimated(
        known,
        &motor,
        log.dt(),
        svf.bandwidth() / (2.0 * std::f64::consts::PI),
    ));
    if slips && mechanical.unknowns.len() == 4 {
        let why = if fix_slip {
            format!(
                "held at the base's {}.traction.slip_stiffness (--fix)",
                known.body_path
            )
        } else {
            format!(
                "the wheels' torque balance (eq D4) does not determine it: {}. Fix: {}",
                dropped.unwrap_or_default(),
                crate::model::slip::FIX
            )
        };
        not_estimated.push(("slip_stiffness".into(), why));
    }
    let mut excitation = e.excitation.clone();
    excitation.extend(m.excitation.clone());
    let found = Found {
        estimates,
        fits,
        not_estimated,
        condition_number: e.fit.condition_number.max(m.fit.condition_number),
        excitation,
        method: format!(
            "filtered regression ({}) of the armature (eq D1), then of the wheel torques' sum \
             and difference (eqs D2) with k_t = {}; Newey-West covariance, bandwidths {} and {}",
            stage::describe(&svf),
            if kt_fixed { "the base's" } else { "k_e" },
            e.covariance.bandwidth,
            m.covariance.bandwidth
        ),
        bandwidth: e.covariance.bandwidth.max(m.covariance.bandwidth),
    };
    Ok(found.identification(ModelKind::DcMotor, log, start, options))
}

/// What the model takes from the base, and why the log does not give it.
fn unestimated(known: &Known, motor: &Motor, dt: f64, hz: f64) -> Vec<(String, String)> {
    let mut out = vec![];
    let inductance = match motor.inductance {
        None => "ideal current control has no armature dynamics: the log's voltage is R i + \
                 k_e N omega at every sample, with no inductance in it"
            .to_string(),
        Some(l) => {
            let r = known
                .number("plant.actuator.resistance")
                .unwrap_or(f64::NAN);
            format!(
                "held at the base's {l:e} H: the armature's time constant L / R = {:.3} ms \
                 against the log's {:.3} ms step leaves L i' a few per cent of R i below the \
                 filter's {:.0} Hz, too little to separate",
                1e3 * l / r,
                1e3 * dt,
                hz
            )
        }
    };
    out.push(("inductance".to_string(), inductance));
    out.push((
        "voltage_limit".to_string(),
        "the base's: it only clamps the armature voltage, and the model reads the voltage the \
         log holds"
            .to_string(),
    ));
    out.push((
        "coulomb_speed".to_string(),
        "the base's: the Coulomb friction's smoothing enters the regressor tanh(omega / \
         omega_c) nonlinearly"
            .to_string(),
    ));
    out.push((
        "gear_ratio".to_string(),
        "the base's: only N k_e and N k_t enter the equations".to_string(),
    ));
    out.push((
        "rotor_inertia".to_string(),
        "the base's, with the wheel inertia: the drive train's inertia multiplies the same \
         acceleration as the mass when the wheels roll"
            .to_string(),
    ));
    if !wheels::body_slips(known) {
        out.push((
            "body friction".to_string(),
            "the base's: the body's friction on v and w acts as the motors' friction on omega \
             = (v +- b w) / r, so the log determines only their sum"
                .to_string(),
        ));
    }
    out
}
