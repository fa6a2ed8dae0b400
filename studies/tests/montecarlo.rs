//! Monte Carlo: determinism across thread counts, the `[montecarlo]` table of a scenario
//! file and its refusals, the summary against the per-run results, and `wmr montecarlo`.

use std::process::Command;
use wmr_core::{MonteCarlo, Scenario, Spread};
use wmr_studies::builtin;
use wmr_studies::montecarlo::{run, spec_with, Flags};
use wmr_studies::progress::Silent;

/// The paper's ASMDC scenario cut to 6 s, so a study of many runs stays quick.
fn short() -> Scenario {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.t_end = 6.0;
    s.windows.clear();
    s
}

fn spec(runs: u64, seed: u64) -> MonteCarlo {
    MonteCarlo {
        runs,
        seed,
        transient: 4.0,
        ..MonteCarlo::default()
    }
}

#[test]
fn the_same_seed_gives_the_same_results_on_any_thread_count() {
    let s = short();
    let one = run(&s, &spec(24, 9), Some(1), &Silent).unwrap();
    for threads in [2, 3] {
        let many = run(&s, &spec(24, 9), Some(threads), &Silent).unwrap();
        assert_eq!(one.runs, many.runs, "{threads} threads");
    }
    let other = run(&s, &spec(24, 10), Some(2), &Silent).unwrap();
    assert_ne!(
        one.runs[0].values, other.runs[0].values,
        "another seed, other draws"
    );
    // A run's draw does not depend on how many runs there are.
    let fewer = run(&s, &spec(5, 9), Some(2), &Silent).unwrap();
    assert_eq!(fewer.runs[..], one.runs[..5]);
}

