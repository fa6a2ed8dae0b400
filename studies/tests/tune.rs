//! Gain tuning, the search: a known optimum found, the same result on any thread count, tuned
//! <= initial on the training draws, an ask/tell search scored elsewhere giving the driver's
//! result, stopping, wide bounds, populations refused. (`tune_input.rs`: the `[tune]` table
//! and `wmr tune`.)

mod tuning;

use serde::{Deserialize, Serialize};
use tuning::short_asmdc;
use wmr_core::{
    Channels, ConfigError, KinematicController, KinematicInput, KinematicLaw, KinematicOutput,
    Scenario, Setup, Vec2, VelocityCommand,
};
use wmr_tuner::{Evaluation, Problem, Scores, Search, Tuner};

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

/// Every evaluation's generation, parameters and scores, bit for bit.
fn bits(history: &[Evaluation]) -> Vec<(u64, u64, Vec<u64>, String)> {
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
