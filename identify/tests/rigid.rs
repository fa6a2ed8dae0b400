//! The rigid model on logs of `wmr`'s own differential drive (tests/common): estimates
//! against the simulated plant's parameters, and the refusals.

mod common;

use common::{rigid_plant, rigid_truth, scenario, simulate, Noise, RIGID_TRUTH as TRUTH};
use wmr_identify::model::rigid::NAMES;
use wmr_identify::{identify, IdentifyError, Log, Options, Signal};

#[test]
fn the_simulated_log_follows_the_frictionless_closed_form() {
    // Equal torques tau on a frictionless body: v = 2 tau t / (r m), w = 0; opposite ones:
    // w = 2 b tau t / (r I).
    let s = scenario(&rigid_plant(6.0, 5.0, None));
    let dt = 1e-3;
    let log = simulate(&s, dt, &vec![[0.05, 0.05]; 1000], &Noise::none(), 0);
    let v = log.get(Signal::V).unwrap();
    assert!((v[999] - 2.0 * 0.05 * 0.999 / (0.03 * 6.0)).abs() < 1e-12);
    let log = simulate(&s, dt, &vec![[0.05, -0.05]; 1000], &Noise::none(), 0);
    let w = log.get(Signal::W).unwrap();
    assert!((w[999] - 2.0 * 0.15 * 0.05 * 0.999 / (0.03 * 5.0)).abs() < 1e-12);
    assert_eq!(log.get(Signal::TauL).unwrap()[3], -0.05);
}

/// A 30 s log at 1 kHz of the plant of `TRUTH` (or frictionless), random-level torques,
/// velocity noise of correlation `rho`.
fn log(friction: bool, rho: f64, seed: u64) -> (wmr_core::Scenario, Log) {
    let [m, i, dv, dw, cv, cw] = TRUTH;
    let s = scenario(&rigid_plant(m, i, friction.then_some([dv, dw, cv, cw])));
    let dt = 1e-3;
    let u = common::random_levels(30_000, dt, [0.12, 1.0], [0.3, 1.5], seed);
    let log = simulate(&s, dt, &u, &Noise::velocities(rho, 0.01, 0.02), seed + 1);
    (s, log)
}

/// `log` with `signal` replaced by `f(signal's samples)` (or dropped when `f` gives `None`).
fn edited(log: &Log, signal: Signal, f: impl Fn(&[f64]) -> Option<Vec<f64>>) -> Log {
    let columns = log
        .signals()
        .filter_map(|s| {
            let values = log.get(s).unwrap();
            if s == signal {
                f(values).map(|v| (s, v))
            } else {
                Some((s, values.to_vec()))
            }
        })
        .collect();
    Log::uniform(log.source(), 0.0, log.dt(), columns).unwrap()
}

#[test]
fn every_estimate_is_within_2_percent_of_the_simulated_plant() {
    let (s, log) = log(true, 0.9, 7);
    let id = identify(&log, &s, &Options::default()).unwrap();
    for (k, name) in NAMES.iter().enumerate() {
        let e = id.estimate(name).unwrap();
        let error = e.value / TRUTH[k] - 1.0;
        println!(
            "{name}: {:.5} (truth {}), error {:.3}%, se {:.2e}",
            e.value,
            TRUTH[k],
            100.0 * error,
            e.std_error
        );
        assert!(
            error.abs() < 0.02,
            "{name}: {} against {}",
            e.value,
            TRUTH[k]
        );
        assert!(e.interval[0] < e.value && e.value < e.interval[1]);
        assert_eq!(e.montecarlo.as_deref(), Some(*name));
    }
    assert_eq!(
        id.estimate("mass").unwrap().fields,
        ["plant.nominal.mass", "plant.actual.mass"]
    );
    assert_eq!(
        id.estimate("coulomb_w").unwrap().fields,
        ["plant.friction.coulomb_w"]
    );
    assert_eq!(id.estimate("inertia").unwrap().unit, "kg m^2");
    assert!(id.not_estimated.is_empty(), "{:?}", id.not_estimated);
    // The model replays the plant: what is left is the noise (sigma 0.01 m/s, 0.02 rad/s).
    for (fit, sigma) in id.fits.iter().zip([0.01, 0.02]) {
        assert_eq!(fit.measured.len(), log.len());
        assert!(
            (fit.residual_rms / sigma - 1.0).abs() < 0.1,
            "{:?}: {}",
            fit.signal,
            fit.residual_rms
        );
    }
    let d = &id.diagnostics;
    assert_eq!((d.samples, d.samples_used, d.dt), (30_000, 30_000, 1e-3));
    assert!(
        d.condition_number > 1.0 && d.condition_number < 1e3,
        "{}",
        d.condition_number
    );
    assert!(d.iterations > 0 && d.bandwidth > 0);
    assert_eq!(d.excitation.len(), 6);
    assert_eq!(id.time.len(), log.len());
}

