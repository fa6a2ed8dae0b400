//! The EKF is consistent: over a Monte Carlo of 200 runs of a robot whose velocity is a
//! random walk, measured by the `encoders`, `gyro` and late `pose_fix` sensors, the average
//! normalized estimation error squared (NEES) of the pose lies inside its two-sided 95%
//! chi-square band (Bar-Shalom, Li and Kirubarajan 2001, sec 5.4). Same seeds, same
//! estimates.

mod support;

use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use support::motion::{Motion, Suite};
use wmr_controllers::{wrap_angle, Ekf, Estimate, Estimator, Pose, Vec2};
use wmr_sensing::{Encoders, Gyro, PoseFixes};

const RUNS: usize = 200;
const STEPS: usize = 5000;

const MOTION: Motion = Motion {
    h: 1e-3,
    r: 0.03,
    b: 0.15,
    nu0: Vec2::new(0.3, 0.2),
    accel: [0.2, 0.5],
};

fn params() -> Ekf {
    Ekf {
        encoder_std: std::f64::consts::TAU / 4096.0 / 12f64.sqrt(),
        gyro_std: 0.01,
        gyro_bias_walk: 2e-3,
        pose_std: [0.02, 0.02, 0.03],
        acceleration_std: MOTION.accel,
        initial_std: [0.02, 0.02, 0.02, 0.02, 0.02, 0.02],
        // The harness's wheels roll: the odometer follows the body exactly.
        slip_std: [0.0, 0.0],
    }
}

/// Run `seed`: the truth, the sensors (the gyro's initial bias and the estimator's initial
/// error drawn from the filter's initial covariance), and the estimates.
fn run(seed: u64) -> (Vec<Pose>, Vec<Estimate>) {
    let p = params();
    let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
    let mut n = || -> f64 { StandardNormal.sample(&mut rng) };
    let s = p.initial_std;
    let suite = Suite {
        encoders: Encoders {
            counts_per_revolution: 4096,
        },
        gyro: Gyro {
            noise_std: p.gyro_std,
            bias_walk: p.gyro_bias_walk,
            bias: s[5] * n(),
            seed: 2000 + seed,
        },
        fixes: PoseFixes {
            rate: 10.0,
            latency: 0.02,
            pose_std: p.pose_std,
            seed: 3000 + seed,
        },
    };
    let start = Pose::new(s[0] * n(), s[1] * n(), s[2] * n());
    let nu = MOTION.nu0 + Vec2::new(s[3] * n(), s[4] * n());
    let truths = MOTION.truths(seed, STEPS);
    let measured = suite.measure(MOTION.h, &truths);
    let mut ekf = p.build(MOTION.h, MOTION.geometry(), start, nu).unwrap();
    let estimates = truths
        .iter()
        .zip(&measured)
        .map(|(t, m)| ekf.estimate(t.t, m))
        .collect();
    (truths.iter().map(|t| t.pose).collect(), estimates)
}

/// `e^T P^-1 e` for a 3x3 symmetric positive-definite `P`, by Cholesky.
fn nees(e: [f64; 3], p: [[f64; 3]; 3]) -> f64 {
    let l00 = p[0][0].sqrt();
    let l10 = p[1][0] / l00;
    let l20 = p[2][0] / l00;
    let l11 = (p[1][1] - l10 * l10).sqrt();
    let l21 = (p[2][1] - l20 * l10) / l11;
    let l22 = (p[2][2] - l20 * l20 - l21 * l21).sqrt();
    let y0 = e[0] / l00;
    let y1 = (e[1] - l10 * y0) / l11;
    let y2 = (e[2] - l20 * y0 - l21 * y1) / l22;
    y0 * y0 + y1 * y1 + y2 * y2
}

/// The chi-square quantile of `df` degrees of freedom at the standard normal quantile `z`,
/// by Wilson and Hilferty (1931) (relative error under 1e-3 at `df = 600`).
fn chi2_quantile(df: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * df);
    df * (1.0 - a + z * a.sqrt()).powi(3)
}

#[test]
fn the_average_pose_nees_lies_in_its_95_percent_band() {
    // The mean of RUNS NEES values of 3 degrees of freedom is chi2(3 RUNS) / RUNS: its
    // two-sided band at probability 95% (z = 1.96) and at 99.9% (z = 3.29).
    let df = 3.0 * RUNS as f64;
    let band = |z: f64| {
        let n = RUNS as f64;
        chi2_quantile(df, -z) / n..=chi2_quantile(df, z) / n
    };
    let (band95, band999) = (band(1.959964), band(3.290527));
    // Every 50th sample over 5 s, each fix's arrival and the samples between.
    let checks: Vec<usize> = (1..=STEPS / 50).map(|i| i * 50 - 1).collect();
    let mut sum = vec![0.0; checks.len()];
    for seed in 0..RUNS as u64 {
        let (truth, est) = run(seed);
        for (s, &k) in sum.iter_mut().zip(&checks) {
            let (t, e) = (truth[k], est[k]);
            let err = [
                t.x - e.pose.x,
                t.y - e.pose.y,
                wrap_angle(t.phi - e.pose.phi),
            ];
            *s += nees(err, e.pose_covariance.unwrap());
        }
    }
    let mean: Vec<f64> = sum.iter().map(|s| s / RUNS as f64).collect();
    let overall = mean.iter().sum::<f64>() / mean.len() as f64;
    // The run-average over the checks (which are correlated in time: a run's error changes
    // slowly, so the checks are not independent draws) inside the 95% band; each check
    // inside the 99.9% band (100 checks).
    assert!(band95.contains(&overall), "{overall} outside {band95:?}");
    for (k, m) in checks.iter().zip(&mean) {
        assert!(band999.contains(m), "sample {k}: {m} outside {band999:?}");
    }
}

#[test]
fn same_seed_same_estimates() {
    assert_eq!(run(7), run(7));
    assert_ne!(run(7).1, run(8).1);
}
