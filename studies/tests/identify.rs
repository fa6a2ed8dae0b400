//! `wmr identify` through the built program: a `wmr run` trace of a robot whose parameters
//! are known -> the result folder (every file; identified.toml that `wmr montecarlo` and
//! `wmr tune` accept; estimates near the truth) and the replay of wmr's own plant next to
//! the model's simulation; the refusals, each naming what the user gave and writing nothing.

mod tuning;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wmr_identify::log::ColumnMap;
use wmr_identify::{Options, Signal};
use wmr_plants::{DifferentialDrive, Friction};
use wmr_studies::builtin;

/// The truth: the paper's robot (m = 6 kg, I = 5 kg m^2, r = 0.03 m, b = 0.15 m) with
/// viscous and Coulomb friction, tracking the paper's path under ASMDC for 20 s without the
/// paper's disturbance (a log records the inputs, not what pushed the robot).
const MASS: f64 = 6.0;
const INERTIA: f64 = 5.0;
const FRICTION: Friction = Friction {
    viscous_v: 1.5,
    viscous_w: 0.2,
    coulomb_v: 0.6,
    coulomb_w: 0.05,
    coulomb_speed_v: 0.01,
    coulomb_speed_w: 0.05,
};

fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .output()
        .expect("the program runs")
}

fn text(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// `dir/truth/trace.csv` of `wmr run` on the truth, and the base scenario file
/// `dir/base.toml` (the paper's plant, cut short, with small [montecarlo] and [tune]
/// tables).
fn trace(dir: &Path) -> (PathBuf, PathBuf) {
    let mut truth = builtin::builtin("paper-asmdc").expect("a built-in");
    truth.name = "truth".into();
    truth.sim.t_end = 20.0;
    truth.disturbances.clear();
    truth.plant = Box::new(DifferentialDrive {
        friction: Some(FRICTION),
        ..DifferentialDrive::default()
    });
    let file = dir.join("truth.toml");
    std::fs::write(&file, truth.to_toml()).expect("written");
    let out = dir.join("truth");
    let o = wmr(&["run", text(&file), "--out", text(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let base = dir.join("base.toml");
    std::fs::write(&base, tuning::short_asmdc(4).to_toml()).expect("written");
    (out.join("trace.csv"), base)
}

/// The entries of `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a folder")
        .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn estimate<'a>(report: &'a Value, name: &str) -> &'a Value {
    report["parameters"]
        .as_array()
        .expect("parameters")
        .iter()
        .find(|p| p["name"] == name)
        .unwrap_or_else(|| panic!("no estimate of {name} in {report}"))
}

#[test]
fn a_wmr_trace_becomes_a_scenario_that_montecarlo_and_tune_accept() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (trace, base) = trace(dir.path());
    let out = dir.path().join("identified");
    let o = wmr(&[
        "identify",
        text(&trace),
        "--scenario",
        text(&base),
        "--out",
        text(&out),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("next: wmr montecarlo"), "{stdout}");
    for file in [
        "identified.toml",
        "report.json",
        "fit.svg",
        "residuals.svg",
        "index.html",
    ] {
        assert!(out.join(file).is_file(), "{file} missing from {:?}", listing(&out));
    }
    let report: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("report.json")).expect("report.json"),
    )
    .expect("JSON");
    assert_eq!(report["model"], "rigid");
    for (name, truth) in [("mass", MASS), ("inertia", INERTIA)] {
        let e = estimate(&report, name);
        let value = e["estimate"].as_f64().expect("a number");
        assert!(
            (value - truth).abs() < 0.02 * truth,
            "{name}: {value} against the truth {truth}"
        );
        let [lo, hi] = [0, 1].map(|i| e["interval"][i].as_f64().expect("a number"));
        assert!(lo <= value && value <= hi, "{name}: [{lo}, {hi}] around {value}");
    }
    // identified.toml is the base with the estimates: its plant's mass is the report's.
    let scenario = wmr_core::Scenario::from_file(&out.join("identified.toml")).expect("loads");
    let mass = scenario.tree()["plant"]["actual"]["mass"]
        .as_float()
        .expect("a constant mass");
    assert_eq!(mass, estimate(&report, "mass")["estimate"].as_f64().unwrap());
    // The page shows the estimate with the exact value of report.json.
    let page = std::fs::read_to_string(out.join("index.html")).expect("index.html");
    assert!(page.contains("data-pointer=\"/parameters/0/estimate\""));
    assert!(page.contains(&format!("wmr tune {}", text(&out.join("identified.toml")))));
    let identified = out.join("identified.toml");
    let mc = wmr(&[
        "montecarlo",
        text(&identified),
        "--runs",
        "2",
        "--quiet",
        "--out",
        text(&dir.path().join("mc")),
    ]);
    assert!(mc.status.success(), "{}", String::from_utf8_lossy(&mc.stderr));
    let tune = wmr(&[
        "tune",
        text(&identified),
        "--budget",
        "4",
        "--threads",
        "2",
        "--quiet",
        "--out",
        text(&dir.path().join("tune")),
    ]);
    assert!(tune.status.success(), "{}", String::from_utf8_lossy(&tune.stderr));
}

