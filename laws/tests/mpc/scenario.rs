//! The bench scenarios (the paper's sinusoid, small and large initial error) solved by the
//! kernel in closed loop agree with clarabel and satisfy the KKT conditions.

use crate::common::scenario::scenario;
use crate::common::*;
use wmr_laws::mpc::structured::{Outcome, Settings, Solver, FEASIBILITY_TOL};

#[test]
fn bench_scenarios_agree_with_clarabel() {
    for offset in [[-0.05, 0.05, 0.1], [-0.3, 0.3, 0.6]] {
        for n in [10usize, 20] {
            let s = Settings {
                horizon: n,
                max_iterations: 4 * n + 20,
                ..Settings::default()
            };
            let samples = scenario(&s, offset);
            let mut solver = Solver::new(&s).unwrap();
            let (mut checked, mut active, mut escalated, mut worst) = (0, 0, 0, 0.0f64);
            for (k, smp) in samples.iter().enumerate() {
                let st = solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
                assert_eq!(st.outcome, Outcome::Solved);
                let lambda = solver.multipliers();
                let is_active = lambda.iter().any(|&l| l > 1e-9);
                // Every third sample with active constraints and every 100th other one.
                if !((is_active && k % 3 == 0) || k % 100 == 0) {
                    continue;
                }
                checked += 1;
                active += is_active as usize;
                let (p, q) = reference_condense(&s, &smp.vr, &smp.wr, smp.e0);
                let (g, b) = reference_constraints(&s, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
                let u = solver.plan();
                let kk = kkt(&p, &q, &g, &b, u, lambda);
                let sc = dual_scale(&p, &q);
                assert!(
                    kk.stationarity <= 1e-9 * sc && kk.primal <= FEASIBILITY_TOL,
                    "{kk:?}"
                );
                assert!(
                    kk.dual <= 1e-9 * sc && kk.complementarity <= 1e-9 * sc,
                    "{kk:?}"
                );
                let mut diff = f64::INFINITY;
                for (i, tol) in [1e-10, 1e-12, 1e-14].into_iter().enumerate() {
                    if let Clarabel::Solved(x, _) = clarabel(&p, &q, &g, &b, tol) {
                        diff = u
                            .iter()
                            .zip(&x)
                            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                        if diff <= 1e-6 {
                            escalated += (i > 0) as usize;
                            break;
                        }
                        assert!(objective(&p, &q, u) <= objective(&p, &q, &x) + 1e-12);
                    }
                }
                worst = worst.max(diff);
                assert!(diff <= 1e-6, "offset {offset:?} N {n} sample {k}: {diff:e}");
            }
            eprintln!("offset {offset:?} N {n}: {checked} checked, {active} active, {escalated} needed tighter clarabel tolerances, worst {worst:.1e}");
            assert!(active >= 10);
        }
    }
}
