//! The dc_motor model on logs of `wmr`'s own actuated plants (tests/common): the estimates
//! against the simulated motors' and body's parameters, and the refusals (missing columns,
//! no excitation) naming what they must.

mod common;

use common::{scenario, simulate, Noise};
use std::f64::consts::PI;
use wmr_core::Scenario;
use wmr_identify::{identify, Identification, IdentifyError, Log, Options, Signal};

/// An actuated `differential_drive` (m = 6 kg, I = 5 kg m^2, r = 0.03 m, b = 0.15 m) on
/// `dc_motor`s with the defaults (R = 1.5 ohm, L = 1 mH, k_t = k_e = 0.03, N = 20, J_m =
/// 2e-6, b = 1e-3, c = 0.01 over 0.1 rad/s) under a PI current loop of 100 rad/s.
fn pi_drive() -> Scenario {
    scenario(
        "type = \"actuated\"\n\
         body = { type = \"differential_drive\", \
           nominal = { mass = 4.0, inertia = 3.75, wheel_radius = 0.03, half_track = 0.15 }, \
           actual = { mass = 6.0, inertia = 5.0, wheel_radius = 0.03, half_track = 0.15 } }\n\
         actuator = { type = \"dc_motor\", control = \"pi\", kp = 0.1, ki = 150.0 }\n",
    )
}

/// The same drive commanded in volts (`control = "voltage"`): the law's input is the
/// armature voltage, held over each step. (A torque law refuses such a plant, so the base
/// loads with the PI drive and then takes this plant.)
fn voltage_drive() -> Scenario {
    let mut s = pi_drive();
    s.plant = toml::from_str(
        "type = \"actuated\"\n\
         body = { type = \"differential_drive\", \
           nominal = { mass = 4.0, inertia = 3.75, wheel_radius = 0.03, half_track = 0.15 }, \
           actual = { mass = 6.0, inertia = 5.0, wheel_radius = 0.03, half_track = 0.15 } }\n\
         actuator = { type = \"dc_motor\", control = \"voltage\" }\n",
    )
    .unwrap();
    s
}

/// `n` samples of `dt` of two sums of sines on the torques' sum and difference (N m):
/// speeds through both signs at several accelerations, the wheels reversing.
fn sines(n: usize, dt: f64, scale: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            let s = 0.16 * (2.0 * PI * 0.23 * t).sin() + 0.08 * (2.0 * PI * 1.1 * t + 0.4).sin();
            let d = 0.1 * (2.0 * PI * 0.37 * t + 1.0).sin() + 0.06 * (2.0 * PI * 1.7 * t).sin();
            [scale * (s + d), scale * (s - d)]
        })
        .collect()
}

/// Noise on the body's velocities (1 mm/s, 1 mrad/s) and the currents (10 mA).
fn noise() -> Noise {
    Noise::velocities(0.0, 1e-3, 1e-3)
        .and(Signal::CurrentR, 1e-2)
        .and(Signal::CurrentL, 1e-2)
}

/// The log without the signals `drop`.
fn without(log: &Log, drop: &[Signal]) -> Log {
    let columns = log
        .signals()
        .filter(|s| !drop.contains(s))
        .map(|s| (s, log.get(s).unwrap_or_default().to_vec()))
        .collect();
    Log::uniform(log.source(), log.time(0), log.dt(), columns).unwrap()
}

/// Asserts each estimate within `tolerance` (relative) of the truth.
fn assert_within(id: &Identification, truth: &[(&str, f64)], tolerance: f64) {
    for (name, value) in truth {
        let e = id
            .estimate(name)
            .unwrap_or_else(|| panic!("{name} not estimated"));
        let error = (e.value - value) / value;
        println!(
            "{name} = {:.6e} (truth {value:e}, {:+.3}%), std error {:.2e}, interval [{:.6e}, {:.6e}]",
            e.value,
            100.0 * error,
            e.std_error,
            e.interval[0],
            e.interval[1]
        );
        assert!(
            error.abs() < tolerance,
            "{name} = {:.6e} against the truth {value:e}: {:.3}% off (std error {:.2e})",
            e.value,
            100.0 * error,
            e.std_error
        );
    }
}

