//! The alternative laws in closed loop: each against a closed form, an invariant, or a bound
//! measured with margin, and the realism options (sensor noise, delay) of the loop.

#[path = "support/constant_command.rs"]
mod constant_command;

use constant_command::ConstantCommand;
use wmr::core::reference::{Circle, Line};
use wmr::laws::{
    Asmdc, ComputedTorque, Inner, Law, LtvMpc, Motor, Passthrough, PurePursuit, QpSolver, Smdc,
    SuperTwisting, TorqueQp,
};
use wmr::plants::{DifferentialDrive, NominalParameters, Unicycle};
use wmr::studies::builtin;
use wmr::{DynamicLaw, GaussianSensor, Metrics, Scenario, Trace, Window};

fn run(s: &Scenario) -> Trace {
    let mut t = Trace::new();
    s.run(&mut t)
        .unwrap_or_else(|e| panic!("{e}\n{}", s.to_toml()));
    t
}

fn col(t: &Trace, name: &str) -> Vec<f64> {
    t.column(name).unwrap_or_else(|| panic!("no column {name}"))
}

/// The paper's scenario (uncertain plant, disturbance from 10 s) with another torque law.
fn paper_with(dynamic: Box<dyn DynamicLaw>) -> Scenario {
    builtin::paper("test", "", dynamic)
}

/// The largest position error from `t0` on.
fn max_error_after(t: &Trace, t0: f64) -> f64 {
    let (time, e1, e2) = (col(t, "t"), col(t, "e1"), col(t, "e2"));
    (0..t.len())
        .filter(|&k| time[k] >= t0)
        .map(|k| e1[k].hypot(e2[k]))
        .fold(0.0, f64::max)
}

fn torque_tv(s: &Scenario) -> f64 {
    let mut m = Metrics::new(&[]);
    s.run(&mut m).unwrap();
    m.window("all").unwrap().commanded.tv
}

#[test]
fn computed_torque_velocity_error_follows_its_closed_form() {
    // Exact plant, no disturbance, constant command nu_c = (0.2, 0.1): per channel
    // e_c' = -Kp e_c - Ki z, z' = e_c, so with Kp = 10, Ki = 25 (double pole at -5) and
    // e_c(0) = nu_c, z(0) = 0: e_c(t) = e_c(0) (1 - 5t) e^(-5t).
    let mut s = paper_with(Box::new(Law(ComputedTorque::default())));
    s.plant = Box::new(DifferentialDrive::exact(NominalParameters::PAPER));
    s.disturbances.clear();
    s.windows.clear();
    s.sim.t_end = 2.0;
    s.kinematic = Box::new(ConstantCommand { v: 0.2, w: 0.1 });
    let t = run(&s);
    let (time, ec1, ec2) = (col(&t, "t"), col(&t, "ec1"), col(&t, "ec2"));
    for k in 0..t.len() {
        let f = (1.0 - 5.0 * time[k]) * (-5.0 * time[k]).exp();
        // Forward Euler and the held torque lag the solution by about one sample, i.e. by
        // at most h |e_c'| <= h Kp |e_c(0)| = 1e-2 |e_c(0)| (measured 2e-3).
        assert!(
            (ec1[k] - 0.2 * f).abs() < 1e-2 * 0.2,
            "t = {}: {} vs {}",
            time[k],
            ec1[k],
            0.2 * f
        );
        assert!(
            (ec2[k] - 0.1 * f).abs() < 1e-2 * 0.1,
            "t = {}: {}",
            time[k],
            ec2[k]
        );
    }
}

#[test]
fn super_twisting_is_continuous_and_exact_on_the_paper_scenario() {
    let st = paper_with(Box::new(Law(SuperTwisting::default())));
    let t = run(&st);
    // Measured: 6.6e-7 m after 15 s (O(h^2) accuracy of the sampled super-twisting).
    let e = max_error_after(&t, 15.0);
    assert!(e < 1e-5, "max position error after 15 s: {e}");
    // Its torque is continuous: a tenth of SMDC-sgn's total variation at most (measured 1/65).
    let (tv_st, tv_sgn) = (
        torque_tv(&st),
        torque_tv(&builtin::builtin("paper-smdc").unwrap()),
    );
    assert!(tv_st < 0.1 * tv_sgn, "TV {tv_st} vs SMDC {tv_sgn}");
}

