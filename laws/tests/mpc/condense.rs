//! (a) The O(N^2) condensing equals a dense reference built by stepping the model.

use crate::common::*;
use rand::RngExt;
use wmr_laws::mpc::structured::condense::Condenser;
use wmr_laws::mpc::structured::{Settings, Solver};

fn rel_err_mat(p: &[f64], r: &[Vec<f64>]) -> f64 {
    let nv = r.len();
    let scale = r.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut err: f64 = 0.0;
    for i in 0..nv {
        for k in 0..nv {
            err = err.max((p[i * nv + k] - r[i][k]).abs());
        }
    }
    err / scale
}

fn rel_err_vec(q: &[f64], r: &[f64]) -> f64 {
    let scale = inf_norm(r).max(1e-300);
    q.iter()
        .zip(r)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / scale
}

#[test]
fn condensing_matches_the_dense_reference() {
    let mut rng = rng(0xC0DE);
    let mut checked = 0;
    for &n in &[1usize, 2, 3, 5, 10, 20, 40] {
        for _ in 0..12 {
            let mut s = random_settings(&mut rng);
            s.horizon = n;
            let (vr, wr) = random_reference(&mut rng, &s);
            let e0 = [
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.6..0.6),
            ];
            let mut c = Condenser::new(n, s.step, s.q, s.r);
            c.condense(e0, &vr, &wr);
            let (p, q) = reference_condense(&s, &vr, &wr, e0);
            let ep = rel_err_mat(c.p(), &p);
            let eq = rel_err_vec(c.q(), &q);
            assert!(ep <= 1e-12, "N = {n}: P relative error {ep:e}");
            assert!(eq <= 1e-12, "N = {n}: q relative error {eq:e}");
            // Exactly symmetric.
            let nv = 2 * n;
            for i in 0..nv {
                for k in 0..nv {
                    assert_eq!(c.p()[i * nv + k], c.p()[k * nv + i]);
                }
            }
            // The free response is the model stepped with U = 0.
            let free = simulate(s.step, &vr, &wr, e0, &vec![0.0; nv]);
            for (a, b) in c.free_response().iter().zip(&free) {
                for r in 0..3 {
                    assert!((a[r] - b[r]).abs() <= 1e-14 * (1.0 + b[r].abs()));
                }
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 84);
}

/// The QP cost is the stage cost up to the constant J(0): 1/2 U'PU + q'U = J(U) - J(0),
/// checked through the solver's accessors (this fixes the scaling of P and q).
#[test]
fn condensed_cost_equals_the_stage_sum_up_to_a_constant() {
    let mut rng = rng(7);
    for _ in 0..50 {
        let s = random_settings(&mut rng);
        let smp = random_sample(&mut rng, &s, 0.0);
        let mut solver = Solver::new(&s).unwrap();
        solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
        let (p, q) = (solver.hessian(), solver.linear_term());
        let nv = 2 * s.horizon;
        let pm: Vec<Vec<f64>> = (0..nv).map(|i| p[i * nv..(i + 1) * nv].to_vec()).collect();
        let j0 = stage_cost(&s, &smp.vr, &smp.wr, smp.e0, &vec![0.0; nv]);
        let u: Vec<f64> = (0..nv).map(|_| rng.random_range(-1.0..1.0)).collect();
        let lhs = objective(&pm, q, &u);
        let rhs = stage_cost(&s, &smp.vr, &smp.wr, smp.e0, &u) - j0;
        assert!(
            (lhs - rhs).abs() <= 1e-11 * (1.0 + rhs.abs() + j0),
            "{lhs} vs {rhs}"
        );
    }
}

/// The reference itself: a unit input at stage i moves e_{i+1} by B's column.
#[test]
fn reference_gamma_sanity() {
    let s = Settings {
        horizon: 3,
        ..Settings::default()
    };
    let (vr, wr) = (vec![0.3; 3], vec![0.5; 3]);
    let (p, q) = reference_condense(&s, &vr, &wr, [0.0; 3]);
    assert!(q.iter().all(|&v| v == 0.0));
    // Last stage's input only affects e_N: P's last block is 2 (B'QB + R).
    let t = s.step;
    assert!((p[4][4] - 2.0 * (t * t * s.q[0] + s.r[0])).abs() < 1e-15);
    assert!((p[5][5] - 2.0 * (t * t * s.q[2] + s.r[1])).abs() < 1e-15);
}
