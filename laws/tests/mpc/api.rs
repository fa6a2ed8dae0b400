//! The public API's contracts: settings validation, invalid input, the iteration cap,
//! infeasibility, the command and its rate, the warm-start shift.

use crate::common::*;
use wmr_laws::mpc::structured::{constraint_rows, Outcome, Settings, Solver, FEASIBILITY_TOL};

#[test]
fn settings_are_validated() {
    assert!(Solver::new(&Settings::default()).is_ok());
    let bad = [
        (
            "horizon",
            Settings {
                horizon: 0,
                ..Default::default()
            },
        ),
        (
            "step",
            Settings {
                step: 0.0,
                ..Default::default()
            },
        ),
        (
            "control_period",
            Settings {
                control_period: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "q",
            Settings {
                q: [1.0, -1.0, 0.0],
                ..Default::default()
            },
        ),
        (
            "r",
            Settings {
                r: [0.1, 0.0],
                ..Default::default()
            },
        ),
        (
            "v_range",
            Settings {
                v_range: [1.0, 1.0],
                ..Default::default()
            },
        ),
        (
            "w_range",
            Settings {
                w_range: [0.0, f64::INFINITY],
                ..Default::default()
            },
        ),
        (
            "accel_max",
            Settings {
                accel_max: [1.0, -1.0],
                ..Default::default()
            },
        ),
        (
            "max_iterations",
            Settings {
                max_iterations: 0,
                ..Default::default()
            },
        ),
    ];
    for (field, s) in bad {
        assert_eq!(Solver::new(&s).unwrap_err().field, field);
    }
}

#[test]
fn invalid_input_is_reported() {
    let mut solver = Solver::new(&Settings::default()).unwrap();
    let v = vec![0.3; 10];
    let w = vec![0.1; 10];
    let ok = solver.solve([0.1, 0.0, 0.0], &v, &w, 1.0, [0.3, 0.1]);
    assert_eq!(ok.outcome, Outcome::Solved);
    let plan = solver.plan().to_vec();
    for st in [
        solver.solve([0.1, 0.0, 0.0], &v[..9], &w, 1.0, [0.3, 0.1]),
        solver.solve([0.1, 0.0, 0.0], &v, &w, f64::NAN, [0.3, 0.1]),
        solver.solve([0.1, 0.0, 0.0], &v, &w, 1.0, [f64::INFINITY, 0.1]),
    ] {
        assert_eq!(st.outcome, Outcome::InvalidInput);
        assert!(solver.plan().iter().all(|&u| u == 0.0));
    }
    // The warm start survived: the same problem again takes one iteration.
    let again = solver.solve([0.1, 0.0, 0.0], &v, &w, 1.0, [0.3, 0.1]);
    assert_eq!((again.outcome, again.iterations), (Outcome::Solved, 1));
    assert_eq!(solver.plan(), &plan[..]);
}

#[test]
fn infeasible_is_reported_and_falls_back_to_the_feedforward() {
    let s = Settings::default();
    let mut solver = Solver::new(&s).unwrap();
    let v = vec![0.3; 10];
    let w = vec![0.1; 10];
    // |v_0 - last| <= 5 * 1e-3 cannot meet v <= 1 from last = 1.1.
    let st = solver.solve([0.1, 0.0, 0.0], &v, &w, 1.0, [1.1, 0.1]);
    assert_eq!(
        st,
        wmr_laws::mpc::structured::Status {
            outcome: Outcome::Infeasible,
            iterations: 0
        }
    );
    assert_eq!(solver.command(), [0.3, 0.1]);
    assert!(solver.plan().iter().all(|&u| u == 0.0));
    // Just within reach: feasible, and the command moves by at most accel_max h.
    let st = solver.solve([0.1, 0.0, 0.0], &v, &w, 1.0, [1.0049, 0.1]);
    assert_eq!(st.outcome, Outcome::Solved);
    let nu = solver.command();
    assert!(nu[0] <= 1.0 + FEASIBILITY_TOL && nu[0] >= 1.0049 - 0.005 - FEASIBILITY_TOL);
}

#[test]
fn iteration_cap_returns_a_feasible_iterate_no_worse_than_the_start() {
    let mut rng = rng(4);
    let mut capped = 0;
    for _ in 0..200 {
        let mut s = random_settings(&mut rng);
        s.max_iterations = 1 + (capped % 3);
        let smp = random_sample(&mut rng, &s, 0.0);
        let mut solver = Solver::new(&s).unwrap();
        let st = solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
        let (g, b) = reference_constraints(&s, &smp.vr, &smp.wr, smp.cos_e3, smp.last);
        if st.outcome != Outcome::IterationCap {
            continue;
        }
        capped += 1;
        assert!(st.iterations <= s.max_iterations);
        let u = solver.plan();
        let gu = mat_vec(&g, u);
        for (i, (a, bi)) in gu.iter().zip(&b).enumerate() {
            assert!(*a <= bi + FEASIBILITY_TOL, "row {i}: {a} > {bi}");
        }
        // The objective is at most that of the (feasible) clamped cold start... and no
        // lower than the optimum.
        let mut full = s.clone();
        full.max_iterations = 500;
        let mut opt = Solver::new(&full).unwrap();
        assert_eq!(
            opt.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last)
                .outcome,
            Outcome::Solved
        );
        assert!(solver.objective() >= opt.objective() - 1e-9);
        assert!(solver.multipliers().iter().all(|&l| l == 0.0));
    }
    assert!(capped >= 20, "{capped}");
}

