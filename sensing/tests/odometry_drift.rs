//! Dead reckoning's drift against hand-computed straight-line cases: a wheel-radius mismatch
//! scales the distance by the radii's ratio, and encoder quantization bounds the heading and
//! the distance errors by one count per wheel.

use std::f64::consts::TAU;
use wmr_controllers::{Estimator, Geometry, Odometry, Pose, Vec2};
use wmr_core::sensing::{Sensor, Truth};
use wmr_sensing::Encoders;

/// Drives straight along x at `v` for `n` samples of `h` on wheels of true radius `r`, the
/// left wheel's angle starting `offset` rad ahead of the right's; dead reckoning with the
/// nominal `geometry` and `counts` per revolution. Every estimate, with the true distance.
fn straight(geometry: Geometry, r: f64, counts: u32, offset: f64, n: u64) -> (Vec<Pose>, f64) {
    let (h, v) = (1e-3, 0.5);
    let mut enc = Encoders {
        counts_per_revolution: counts,
    }
    .start(h);
    let mut odo = Odometry::default()
        .build(h, geometry, Pose::default(), Vec2::new(v, 0.0))
        .unwrap();
    let mut out = Vec::new();
    for k in 0..n {
        let theta = v * k as f64 * h / r;
        let truth = Truth {
            k,
            t: k as f64 * h,
            pose: Pose::new(v * k as f64 * h, 0.0, 0.0),
            nu: Vec2::new(v, 0.0),
            wheel_angles: Vec2::new(theta, theta + offset),
            wheel_speeds: Vec2::new(v / r, v / r),
        };
        let mut m = Default::default();
        enc.measure(&truth, &mut m);
        out.push(odo.estimate(truth.t, &m).pose);
    }
    (out, v * (n - 1) as f64 * h)
}

#[test]
fn a_wheel_radius_mismatch_scales_the_distance() {
    // Nominal r 2% above the true 0.03 m: 10 m driven reads 10.2 m, to one count
    // (r 2 pi / counts each wheel; the mean of two wheels' errors is within one count).
    let nominal = Geometry {
        wheel_radius: 0.0306,
        half_track: 0.15,
    };
    let counts = 2048;
    let (poses, d) = straight(nominal, 0.03, counts, 0.0, 20_001);
    let end = poses.last().unwrap();
    let want = d * 0.0306 / 0.03;
    let count = nominal.wheel_radius * TAU / f64::from(counts);
    assert!((d - 10.0).abs() < 1e-9);
    assert!((end.x - want).abs() < count, "{} vs {want}", end.x);
    assert!(
        end.y.abs() < 1e-12 && end.phi.abs() < 1e-12,
        "equal wheels, no turn"
    );
}

#[test]
fn quantization_bounds_the_heading_by_one_count_over_the_track() {
    // The wheels' readings differ from the truth by less than one count q each, so the
    // turn r (d_r - d_l) / (2 b) read after any distance is within r q / b; the lateral
    // drift within that angle times the distance.
    let g = Geometry {
        wheel_radius: 0.03,
        half_track: 0.15,
    };
    let counts = 512;
    let q = TAU / f64::from(counts);
    let bound = g.wheel_radius * q / g.half_track;
    let (poses, d) = straight(g, 0.03, counts, 0.37 * q, 4001);
    let worst = poses.iter().map(|p| p.phi.abs()).fold(0.0, f64::max);
    assert!(worst < bound, "{worst} >= {bound}");
    assert!(
        worst > 0.1 * bound,
        "the offset makes the wheels' counts differ: {worst}"
    );
    let end = poses.last().unwrap();
    assert!(end.y.abs() < bound * d, "{} vs {}", end.y, bound * d);
    assert!((end.x - d).abs() < g.wheel_radius * q, "{} vs {d}", end.x);
}
