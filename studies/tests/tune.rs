//! Gain tuning: a known optimum found, the same result on any thread count, tuned <= initial
//! on the training draws, `wmr tune` writing a `tuned.toml` that `wmr run` accepts, and every
//! bad `[tune]` input refused naming its field.

use serde::{Deserialize, Serialize};
use std::process::Command;
use wmr_core::{
    Channels, ConfigError, KinematicController, KinematicInput, KinematicLaw, KinematicOutput,
    MonteCarlo, Scenario, Setup, Tune, Vec2, VelocityCommand,
};
use wmr_studies::builtin;
use wmr_studies::tune::{Problem, Scores, Search, Tuner};

/// An open-loop law: a constant velocity command.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct ConstantCommand {
    v: f64,
    w: f64,
}

struct Repeat(VelocityCommand);

impl KinematicController for Repeat {
    fn command(&mut self, _input: &KinematicInput) -> KinematicOutput {
        KinematicOutput {
            command: self.0,
            channels: Channels::NONE,
        }
    }
}

#[typetag::serde(name = "test_constant_command")]
impl KinematicLaw for ConstantCommand {
    fn build(&self, _setup: &Setup) -> Result<Box<dyn KinematicController>, ConfigError> {
        Ok(Box::new(Repeat(VelocityCommand {
            nu_c: Vec2::new(self.v, self.w),
            nu_c_dot: Vec2::zeros(),
        })))
    }
}

/// A unicycle driven open loop along a line reference at 0.1 m/s from its start: the
/// position error is zero exactly for `v = 0.1`, `w = 0`, and grows away from it.
const OPEN_LOOP: &str = r#"
name = "open-loop"
[sim]
t_end = 2.0
dt = 0.01
[plant]
type = "unicycle"
[reference]
type = "line"
start = [0.0, 0.0]
heading = 0.0
speed = 0.1
[kinematic]
type = "test_constant_command"
v = 0.3
w = 0.2
[dynamic]
type = "passthrough"
[montecarlo]
transient = 1.0
[tune]
runs = 2
seed = 3
budget = 300
[[tune.parameters]]
path = "kinematic.v"
low = 0.01
high = 1.0
scale = "log"
[[tune.parameters]]
path = "kinematic.w"
low = -0.5
high = 0.5
[tune.objective]
window = "all"
weights = { rms_position = 1.0 }
"#;

#[test]
fn the_known_optimum_of_an_open_loop_command_is_found() {
    let s = Scenario::from_toml(OPEN_LOOP, "open-loop.toml").unwrap();
    let problem = Problem::new(&s).unwrap();
    assert_eq!(problem.initial, [0.3, 0.2]);
    let out = Tuner::new(&problem).threads(Some(2)).run().unwrap();
    assert_eq!(out.history.len(), 300);
    let best = out.best();
    let [v, w] = best.parameters[..] else {
        panic!()
    };
    // The optimum is (0.1, 0) with objective 0 (CMA-ES gets there linearly: 0.005 after 120
    // evaluations, 4e-5 after 290); an error of 1% in v leaves an RMS error of
    // about 0.001 * rms(t) ~ 1.2 mm.
    assert!((v - 0.1).abs() < 1e-3, "v = {v}");
    assert!(w.abs() < 2e-3, "w = {w}");
    assert!(best.scores.objective < 1e-3, "{:?}", best.scores);
    assert!(best.scores.objective < out.initial().scores.objective);
}

/// The paper's ASMDC cut to 4 s with a late window, tuning two gains of two plug-ins over
/// three draws of the default uncertainty set.
fn short_asmdc(budget: u64) -> Scenario {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.t_end = 4.0;
    s.windows = vec![wmr_core::Window::new("late", 2.0, 4.0)];
    s.montecarlo = Some(MonteCarlo {
        transient: 2.0,
        threshold: 0.05,
        ..MonteCarlo::default()
    });
    let tune: Tune = toml::from_str(&format!(
        r#"
runs = 3
seed = 5
budget = {budget}
validation = {{ runs = 4, seed = 9 }}
[[parameters]]
path = "kinematic.k1"
low = -5.0
high = 30.0
[[parameters]]
path = "dynamic.beta"
low = 0.5
high = 20.0
scale = "log"
[objective]
window = "late"
aggregate = {{ quantile = 0.5 }}
weights = {{ rms_position = 1000.0, torque_tv = 0.01 }}
[[constraints]]
metric = "peak_torque"
window = "all"
max = 40.0
"#
    ))
    .unwrap();
    s.tune = Some(tune);
    s.validate().unwrap();
    s
}

