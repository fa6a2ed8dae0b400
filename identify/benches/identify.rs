//! The cost of identifying the rigid model from a 60 s log at 1 kHz (60 000 samples): the
//! filtered regression, the output-error refinement and the sandwich covariance of both axes,
//! on a log of `wmr`'s own plant with friction and AR(1) velocity noise (tests/common).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{random_levels, rigid_truth, simulate, Noise};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use wmr_identify::{identify, Options};

fn rigid(c: &mut Criterion) {
    let s = rigid_truth();
    let dt = 1e-3;
    let u = random_levels(60_000, dt, [0.12, 1.0], [0.3, 1.5], 1);
    let log = simulate(&s, dt, &u, &Noise::velocities(0.9, 0.01, 0.02), 2);
    let options = Options::default();
    let mut g = c.benchmark_group("identify");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("rigid/60s_1kHz", |b| {
        b.iter(|| identify(black_box(&log), &s, &options).expect("the bench's log identifies"))
    });
    g.finish();
}

criterion_group!(benches, rigid);
criterion_main!(benches);
