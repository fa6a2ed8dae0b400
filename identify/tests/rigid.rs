//! The rigid model on logs of `wmr`'s own differential drive (tests/common): estimates
//! against the simulated plant's parameters, and the refusals.

mod common;

use common::{rigid_plant, scenario, simulate, Noise};

#[test]
fn the_simulated_log_follows_the_frictionless_closed_form() {
    // Equal torques tau on a frictionless body: v = 2 tau t / (r m), w = 0; opposite ones:
    // w = 2 b tau t / (r I).
    let s = scenario(&rigid_plant(6.0, 5.0, None));
    let dt = 1e-3;
    let log = simulate(&s, dt, &vec![[0.05, 0.05]; 1000], &Noise::none(), 0);
    let v = log.get(wmr_identify::Signal::V).unwrap();
    assert!((v[999] - 2.0 * 0.05 * 0.999 / (0.03 * 6.0)).abs() < 1e-12);
    let log = simulate(&s, dt, &vec![[0.05, -0.05]; 1000], &Noise::none(), 0);
    let w = log.get(wmr_identify::Signal::W).unwrap();
    assert!((w[999] - 2.0 * 0.15 * 0.05 * 0.999 / (0.03 * 5.0)).abs() < 1e-12);
    assert_eq!(log.get(wmr_identify::Signal::TauL).unwrap()[3], -0.05);
}

/// The truth of the logs below: `[mass, inertia, viscous_v, viscous_w, coulomb_v, coulomb_w]`.
const TRUTH: [f64; 6] = [6.0, 5.0, 1.0, 0.2, 0.5, 0.1];

/// A 30 s log at 1 kHz of the plant of `TRUTH` (or frictionless), random-level torques,
/// velocity noise of correlation `rho`.
fn log(friction: bool, rho: f64, seed: u64) -> (wmr_core::Scenario, wmr_identify::Log) {
    let [m, i, dv, dw, cv, cw] = TRUTH;
    let s = scenario(&rigid_plant(m, i, friction.then_some([dv, dw, cv, cw])));
    let dt = 1e-3;
    let u = common::random_levels(30_000, dt, [0.12, 1.0], [0.3, 1.5], seed);
    let log = simulate(&s, dt, &u, &Noise::velocities(rho, 0.01, 0.02), seed + 1);
    (s, log)
}

#[test]
fn explore() {
    let (s, log) = log(true, 0.9, 7);
    let id = wmr_identify::identify(&log, &s, &wmr_identify::Options::default()).unwrap();
    for e in &id.estimates {
        println!("{} {} se {} {:?}", e.name, e.value, e.std_error, e.interval);
    }
    println!("{:?}\n{:?}", id.diagnostics, id.not_estimated);
}
