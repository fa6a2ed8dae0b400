//! The slip model on logs of `wmr`'s own `slip_drive` (tests/common): the slip stiffness,
//! mass and inertia against the simulated plant's, what it reports as not identifiable, and
//! the refusals (no wheel speeds; a log whose slip is zero, as odometry makes it).

mod common;

use common::{random_levels, scenario, simulate, Noise};
use wmr_core::Scenario;
use wmr_identify::{identify, IdentifyError, Log, ModelKind, Options, Signal};

/// A bare `slip_drive` (m = 6 kg, I = 5 kg m^2, r = 0.03 m, b = 0.15 m, J = 4.5e-5 kg m^2)
/// on a floor of slip stiffness `c_x` (N s/m), lateral stiffness 500 N s/m and mu = 0.8.
fn slip_drive(c_x: f64) -> Scenario {
    scenario(&format!(
        "type = \"slip_drive\"\n\
         wheel_inertia = 4.5e-5\n\
         nominal = {{ mass = 4.0, inertia = 3.75, wheel_radius = 0.03, half_track = 0.15 }}\n\
         actual = {{ mass = 6.0, inertia = 5.0, wheel_radius = 0.03, half_track = 0.15 }}\n\
         traction = {{ slip_stiffness = {c_x:?}, lateral_stiffness = 500.0, friction = 0.8 }}\n"
    ))
}

/// The wheel's slip relaxes in `J / (r^2 C_x)` = 0.1 ms: the plant's step (and the log's).
const DT: f64 = 1e-4;

/// 10 s of torque levels (sum within +-0.3 N m, difference within +-0.1 N m, held 0.2 to
/// 0.8 s): the floor's pull stays inside mu m g / 2 = 23.5 N per wheel (0.7 N m).
fn levels(seed: u64) -> Vec<[f64; 2]> {
    random_levels(100_000, DT, [0.3, 0.1], [0.2, 0.8], seed)
}

/// Noise on the body's velocities (1 mm/s, 1 mrad/s) and the wheel speeds (10 mrad/s).
fn noise() -> Noise {
    Noise::velocities(0.0, 1e-3, 1e-3)
        .and(Signal::OmegaR, 1e-2)
        .and(Signal::OmegaL, 1e-2)
}

/// The log with `replace`'s columns swapped in and `drop`'s left out.
fn edited(log: &Log, replace: Vec<(Signal, Vec<f64>)>, drop: &[Signal]) -> Log {
    let mut columns: Vec<(Signal, Vec<f64>)> = log
        .signals()
        .filter(|s| !drop.contains(s) && !replace.iter().any(|(r, _)| r == s))
        .map(|s| (s, log.get(s).unwrap_or_default().to_vec()))
        .collect();
    columns.extend(replace);
    Log::uniform(log.source(), log.time(0), log.dt(), columns).unwrap()
}

fn slip() -> Options {
    Options {
        model: Some(ModelKind::Slip),
        ..Options::default()
    }
}

#[test]
fn the_slip_stiffness_mass_and_inertia_are_identified_within_2_percent() {
    for (c_x, seed) in [(500.0, 1), (150.0, 2)] {
        let s = slip_drive(c_x);
        let log = simulate(&s, DT, &levels(seed), &noise(), seed);
        let id = identify(&log, &s, &Options::default()).unwrap();
        assert_eq!(id.model, ModelKind::Slip);
        for (name, truth) in [("slip_stiffness", c_x), ("mass", 6.0), ("inertia", 5.0)] {
            let e = id.estimate(name).unwrap();
            let error = (e.value - truth) / truth;
            println!(
                "C_x {c_x}: {name} = {:.6e} (truth {truth:e}, {:+.3}%), std error {:.2e}, \
                 interval [{:.6e}, {:.6e}]",
                e.value,
                100.0 * error,
                e.std_error,
                e.interval[0],
                e.interval[1]
            );
            assert!(error.abs() < 0.02, "{name}: {:.3}% off", 100.0 * error);
        }
        let c = id.estimate("slip_stiffness").unwrap();
        assert_eq!(c.fields, ["plant.traction.slip_stiffness"]);
        assert_eq!(c.montecarlo.as_deref(), Some("slip_stiffness"));
        for name in ["lateral_stiffness", "friction"] {
            assert!(
                id.not_estimated.iter().any(|(n, _)| n == name),
                "{name}: {:?}",
                id.not_estimated
            );
        }
        // The identified scenario loads with the stiffness in its traction table.
        let out = wmr_identify::identified(&s, &id).unwrap();
        let written = out.scenario.tree()["plant"]["traction"]["slip_stiffness"].as_float();
        assert_eq!(written, Some(c.value));
        assert!(out.varied.iter().any(|(n, _)| n == "slip_stiffness"));
        // The body replayed on the measured wheel speeds follows the measured velocities.
        let fit = id.fits.iter().find(|f| f.signal == Signal::V).unwrap();
        assert!(fit.residual_rms < 0.01, "{}", fit.residual_rms);
    }
}

