//! The torque-limited law's box QP: the exact solver against clarabel and against the KKT
//! conditions, on random instances built as the law builds them (random robots, weights,
//! regularization, desired accelerations and limits).

use nalgebra::Matrix2;
#[path = "support/proptest_config.rs"]
mod proptest_config;

use proptest::prelude::*;
use proptest_config::config;
use wmr::controllers::box_qp;
use wmr::laws::ClarabelBoxQp;
use wmr::plants::proptest::nominal_parameters;
use wmr::Vec2;

/// `H = 2 (E0' W E0 + lambda I)` and `g = 2 E0' W a`, as `TorqueQp::prepare` and `control`.
fn instance(e0: Matrix2<f64>, w: [f64; 2], lambda: f64, a: Vec2) -> (Matrix2<f64>, Vec2) {
    let w = Matrix2::from_diagonal(&Vec2::from(w));
    let h = (e0.transpose() * w * e0 + Matrix2::identity() * lambda) * 2.0;
    (h, e0.transpose() * w * a * 2.0)
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn exact_and_clarabel_agree_and_respect_the_limits(
        p in nominal_parameters(),
        w in [0.1..10.0f64, 0.1..10.0f64],
        lambda in prop_oneof![Just(0.0), 0.0..1e-2f64],
        a in [-60.0..60.0f64, -60.0..60.0f64],
        l in [0.01..5.0f64, 0.01..5.0f64],
    ) {
        let (h, g) = instance(p.model().e, w, lambda, Vec2::from(a));
        let l = Vec2::from(l);
        let exact = box_qp::solve(&h, &g, &l);
        prop_assert!(box_qp::inside(&exact, &l), "{exact} outside {l}");
        // KKT: the gradient H tau - g vanishes in a free coordinate and pushes outward at an
        // active bound.
        let grad = h * exact - g;
        let scale = 1.0 + g.abs().max() + (h.abs() * l).max();
        for i in 0..2 {
            if exact[i].abs() < l[i] * (1.0 - 1e-12) {
                prop_assert!(grad[i].abs() <= 1e-9 * scale, "free coordinate {i}: gradient {grad}");
            } else if exact[i] > 0.0 {
                prop_assert!(grad[i] <= 1e-9 * scale, "upper bound {i}: gradient {grad}");
            } else {
                prop_assert!(grad[i] >= -1e-9 * scale, "lower bound {i}: gradient {grad}");
            }
        }
        let mut solver = ClarabelBoxQp::new(&h).unwrap();
        let ipm = solver.try_solve(&g, &l).expect("clarabel converges on a strictly convex box QP");
        prop_assert!((ipm - exact).abs().max() <= 1e-6, "clarabel {ipm} vs exact {exact}");
        prop_assert!(ipm[0].abs() <= l[0] + 1e-9 && ipm[1].abs() <= l[1] + 1e-9);
        // The same solver, updated in place for another instance, still agrees.
        let (g2, l2) = (-g * 0.5, l * 0.7);
        let again = solver.try_solve(&g2, &l2).unwrap();
        let exact2 = box_qp::solve(&h, &g2, &l2);
        prop_assert!((again - exact2).abs().max() <= 1e-6, "updated clarabel {again} vs exact {exact2}");
    }
}
