//! The cost of one EKF step at 1 kHz: encoders and gyro every sample, a 10 Hz pose fix 20 ms
//! late (re-propagating 20 samples) every 100th. Timed over a recorded stretch of 1000
//! samples, the filter built afresh for each pass; the figure is per sample, the fixes'
//! re-propagation included.

#[path = "../tests/support/motion.rs"]
#[allow(dead_code)]
mod motion;

use criterion::{criterion_group, criterion_main, Criterion};
use motion::{Motion, Suite};
use std::hint::black_box;
use std::time::{Duration, Instant};
use wmr_controllers::{Ekf, Estimator, Pose, Vec2};
use wmr_sensing::{Encoders, Gyro, PoseFixes};

fn ekf(c: &mut Criterion) {
    let motion = Motion {
        h: 1e-3,
        r: 0.03,
        b: 0.15,
        nu0: Vec2::new(0.3, 0.2),
        accel: [0.2, 0.5],
    };
    let suite = Suite {
        encoders: Encoders {
            counts_per_revolution: 4096,
        },
        gyro: Gyro {
            noise_std: 0.01,
            bias_walk: 2e-3,
            bias: 0.01,
            seed: 1,
        },
        fixes: PoseFixes {
            rate: 10.0,
            latency: 0.02,
            pose_std: [0.02, 0.02, 0.03],
            seed: 2,
        },
    };
    let truths = motion.truths(0, 1000);
    let measured = suite.measure(motion.h, &truths);
    let geometry = motion.geometry();
    let fresh = || {
        Ekf::default()
            .build(motion.h, geometry, Pose::default(), motion.nu0)
            .unwrap()
    };
    let mut g = c.benchmark_group("estimator");
    g.bench_function("ekf_step", |b| {
        b.iter_custom(|iters| {
            let (mut total, mut done) = (Duration::ZERO, 0u64);
            while done < iters {
                let mut e = fresh();
                let n = ((iters - done) as usize).min(measured.len());
                let start = Instant::now();
                for (t, m) in truths[..n].iter().zip(&measured) {
                    let out = e.estimate(t.t, black_box(m));
                    black_box(&out);
                }
                total += start.elapsed();
                done += n as u64;
            }
            total
        })
    });
    g.finish();
}

criterion_group!(benches, ekf);
criterion_main!(benches);