#[test]
fn the_regression_alone_is_within_1_percent_without_noise() {
    // With noise, tanh of the noisy velocity and the noise in the regressors bias the
    // regression (the output-error refinement removes that); without, only the filter's
    // discretisation is left.
    let s = rigid_truth();
    let u = common::random_levels(30_000, 1e-3, [0.12, 1.0], [0.3, 1.5], 8);
    let log = simulate(&s, 1e-3, &u, &Noise::none(), 0);
    let options = Options {
        refine: false,
        ..Options::default()
    };
    let id = identify(&log, &s, &options).unwrap();
    for (k, name) in NAMES.iter().enumerate() {
        let e = id.estimate(name).unwrap();
        assert!(
            (e.value / TRUTH[k] - 1.0).abs() < 0.01,
            "{name}: {}",
            e.value
        );
    }
    assert_eq!(id.diagnostics.iterations, 0);
    assert!(id.diagnostics.samples_used < log.len());
}

#[test]
fn a_frictionless_plant_has_friction_indistinguishable_from_zero() {
    let (m, i) = (TRUTH[0], TRUTH[1]);
    let s = scenario(&rigid_plant(m, i, None));
    let u = common::random_levels(30_000, 1e-3, [0.12, 1.0], [0.3, 1.5], 11);
    let log = simulate(&s, 1e-3, &u, &Noise::velocities(0.9, 0.01, 0.02), 12);
    let id = identify(&log, &s, &Options::default()).unwrap();
    for (name, truth) in [("mass", m), ("inertia", i)] {
        let e = id.estimate(name).unwrap();
        assert!((e.value / truth - 1.0).abs() < 0.02, "{name}: {}", e.value);
    }
    let zeroed: Vec<&str> = id.not_estimated.iter().map(|(n, _)| n.as_str()).collect();
    for name in &NAMES[2..] {
        assert!(zeroed.contains(name), "{name} in {:?}", id.not_estimated);
        assert!(id.estimate(name).is_none());
    }
    assert!(id
        .not_estimated
        .iter()
        .all(|(_, why)| why.contains("not distinguishable from zero")));
}

#[test]
fn a_missing_column_is_named() {
    let (s, log) = log(true, 0.0, 1);
    for signal in [Signal::V, Signal::W, Signal::TauR, Signal::TauL] {
        let e = identify(&edited(&log, signal, |_| None), &s, &Options::default()).unwrap_err();
        match &e {
            IdentifyError::MissingSignal { signal: name, .. } => assert_eq!(name, signal.name()),
            other => panic!("{other}"),
        }
        assert!(
            e.to_string().contains(&format!("--columns {signal}=")),
            "{e}"
        );
    }
}

