//! Iteration counts on random sequences (with jumps): every solve finishes within the
//! recommended cap `4 N + 20`, and warm starts need fewer iterations than cold starts on
//! average. Run with `--nocapture` for the distribution.

use crate::common::*;
use wmr_laws::mpc::structured::{Outcome, Solver};

#[test]
fn iteration_counts_stay_within_the_recommended_cap() {
    let mut rng = rng(5);
    let (mut cold, mut warm) = (Vec::new(), Vec::new());
    for _ in 0..150 {
        let s = random_settings(&mut rng);
        let mut solver = Solver::new(&s).unwrap();
        let mut fresh = Solver::new(&s).unwrap();
        let mut smp = random_sample(&mut rng, &s, 0.0);
        for _ in 0..10 {
            let st = solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
            fresh.reset_warm_start();
            let sc = fresh.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
            assert_eq!(st.outcome, sc.outcome);
            if st.outcome == Outcome::Solved {
                warm.push((st.iterations, s.horizon));
                cold.push((sc.iterations, s.horizon));
            }
            smp = next_sample(&mut rng, &s, &smp, solver.command(), 0.3);
        }
    }
    let mut means = Vec::new();
    for (name, v) in [("cold", &cold), ("warm", &warm)] {
        let mut it: Vec<usize> = v.iter().map(|x| x.0).collect();
        it.sort();
        let mean = it.iter().sum::<usize>() as f64 / it.len() as f64;
        let ratio = v
            .iter()
            .map(|&(i, n)| i as f64 / n as f64)
            .fold(0.0, f64::max);
        eprintln!(
            "{name}: {} solves, mean {mean:.2} median {} p90 {} p99 {} max {} (max iterations/N {ratio:.2})",
            it.len(),
            it[it.len() / 2],
            it[it.len() * 9 / 10],
            it[it.len() * 99 / 100],
            it[it.len() - 1]
        );
        for &(i, n) in v.iter() {
            assert!(i <= 4 * n + 20, "{name}: {i} iterations at N = {n}");
        }
        means.push(mean);
    }
    assert!(cold.len() >= 1000);
    assert!(
        means[1] < 0.75 * means[0],
        "warm {} vs cold {}",
        means[1],
        means[0]
    );
}