#[test]
fn super_twisting_refuses_gains_outside_its_condition() {
    let text = paper_with(Box::new(Law(SuperTwisting::default())))
        .to_toml()
        .replace(
            "k1 = [9.486832980505138, 9.486832980505138]",
            "k1 = [9.48, 5.0]",
        );
    let e = Scenario::from_toml(&text, "st.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`dynamic.k1[1]`") && e.contains("k1 > sqrt(k2)"),
        "{e}"
    );
}

#[test]
fn asmdc_leakage_bounds_the_gain_and_dead_zone_ignores_noise() {
    let gamma_end = |law: Asmdc, sensor: GaussianSensor| {
        let mut s = paper_with(Box::new(Law(law)));
        s.sim.sensor = sensor;
        let t = run(&s);
        let g = col(&t, "gamma1");
        (g[g.len() - 1], max_error_after(&t, 15.0))
    };
    let plain = gamma_end(Asmdc::PAPER, GaussianSensor::default());
    let mut leaky = Asmdc::PAPER;
    leaky.sigma = [0.2; 2];
    let with_leak = gamma_end(leaky, GaussianSensor::default());
    assert!(
        with_leak.0 < plain.0,
        "leakage lowers gamma: {with_leak:?} vs {plain:?}"
    );
    assert!(with_leak.1 < 0.01, "and still tracks: {with_leak:?}");
    let noisy = GaussianSensor {
        velocity_std: [0.01, 0.02],
        seed: 5,
        ..GaussianSensor::default()
    };
    let pumped = gamma_end(Asmdc::PAPER, noisy);
    let mut dz = Asmdc::PAPER;
    dz.dead_zone = [0.05; 2];
    let guarded = gamma_end(dz, noisy);
    assert!(
        pumped.0 > plain.0,
        "noise pumps gamma: {pumped:?} vs {plain:?}"
    );
    assert!(
        guarded.0 < pumped.0,
        "the dead zone stops it: {guarded:?} vs {pumped:?}"
    );
}

fn qp(law: Inner, tau_max: f64, solver: QpSolver) -> TorqueQp {
    let mut q = TorqueQp::new(law, tau_max);
    q.solver = solver;
    q
}

#[test]
fn torque_qp_with_inactive_limits_is_the_unconstrained_law_bit_for_bit() {
    for solver in [QpSolver::Exact, QpSolver::Clarabel] {
        let a = run(&paper_with(Box::new(Law(Asmdc::PAPER))));
        let b = run(&paper_with(Box::new(Law(qp(
            Inner::Asmdc(Asmdc::PAPER),
            1e6,
            solver,
        )))));
        assert_eq!(a.len(), b.len());
        for name in a.columns() {
            let (x, y) = (col(&a, name), col(&b, name));
            assert!(
                x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()),
                "{name} differs ({solver:?})"
            );
        }
        assert!(col(&b, "saturated").iter().all(|&s| s == 0.0));
    }
}

#[test]
fn torque_qp_respects_its_limits_and_freezes_adaptation_while_saturated() {
    for solver in [QpSolver::Exact, QpSolver::Clarabel] {
        let s = paper_with(Box::new(Law(qp(Inner::Asmdc(Asmdc::PAPER), 1.0, solver))));
        let t = run(&s);
        let (tr, tl, sat) = (col(&t, "tau_r"), col(&t, "tau_l"), col(&t, "saturated"));
        assert!(
            tr.iter().chain(&tl).all(|u| u.abs() <= 1.0 + 1e-9),
            "{solver:?}"
        );
        let n_sat = sat.iter().filter(|&&v| v == 1.0).count();
        assert!(
            n_sat > 100,
            "the 1 N m limit binds in the transient ({n_sat} samples)"
        );
        let g = col(&t, "gamma1");
        for k in 0..t.len() - 1 {
            if sat[k] == 1.0 {
                assert_eq!(g[k + 1], g[k], "gamma moved while saturated at row {k}");
            }
        }
        // Measured 9.2 mm after 15 s (the limit also binds under the disturbance).
        assert!(max_error_after(&t, 15.0) < 0.02, "{solver:?}");
    }
}