/// Asserts that identifying `log` of the robot of `TRUTH` is refused as unidentifiable,
/// naming `parameter` and a fix that says `motion`.
fn assert_unidentifiable(log: &Log, parameter: &str, motion: &str) {
    let e = identify(log, &rigid_truth(), &Options::default()).unwrap_err();
    println!("{e}");
    match &e {
        IdentifyError::Unidentifiable {
            parameters, fix, ..
        } => {
            assert!(parameters.contains(parameter), "{e}");
            assert!(fix.contains(motion), "{e}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn constant_torques_are_refused_naming_mass() {
    let noise = Noise::velocities(0.0, 0.01, 0.02);
    let log = simulate(&rigid_truth(), 1e-3, &vec![[0.08, 0.02]; 20_000], &noise, 3);
    assert_unidentifiable(&log, "mass", "accelerate and brake");
}

#[test]
fn no_turning_is_refused_naming_inertia() {
    // Equal torques on both wheels: the yaw axis has no input.
    let u = common::random_levels(20_000, 1e-3, [0.12, 0.0], [0.3, 1.5], 4);
    let noise = Noise::velocities(0.0, 0.01, 0.02);
    let log = simulate(&rigid_truth(), 1e-3, &u, &noise, 5);
    assert_unidentifiable(&log, "inertia", "turn both ways");
}

#[test]
fn reversed_torques_are_refused_as_a_sign_convention() {
    let (s, log) = log(true, 0.0, 2);
    let flipped = edited(&log, Signal::TauR, |t| Some(t.iter().map(|x| -x).collect()));
    let flipped = edited(&flipped, Signal::TauL, |t| {
        Some(t.iter().map(|x| -x).collect())
    });
    let e = identify(&flipped, &s, &Options::default()).unwrap_err();
    println!("{e}");
    match &e {
        IdentifyError::Unidentifiable {
            parameters, fix, ..
        } => {
            assert_eq!(parameters, "mass", "{e}");
            assert!(fix.contains("sign conventions"), "{e}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn fixed_parameters_are_held_and_unknown_names_refused() {
    let (s, log) = log(true, 0.0, 9);
    let options = Options {
        fixed: vec!["coulomb_v".into(), "inertia".into()],
        ..Options::default()
    };
    let id = identify(&log, &s, &options).unwrap();
    assert!(id.estimate("coulomb_v").is_none() && id.estimate("inertia").is_none());
    let held: Vec<&str> = id.not_estimated.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(held, ["inertia", "coulomb_v"]);
    assert!(
        id.not_estimated[1].1.contains("0.5"),
        "{:?}",
        id.not_estimated
    );
    for (k, name) in NAMES.iter().enumerate() {
        if let Some(e) = id.estimate(name) {
            assert!(
                (e.value / TRUTH[k] - 1.0).abs() < 0.02,
                "{name}: {}",
                e.value
            );
        }
    }
    // Every forward parameter held: the forward axis has nothing to estimate.
    let options = Options {
        fixed: vec!["mass".into(), "viscous_v".into(), "coulomb_v".into()],
        ..Options::default()
    };
    let id = identify(&log, &s, &options).unwrap();
    let names: Vec<&str> = id.estimates.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["inertia", "viscous_w", "coulomb_w"]);
    // Held at the truth, the forward simulation leaves only the noise (0.01 m/s).
    let rms = id.fits[0].residual_rms;
    assert!((rms / 0.01 - 1.0).abs() < 0.1, "{rms}");
    let options = Options {
        fixed: vec!["drag".into()],
        ..Options::default()
    };
    let e = identify(&log, &s, &options).unwrap_err().to_string();
    assert!(
        e.contains("`drag`")
            && e.contains("mass, inertia, viscous_v, viscous_w, coulomb_v, coulomb_w"),
        "{e}"
    );
}

#[test]
fn the_identified_scenario_carries_the_estimates_into_a_base_without_friction() {
    // The log's robot has friction; the base (the same robot as far as geometry goes) has
    // none: the estimates create its `friction` table.
    let (_, log) = log(true, 0.0, 13);
    let base = scenario(&rigid_plant(4.0, 3.75, None));
    let id = identify(&log, &base, &Options::default()).unwrap();
    let out = wmr_identify::identified(&base, &id).unwrap();
    let tree = out.scenario.tree();
    for (k, name) in NAMES.iter().enumerate() {
        let value = id.estimate(name).unwrap().value;
        assert!((value / TRUTH[k] - 1.0).abs() < 0.02, "{name}: {value}");
        for field in &id.estimate(name).unwrap().fields {
            let written = field
                .split('.')
                .try_fold(&tree, |t, key| t.get(key))
                .and_then(toml::Value::as_float);
            assert_eq!(written, Some(value), "{field}");
        }
    }
}
