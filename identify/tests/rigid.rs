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