#[test]
fn torque_qp_motor_limit_follows_the_torque_speed_line() {
    let motor = Motor {
        stall_torque: 1.5,
        free_speed: 40.0,
    };
    let mut law = qp(Inner::Smdc(Smdc::PAPER), 1.2, QpSolver::Exact);
    law.motor = Some(motor);
    let t = run(&paper_with(Box::new(Law(law))));
    let (v, w, tr, tl) = (
        col(&t, "v"),
        col(&t, "w"),
        col(&t, "tau_r"),
        col(&t, "tau_l"),
    );
    let (r, b) = (0.03, 0.15);
    for k in 0..t.len() {
        for (speed, tau) in [
            ((v[k] + b * w[k]) / r, tr[k]),
            ((v[k] - b * w[k]) / r, tl[k]),
        ] {
            let limit = (1.5 * (1.0 - speed.abs() / 40.0)).clamp(0.0, 1.2);
            assert!(tau.abs() <= limit + 1e-9, "row {k}: |{tau}| > {limit}");
        }
    }
}

#[test]
fn pure_pursuit_converges_on_a_line_and_keeps_its_offset_on_a_circle() {
    let l = PurePursuit::default().lookahead;
    let circle = Circle::default();
    // On a line the arc through the goal converges to the line itself. On a circle of radius
    // R the goal sits L ahead on the tangent, off the circle by ~L^2 / (2R): the robot settles
    // about that far from the reference point.
    let offset = l * l / (2.0 * circle.radius);
    let cases: Vec<(Box<dyn wmr::Reference>, f64, f64)> = vec![
        (
            Box::new(Line {
                start: [0.5, 0.5],
                heading: 0.3,
                speed: 0.2,
            }),
            0.0,
            1e-5,
        ),
        (Box::new(circle), offset, 0.2 * offset),
    ];
    for (r, expect, tol) in cases {
        let mut s = paper_with(Box::new(Law(Asmdc::PAPER)));
        s.plant = Box::new(DifferentialDrive::exact(NominalParameters::PAPER));
        s.disturbances.clear();
        s.kinematic = Box::new(Law(PurePursuit::default()));
        s.reference = r;
        s.windows = vec![Window::new("late", 20.0, 30.0)];
        let e = max_error_after(&run(&s), 20.0);
        assert!((e - expect).abs() < tol, "{e} vs {expect}\n{}", s.to_toml());
    }
}

#[test]
fn ltv_mpc_tracks_within_its_bounds_on_the_kinematic_plant() {
    let mut s = paper_with(Box::new(Law(Passthrough {})));
    s.plant = Box::new(Unicycle {});
    s.disturbances.clear();
    s.windows.clear();
    s.reference = Box::new(Circle::default());
    s.sim.t_end = 12.0;
    s.sim.control_every = 10; // 100 Hz, as an MPC would run
    let mpc = LtvMpc {
        v_range: [-0.3, 0.6],
        w_range: [-1.0, 1.0],
        ..LtvMpc::default()
    };
    s.kinematic = Box::new(mpc.clone());
    let t = run(&s);
    let (vc, wc) = (col(&t, "vc"), col(&t, "wc"));
    let h = s.sim.control_period();
    for k in 0..t.len() {
        assert!(
            vc[k] >= -0.3 - 1e-6 && vc[k] <= 0.6 + 1e-6,
            "vc = {}",
            vc[k]
        );
        assert!(wc[k].abs() <= 1.0 + 1e-6, "wc = {}", wc[k]);
        if k > 0 {
            assert!(
                (vc[k] - vc[k - 1]).abs() <= mpc.accel_max[0] * h + 1e-6,
                "v rate at {k}"
            );
            assert!(
                (wc[k] - wc[k - 1]).abs() <= mpc.accel_max[1] * h + 1e-6,
                "w rate at {k}"
            );
        }
    }
    assert!(col(&t, "mpc_fallback").iter().all(|&f| f == 0.0));
    let e = max_error_after(&t, 8.0);
    assert!(e < 0.01, "max error after 8 s: {e}");
}

