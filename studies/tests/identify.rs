//! `wmr identify` through the built program: a `wmr run` trace of a robot whose parameters
//! are known -> the result folder (every file; identified.toml that `wmr montecarlo` and
//! `wmr tune` accept; estimates near the truth) and the replay of wmr's own plant next to
//! the model's simulation; the refusals, each naming what the user gave and writing nothing.

mod tuning;

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wmr_identify::{
    Diagnostics, Estimate, Identification, Log, ModelKind, Options, OutputFit, Signal,
};
use wmr_plants::{DifferentialDrive, Friction};
use wmr_report::ResultDir;
use wmr_studies::builtin;
use wmr_studies::identify::Results;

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

/// The truth as a scenario.
fn truth() -> wmr_core::Scenario {
    let mut truth = builtin::builtin("paper-asmdc").expect("a built-in");
    truth.name = "truth".into();
    truth.sim.t_end = 20.0;
    truth.disturbances.clear();
    truth.windows = vec![wmr_core::Window::new("5-20s", 5.0, 20.0)];
    truth.plant = Box::new(DifferentialDrive {
        friction: Some(FRICTION),
        ..DifferentialDrive::default()
    });
    truth
}

/// `dir/NAME/trace.csv` of `wmr run` on `scenario` (written as `dir/NAME.toml`).
fn run(scenario: &wmr_core::Scenario, dir: &Path) -> PathBuf {
    let file = dir.join(format!("{}.toml", scenario.name));
    std::fs::write(&file, scenario.to_toml()).expect("written");
    let out = dir.join(&scenario.name);
    let o = wmr(&["run", text(&file), "--out", text(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out.join("trace.csv")
}

/// `dir/truth/trace.csv` of `wmr run` on the truth, and the base scenario file
/// `dir/base.toml` (the paper's plant, cut short, with small [montecarlo] and [tune]
/// tables).
fn trace(dir: &Path) -> (PathBuf, PathBuf) {
    let base = dir.join("base.toml");
    std::fs::write(&base, tuning::short_asmdc(4).to_toml()).expect("written");
    (run(&truth(), dir), base)
}

/// The entries of `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a folder")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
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
        assert!(
            out.join(file).is_file(),
            "{file} missing from {:?}",
            listing(&out)
        );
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
        assert!(
            lo <= value && value <= hi,
            "{name}: [{lo}, {hi}] around {value}"
        );
    }
    // identified.toml is the base with the estimates: its plant's mass is the report's.
    let scenario = wmr_core::Scenario::from_file(&out.join("identified.toml")).expect("loads");
    let mass = scenario.tree()["plant"]["actual"]["mass"]
        .as_float()
        .expect("a constant mass");
    assert_eq!(
        mass,
        estimate(&report, "mass")["estimate"].as_f64().unwrap()
    );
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
    assert!(
        mc.status.success(),
        "{}",
        String::from_utf8_lossy(&mc.stderr)
    );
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
    assert!(
        tune.status.success(),
        "{}",
        String::from_utf8_lossy(&tune.stderr)
    );
}

/// `log` with seeded white Gaussian noise of standard deviation `sigma[0]` on `v` and
/// `sigma[1]` on `w`.
fn noisy(log: &Log, sigma: [f64; 2], seed: u64) -> Log {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let columns = log
        .signals()
        .map(|s| {
            let c = log.get(s).expect("held").to_vec();
            let sd = match s {
                Signal::V => sigma[0],
                Signal::W => sigma[1],
                _ => return (s, c),
            };
            let noisy = c
                .iter()
                .map(|x| {
                    let n: f64 = StandardNormal.sample(&mut rng);
                    x + sd * n
                })
                .collect::<Vec<f64>>();
            (s, noisy)
        })
        .collect();
    Log::uniform("<noisy>", 0.0, log.dt(), columns).expect("a log")
}

/// The replay of the identified scenario's own plant (`wmr_identify::replay`, wmr's
/// `derivative` under RK4) and the model's output-error simulation (`OutputFit::simulated`)
/// are two implementations of the same identified model on the same inputs. Each axis'
/// velocity dynamics `M y' = u - d y - c tanh(y / y_c)` has a right side decreasing in `y`,
/// so two solutions on the same inputs never move apart: the two may differ by where they
/// start (the replay from the measured velocity at the first fitted sample, the model from
/// its estimated initial velocity) and by rounding, never by more. On the noiseless log
/// they start together and agree to rounding (measured: 9e-16 m/s, rad/s); on a log with
/// velocity noise they differ by at most their difference at the start. The estimates are
/// within 2% of the truth on both logs.
#[test]
fn the_replayed_plant_agrees_with_the_models_simulation() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let clean = simulated(&truth(), dir.path());
    let logs = [(noisy(&clean, [0.005, 0.01], 7), false), (clean, true)];
    for (log, exact) in logs {
        let base = builtin::builtin("paper-asmdc").expect("a built-in");
        let source = log.source().to_string();
        let r = wmr_studies::identify::of_log(log, base, &Options::default()).expect("identified");
        for (name, truth) in [("mass", MASS), ("inertia", INERTIA)] {
            let e = r.identification.estimate(name).expect("estimated");
            println!(
                "{source}: {name} = {:.6e} +- {:.2e} {}",
                e.value, e.std_error, e.unit
            );
            assert!(
                (e.value - truth).abs() < 0.02 * truth,
                "{source}: {name} {}",
                e.value
            );
        }
        for fit in &r.identification.fits {
            let replayed = r
                .replayed(fit.signal)
                .expect("the plant replays every output");
            let (lo, hi) = fit
                .measured
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            let gap: Vec<f64> = replayed
                .iter()
                .zip(&fit.simulated)
                .map(|(a, b)| (a - b).abs())
                .collect();
            let worst = gap.iter().copied().fold(0.0, f64::max);
            let rounding = 1e-9 * (hi - lo);
            println!(
                "{source}: {}: replay - model at most {worst:e} (at the start {:e}), range {:e}",
                fit.signal,
                gap[0],
                hi - lo
            );
            assert!(
                worst <= gap[0] + rounding,
                "{source}: {}: {worst:e}",
                fit.signal
            );
            if exact {
                assert!(worst <= rounding, "{source}: {}: {worst:e}", fit.signal);
            }
        }
        assert!(r.identification.fits.iter().any(|f| f.signal == Signal::V));
    }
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
    assert_eq!(
        listing(dir),
        before,
        "{args:?} wrote into {}",
        dir.display()
    );
    stderr
}