#[test]
fn a_log_whose_velocities_come_from_the_wheels_is_refused_naming_the_stiffness_and_the_fix() {
    // Odometry: v = r (omega_r + omega_l) / 2, w = r (omega_r - omega_l) / (2 b): no slip.
    let s = slip_drive(500.0);
    let log = simulate(&s, DT, &levels(3)[..20_000], &Noise::none(), 3);
    let (o_r, o_l) = (
        log.get(Signal::OmegaR).unwrap(),
        log.get(Signal::OmegaL).unwrap(),
    );
    let v = o_r
        .iter()
        .zip(o_l)
        .map(|(a, b)| 0.03 * (a + b) / 2.0)
        .collect();
    let w = o_r
        .iter()
        .zip(o_l)
        .map(|(a, b)| 0.03 * (a - b) / 0.3)
        .collect();
    let odometry = edited(&log, vec![(Signal::V, v), (Signal::W, w)], &[]);
    let e = identify(&odometry, &s, &slip()).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::Unidentifiable { parameters, .. } if parameters == "slip_stiffness"),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("harder accelerations")
            && text.contains("slipperier floor")
            && text.contains("odometry"),
        "{text}"
    );
}

#[test]
fn a_slip_too_small_against_the_noise_is_refused() {
    // Torques 100 times smaller: the slip velocity (F / C_x, 0.1 mm/s) sinks below the
    // velocities' noise (1 cm/s).
    let s = slip_drive(500.0);
    let inputs = random_levels(100_000, DT, [0.003, 0.001], [0.2, 0.8], 4);
    let noisy = Noise::velocities(0.0, 1e-2, 1e-2);
    let log = simulate(&s, DT, &inputs, &noisy, 4);
    let e = identify(&log, &s, &slip()).unwrap_err();
    assert!(
        matches!(&e, IdentifyError::Unidentifiable { parameters, .. } if parameters == "slip_stiffness"),
        "{e}"
    );
    assert!(e.to_string().contains("standard error"), "{e}");
    println!("{e}");
}

#[test]
fn a_log_without_wheel_speeds_or_torques_is_refused_naming_the_column() {
    let s = slip_drive(500.0);
    let log = simulate(&s, DT, &levels(5)[..2_000], &Noise::none(), 5);
    for (drop, name) in [
        (vec![Signal::OmegaR, Signal::OmegaL], "omega_r"),
        (vec![Signal::TauL], "tau_l"),
    ] {
        let e = identify(&edited(&log, vec![], &drop), &s, &slip()).unwrap_err();
        assert!(
            matches!(&e, IdentifyError::MissingSignal { signal, .. } if signal == name),
            "{e}"
        );
        assert!(e.to_string().contains(&format!("`{name}`")), "{e}");
    }
    // 0.2 s at 10 kHz: shorter than the 5 Hz filter's start-up (0.54 s).
    let e = identify(&log, &s, &slip()).unwrap_err().to_string();
    assert!(e.contains("start-up") && e.contains("log at least"), "{e}");
}