const MOTOR: [(&str, f64); 5] = [
    ("resistance", 1.5),
    ("back_emf_constant", 0.03),
    ("torque_constant", 0.03),
    ("viscous_friction", 1e-3),
    ("coulomb_friction", 0.01),
];

#[test]
fn a_pi_driven_motor_and_its_rolling_body_are_identified_within_2_percent() {
    let s = pi_drive();
    let dt = 1e-3;
    let log = simulate(&s, dt, &sines(30_000, dt, 1.0), &noise(), 1);
    let id = identify(&log, &s, &Options::default()).unwrap();
    assert_within(&id, &MOTOR, 0.02);
    assert_within(&id, &[("mass", 6.0), ("inertia", 5.0)], 0.02);
    let r = id.estimate("resistance").unwrap();
    assert_eq!(r.fields, ["plant.actuator.resistance"]);
    assert_eq!(r.montecarlo.as_deref(), Some("motor.resistance"));
    let m = id.estimate("mass").unwrap();
    assert_eq!(
        m.fields,
        ["plant.body.nominal.mass", "plant.body.actual.mass"]
    );
    assert_eq!(m.montecarlo.as_deref(), Some("mass"));
    let kt = id.estimate("torque_constant").unwrap();
    assert_eq!(kt.fields, ["plant.actuator.torque_constant"]);
    // The inductance is the base's, with the reason; the body's friction is not separable.
    let why = |name: &str| {
        id.not_estimated
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, w)| w.clone())
            .unwrap_or_else(|| panic!("{name} not in not_estimated: {:?}", id.not_estimated))
    };
    assert!(
        why("inductance").contains("L / R = 0.667 ms"),
        "{}",
        why("inductance")
    );
    assert!(why("body friction").contains("sum"));
    // The fits: the replayed body follows the measured velocities to the noise's order.
    let fit = id.fits.iter().find(|f| f.signal == Signal::V).unwrap();
    assert!(fit.residual_rms < 0.01, "{}", fit.residual_rms);
}

#[test]
fn the_realistic_robot_on_slipping_wheels_is_identified_within_2_percent() {
    // realistic-asmdc's plant: the motors under ideal current control on a slip_drive body
    // (C_x = 500 N s/m, mu = 0.5); its wheel speeds are measured, its v and w apart from
    // them.
    let s = wmr_scenarios::builtin("realistic-asmdc").unwrap();
    let dt = 1e-3;
    let noise = noise().and(Signal::OmegaR, 1e-2).and(Signal::OmegaL, 1e-2);
    let log = simulate(&s, dt, &sines(30_000, dt, 1.0), &noise, 2);
    let id = identify(&log, &s, &Options::default()).unwrap();
    assert_within(&id, &MOTOR, 0.02);
    assert_within(&id, &[("mass", 6.0), ("inertia", 5.0)], 0.02);
    let (_, why) = id
        .not_estimated
        .iter()
        .find(|(n, _)| n == "inductance")
        .unwrap();
    assert!(why.contains("ideal current control"), "{why}");
    // The wheels' balance with the floor's pull (eq D4) gives the slip stiffness too.
    assert_within(&id, &[("slip_stiffness", 500.0)], 0.02);
    let c = id.estimate("slip_stiffness").unwrap();
    assert_eq!(c.fields, ["plant.body.traction.slip_stiffness"]);
}

#[test]
fn a_log_without_voltage_or_current_is_refused_naming_the_column_and_the_rigid_model() {
    let s = pi_drive();
    let log = simulate(&s, 1e-3, &sines(2_000, 1e-3, 1.0), &Noise::none(), 3);
    for (drop, name) in [
        (vec![Signal::VoltageR, Signal::VoltageL], "voltage_r"),
        (vec![Signal::CurrentL], "i_l"),
    ] {
        let e = identify(&without(&log, &drop), &s, &Options::default()).unwrap_err();
        assert!(
            matches!(&e, IdentifyError::MissingSignal { signal, .. } if signal == name),
            "{e}"
        );
        let text = e.to_string();
        assert!(
            text.contains(&format!("`{name}`")) && text.contains("--model rigid"),
            "{text}"
        );
    }
}

