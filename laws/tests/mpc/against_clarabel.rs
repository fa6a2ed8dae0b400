//! (b) On random instances and sequences, the active-set solution agrees with clarabel's
//! (tolerances 1e-10), satisfies the KKT conditions of a QP built independently in the
//! test, and infeasibility is reported exactly when clarabel reports it.

use crate::common::*;
use wmr_laws::mpc::structured::{Outcome, Solver, FEASIBILITY_TOL};

/// Agreement of the plan and the first command with clarabel's.
const AGREE: f64 = 1e-6;

#[derive(Default, Debug)]
struct Tally {
    samples: usize,
    infeasible: usize,
    with_active: usize,
    rate_active: usize,
    range_active: usize,
    warm_infeasible: usize,
    worst_diff: f64,
    worst_stat: f64,
    escalated: usize,
    unconstrained: usize,
    max_iterations: usize,
}

fn check(solver: &mut Solver, smp: &Sample, tally: &mut Tally, ctx: &str) -> [f64; 2] {
    let s = solver.settings().clone();
    let nv = 2 * s.horizon;
    // The previous plan, shifted as the solver does, against the new bounds.
    let (g, b) = reference_constraints(&s, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
    let prev_plan = solver.plan().to_vec();
    let prev_ok = solver.status().outcome == Outcome::Solved;
    let st = solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
    let (p, q) = reference_condense(&s, &smp.vr, &smp.wr, smp.e0);
    tally.samples += 1;
    tally.max_iterations = tally.max_iterations.max(st.iterations);
    // The solver's own b must be the same as the independent one.
    for (i, (a, r)) in solver.constraint_bounds().iter().zip(&b).enumerate() {
        assert!(
            (a - r).abs() <= 1e-14 * (1.0 + r.abs()),
            "{ctx}: b[{i}] {a} vs {r}"
        );
    }
    // Its rows must be the same as the independent G.
    for (i, row) in solver.constraint_rows().iter().enumerate() {
        let mut dense = vec![0.0; nv];
        for (c, v) in row.terms() {
            dense[c] += v;
        }
        assert_eq!(dense, g[i], "{ctx}: row {i}");
    }
    let cl = clarabel(&p, &q, &g, &b, 1e-10);
    match (st.outcome, cl) {
        (Outcome::Infeasible, Clarabel::Infeasible) => {
            tally.infeasible += 1;
            assert!(solver.plan().iter().all(|&u| u == 0.0), "{ctx}");
            let c = solver.offsets();
            assert_eq!(solver.command(), [c[0], c[1]], "{ctx}: feedforward");
            solver.command()
        }
        (Outcome::Solved, Clarabel::Solved(x, cst)) => {
            let u = solver.plan();
            let lambda = solver.multipliers();
            // Objective no worse than clarabel's.
            let (f, fc) = (objective(&p, &q, u), objective(&p, &q, &x));
            assert!(
                f <= fc + 1e-9 * (1.0 + fc.abs()),
                "{ctx}: f {f} > clarabel {fc}"
            );
            // KKT on the independently built QP.
            let k = kkt(&p, &q, &g, &b, u, lambda);
            let sc = dual_scale(&p, &q);
            tally.worst_stat = tally.worst_stat.max(k.stationarity / sc);
            assert!(k.stationarity <= 1e-9 * sc, "{ctx}: {k:?}");
            assert!(k.primal <= FEASIBILITY_TOL, "{ctx}: {k:?}");
            assert!(k.dual <= 1e-9 * sc, "{ctx}: {k:?}");
            assert!(k.complementarity <= 1e-9 * sc, "{ctx}: {k:?}");
            let mut diff = u
                .iter()
                .zip(&x)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let mut x = x;
            if diff > AGREE {
                // clarabel's stopping test at 1e-10 sometimes leaves the plan off by a few
                // 1e-6 (its objective then exceeds ours); tighter clarabel tolerances must
                // then converge to our plan.
                tally.escalated += 1;
                for tol in [1e-12, 1e-14] {
                    if let Clarabel::Solved(x2, _) = clarabel(&p, &q, &g, &b, tol) {
                        diff = u
                            .iter()
                            .zip(&x2)
                            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                        x = x2;
                        if diff <= AGREE {
                            break;
                        }
                    }
                }
            }
            tally.worst_diff = tally.worst_diff.max(diff);
            assert!(
                diff <= AGREE,
                "{ctx}: |U - U_clarabel| = {diff:e} ({cst:?}, {} iterations), f - f_clarabel = {:e}, {k:?}\nU  = {u:?}\nUc = {x:?}",
                st.iterations, f - fc
            );
            // First command.
            let c = solver.offsets();
            let nu_cl = [c[0] - x[0], c[1] - x[1]];
            let nu = solver.command();
            assert!((nu[0] - nu_cl[0]).abs() <= AGREE && (nu[1] - nu_cl[1]).abs() <= AGREE);
            // Primal feasibility checked in terms of the commanded velocities too.
            let lim = [s.v_range, s.w_range];
            for j in 0..s.horizon {
                for ch in 0..2 {
                    let nu = c[2 * j + ch] - u[2 * j + ch];
                    assert!(nu >= lim[ch][0] - 1e-9 && nu <= lim[ch][1] + 1e-9, "{ctx}");
                    let (prev, dt) = if j == 0 {
                        (smp.last[ch], s.control_period)
                    } else {
                        (c[2 * j - 2 + ch] - u[2 * j - 2 + ch], s.step)
                    };
                    assert!((nu - prev).abs() <= s.accel_max[ch] * dt + 1e-9, "{ctx}");
                }
            }
            let active: Vec<usize> = (0..b.len()).filter(|&i| lambda[i] > 1e-7).collect();
            if active.is_empty() {
                tally.unconstrained += 1;
            } else {
                tally.with_active += 1;
            }
            if active.iter().any(|&i| i % 4 >= 2) {
                tally.rate_active += 1;
            }
            if active.iter().any(|&i| i % 4 < 2 && i >= 4 * 2) {
                tally.range_active += 1;
            }
            if prev_ok {
                let gu = mat_vec(&g, &prev_plan_shifted(&prev_plan, solver));
                if gu.iter().zip(&b).any(|(a, b)| a > &(b + 1e-9)) {
                    tally.warm_infeasible += 1;
                }
            }
            nu
        }
        (o, Clarabel::Other(cs)) => panic!("{ctx}: clarabel {cs:?}, ours {o:?}"),
        (o, Clarabel::Infeasible) => panic!("{ctx}: clarabel infeasible, ours {o:?}"),
        (o, Clarabel::Solved(..)) => panic!("{ctx}: clarabel solved, ours {o:?}"),
    }
}

fn prev_plan_shifted(prev: &[f64], solver: &Solver) -> Vec<f64> {
    let nv = prev.len();
    let sh = 2 * solver.warm_start_shift();
    (0..nv)
        .map(|k| {
            if k + sh < nv {
                prev[k + sh]
            } else {
                prev[nv - 2 + k % 2]
            }
        })
        .collect()
}

#[test]
fn agrees_with_clarabel_on_random_sequences() {
    let mut rng = rng(2024);
    let mut tally = Tally::default();
    for case in 0..60 {
        let s = random_settings(&mut rng);
        let mut solver = Solver::new(&s).unwrap();
        let mut smp = random_sample(&mut rng, &s, 0.15);
        for step in 0..8 {
            let ctx = format!("case {case} step {step} {s:?} {smp:?}");
            let applied = check(&mut solver, &smp, &mut tally, &ctx);
            smp = next_sample(&mut rng, &s, &smp, applied, 0.3);
        }
    }
    eprintln!("{tally:?}");
    // The instance mix must exercise what it claims to.
    assert!(tally.samples >= 400);
    assert!(tally.infeasible >= 20, "{tally:?}");
    assert!(tally.with_active >= 100, "{tally:?}");
    assert!(tally.rate_active >= 50, "{tally:?}");
    assert!(tally.range_active >= 20, "{tally:?}");
    assert!(tally.warm_infeasible >= 20, "{tally:?}");
    assert!(tally.unconstrained >= 10, "{tally:?}");
}

#[test]
fn agrees_with_clarabel_on_independent_cold_instances() {
    let mut rng = rng(99);
    let mut tally = Tally::default();
    for case in 0..200 {
        let s = random_settings(&mut rng);
        let mut solver = Solver::new(&s).unwrap();
        let smp = random_sample(&mut rng, &s, 0.1);
        let ctx = format!("case {case} {s:?} {smp:?}");
        check(&mut solver, &smp, &mut tally, &ctx);
    }
    eprintln!("{tally:?}");
    assert!(
        tally.infeasible >= 5 && tally.with_active >= 50,
        "{tally:?}"
    );
}