/// The trace with its data line `line` (1 = the header) rewritten by `edit`, as `name`.
fn edited(trace: &Path, name: &str, line: usize, edit: impl Fn(&str) -> String) -> PathBuf {
    let original = std::fs::read_to_string(trace).expect("the trace");
    let text: Vec<String> = original
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                edit(l)
            } else {
                l.to_string()
            }
        })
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
        (vec![text(&trace), "--columns", "v=odom_v"], vec!["odom_v"]),
        (
            vec![text(&trace), "--model", "bogus"],
            vec!["--model", "bogus"],
        ),
        (
            vec![text(&trace), "--confidence", "1.5"],
            vec!["--confidence"],
        ),
        (
            vec![text(&trace), "--scenario", "no-such-scenario"],
            vec!["no-such-scenario"],
        ),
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
    assert!(
        stderr.contains("mine") && stderr.contains("--force"),
        "{stderr}"
    );
    assert_eq!(listing(&mine), ["notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "mine"
    );
}

/// The log of a `wmr run` of `truth` (in `dir`), read as `wmr identify` reads it.
fn simulated(truth: &wmr_core::Scenario, dir: &Path) -> Log {
    Log::read(&run(truth, dir), &Default::default()).expect("the trace reads")
}

/// An estimate of `name` written to the plant's nominal and actual fields.
fn exact(name: &str, unit: &str, value: f64) -> Estimate {
    Estimate {
        name: name.into(),
        unit: unit.into(),
        value,
        std_error: 0.01 * value,
        interval: [0.98 * value, 1.02 * value],
        fields: vec![
            format!("plant.nominal.{name}"),
            format!("plant.actual.{name}"),
        ],
        montecarlo: Some(name.into()),
    }
}

/// Every `data-pointer` of the page with the `data-value` next to it.
fn page_numbers(page: &str) -> Vec<(String, String)> {
    let attr = |cell: &str, name: &str| {
        let key = format!("{name}=\"");
        cell.find(&key).map(|i| {
            let rest = &cell[i + key.len()..];
            rest[..rest.find('"').expect("a closed attribute")].to_string()
        })
    };
    page.split("<td ")
        .skip(1)
        .filter_map(|cell| {
            let cell = &cell[..cell.find('>').expect("a closed tag")];
            Some((attr(cell, "data-pointer")?, attr(cell, "data-value")?))
        })
        .collect()
}

