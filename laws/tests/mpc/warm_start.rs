//! (c) Warm starting changes the iteration counts, not the answer.

use crate::common::*;
use wmr_laws::mpc::structured::{Outcome, Settings, Solver};

#[test]
fn warm_start_changes_iterations_not_the_answer() {
    let mut rng = rng(31337);
    let (mut it_warm, mut it_cold, mut differing, mut solved) = (0usize, 0usize, 0usize, 0usize);
    for case in 0..60 {
        let s = random_settings(&mut rng);
        let mut warm = Solver::new(&s).unwrap();
        let mut cold = Solver::new(&s).unwrap();
        let mut smp = random_sample(&mut rng, &s, 0.05);
        for step in 0..10 {
            let sw = warm.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
            cold.reset_warm_start();
            let sc = cold.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
            assert_eq!(sw.outcome, sc.outcome, "case {case} step {step}");
            if sw.outcome == Outcome::Solved {
                solved += 1;
                let d = warm
                    .plan()
                    .iter()
                    .zip(cold.plan())
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                assert!(
                    d <= 1e-9,
                    "case {case} step {step}: warm and cold differ by {d:e}"
                );
                it_warm += sw.iterations;
                it_cold += sc.iterations;
                if sw.iterations != sc.iterations {
                    differing += 1;
                }
            }
            smp = next_sample(&mut rng, &s, &smp, warm.command(), 0.1);
        }
    }
    eprintln!("solved {solved}: iterations warm {it_warm}, cold {it_cold}, differing {differing}");
    assert!(solved >= 400);
    assert!(differing >= solved / 4, "{differing} of {solved}");
    assert!(2 * it_warm < it_cold, "warm {it_warm} vs cold {it_cold}");
}

/// On a smooth sequence (1 ms samples of a slowly varying problem with constraints active)
/// the warm start usually finishes in one subproblem solve.
#[test]
fn smooth_sequence_mostly_needs_one_iteration() {
    let s = Settings {
        horizon: 10,
        accel_max: [1.0, 4.0],
        ..Settings::default()
    };
    let mut solver = Solver::new(&s).unwrap();
    let mut last = [0.3, 0.0];
    let (mut ones, mut total, mut active) = (0, 0, 0);
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        let vr: Vec<f64> = (0..10)
            .map(|j| 0.3 + 0.1 * (t + 0.1 * j as f64).sin())
            .collect();
        let wr: Vec<f64> = (0..10)
            .map(|j| 0.8 * (0.5 * (t + 0.1 * j as f64)).cos())
            .collect();
        // A slowly decaying error.
        let e0 = [0.4 * (-t).exp(), -0.3 * (-t).exp(), 0.2 * (-t).exp()];
        let st = solver.solve(e0, &vr, &wr, e0[2].cos(), last);
        assert_eq!(st.outcome, Outcome::Solved, "sample {k}");
        last = solver.command();
        total += 1;
        if st.iterations == 1 {
            ones += 1;
        }
        if solver.multipliers().iter().any(|&l| l > 1e-9) {
            active += 1;
        }
    }
    eprintln!("{ones} of {total} in one iteration, {active} with active constraints");
    assert!(
        active >= 200,
        "the sequence must exercise active constraints: {active}"
    );
    assert!(ones * 10 >= total * 9, "{ones} of {total}");
}