#[test]
fn a_slipping_body_without_wheel_speeds_is_refused_naming_omega() {
    let s = wmr_scenarios::builtin("realistic-asmdc").unwrap();
    let log = simulate(&s, 1e-3, &sines(2_000, 1e-3, 1.0), &Noise::none(), 4);
    let log = without(&log, &[Signal::OmegaR, Signal::OmegaL]);
    let e = identify(&log, &s, &Options::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(&e, IdentifyError::MissingSignal { signal, .. } if signal == "omega_r"),
        "{e}"
    );
    assert!(text.contains("slip_drive"), "{text}");
}

#[test]
fn a_motor_at_rest_is_refused_naming_the_electrical_parameters_and_the_motion() {
    let s = pi_drive();
    let log = simulate(&s, 1e-3, &vec![[0.0, 0.0]; 3_000], &Noise::none(), 5);
    let e = identify(&log, &s, &Options::default()).unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(&e, IdentifyError::Unidentifiable { parameters, .. }
            if parameters == "resistance, back_emf_constant"),
        "{text}"
    );
    assert!(text.contains("accelerate and brake"), "{text}");
}

#[test]
fn a_fixed_parameter_is_held_at_the_base_value_and_reported() {
    let s = pi_drive();
    let dt = 1e-3;
    let log = simulate(&s, dt, &sines(20_000, dt, 1.0), &noise(), 6);
    let options = Options {
        fixed: vec!["coulomb_friction".into()],
        ..Options::default()
    };
    let id = identify(&log, &s, &options).unwrap();
    assert!(id.estimate("coulomb_friction").is_none());
    assert!(id
        .not_estimated
        .iter()
        .any(|(n, w)| n == "coulomb_friction" && w.contains("--fix")));
    assert_within(&id, &[("viscous_friction", 1e-3), ("mass", 6.0)], 0.02);
    let bad = Options {
        fixed: vec!["friction".into()],
        ..Options::default()
    };
    let e = identify(&log, &s, &bad).unwrap_err().to_string();
    assert!(
        e.contains("--fix") && e.contains("`friction`") && e.contains("coulomb_friction"),
        "{e}"
    );
}

#[test]
fn a_voltage_driven_motor_is_identified_within_2_percent() {
    // The armature's time constant L / R = 0.67 ms: the plant's step is 0.1 ms (dt R / L =
    // 0.15), the log's too.
    let s = voltage_drive();
    let dt = 1e-4;
    let volts: Vec<[f64; 2]> = sines(200_000, dt, 1.0)
        .into_iter()
        .map(|[a, b]| [25.0 * a, 25.0 * b])
        .collect();
    let log = simulate(&s, dt, &volts, &noise(), 7);
    let id = identify(&log, &s, &Options::default()).unwrap();
    assert_within(&id, &MOTOR, 0.02);
    assert_within(&id, &[("mass", 6.0), ("inertia", 5.0)], 0.02);
}

#[test]
fn odometry_on_slipping_wheels_is_refused_naming_the_bodys_parameters_and_the_fix() {
    // v and w from the wheel speeds carry the wheels' motion, not the slipping body's (fitted
    // anyway, the inertia came out 65% low): refused.
    let s = wmr_scenarios::builtin("realistic-asmdc").unwrap();
    let dt = 1e-3;
    let log = simulate(&s, dt, &sines(5_000, dt, 1.0), &Noise::none(), 8);
    let (o_r, o_l) = (
        log.get(Signal::OmegaR).unwrap(),
        log.get(Signal::OmegaL).unwrap(),
    );
    let v: Vec<f64> = o_r
        .iter()
        .zip(o_l)
        .map(|(a, b)| 0.03 * (a + b) / 2.0)
        .collect();
    let w: Vec<f64> = o_r
        .iter()
        .zip(o_l)
        .map(|(a, b)| 0.03 * (a - b) / 0.3)
        .collect();
    let mut columns: Vec<(Signal, Vec<f64>)> = log
        .signals()
        .filter(|s| *s != Signal::V && *s != Signal::W)
        .map(|s| (s, log.get(s).unwrap_or_default().to_vec()))
        .collect();
    columns.extend([(Signal::V, v), (Signal::W, w)]);
    let odometry = Log::uniform(log.source(), 0.0, dt, columns).unwrap();
    let e = identify(&odometry, &s, &Options::default()).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::Unidentifiable { parameters, .. }
            if parameters.contains("mass") && parameters.contains("slip_stiffness")),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("odometry") && text.contains("motion capture"),
        "{text}"
    );
}
