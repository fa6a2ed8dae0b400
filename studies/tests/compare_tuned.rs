//! The tuned comparison (`compare --tuned`) on a tiny budget: every torque law of the catalog
//! has tuning bounds its law accepts everywhere, every law is tuned on both scenarios, tuned
//! is never worse than default on the training draws, the files do not depend on the thread
//! count, the tuned scenario files run with `wmr run` and `wmr montecarlo` reproduces their
//! validation metric, and bad flags are refused by name.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};
use wmr_core::Scenario;
use wmr_studies::compare::{self, tuned};
use wmr_tuner::{Candidates, Scale};

fn compare(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_compare"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &Output, what: &str) {
    assert!(
        o.status.success(),
        "{what} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A CSV file as rows of column name -> text.
fn csv_rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &BTreeMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

#[test]
fn every_torque_law_has_bounds_its_law_accepts_at_every_corner() {
    let laws = compare::dynamic_laws().unwrap();
    assert!(laws.len() >= 6, "{} torque laws", laws.len());
    let cases = compare::cases();
    let settings = tuned::Settings::default();
    for case in cases.iter().filter(|c| tuned::SCENARIOS.contains(&c.name)) {
        for (name, law) in &laws {
            let params = tuned::parameters(name)
                .unwrap_or_else(|| panic!("`{name}` registers no tunable ranges"));
            assert!(params.iter().all(|p| p.scale == Scale::Log && p.low > 0.0));
            // Builds the problem: paths exist, the default lies within the bounds.
            let problem = tuned::problem(case, name, law.clone(), &settings)
                .unwrap_or_else(|e| panic!("{}/{name}: {e}", case.name));
            // Every corner of the box (and so, for these monotone conditions, the whole box)
            // is a law the law itself accepts.
            for corner in 0..1u32 << params.len() {
                let x: Vec<f64> = params
                    .iter()
                    .enumerate()
                    .map(|(i, p)| if corner >> i & 1 == 1 { p.high } else { p.low })
                    .collect();
                let s = problem
                    .scenario_at(&x)
                    .unwrap_or_else(|e| panic!("{name} refuses corner {x:?}: {e}"));
                assert!(s.controllers().is_ok(), "{name} at {x:?}");
            }
        }
    }
    // A law the table does not know is refused by name, with the file to edit.
    let err = tuned::problem(&cases[1], "no_such_law", laws[0].1.clone(), &settings)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("no_such_law") && err.contains("; tune ["),
        "{err}"
    );
}

const TINY: [&str; 9] = [
    "--tuned",
    "--budget",
    "4",
    "--runs",
    "2",
    "--validation-runs",
    "1",
    "--seed",
    "3",
];

#[test]
fn the_tuned_comparison_tunes_every_law_and_its_files_check_out() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("t1"), tmp.path().join("t2"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        let mut args = TINY.to_vec();
        args.extend([
            "--threads",
            threads,
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ]);
        ok(&compare(&args), "compare --tuned");
    }
    // Determinism: the same files whatever the thread count (index.html holds the time).
    for f in ["tuned.csv", "gains.csv", "tuned.md", "tuned.json"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between 1 and 2 threads"
        );
    }
    let rows = csv_rows(&a.join("tuned.csv"));
    let gains = csv_rows(&a.join("gains.csv"));
    let laws: Vec<&str> = compare::dynamic_laws()
        .unwrap()
        .iter()
        .map(|(n, _)| *n)
        .collect();
    assert_eq!(rows.len(), 2 * laws.len() * 4);
    for case in tuned::SCENARIOS {
        for law in &laws {
            let pick = |gains: &str, draws: &str| {
                rows.iter()
                    .find(|r| {
                        r["scenario"] == case
                            && r["law"] == *law
                            && r["gains"] == gains
                            && r["draws"] == draws
                    })
                    .unwrap_or_else(|| panic!("no {case}/{law} {gains} {draws} row"))
            };
            let (d, t) = (pick("default", "training"), pick("tuned", "training"));
            assert_eq!(num(t, "evaluations"), 4.0, "{case}/{law}");
            assert_eq!((num(t, "runs"), num(t, "seed")), (2.0, 3.0));
            let v = pick("tuned", "validation");
            assert_eq!((num(v, "runs"), num(v, "seed")), (1.0, 4.0));
            // Tuned is never worse on the training draws: by objective when the default is
            // feasible, else by feasibility or fewer diverged draws.
            if d["feasible"] == "true" {
                assert_eq!(t["feasible"], "true", "{case}/{law}");
                assert!(
                    num(t, "objective") <= num(d, "objective"),
                    "{case}/{law}: tuned {} > default {}",
                    t["objective"],
                    d["objective"]
                );
            } else {
                assert!(
                    t["feasible"] == "true" || num(t, "diverged") <= num(d, "diverged"),
                    "{case}/{law}"
                );
            }
            // The objective is the stated weighted sum (means are linear, so the sum of the
            // weighted means).
            for r in [d, t] {
                if r["feasible"] == "true" {
                    let want = 1000.0 * num(r, "rms_position") + 1e-4 * num(r, "torque_tv");
                    assert!((num(r, "objective") - want).abs() <= 1e-12 * want.abs());
                }
            }
            // The tuned scenario file holds the gains of gains.csv, within their bounds.
            let file = a.join(format!("scenarios/{case}-{law}.toml"));
            let text = std::fs::read_to_string(&file).unwrap();
            let s = Scenario::from_toml(&text, file.to_str().unwrap()).unwrap();
            let tune = s.tune.clone().unwrap();
            let at_file = tune.initial(&s).unwrap();
            let listed: Vec<&BTreeMap<String, String>> = gains
                .iter()
                .filter(|g| g["scenario"] == case && g["law"] == *law)
                .collect();
            assert_eq!(listed.len(), tune.parameters.len());
            for (g, x) in listed.iter().zip(&at_file) {
                assert_eq!(num(g, "tuned"), *x, "{case}/{law} {}", g["parameter"]);
                assert!(num(g, "low") <= *x && *x <= num(g, "high"));
            }
            assert!(a.join(format!("history/{case}-{law}.csv")).is_file());
        }
    }
    // Two tuned files run through the CLI: `wmr run` accepts them, and `wmr montecarlo` on
    // the validation draw (1 run, seed 4) reproduces the validation RMS error after 15 s.
    for (case, law) in [("paper", "asmdc"), ("limited", "torque_qp")] {
        let file = a.join(format!("scenarios/{case}-{law}.toml"));
        let out = tmp.path().join(format!("run-{case}-{law}"));
        let o = Command::new(env!("CARGO_BIN_EXE_wmr"))
            .args(["run", file.to_str().unwrap(), "--no-trace", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        ok(&o, "wmr run");
        let mc = tmp.path().join(format!("mc-{case}-{law}"));
        let o = Command::new(env!("CARGO_BIN_EXE_wmr"))
            .args(["montecarlo", file.to_str().unwrap()])
            .args(["--runs", "1", "--seed", "4", "--transient", "15", "--quiet"])
            .arg("--out")
            .arg(&mc)
            .output()
            .unwrap();
        ok(&o, "wmr montecarlo");
        let run = &csv_rows(&mc.join("runs.csv"))[0];
        let v = rows
            .iter()
            .find(|r| {
                r["scenario"] == case
                    && r["law"] == law
                    && r["gains"] == "tuned"
                    && r["draws"] == "validation"
            })
            .unwrap();
        assert_eq!(v["diverged"], "0", "{case}/{law}");
        let (want, got) = (num(v, "rms_position"), num(run, "post_rms_position"));
        assert!(
            (want - got).abs() <= 1e-12 * want,
            "{case}/{law}: tuned.csv {want}, wmr montecarlo {got}"
        );
    }
}

#[test]
fn bad_flags_are_refused_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    for (args, says) in [
        (vec!["--tuned", "--budget", "0"], "--budget 0"),
        (vec!["--tuned", "--runs", "0"], "--runs 0"),
        (
            vec!["--tuned", "--validation-runs", "0"],
            "--validation-runs 0",
        ),
        (vec!["--tuned", "--threads", "0"], "--threads 0"),
        (vec!["--tuned", "--seed", "18446744073709551615"], "--seed"),
        (vec!["--tuned", "--budget", "ten"], "--budget"),
        (vec!["--budget", "5"], "--tuned"),
    ] {
        let mut a = args.clone();
        a.extend(["--quiet", "--out", o]);
        let r = compare(&a);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{args:?} was accepted");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {o}");
    }
}