#[test]
fn sensor_noise_is_seeded_and_delay_degrades_tracking() {
    let noisy = |seed: u64, delay: u32| {
        let mut s = builtin::builtin("paper-asmdc").unwrap();
        s.sim.sensor = GaussianSensor {
            pose_std: [1e-3, 1e-3, 5e-3],
            velocity_std: [5e-3, 1e-2],
            delay,
            seed,
        };
        s
    };
    let (a, b, c) = (run(&noisy(1, 0)), run(&noisy(1, 0)), run(&noisy(2, 0)));
    assert_eq!(col(&a, "tau_r"), col(&b, "tau_r"), "same seed, same run");
    assert_ne!(
        col(&a, "tau_r"),
        col(&c, "tau_r"),
        "another seed, other noise"
    );
    let clean = max_error_after(&run(&builtin::builtin("paper-asmdc").unwrap()), 15.0);
    let with_noise = max_error_after(&a, 15.0);
    // 3 ms: the paper's loop tolerates it; from 5 ms on its torque oscillates (see the notes).
    let delayed = max_error_after(&run(&noisy(1, 3)), 15.0);
    assert!(
        clean < with_noise && with_noise < delayed,
        "{clean} {with_noise} {delayed}"
    );
    // The trace and the metrics see the true state: x is the plant's, not the measurement.
    let t = run(&noisy(1, 0));
    let (x, v) = (col(&t, "x"), col(&t, "v"));
    for k in 0..t.len() - 1 {
        // x' = v cos(phi): a step moves x by at most max |v| h, far less than the 1 mm noise.
        let bound = v[k].abs().max(v[k + 1].abs()) * 1e-3 * 1.01 + 1e-9;
        assert!((x[k + 1] - x[k]).abs() <= bound, "row {k}: x jumps");
    }
}