#[test]
fn the_same_seed_gives_the_same_tuning_on_any_thread_count_and_never_worse_than_initial() {
    let s = short_asmdc(30);
    let problem = Problem::new(&s).unwrap();
    let one = Tuner::new(&problem).threads(Some(1)).run().unwrap();
    let two = Tuner::new(&problem).threads(Some(2)).run().unwrap();
    // Debug text: equal also where a refused candidate's scores are NaN.
    assert_eq!(format!("{:?}", one.history), format!("{:?}", two.history));
    assert_eq!(one.best, two.best);
    let (initial, best) = (one.initial(), one.best());
    assert_eq!(initial.parameters, [10.0, 5.0]);
    assert!(initial.scores.feasible(), "{:?}", initial.scores);
    assert!(best.scores.feasible());
    assert!(best.scores.objective <= initial.scores.objective);
    for e in &one.history {
        if e.scores.feasible() {
            assert!(best.scores.objective <= e.scores.objective);
        }
        // k1 <= 0 breaks backstepping's condition: the law refuses it, the candidate is
        // infeasible and never the best.
        if e.parameters[0] <= 0.0 {
            assert!(e.scores.refused.is_some() && !e.scores.feasible(), "{e:?}");
        }
    }
    // Every parameter stays within its bounds.
    assert!(one.history.iter().all(
        |e| (-5.0..=30.0).contains(&e.parameters[0]) && (0.5..=20.0).contains(&e.parameters[1])
    ));
    // Another seed, another search.
    let mut s2 = s.clone();
    s2.tune.as_mut().unwrap().seed = 6;
    let other = Tuner::new(&Problem::new(&s2).unwrap())
        .threads(Some(2))
        .run()
        .unwrap();
    assert_ne!(other.history[1].parameters, one.history[1].parameters);
}

#[test]
fn a_diverging_draw_makes_a_candidate_infeasible() {
    let mut s = short_asmdc(1);
    s.sim.max_position_error = Some(0.05);
    s.initial.x = 0.5;
    s.montecarlo.as_mut().unwrap().initial.x = wmr_core::Spread::Fixed(0.0);
    s.tune.as_mut().unwrap().parameters[0].low = 1.0;
    let problem = Problem::new(&s).unwrap();
    let scores = problem.evaluate(&[vec![10.0, 5.0]], problem.training());
    assert_eq!(scores[0].diverged, 3, "{:?}", scores[0]);
    assert!(!scores[0].feasible());
}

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

/// Every evaluation's generation, parameters and scores, bit for bit.
fn bits(history: &[wmr_studies::tune::Evaluation]) -> Vec<(u64, u64, Vec<u64>, String)> {
    history
        .iter()
        .map(|e| {
            let p = e.parameters.iter().map(|v| v.to_bits()).collect();
            (e.index, e.generation, p, e.scores.encode())
        })
        .collect()
}

#[test]
fn a_search_scored_one_candidate_at_a_time_elsewhere_gives_the_tuners_outcome() {
    // 20 evaluations of lambda = 6: the initial values, three whole generations, one cut to 1.
    let problem = Problem::new(&short_asmdc(20)).unwrap();
    let tuner = Tuner::new(&problem).threads(Some(2)).run().unwrap();
    let mut search = Search::new(&problem, None);
    assert_eq!(search.lambda(), 6);
    assert!(search.tell(vec![]).is_err(), "nothing asked yet");
    let mut sizes = Vec::new();
    while let Some(candidates) = search.ask() {
        assert_eq!(
            search.ask().as_ref(),
            Some(&candidates),
            "asked again: the same"
        );
        let e = search.tell(vec![]).unwrap_err().to_string();
        assert!(
            e.contains(&format!("0 scores for the {} candidates", candidates.len())),
            "{e}"
        );
        sizes.push(candidates.len());
        // Each candidate alone, its scores shipped as text, as a cluster worker would.
        let scores: Vec<Scores> = candidates
            .iter()
            .map(|x| {
                let s = problem.evaluate(std::slice::from_ref(x), problem.training());
                Scores::decode(&s[0].encode()).unwrap()
            })
            .collect();
        search.tell(scores).unwrap();
        assert_eq!(search.best().unwrap().index as usize, {
            let h = search.history();
            (1..h.len()).fold(0, |b, i| {
                if h[i].scores.better_than(&h[b].scores) {
                    i
                } else {
                    b
                }
            })
        });
    }
    assert_eq!(sizes, [1, 6, 6, 6, 1]);
    assert_eq!(search.ask(), None, "spent stays spent");
    let hand = search.outcome().unwrap();
    assert_eq!(bits(&hand.history), bits(&tuner.history));
    assert_eq!(
        (hand.best, hand.stopped_early, hand.lambda),
        (tuner.best, tuner.stopped_early, tuner.lambda)
    );
    assert!(!hand.stopped_early);
    // A stop after the first generation: the scenario's values and one generation.
    let mut search = Search::new(&problem, Some(3));
    assert!(
        Search::new(&problem, Some(3)).outcome().is_none(),
        "nothing told, no outcome"
    );
    for round in 0..3 {
        let Some(c) = search.ask() else { break };
        let scores = problem.evaluate(&c, problem.training());
        search.tell(scores).unwrap();
        if round == 1 {
            search.stop();
        }
    }
    let out = search.outcome().unwrap();
    assert_eq!(
        (out.history.len(), out.stopped_early, out.lambda),
        (4, true, 3)
    );
}

