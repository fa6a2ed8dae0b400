//! Gain tuning, the input and the program: every bad `[tune]` input refused naming its
//! field, the built-in tuning examples, parameter paths into nested tables and arrays, `wmr
//! tune` writing a `tuned.toml` that `wmr run` accepts, and Ctrl-C stopping it.

mod tuning;

use std::process::Command;
use tuning::short_asmdc;
use wmr_core::{Scenario, Tune};
use wmr_studies::builtin;
use wmr_tuner::{Candidates, Problem};

#[test]
fn wmr_tune_writes_a_tuned_scenario_that_wmr_run_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("short.toml");
    std::fs::write(&file, short_asmdc(200).to_toml()).unwrap();
    let out = dir.path().join("tuned");
    let wmr = env!("CARGO_BIN_EXE_wmr");
    let o = Command::new(wmr)
        .args([
            "tune",
            file.to_str().unwrap(),
            "--budget",
            "13",
            "--seed",
            "2",
        ])
        .args(["--threads", "2", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("initial vs tuned on 4 validation draws"),
        "{stdout}"
    );
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = history.lines();
    let header = lines.next().unwrap();
    assert!(
        header
            .starts_with("evaluation,generation,kinematic.k1,dynamic.beta,objective,rms_position"),
        "{header}"
    );
    assert!(
        header.ends_with("peak_torque@all<=40,diverged,feasible,refused"),
        "{header}"
    );
    assert_eq!(lines.count(), 13);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["evaluations"], 13);
    assert_eq!(report["training"]["seed"], 2);
    for side in ["initial", "tuned"] {
        for set in ["training", "validation"] {
            assert!(
                report[side][set]["metrics"]["rms_position"].is_number(),
                "{side} {set}"
            );
        }
    }
    assert!(
        report["tuned"]["training"]["objective"].as_f64().unwrap()
            <= report["initial"]["training"]["objective"].as_f64().unwrap()
    );
    assert!(std::fs::read_to_string(out.join("convergence.svg"))
        .unwrap()
        .contains("<svg"));
    // The tuned file is the complete scenario at the tuned values.
    let tuned_file = out.join("tuned.toml");
    let tuned = Scenario::from_file(&tuned_file).unwrap();
    let k1 = report["tuned"]["parameters"]["kinematic.k1"]
        .as_f64()
        .unwrap();
    let toml = tuned.to_toml();
    assert!(
        toml.contains(&format!("k1 = {k1:?}")),
        "k1 = {k1} in\n{toml}"
    );
    assert!(tuned.tune.is_some() && tuned.montecarlo.is_some());
    let run = Command::new(wmr)
        .args(["run", tuned_file.to_str().unwrap(), "--out"])
        .arg(dir.path().join("run"))
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    // Refusals exit 2, naming the field.
    let o = Command::new(wmr)
        .args(["tune", file.to_str().unwrap(), "--budget", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--budget 0: give 1 to 100000"));
    let o = Command::new(wmr)
        .args(["tune", "paper-asmdc"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`tune`"));
}

/// An edit of a valid `[tune]` table.
type Edit = Box<dyn Fn(&mut Tune)>;

#[test]
fn every_bad_tune_input_is_refused_naming_its_field() {
    let base = short_asmdc(10);
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "unknown path",
            Box::new(|t| t.parameters[0].path = "kinematic.k9".into()),
            "tune.parameters[0].path",
        ),
        (
            "unknown section",
            Box::new(|t| t.parameters[1].path = "dynamics.beta".into()),
            "tune.parameters[1].path",
        ),
        (
            "non-numeric field",
            Box::new(|t| t.parameters[0].path = "reference.type".into()),
            "tune.parameters[0].path",
        ),
        (
            "an element past the end",
            Box::new(|t| t.parameters[0].path = "dynamic.rho[2]".into()),
            "tune.parameters[0].path",
        ),
        (
            "an integer field",
            Box::new(|t| t.parameters[0].path = "sim.control_every".into()),
            "tune.parameters[0].path",
        ),
        (
            "a field tuned twice",
            Box::new(|t| t.parameters[1].path = "kinematic.k1".into()),
            "tune.parameters[1].path",
        ),
        (
            "low >= high",
            Box::new(|t| {
                t.parameters[1].low = 20.0;
                t.parameters[1].high = 20.0
            }),
            "tune.parameters[1].high",
        ),
        (
            "log scale with low <= 0",
            Box::new(|t| t.parameters[1].low = 0.0),
            "tune.parameters[1].low",
        ),
        (
            "initial value outside the bounds",
            Box::new(|t| t.parameters[0].high = 5.0),
            "tune.parameters[0].low",
        ),
        ("budget 0", Box::new(|t| t.budget = 0), "tune.budget"),
        ("runs 0", Box::new(|t| t.runs = 0), "tune.runs"),
        (
            "unknown metric",
            Box::new(|t| {
                t.objective.weights.insert("rms_positon".into(), 1.0);
            }),
            "tune.objective.weights.rms_positon",
        ),
        (
            "unknown window",
            Box::new(|t| t.objective.window = "15-30s".into()),
            "tune.objective.window",
        ),
        (
            "quantile above 1",
            Box::new(|t| t.objective.aggregate = wmr_core::Aggregate::Quantile(1.5)),
            "tune.objective.aggregate.quantile",
        ),
        (
            "unknown constraint metric",
            Box::new(|t| t.constraints[0].metric = "succes_probability".into()),
            "tune.constraints[0].metric",
        ),
        (
            "constraint on an unknown window",
            Box::new(|t| t.constraints[0].window = Some("early".into())),
            "tune.constraints[0].window",
        ),
        (
            "no parameters",
            Box::new(|t| t.parameters.clear()),
            "tune.parameters",
        ),
    ];
    for (what, edit, field) in cases {
        let mut s = base.clone();
        edit(s.tune.as_mut().unwrap());
        let e = s.validate().expect_err(what);
        assert_eq!(e.field(), field, "{what}: {e}");
        // And from a file, with the file name first.
        let err = Scenario::from_toml(&s.to_toml(), "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with(&format!("bad.toml: `{field}`")),
            "{what}: {err}"
        );
    }
    // A parse-level mistake in the table names its line.
    let text = base
        .to_toml()
        .replace("scale = \"log\"", "scale = \"logarithmic\"");
    let err = Scenario::from_toml(&text, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("logarithmic") && err.contains("line"), "{err}");
}

#[test]
fn the_built_in_tuning_examples_load_and_start_from_the_papers_values() {
    for name in ["tune-smdc", "tune-asmdc-100hz"] {
        assert!(builtin::NAMES.contains(&name));
        let s = builtin::builtin(name).unwrap();
        let back = Scenario::from_toml(&s.to_toml(), name).unwrap();
        assert_eq!(back.to_toml(), s.to_toml());
        let p = Problem::new(&s).unwrap();
        assert!(!p.initial.is_empty(), "{name}");
    }
    let p = Problem::new(&builtin::builtin("tune-smdc").unwrap()).unwrap();
    assert_eq!(p.initial, [2.0, 5.0]);
}

#[test]
fn paths_reach_nested_tables_single_elements_and_arrays_of_tables() {
    let mut s = builtin::builtin("paper-smdc-atan").unwrap();
    let tune: Tune = toml::from_str(
        r#"
[[parameters]]
path = "dynamic.switching.eps"
low = 0.01
high = 1.0
scale = "log"
[[parameters]]
path = "dynamic.k[1]"
low = 0.5
high = 10.0
[[parameters]]
path = "disturbances[0].onset"
low = 5.0
high = 20.0
[objective]
window = "15-30s"
weights = { rms_position = 1.0 }
"#,
    )
    .unwrap();
    s.tune = Some(tune.clone());
    s.validate().unwrap();
    assert_eq!(tune.initial(&s).unwrap(), [0.05, 2.0, 10.0]);
    let t = tune.apply(&s, &[0.2, 3.5, 12.0], false).unwrap();
    assert!(t.tune.is_none());
    let text = t.to_toml();
    assert!(text.contains("eps = [0.2, 0.2]"), "{text}");
    assert!(text.contains("k = [2.0, 3.5]"), "{text}");
    assert!(text.contains("onset = 12.0"), "{text}");
    // A candidate that breaks a law's condition is refused by the law, naming the field.
    let e = tune.apply(&s, &[-0.1, 3.5, 12.0], false).unwrap_err();
    assert_eq!(e.field(), "dynamic.switching.eps[0]", "{e}");
}

#[test]
fn ctrl_c_stops_wmr_tune_after_a_generation_writes_the_best_and_exits_1() {
    use std::time::{Duration, Instant};
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("t");
    let mut child = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args([
            "tune",
            "tune-smdc",
            "--budget",
            "100000",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_secs(3));
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            child.kill().unwrap();
            panic!("wmr tune still running 120 s after SIGINT");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let o = child.wait_with_output().unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert_eq!(status.code(), Some(1), "{stdout}\n{stderr}");
    assert!(
        stdout.contains("stopped by Ctrl-C") && stdout.contains("(stopped early)"),
        "{stdout}"
    );
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let evaluations = history.lines().count() - 1;
    assert!(
        (1..100_000).contains(&evaluations),
        "{evaluations} evaluations"
    );
    assert!(out.join("tuned.toml").is_file() && out.join("report.json").is_file());
}