#[test]
fn every_new_law_refuses_bad_parameters_by_name_and_round_trips() {
    // The paper scenario with each new law, as TOML.
    let dynamic = |d: Box<dyn DynamicLaw>| paper_with(d).to_toml();
    let kinematic = |k: Box<dyn wmr::KinematicLaw>| {
        let mut s = paper_with(Box::new(Law(Asmdc::PAPER)));
        s.kinematic = k;
        s.to_toml()
    };
    let ct = dynamic(Box::new(Law(ComputedTorque::default())));
    let st = dynamic(Box::new(Law(SuperTwisting::default())));
    let qp = dynamic(Box::new(Law(TorqueQp::default())));
    let asmdc = dynamic(Box::new(Law(Asmdc::PAPER)));
    let pp = kinematic(Box::new(Law(PurePursuit::default())));
    let mpc = kinematic(Box::<LtvMpc>::default());
    // (file, line as written, edited line, the field the error must name)
    let cases = [
        (
            &ct,
            "kp = [10.0, 10.0]",
            "kp = [0.0, 10.0]",
            "`dynamic.kp[0]`",
        ),
        (
            &ct,
            "ki = [25.0, 25.0]",
            "ki = [25.0, -1.0]",
            "`dynamic.ki[1]`",
        ),
        (&st, "beta = 5.0", "beta = -5.0", "`dynamic.beta`"),
        (&qp, "tau_max = 5.0", "tau_max = 0.0", "`dynamic.tau_max`"),
        (
            &qp,
            "rho = [50.0, 50.0]",
            "rho = [50.0, 0.0]",
            "`dynamic.law.rho[1]`",
        ),
        (&qp, "lambda = 0.0", "lambda = -1.0", "`dynamic.lambda`"),
        (
            &qp,
            "weights = [1.0, 1.0]",
            "weights = [1.0, 0.0]",
            "`dynamic.weights[1]`",
        ),
        (
            &qp,
            "tau_max = 5.0",
            "tau_max = 5.0\nmotor = { stall_torque = 2.0, free_speed = 0.0 }",
            "`dynamic.motor.free_speed`",
        ),
        (
            &asmdc,
            "gamma0 = [0.0, 0.0]",
            "gamma0 = [0.0, 0.0]\nsigma = [-0.1, 0.0]",
            "`dynamic.sigma[0]`",
        ),
        (
            &asmdc,
            "gamma0 = [0.0, 0.0]",
            "gamma0 = [0.0, 0.0]\ndead_zone = [0.0, nan]",
            "`dynamic.dead_zone[1]`",
        ),
        (
            &pp,
            "lookahead = 0.3",
            "lookahead = 0.0",
            "`kinematic.lookahead`",
        ),
        (&pp, "k_s = 2.0", "k_s = -2.0", "`kinematic.k_s`"),
        (&mpc, "horizon = 10", "horizon = 0", "`kinematic.horizon`"),
        (&mpc, "step = 0.1", "step = 0.0", "`kinematic.step`"),
        (&mpc, "r = [0.1, 0.1]", "r = [0.0, 0.1]", "`kinematic.r[0]`"),
        (
            &mpc,
            "v_range = [-1.0, 1.0]",
            "v_range = [1.0, -1.0]",
            "`kinematic.v_range`",
        ),
        (
            &asmdc,
            "[sim]",
            "[sim]\nsensor = { delay = 100 }",
            "`sim.sensor.delay`",
        ),
        (
            &asmdc,
            "[sim]",
            "[sim]\nsensor = { pose_std = [0.0, -1.0, 0.0] }",
            "`sim.sensor.pose_std[1]`",
        ),
        (
            &asmdc,
            "type = \"differential_drive\"",
            "type = \"differential_drive\"\ntorque_limit = -5.0",
            "`plant.torque_limit`",
        ),
    ];
    for (text, from, to, field) in cases {
        assert!(text.contains(from), "case does not apply: {from}\n{text}");
        let back = Scenario::from_toml(text, "ok.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(&back.to_toml(), text, "round trip");
        let e = Scenario::from_toml(&text.replacen(from, to, 1), "bad.toml")
            .err()
            .unwrap_or_else(|| panic!("accepted {to}"))
            .to_string();
        assert!(e.contains(field), "expected {field}: {e}");
    }
}

#[test]
fn ltv_mpc_structured_solver_tracks_like_clarabel_on_every_compare_scenario() {
    use wmr::laws::MpcSolver;
    for case in wmr::studies::compare::cases() {
        let run_with = |solver: MpcSolver| {
            let mut s = case.scenario.clone();
            s.sim.t_end = 6.0;
            s.windows.clear();
            s.kinematic = Box::new(LtvMpc {
                solver,
                ..LtvMpc::default()
            });
            let mut t = Trace::new();
            // A run may diverge (plain ASMDC on saturating motors does); both must alike.
            let r = s.run(&mut t).is_ok();
            (t, r)
        };
        let ((a, ra), (b, rb)) = (
            run_with(MpcSolver::Structured),
            run_with(MpcSolver::Clarabel),
        );
        assert_eq!((ra, a.len()), (rb, b.len()), "{}", case.name);
        let (ax, ay, bx, by) = (col(&a, "x"), col(&a, "y"), col(&b, "x"), col(&b, "y"));
        let worst = (0..a.len())
            .map(|k| (ax[k] - bx[k]).hypot(ay[k] - by[k]))
            .fold(0.0, f64::max);
        // The realistic robot's loop (slip, an EKF fed by quantized encoders) amplifies the
        // solvers' last-digit differences; there both must still track alike to 0.1 mm.
        let tolerance = if case.name == "realistic" { 1e-4 } else { 1e-6 };
        assert!(
            worst < tolerance,
            "{}: positions differ by {worst} m",
            case.name
        );
        assert!(
            col(&a, "mpc_fallback").iter().all(|&f| f == 0.0),
            "{}",
            case.name
        );
    }
}
