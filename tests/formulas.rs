//! The formulas against independent values: matrix inverse, command derivative against finite
//! differences along a simulated trajectory, the Lyapunov function of eqs 28-30.

use approx::assert_relative_eq;
use nalgebra::Matrix2;
use wmr::laws::{Backstepping, Law, Passthrough, PurePursuit};
use wmr::plants::{DifferentialDrive, NominalParameters, Unicycle};
use wmr::studies::builtin;
use wmr::{Observer, Plant, Sample};

/// Records every sample.
#[derive(Default)]
struct Samples(Vec<Sample<'static>>);

impl Observer for Samples {
    fn observe(&mut self, s: &Sample) {
        self.0.push(s.rigid());
    }
}

#[test]
fn nominal_inverse_times_nominal_matrix_is_identity() {
    for (m, i, r, b) in [
        (4.0, 3.75, 0.03, 0.15),
        (2.0, 8.0, 0.1, 0.4),
        (10.0, 1.0, 0.05, 0.2),
    ] {
        let p = DifferentialDrive::exact(NominalParameters {
            mass: m,
            inertia: i,
            wheel_radius: r,
            half_track: b,
        });
        let model = p.nominal_model().unwrap();
        assert_relative_eq!(model.e_inv * model.e, Matrix2::identity(), epsilon = 1e-12);
        assert_relative_eq!(model.e * model.e_inv, Matrix2::identity(), epsilon = 1e-12);
        // eq 11 entry by entry.
        assert_relative_eq!(model.e[(0, 0)], 1.0 / (m * r), epsilon = 1e-12);
        assert_relative_eq!(model.e[(1, 1)], -b / (i * r), epsilon = 1e-12);
    }
}

#[test]
fn command_derivative_matches_finite_differences_along_the_paper_run() {
    check_command_derivative(&builtin::builtin("paper-asmdc").unwrap());
}

#[test]
fn pure_pursuit_derivative_matches_finite_differences_along_the_paper_run() {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.kinematic = Box::new(Law(PurePursuit::default()));
    check_command_derivative(&s);
}

/// The kinematic law's closed-form `nu_c'` against central differences of `nu_c` along the
/// scenario's run.
fn check_command_derivative(s: &wmr::Scenario) {
    let mut obs = Samples::default();
    s.run(&mut obs).unwrap();
    let h = s.sim.control_period();
    let mut worst = (0.0f64, 0.0);
    for k in 1000..obs.0.len() - 1 {
        let (a, b, c) = (&obs.0[k - 1], &obs.0[k], &obs.0[k + 1]);
        if (b.t - 10.0).abs() < 0.01 {
            continue; // the disturbance switches on at 10 s: nu' jumps, and the law reacts over a few samples
        }
        let fd = (c.command.nu_c - a.command.nu_c) / (2.0 * h);
        let d = (fd - b.command.nu_c_dot).abs();
        let scale = 1.0 + b.command.nu_c_dot.abs().max();
        if d.max() / scale > worst.0 {
            worst = (d.max() / scale, b.t);
        }
    }
    // O(h^2) central-difference error plus O(h) from the torque steps of the sampled law.
    assert!(
        worst.0 < 2e-4,
        "relative mismatch {:e} at t = {}",
        worst.0,
        worst.1
    );
}

/// Backstepping on the kinematic unicycle (perfect velocity tracking), started off the
/// reference.
fn kinematic_run(reference: Box<dyn wmr::Reference>, t_end: f64) -> (Vec<Sample<'static>>, f64) {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.plant = Box::new(Unicycle::default());
    s.dynamic = Box::new(Law(Passthrough {}));
    s.disturbances.clear();
    s.windows.clear();
    s.reference = reference;
    s.initial = wmr::Initial {
        x: -0.3,
        y: -0.4,
        phi: 0.5,
        v: 0.0,
        w: 0.0,
    };
    s.sim.t_end = t_end;
    let mut obs = Samples::default();
    s.run(&mut obs).unwrap();
    (obs.0, s.sim.control_period())
}

#[test]
fn lyapunov_l1_never_increases_with_perfect_velocity_tracking() {
    let refs: Vec<Box<dyn wmr::Reference>> = vec![
        Box::new(wmr::core::reference::Sinusoid::default()),
        Box::new(wmr::core::reference::Circle::default()),
        Box::new(wmr::core::reference::Lemniscate::default()),
    ];
    let Backstepping { k1, k2, k3 } = Backstepping::PAPER;
    for r in refs {
        let (samples, h) = kinematic_run(r, 20.0);
        // eq 28, written out here.
        let l1: Vec<f64> = samples
            .iter()
            .map(|s| {
                0.5 * (s.error.e1.powi(2) + s.error.e2.powi(2)) + (1.0 - s.error.e3.cos()) / k2
            })
            .collect();
        for (s, l) in samples.iter().zip(&l1) {
            assert!((s.channels[0] - l).abs() < 1e-15, "channel L1 is eq 28");
        }
        for k in 0..l1.len() - 1 {
            assert!(
                l1[k + 1] <= l1[k] + 1e-12,
                "L1 rose at row {k}: {} -> {}",
                l1[k],
                l1[k + 1]
            );
        }
        assert!(
            l1[0] > 0.1 && *l1.last().unwrap() < 1e-3 * l1[0],
            "L1 decays: {} -> {}",
            l1[0],
            l1.last().unwrap()
        );
        // Its rate matches eq 30, L1' = -k1 e1^2 - (k3/k2) v_r sin^2 e3, to O(h).
        for k in (10..l1.len() - 1).step_by(97) {
            let fd = (l1[k + 1] - l1[k]) / h;
            let (e, v_r) = (&samples[k].error, samples[k].reference.nu[0]);
            let eq30 = -k1 * e.e1 * e.e1 - k3 / k2 * v_r * e.e3.sin().powi(2);
            assert!(
                (fd - eq30).abs() < 0.02 * (1e-6 + eq30.abs()),
                "row {k}: finite difference {fd} vs eq 30 {eq30}"
            );
        }
    }
}