#[test]
fn draws_follow_their_spreads() {
    let s = short();
    let mut m = spec(400, 3);
    m.parameters
        .insert("mass".into(), Spread::Uniform([0.8, 1.2]));
    m.parameters.insert("inertia".into(), Spread::Fixed(2.0));
    m.initial.x = Spread::Normal([0.1, 0.05]);
    let cols = m.columns();
    let at = |name: &str| cols.iter().position(|c| c == name).unwrap();
    let draws: Vec<Vec<f64>> = (0..m.runs).map(|i| s.draw(&m, i).unwrap().values).collect();
    let mass: Vec<f64> = draws.iter().map(|d| d[at("mass")]).collect();
    assert!(mass.iter().all(|&f| (0.8..=1.2).contains(&f)));
    let mean = mass.iter().sum::<f64>() / mass.len() as f64;
    // Uniform on [0.8, 1.2]: mean 1, standard error 0.4 / sqrt(12 * 400) ~ 0.0058.
    assert!((mean - 1.0).abs() < 0.03, "mean factor {mean}");
    assert!(draws.iter().all(|d| d[at("inertia")] == 2.0));
    let x: Vec<f64> = draws.iter().map(|d| d[at("x0")]).collect();
    let xm = x.iter().sum::<f64>() / x.len() as f64;
    let xs = (x.iter().map(|v| (v - xm).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
    assert!(
        (xm - 0.1).abs() < 0.015 && (xs - 0.05).abs() < 0.01,
        "{xm} {xs}"
    );
    // The draw is applied: the actual mass (6 kg in the paper) is scaled, the nominal not.
    let d = s.draw(&m, 0).unwrap();
    let toml = d.scenario.to_toml();
    let mass_line = format!("mass = {}", 6.0 * d.values[at("mass")]);
    assert!(toml.contains(&mass_line), "{mass_line} in\n{toml}");
    assert!(toml.contains("mass = 4.0"), "nominal mass unchanged");
    assert_eq!(d.scenario.initial.x, s.initial.x + d.values[at("x0")]);
}

#[test]
fn the_summary_agrees_with_the_runs() {
    let study = run(&short(), &spec(30, 4), None, &Silent).unwrap();
    let sum = study.summary();
    let ok = study
        .runs
        .iter()
        .filter(|r| r.diverged.is_none() && r.post.position.max < study.spec.threshold)
        .count() as u64;
    assert_eq!(sum.successes, ok);
    assert_eq!(sum.runs, 30);
    assert!(sum.ci95.0 <= sum.success_probability && sum.success_probability <= sum.ci95.1);
    let mut post: Vec<f64> = study.runs.iter().map(|r| r.post.position.max).collect();
    post.sort_by(f64::total_cmp);
    assert_eq!(sum.post_max_max, post[29]);
    assert!(sum.post_max_p05 <= sum.post_max_p50 && sum.post_max_p50 <= sum.post_max_p95);
    let mut csv = Vec::new();
    study.write_csv(&mut csv).unwrap();
    let csv = String::from_utf8(csv).unwrap();
    assert_eq!(csv.lines().count(), 31);
    assert!(csv.lines().next().unwrap().starts_with(
        "run,inertia,mass,x0,y0,phi0,amplitude,frequency,onset_shift,status,success,"
    ));
}

fn with_table(table: &str) -> Result<Scenario, String> {
    let text = short().to_toml() + "\n[montecarlo]\ntransient = 4.0\n" + table;
    Scenario::from_toml(&text, "mc.toml").map_err(|e| e.to_string())
}

#[test]
fn the_montecarlo_table_loads_round_trips_and_refuses_bad_spreads() {
    let s = with_table(
        "runs = 7\nseed = 3\n[montecarlo.parameters]\nmass = { uniform = [0.5, 1.5] }\n",
    )
    .unwrap();
    let m = s.montecarlo.clone().unwrap();
    assert_eq!((m.runs, m.seed), (7, 3));
    assert_eq!(m.parameters["mass"], Spread::Uniform([0.5, 1.5]));
    let back = Scenario::from_toml(&s.to_toml(), "back.toml").unwrap();
    assert_eq!(back.montecarlo, s.montecarlo);
    let nine = Flags {
        runs: Some(9),
        ..Flags::default()
    };
    assert_eq!(spec_with(&s, &nine).unwrap().runs, 9);

    let cases = [
        (
            "[montecarlo.parameters]\nheight = { fixed = 1.0 }\n",
            "`montecarlo.parameters.height`",
            "known: mass, inertia, wheel_radius, half_track",
        ),
        (
            "[montecarlo.parameters]\nmass = { uniform = [-0.5, 1.5] }\n",
            "`montecarlo.parameters.mass`",
            "must stay > 0",
        ),
        (
            "[montecarlo.parameters]\nmass = { normal = [1.0, 0.5] }\n",
            "`montecarlo.parameters.mass`",
            "narrow it",
        ),
        (
            "[montecarlo.parameters]\nmass = { uniform = [1.5, 0.5] }\n",
            "`montecarlo.parameters.mass`",
            "low <= high",
        ),
        (
            "[montecarlo.initial]\nx = { normal = [0.0, -1.0] }\n",
            "`montecarlo.initial.x`",
            "std >= 0",
        ),
        (
            "[montecarlo.disturbance]\nonset = { fixed = nan }\n",
            "`montecarlo.disturbance.onset`",
            "finite",
        ),
        ("runs = 0\n", "`montecarlo.runs`", ">= 1"),
        ("threshold = 0.0\n", "`montecarlo.threshold`", "> 0"),
    ];
    for (table, field, says) in cases {
        let e = with_table(table).unwrap_err();
        assert!(e.contains(field) && e.contains(says), "{table}: {e}");
    }
    let e = Scenario::from_toml(
        &(short().to_toml() + "\n[montecarlo]\ntransient = 6.0\n"),
        "mc.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`montecarlo.transient`") && e.contains("t_end = 6"),
        "{e}"
    );
    let e = with_table("[montecarlo.parameters]\nmass = { triangular = [0, 1] }\n").unwrap_err();
    assert!(
        e.contains("unknown variant `triangular`") && e.contains("`uniform`"),
        "{e}"
    );
}

#[test]
fn wmr_montecarlo_writes_its_results() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mc.toml");
    std::fs::write(
        &file,
        short().to_toml() + "\n[montecarlo]\ntransient = 4.0\nthreshold = 0.005\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args([
            "montecarlo",
            file.to_str().unwrap(),
            "--runs",
            "8",
            "--seed",
            "2",
        ])
        .args(["--threads", "2", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("8 runs (seed 2)") && stdout.contains("Clopper-Pearson"),
        "{stdout}"
    );
    assert!(
        o.stderr.is_empty(),
        "no progress bar when stderr is not a terminal"
    );
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 9);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["runs"], 8);
    assert_eq!(json["threshold"], 0.005);
    let svg = std::fs::read_to_string(out.join("histogram.svg")).unwrap();
    assert!(svg.contains("max position error (mm)") && svg.contains("success threshold"));

    let o = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(["montecarlo", "paper-asmdc", "--threads", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--threads"));
}