#[test]
fn a_stop_request_ends_the_search_after_the_generation_under_way() {
    let s = short_asmdc(50);
    let problem = Problem::new(&s).unwrap();
    let stop = std::sync::atomic::AtomicBool::new(true);
    let out = Tuner::new(&problem).stop_on(&stop).run().unwrap();
    assert!(out.stopped_early);
    assert_eq!(out.history.len(), 1, "only the scenario's own values");
    assert_eq!(out.best, 0);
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
fn a_search_over_wide_but_valid_bounds_explores_them() {
    // Spans of 2e307 (linear) and a ratio of 1e300 (log) are finite: the first generation
    // spreads over them (sigma0 = 0.25 of the unit cube), no candidate pinned to a bound.
    let text = OPEN_LOOP
        .replace("low = 0.01\nhigh = 1.0", "low = 1e-150\nhigh = 1e150")
        .replace("low = -0.5\nhigh = 0.5", "low = -1e307\nhigh = 1e307")
        .replace("budget = 300", "budget = 7");
    let s = Scenario::from_toml(&text, "wide.toml").unwrap();
    let problem = Problem::new(&s).unwrap();
    let mut search = Search::new(&problem, None);
    let first = search.ask().unwrap();
    assert_eq!(first, [vec![0.3, 0.2]]);
    search
        .tell(problem.evaluate(&first, problem.training()))
        .unwrap();
    let generation = search.ask().unwrap();
    assert!(generation.len() >= 2);
    for (k, (low, high)) in [(1e-150, 1e150), (-1e307, 1e307)].into_iter().enumerate() {
        let xs: Vec<f64> = generation.iter().map(|c| c[k]).collect();
        assert!(
            xs.iter().all(|x| x.is_finite() && *x > low && *x < high),
            "parameter {k} at a bound: {xs:?}"
        );
        let (lo, hi) = xs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        // Unit-cube coordinates 0.25 apart at least: a factor of 1e10 on the log scale, 1e305
        // on the linear one, whatever the draw (lambda = 6 normal steps of 0.25).
        let apart = if k == 0 {
            hi / lo > 1e10
        } else {
            hi - lo > 1e305
        };
        assert!(apart, "parameter {k} does not explore: {xs:?}");
    }
}

#[test]
fn a_heading_past_the_angle_limit_diverges_the_run() {
    // phi' = w = 1e6 rad/s from 0: |phi| passes 1e6 rad just after t = 1 s (dt = 0.01).
    let text = OPEN_LOOP.replace("w = 0.2", "w = 1e6");
    let text = &text[..text.find("[tune]").unwrap()];
    let s = Scenario::from_toml(text, "spin.toml").unwrap();
    let mut metrics = wmr_core::Metrics::new(&[]);
    match s.run(&mut metrics) {
        Err(wmr_core::RunError::Diverged(e @ wmr_core::SimError::Angle { t, value })) => {
            assert!((1.0..1.015).contains(&t), "t = {t}");
            assert!((1e6..1.011e6).contains(&value), "phi = {value}");
            let m = e.to_string();
            assert!(
                m.contains(&format!("heading phi = {value} rad exceeds +-1e6 rad")),
                "{m}"
            );
        }
        other => panic!("not an angle divergence: {other:?}"),
    }
}

#[test]
fn a_population_outside_its_limits_is_refused_before_the_search() {
    let s = Scenario::from_toml(OPEN_LOOP, "open-loop.toml").unwrap();
    let problem = Problem::new(&s).unwrap();
    for lambda in [0, 1, 10_001, usize::MAX] {
        let e = Tuner::new(&problem)
            .lambda(lambda)
            .run()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!(
                "a population (lambda) of {lambda}: give 2 to 10000"
            )),
            "{e}"
        );
    }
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
