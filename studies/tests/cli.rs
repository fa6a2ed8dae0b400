//! The `wmr` and `paper` programs, run as a user runs them.

use std::path::Path;
use std::process::{Command, Output};

fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .output()
        .expect("runs wmr")
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

#[test]
fn run_writes_the_trace_and_metrics_of_a_built_in() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("asmdc");
    let o = wmr(&["run", "paper-asmdc", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x,y,phi,xr,yr,phir,e1,e2,e3,v,w,vc,wc,tau_r,tau_l,s1,s2,gamma1,gamma2,L1"
    );
    assert_eq!(lines.count(), 30_001);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "complete");
    let names: Vec<&str> = json["windows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["all", "5-10s", "15-30s"]);
    let summary = text(&o.stdout);
    assert!(
        summary.contains("paper-asmdc: 30001 samples, complete"),
        "{summary}"
    );
}

#[test]
fn show_prints_toml_that_run_accepts_back_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["paper-smdc", "paper-smdc-atan", "paper-asmdc"] {
        let shown = wmr(&["show", name]);
        assert!(shown.status.success());
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, &shown.stdout).unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        assert!(wmr(&["run", name, "--out", a.to_str().unwrap()])
            .status
            .success());
        let o = wmr(&["run", file.to_str().unwrap(), "--out", b.to_str().unwrap()]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let read = |d: &Path| std::fs::read(d.join("trace.csv")).unwrap();
        assert!(
            read(&a) == read(&b),
            "{name}: the shown file runs to the same trace"
        );
    }
}

#[test]
fn list_names_every_plug_in_with_defaults_and_the_built_ins() {
    let o = wmr(&["list"]);
    assert!(o.status.success());
    let s = text(&o.stdout);
    for tag in [
        "differential_drive",
        "unicycle",
        "sinusoid",
        "line",
        "circle",
        "lemniscate",
        "backstepping",
        "smdc",
        "asmdc",
        "passthrough",
        "harmonic",
    ] {
        assert!(
            s.contains(&format!("type = \"{tag}\"")),
            "missing {tag}:\n{s}"
        );
    }
    assert!(
        s.contains("k2 = 25.0") && s.contains("rho = [50.0, 50.0]"),
        "defaults are shown:\n{s}"
    );
    assert!(s.contains("paper-smdc-atan"));
}

#[test]
fn bad_input_is_refused_with_status_2_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    let good = text(&wmr(&["show", "paper-asmdc"]).stdout);
    std::fs::write(&file, good.replace("type = \"asmdc\"", "type = \"asmcd\"")).unwrap();
    let out = dir.path().join("never");
    let o = wmr(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("line") && err.contains("`asmdc`"),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written for refused input");
    let o = wmr(&["run", "paper-asmd"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("the built-ins are `paper-smdc`"));
    let o = wmr(&["run", dir.path().join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("cannot read"));
}

#[test]
fn a_diverging_run_exits_1_and_keeps_its_trace_marked_diverged() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("runaway.toml");
    let good = text(&wmr(&["show", "paper-smdc"]).stdout);
    let bad = good
        .replace("max_position_error = 2.0", "max_position_error = 1.0")
        .replace("bias = [0.0, 0.0]", "bias = [40.0, 0.0]");
    std::fs::write(&file, bad).unwrap();
    let out = dir.path().join("o");
    let o = wmr(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("diverged at t ="),
        "{}",
        text(&o.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(json["status"], "diverged");
    assert!(json["error"]
        .as_str()
        .unwrap()
        .contains("max_position_error"));
    let rows = std::fs::read_to_string(out.join("trace.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert!(
        rows > 10_000 && rows < 30_001,
        "trace kept up to the stop: {rows} rows"
    );
}

#[test]
fn the_paper_study_writes_its_figures_and_passes_its_claims() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_paper"))
        .args(["--out", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}\n{}", text(&o.stderr));
    assert_eq!(stdout.matches("[pass]").count(), 4, "{stdout}");
    for f in [
        "fig3a_xy",
        "fig3b_errors",
        "fig3c_torques",
        "fig3d_v",
        "fig3d_w",
        "fig4a_xy",
        "fig4b_errors",
        "fig4c_torques",
        "fig4d_v",
        "fig4d_w",
        "fig4e_gamma",
    ] {
        let svg = std::fs::read_to_string(dir.path().join(format!("{f}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && (svg.contains("t (s)") || svg.contains("x (m)")),
            "{f} has labelled axes"
        );
    }
    assert!(
        std::fs::read_to_string(dir.path().join("fig4c_torques.svg"))
            .unwrap()
            .contains("disturbance on (t = 10 s)")
    );
    assert!(dir.path().join("paper-asmdc/trace.csv").exists());
}
