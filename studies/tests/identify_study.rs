//! The identify study, short (a small tuning budget): the estimates against the simulated
//! robot's true mass and inertia, and the law tuned on the identified model against the law
//! tuned on the true model, both run on the true robot; then the folder the study writes.

use std::time::Instant;
use wmr_report::ResultDir;
use wmr_studies::compare::tuned::Settings as TuneSettings;
use wmr_studies::identify_study::{self, Settings};

/// The short study: 20 s of log as the full one; each tuning 12 evaluations over 2 training
/// and 2 validation draws.
fn short() -> Settings {
    Settings {
        log_seconds: 20.0,
        tune: TuneSettings {
            budget: 12,
            runs: 2,
            seed: 1,
            validation_runs: 2,
            threads: Some(2),
        },
    }
}

#[test]
fn the_loop_identifies_the_robot_and_tunes_as_well_as_the_truth() {
    let started = Instant::now();
    let r = identify_study::run(&short()).expect("the study runs");
    // The truth: paper-asmdc's actual plant (docs/model.md: m = 6 kg, I = 5 kg m^2), not the
    // believed 4 and 3.75.
    for (name, truth) in [("mass", 6.0), ("inertia", 5.0)] {
        let e = r
            .identification
            .estimate(name)
            .unwrap_or_else(|| panic!("{name} is estimated"));
        assert!(
            ((e.value - truth) / truth).abs() < 0.02,
            "{name}: {} is not within 2% of the truth {truth}",
            e.value
        );
        assert!(
            e.std_error > 0.0 && e.interval[0] < e.value && e.value < e.interval[1],
            "{name}: the interval {:?} must hold the estimate {}",
            e.interval,
            e.value
        );
        // The identified scenario believes the estimate, not the paper's nominal value.
        let believed = r.comparison[1].nominal[usize::from(name == "inertia")];
        assert_eq!(believed, e.value, "{name}: the tuned law's nominal model");
    }
    let [paper, identified, truth] = &r.comparison;
    assert_eq!(
        paper.nominal,
        [4.0, 3.75],
        "the paper's law believes the nominal plant"
    );
    assert_eq!(
        truth.nominal,
        [6.0, 5.0],
        "the reference law knows the truth"
    );
    // The stated factor: tuned on the identified model, the law is within 1.25 times the
    // error of the law tuned on the truth (both on the true robot, 15-30 s).
    assert!(
        r.ratio() < 1.25,
        "tuned on the identified model: RMS {} m, on the true model: {} m",
        identified.rms_position,
        truth.rms_position
    );
    for c in &r.comparison {
        assert!(
            c.rms_position.is_finite() && c.rms_position > 0.0 && c.rms_position < 0.01,
            "{}: RMS {} m",
            c.law,
            c.rms_position
        );
    }

    let base = tempfile::tempdir().expect("a temporary folder");
    let out = base.path().join("identify");
    let dir = ResultDir::options("identify")
        .begin(&out)
        .expect("the folder");
    identify_study::write(&dir, &r, started.elapsed().as_secs_f64()).expect("the files");
    identify_study::page(&dir, &r, started).expect("the page");
    dir.commit().expect("committed");
    for f in [
        "identify.json",
        "log.csv",
        "identified.toml",
        "report.json",
        "tuned-identified.toml",
        "tuned-truth.toml",
        "index.html",
    ] {
        assert!(out.join(f).is_file(), "{f} is written");
    }
    // log.csv holds the log: its rows, and the measured v of a sample read back exactly.
    let text = std::fs::read_to_string(out.join("log.csv")).expect("log.csv");
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "t,v,w,tau_r,tau_l");
    assert_eq!(rows.len(), r.log.len() + 1);
    let v: f64 = rows[1000]
        .split(',')
        .nth(1)
        .expect("a v")
        .parse()
        .expect("a number");
    assert_eq!(v, r.log.get(wmr_identify::Signal::V).expect("v")[999]);
    // The identified scenario loads, believing the estimates.
    let s = wmr_core::Scenario::from_file(&out.join("identified.toml")).expect("it loads");
    let mass = s.tree()["plant"]["nominal"]["mass"].as_float();
    assert_eq!(mass, r.identification.estimate("mass").map(|e| e.value));
}