/// The replay of the identified scenario's own plant (`wmr_identify::replay`, wmr's
/// `derivative` under RK4) and the model's output-error simulation (`OutputFit::simulated`)
/// are two implementations of the same identified model on the same inputs: on the truth's
/// log they agree to within a small fraction of the signal's range.
#[test]
fn the_replayed_plant_agrees_with_the_models_simulation() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (trace, _) = trace(dir.path());
    let base = builtin::builtin("paper-asmdc").expect("a built-in");
    let r = wmr_studies::identify::run(&trace, &ColumnMap::default(), base, &Options::default())
        .expect("identified");
    for fit in &r.identification.fits {
        let replayed = r.replayed(fit.signal).expect("the plant replays every fitted output");
        let (lo, hi) = fit
            .measured
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let worst = replayed
            .iter()
            .zip(&fit.simulated)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-3 * (hi - lo),
            "{}: replay and model differ by {worst:e} over a range {:e}",
            fit.signal,
            hi - lo
        );
    }
    assert!(r.identification.fits.iter().any(|f| f.signal == Signal::V));
}

/// Runs `wmr identify` with `args` in `dir`, whose listing must not change; returns stderr
/// after checking the refusal's exit status (2).
fn refused(dir: &Path, args: &[&str]) -> String {
    let before = listing(dir);
    let mut all = vec!["identify"];
    all.extend_from_slice(args);
    let o = wmr(&all);
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(listing(dir), before, "{args:?} wrote into {}", dir.display());
    stderr
}

/// The trace with its data line `line` (1 = the header) rewritten by `edit`, as `name`.
fn edited(trace: &Path, name: &str, line: usize, edit: impl Fn(&str) -> String) -> PathBuf {
    let original = std::fs::read_to_string(trace).expect("the trace");
    let text: Vec<String> = original
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { edit(l) } else { l.to_string() })
        .collect();
    let file = trace.with_file_name(name);
    std::fs::write(&file, text.join("\n") + "\n").expect("written");
    file
}

#[test]
fn refusals_name_what_the_user_gave_and_write_nothing() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let (trace, _) = trace(dir.path());
    let folder = trace.parent().expect("the run's folder").to_path_buf();
    let out = dir.path().join("out");
    let out = text(&out);
    let header: Vec<String> = std::fs::read_to_string(&trace)
        .expect("the trace")
        .lines()
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let column = |name: &str| header.iter().position(|c| c == name).expect("a column");
    let (v, t) = (column("v"), column("t"));
    let nan = edited(&trace, "nan.csv", 6, |l| {
        let mut cells: Vec<&str> = l.split(',').collect();
        cells[v] = "NaN";
        cells.join(",")
    });
    let backwards = edited(&trace, "backwards.csv", 8, |l| {
        let mut cells: Vec<&str> = l.split(',').collect();
        cells[t] = "0";
        cells.join(",")
    });
    let absent = folder.join("absent.csv");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec![text(&absent)], vec!["absent.csv"]),
        (vec![text(&nan)], vec!["nan.csv", "`v`", "row"]),
        (vec![text(&backwards)], vec!["backwards.csv", "row", "time"]),
        (
            vec![text(&trace), "--columns", "v=odom_v"],
            vec!["odom_v"],
        ),
        (vec![text(&trace), "--model", "bogus"], vec!["--model", "bogus"]),
        (vec![text(&trace), "--confidence", "1.5"], vec!["--confidence"]),
        (vec![text(&trace), "--scenario", "no-such-scenario"], vec!["no-such-scenario"]),
    ];
    for (args, named) in cases {
        let mut args = args.clone();
        args.extend(["--out", out]);
        let stderr = refused(dir.path(), &args);
        for n in named {
            assert!(stderr.contains(n), "{args:?}: `{n}` not in {stderr}");
        }
        assert!(!Path::new(out).exists());
    }
    // A folder of the user's is not replaced without --force, and is left as it was.
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).expect("a folder");
    std::fs::write(mine.join("notes.txt"), "mine").expect("written");
    let stderr = refused(dir.path(), &[text(&trace), "--out", text(&mine)]);
    assert!(stderr.contains("mine") && stderr.contains("--force"), "{stderr}");
    assert_eq!(listing(&mine), ["notes.txt"]);
    assert_eq!(std::fs::read_to_string(mine.join("notes.txt")).unwrap(), "mine");
}
