//! The 95% intervals of the rigid model are honest: over 200 seeded logs of `wmr`'s own plant
//! (20 s at 200 Hz, random-level torques; velocity noise AR(1) with rho 0.9 in half of them,
//! 0.6 in a quarter, white in the rest), each parameter's interval covers the simulated
//! truth in 90-99% of the logs.

mod common;

use common::{random_levels, rigid_truth, simulate, Noise, RIGID_TRUTH as TRUTH};
use wmr_identify::model::rigid::NAMES;
use wmr_identify::{identify, Options};

#[test]
fn the_95_percent_intervals_cover_the_truth_in_90_to_99_percent_of_200_logs() {
    let s = rigid_truth();
    let (dt, n, logs) = (0.005, 4000, 200u64);
    let options = Options::default();
    let mut covered = [0usize; 6];
    let mut relative_error = [0.0f64; 6];
    for seed in 0..logs {
        let rho = match seed % 4 {
            0 | 1 => 0.9,
            2 => 0.6,
            _ => 0.0,
        };
        let u = random_levels(n, dt, [0.12, 1.0], [0.3, 1.5], 1000 + seed);
        let log = simulate(
            &s,
            dt,
            &u,
            &Noise::velocities(rho, 0.005, 0.01),
            5000 + seed,
        );
        let id = identify(&log, &s, &options).unwrap_or_else(|e| panic!("log {seed}: {e}"));
        for (k, name) in NAMES.iter().enumerate() {
            let e = id.estimate(name).unwrap_or_else(|| {
                panic!("log {seed}: {name} not estimated: {:?}", id.not_estimated)
            });
            if e.interval[0] <= TRUTH[k] && TRUTH[k] <= e.interval[1] {
                covered[k] += 1;
            }
            relative_error[k] = relative_error[k].max((e.value / TRUTH[k] - 1.0).abs());
        }
    }
    let mut failed = Vec::new();
    for k in 0..6 {
        let coverage = covered[k] as f64 / logs as f64;
        println!(
            "{:>10}: 95% interval covers the truth in {:.1}% of {logs} logs; worst error {:.2}%",
            NAMES[k],
            100.0 * coverage,
            100.0 * relative_error[k]
        );
        if !(0.90..=0.99).contains(&coverage) {
            failed.push(NAMES[k]);
        }
    }
    assert!(failed.is_empty(), "coverage outside 90-99% for {failed:?}");
}