/// The folder of an identification made by hand (the estimators aside) on a log simulated
/// in the library (the readers aside): every file is there, identified.toml holds the
/// estimates and their uncertainty set, every number of the page is report.json's at its
/// pointer, and the replay at the fit's times retraces the simulated log (the identified
/// scenario is the truth: the paper's plant, m = 6, I = 5, without the disturbance).
#[test]
fn the_folder_of_a_hand_made_identification_is_complete() {
    let mut truth = builtin::builtin("paper-asmdc").expect("a built-in");
    truth.sim.t_end = 5.0;
    truth.disturbances.clear();
    truth.windows = vec![wmr_core::Window::new("1-5s", 1.0, 5.0)];
    let dir = tempfile::tempdir().expect("a temporary folder");
    let log = simulated(&truth, dir.path());
    let from = 1000;
    let time: Vec<f64> = (from..log.len()).map(|k| log.time(k)).collect();
    let fit = |s: Signal| {
        let measured = log.get(s).expect("logged")[from..].to_vec();
        let simulated: Vec<f64> = measured.iter().map(|m| m + 1e-4).collect();
        OutputFit {
            signal: s,
            measured,
            simulated,
            residual_rms: 1e-4,
        }
    };
    let identification = Identification {
        model: ModelKind::Rigid,
        source: "<simulated>".into(),
        estimates: vec![
            exact("mass", "kg", MASS),
            exact("inertia", "kg m^2", INERTIA),
        ],
        time,
        fits: vec![fit(Signal::V), fit(Signal::W)],
        diagnostics: Diagnostics {
            samples: log.len(),
            samples_used: log.len() - from,
            dt: log.dt(),
            condition_number: 12.5,
            excitation: vec![("mass".into(), 0.3), ("inertia".into(), 0.1)],
            method: "by hand".into(),
            iterations: 0,
            bandwidth: 10,
        },
        confidence: 0.95,
        not_estimated: vec![("viscous_v".into(), "the plant has no friction".into())],
    };
    let base = builtin::builtin("paper-asmdc").expect("a built-in");
    let r = Results::new(log, base, identification).expect("the estimates fit the base");
    for s in [Signal::V, Signal::W] {
        let (a, b) = (
            r.replayed(s).expect("replayed"),
            r.log.get(s).expect("logged"),
        );
        assert_eq!(a.len(), b.len() - from);
        let worst = a
            .iter()
            .zip(&b[from..])
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-9,
            "{s}: the replay departs from the run by {worst:e}"
        );
    }
    let out = dir.path().join("out");
    let folder = ResultDir::options("test").begin(&out).expect("begun");
    wmr_studies::identify::write(&folder, &r).expect("written");
    wmr_studies::identify::page(&folder, &r, std::time::Instant::now()).expect("the page");
    folder.commit().expect("committed");
    let written = listing(&out);
    for file in [
        "fit.svg",
        "identified.toml",
        "index.html",
        "report.json",
        "residuals.svg",
    ] {
        assert!(
            written.iter().any(|f| f == file),
            "{file} missing from {written:?}"
        );
    }
    let scenario = wmr_core::Scenario::from_file(&out.join("identified.toml")).expect("loads");
    let tree = scenario.tree();
    assert_eq!(tree["plant"]["actual"]["inertia"].as_float(), Some(INERTIA));
    assert_eq!(tree["plant"]["nominal"]["mass"].as_float(), Some(MASS));
    let set = &tree["montecarlo"]["parameters"]["mass"]["uniform"];
    let factor = |i: usize| set[i].as_float().expect("a factor");
    assert!(
        (factor(0) - 0.98).abs() < 1e-12 && (factor(1) - 1.02).abs() < 1e-12,
        "{set}"
    );
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let page = std::fs::read_to_string(out.join("index.html")).expect("index.html");
    let numbers = page_numbers(&page);
    assert!(numbers.len() >= 20, "{} numbers on the page", numbers.len());
    for (pointer, value) in numbers {
        let json = report
            .pointer(&pointer)
            .unwrap_or_else(|| panic!("no {pointer}"));
        let json = json.as_f64().unwrap_or_else(|| panic!("{pointer}: {json}"));
        assert_eq!(value.parse::<f64>().unwrap(), json, "{pointer}");
    }
    for svg in ["fit.svg", "residuals.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).expect("a figure");
        assert!(
            text.starts_with("<svg") && text.ends_with("</svg>"),
            "{svg}"
        );
    }
}