#[test]
fn command_and_rate_follow_the_plan() {
    let s = Settings::default();
    let mut solver = Solver::new(&s).unwrap();
    let v: Vec<f64> = (0..10).map(|j| 0.3 + 0.01 * j as f64).collect();
    let w = vec![0.2; 10];
    let c3 = 0.1f64.cos();
    solver.solve([0.05, 0.02, 0.1], &v, &w, c3, [0.3, 0.2]);
    let u = solver.plan();
    let nu0 = [v[0] * c3 - u[0], w[0] - u[1]];
    let nu1 = [v[1] * c3 - u[2], w[1] - u[3]];
    assert_eq!(solver.command(), nu0);
    let rate = solver.command_rate().unwrap();
    for ch in 0..2 {
        assert!((rate[ch] - (nu1[ch] - nu0[ch]) / s.step).abs() < 1e-12);
    }
    let mut one = Solver::new(&Settings { horizon: 1, ..s }).unwrap();
    assert_eq!(
        one.solve([0.05, 0.02, 0.1], &v[..1], &w[..1], c3, [0.3, 0.2])
            .outcome,
        Outcome::Solved
    );
    assert_eq!(one.command_rate(), None);
}

#[test]
fn warm_start_shift_is_round_h_over_t() {
    for (h, t, n, shift) in [
        (1e-3, 0.1, 10, 0),
        (0.049, 0.1, 10, 0),
        (0.05, 0.1, 10, 1),
        (0.1, 0.1, 10, 1),
        (0.25, 0.1, 10, 3),
        (5.0, 0.1, 10, 10),
    ] {
        let s = Settings {
            control_period: h,
            step: t,
            horizon: n,
            ..Settings::default()
        };
        assert_eq!(
            Solver::new(&s).unwrap().warm_start_shift(),
            shift,
            "h {h} T {t}"
        );
    }
}

/// With h = T the solve comes a whole stage later: the shifted plan is the right warm start,
/// and on an unconstrained, exactly repeating problem it is optimal at once.
#[test]
fn shifted_warm_start_at_h_equal_t() {
    let s = Settings {
        control_period: 0.1,
        ..Settings::default()
    };
    let mut solver = Solver::new(&s).unwrap();
    let v = vec![0.3; 10];
    let w = vec![0.0; 10];
    let mut last = [0.3, 0.0];
    let mut e0 = [0.02, 0.0, 0.0];
    let mut iters = Vec::new();
    for _ in 0..20 {
        let st = solver.solve(e0, &v, &w, e0[2].cos(), last);
        assert_eq!(st.outcome, Outcome::Solved);
        iters.push(st.iterations);
        last = solver.command();
        // The predicted error one stage on (what the plan expects to see next).
        let u = solver.plan();
        e0 = step(s.step, v[0], w[0], e0, [u[0], u[1]]);
    }
    assert!(iters[5..].iter().all(|&i| i == 1), "{iters:?}");
}

#[test]
fn constraint_rows_match_the_documented_order() {
    let rows = constraint_rows(3);
    assert_eq!(rows.len(), 24);
    let u = [1.0, 2.0, 3.0, 5.0, 7.0, 11.0];
    // Stage 1, channel w (k = 3): rows 12..16.
    assert_eq!(rows[12].dot(&u), 5.0);
    assert_eq!(rows[13].dot(&u), -5.0);
    assert_eq!(rows[14].dot(&u), 5.0 - 2.0);
    assert_eq!(rows[15].dot(&u), -(5.0 - 2.0));
    // Stage 0 rate rows act on u_0 alone.
    assert_eq!(rows[2].dot(&u), 1.0);
    assert_eq!(rows[7].dot(&u), -2.0);
}
