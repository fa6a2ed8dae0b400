//! The EKF's handling of late fixes, against a second route to the same numbers: a fix
//! fused `d` samples late and re-propagated gives what a filter given the same fix on time
//! gives, once both have seen the same samples; a fix's heading is fused modulo 2 pi; a fix
//! older than the history is dropped.

mod support;

use std::f64::consts::TAU;
use support::motion::{Motion, Suite};
use wmr_controllers::estimate::HISTORY;
use wmr_controllers::{Ekf, EkfEstimator, Estimate, Estimator, Measurements, Pose, Vec2};
use wmr_sensing::{Encoders, Gyro, PoseFixes};

const MOTION: Motion = Motion {
    h: 1e-3,
    r: 0.03,
    b: 0.15,
    nu0: Vec2::new(0.3, 0.4),
    accel: [0.2, 0.5],
};

/// The measurements of 600 samples with fixes every 100 samples, `latency` s late.
fn measured(latency: f64) -> Vec<Measurements> {
    let suite = Suite {
        encoders: Encoders {
            counts_per_revolution: 1024,
        },
        gyro: Gyro {
            noise_std: 0.01,
            bias_walk: 1e-3,
            bias: 0.02,
            seed: 4,
        },
        fixes: PoseFixes {
            rate: 10.0,
            latency,
            pose_std: [0.01, 0.01, 0.02],
            seed: 5,
        },
    };
    suite.measure(MOTION.h, &MOTION.truths(3, 600))
}

/// The default EKF on the true geometry, from the truth's start.
fn filter() -> EkfEstimator {
    Ekf::default()
        .build(MOTION.h, MOTION.geometry(), Pose::default(), MOTION.nu0)
        .unwrap()
}

fn estimates(measured: &[Measurements]) -> Vec<Estimate> {
    let mut ekf = filter();
    measured
        .iter()
        .enumerate()
        .map(|(k, m)| ekf.estimate(k as f64 * MOTION.h, m))
        .collect()
}

fn close(a: &Estimate, b: &Estimate, tol: f64) -> bool {
    let (p, q) = (a.pose, b.pose);
    let (ca, cb) = (a.pose_covariance.unwrap(), b.pose_covariance.unwrap());
    (p.x - q.x).abs() < tol
        && (p.y - q.y).abs() < tol
        && (p.phi - q.phi).abs() < tol
        && (a.nu - b.nu).abs().max() < tol
        && (0..3).all(|i| (0..3).all(|j| (ca[i][j] - cb[i][j]).abs() < tol * 1e-3))
}

#[test]
fn a_late_fix_re_propagated_equals_the_same_fix_on_time() {
    let d = 30;
    let late = measured(d as f64 * MOTION.h);
    // The same fixes, delivered at the sample they were taken.
    let mut on_time = late.clone();
    for m in on_time.iter_mut() {
        m.pose_fix = None;
    }
    for (k, m) in late.iter().enumerate() {
        if let Some(mut f) = m.pose_fix {
            f.age = 0.0;
            on_time[k - d].pose_fix = Some(f);
        }
    }
    let (a, b) = (estimates(&late), estimates(&on_time));
    // From each late arrival on (until the next fix is taken), the two agree.
    for k in (0..600).filter(|k| k % 100 >= d) {
        assert!(
            close(&a[k], &b[k], 1e-12),
            "sample {k}: {:?} vs {:?}",
            a[k],
            b[k]
        );
    }
    // Between a fix's taking and its arrival they differ (the late one has not seen it).
    assert!(!close(&a[110], &b[110], 1e-9));
}

#[test]
fn a_fix_heading_a_turn_away_is_the_same_fix() {
    let m = measured(0.02);
    let mut turned = m.clone();
    for x in turned.iter_mut() {
        if let Some(f) = &mut x.pose_fix {
            f.pose.phi += TAU;
        }
    }
    let (a, b) = (estimates(&m), estimates(&turned));
    assert!(a.iter().zip(&b).all(|(a, b)| close(a, b, 1e-9)));
}

#[test]
fn a_fix_older_than_the_history_is_dropped() {
    let mut m = measured(0.0);
    for x in m.iter_mut() {
        x.pose_fix = None;
    }
    let fix = |age: f64| wmr_controllers::PoseFix {
        pose: Pose::new(5.0, 5.0, 1.0),
        age,
    };
    let mut ekf = filter();
    for (k, x) in m.iter().enumerate().take(300) {
        ekf.estimate(k as f64 * MOTION.h, x);
    }
    let mut before = ekf;
    let mut x = m[300];
    x.pose_fix = Some(fix(HISTORY as f64 * MOTION.h));
    let got = ekf.estimate(0.3, &x);
    assert_eq!(ekf.dropped_fixes(), 1);
    assert_eq!(got, before.estimate(0.3, &m[300]), "as without the fix");
    x.pose_fix = Some(fix((HISTORY - 1) as f64 * MOTION.h));
    let far = ekf.estimate(0.301, &x);
    assert_eq!(ekf.dropped_fixes(), 1, "the oldest sample held is reached");
    assert!(far.pose.x > 0.5, "{:?}", far.pose);
}

#[test]
fn the_covariance_stays_exactly_symmetric_and_positive_definite() {
    let mut ekf = filter();
    for (k, m) in measured(0.02).iter().enumerate() {
        ekf.estimate(k as f64 * MOTION.h, m);
        let p = ekf.covariance();
        // Cholesky: every pivot positive.
        let n = p.len();
        let mut l = vec![[0.0; 8]; n];
        for i in 0..n {
            for j in 0..=i {
                assert_eq!(
                    p[i][j].to_bits(),
                    p[j][i].to_bits(),
                    "sample {k}: ({i}, {j})"
                );
                let s: f64 = (0..j).map(|c| l[i][c] * l[j][c]).sum();
                if i == j {
                    assert!(p[i][i] - s > 0.0, "sample {k}: pivot {i}");
                    l[i][i] = (p[i][i] - s).sqrt();
                } else {
                    l[i][j] = (p[i][j] - s) / l[j][j];
                }
            }
        }
    }
}
