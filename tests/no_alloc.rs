//! The control step allocates nothing: a counting global allocator shows that a step of
//! every law, a plant RK4 step, and the simulator's loop (per sample) allocate zero times.
//! The exception is clarabel's `solve` itself (one allocation per call, inside clarabel:
//! the `solver = "clarabel"` options of `torque_qp` and `ltv_mpc`); our side of those laws
//! (condensing with faer, in-place updates of the solver's data) allocates nothing, which
//! the bound of one allocation per step checks. LTV-MPC's own structured solver allocates
//! nothing at all. Allocations are counted per thread, so the test harness's
//! other threads do not interfere.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made on this thread while `f` runs.
fn allocations(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(|c| c.get());
    f();
    ALLOCATIONS.with(|c| c.get()) - before
}

use std::hint::black_box;
use wmr::core::catalog::{self, Kind};
use wmr::core::plant::{rk4_step, StagePerturbations};
use wmr::laws::{Asmdc, Inner, Law, QpSolver, TorqueQp};
use wmr::plants::{DifferentialDrive, Unicycle};
use wmr::studies::builtin;
use wmr::{
    DynamicInput, DynamicLaw, InputKind, KinematicInput, KinematicLaw, Metrics, Perturbation,
    Plant, PlantState, Pose, PoseError, Reference, Setup, Trace, Vec2,
};

/// Laws whose step calls clarabel's `solve`, which allocates once per call.
const CALLS_CLARABEL: [&str; 2] = ["ltv_mpc_clarabel", "torque_qp_clarabel"];

/// Whether `n` allocations in 100 steps of law `name` are what it may make.
fn allowed(name: &str, n: u64) -> bool {
    if CALLS_CLARABEL.contains(&name) {
        n <= 101
    } else {
        n == 0
    }
}

/// Every example of every law of `kind` in the catalog, by name.
fn catalog_laws<T: serde::de::DeserializeOwned>(kind: Kind) -> Vec<(&'static str, T)> {
    catalog::examples(kind).unwrap()
}

/// Every dynamic law of the catalog, plus the clarabel option of the QP law, with a 0.05 N m
/// limit that binds here (so the QP runs every step).
fn dynamic_laws() -> Vec<(&'static str, Box<dyn DynamicLaw>)> {
    let mut laws = catalog_laws::<Box<dyn DynamicLaw>>(Kind::DynamicLaw);
    for (name, solver) in [
        ("torque_qp_binding", QpSolver::Exact),
        ("torque_qp_clarabel", QpSolver::Clarabel),
    ] {
        let mut q = TorqueQp::new(Inner::Asmdc(Asmdc::PAPER), 0.05);
        q.solver = solver;
        laws.push((name, Box::new(Law(q))));
    }
    laws
}

#[test]
fn no_step_allocates() {
    assert_eq!(
        allocations(|| drop(black_box(vec![1u8]))),
        1,
        "the counter sees allocations"
    );
    let reference = wmr::core::reference::Sinusoid::default();
    let r = reference.sample(3.0);
    let state = PlantState {
        pose: Pose::new(r.pose.x + 0.01, r.pose.y - 0.02, r.pose.phi + 0.1),
        nu: r.nu,
    };
    let input = KinematicInput {
        t: 3.0,
        pose: state.pose,
        nu: state.nu,
        reference: &r,
        error: PoseError::between(&r.pose, &state.pose),
    };
    let mut command = None;
    let mut failures = Vec::new();
    let plant = DifferentialDrive::default();
    let torque = Setup {
        control_period: 1e-3,
        input: InputKind::Torque,
        nominal: plant.nominal_model(),
    };
    let velocity = Setup {
        input: InputKind::Velocity,
        nominal: None,
        ..torque
    };
    let mut kinematic = catalog_laws::<Box<dyn KinematicLaw>>(Kind::KinematicLaw);
    kinematic.push((
        "ltv_mpc_clarabel",
        Box::new(wmr::laws::LtvMpc {
            solver: wmr::laws::MpcSolver::Clarabel,
            ..Default::default()
        }),
    ));
    assert!(kinematic.len() >= 3, "the catalog lists the kinematic laws");
    for (name, law) in kinematic {
        let mut kin = law.build(&torque).unwrap();
        let n = allocations(|| {
            for _ in 0..100 {
                command = Some(black_box(kin.command(black_box(&input))).command);
            }
        });
        if !allowed(name, n) {
            failures.push(format!("{name} allocated {n} times in 100 steps"));
        }
    }
    let command = command.unwrap();

    let laws = dynamic_laws();
    assert!(laws.len() >= 9, "the catalog lists the dynamic laws");
    for (name, law) in laws {
        // A torque law on the torque plant; the passthrough on a velocity plant.
        let mut law = law
            .build(&torque)
            .or_else(|_| law.build(&velocity))
            .unwrap_or_else(|e| panic!("{name} builds on neither plant: {e}"));
        let input = DynamicInput {
            t: 3.0,
            nu: state.nu,
            command,
        };
        let n = allocations(|| {
            for _ in 0..100 {
                black_box(law.control(black_box(&input)));
            }
        });
        if !allowed(name, n) {
            failures.push(format!("{name} allocated {n} times in 100 steps"));
        }
    }

    let disturbances = builtin::builtin("paper-asmdc").unwrap().disturbances;
    let plants: [(&str, Box<dyn Plant>); 2] = [
        ("differential drive", Box::new(plant.clone())),
        ("unicycle", Box::new(Unicycle {})),
    ];
    for (name, p) in plants {
        let n = allocations(|| {
            let mut x = state;
            for j in 0..100 {
                let t = 10.0 + j as f64 * 1e-3;
                let d = StagePerturbations {
                    start: Perturbation::at(&disturbances, t),
                    mid: Perturbation::at(&disturbances, t + 5e-4),
                    end: Perturbation::at(&disturbances, t + 1e-3),
                };
                x = rk4_step(&*p, t, 1e-3, &x, &mut [], &Vec2::new(0.1, -0.1), &d);
            }
            black_box(x);
        });
        if n != 0 {
            failures.push(format!(
                "the {name}'s RK4 step allocated {n} times in 100 steps"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The simulator allocates only while it sets up: a run of 30 s makes exactly as many
/// allocations as a run of 3 s, with metrics and with a trace (preallocated at the start).
#[test]
fn a_run_allocates_only_at_setup() {
    for name in builtin::NAMES {
        let count = |t_end: f64, trace: bool| {
            let mut s = builtin::builtin(name).unwrap();
            s.sim.t_end = t_end;
            s.windows.clear();
            let mut metrics = Metrics::new(&[]);
            let mut t = Trace::new();
            allocations(|| {
                if trace {
                    s.run(&mut (&mut metrics, &mut t)).unwrap();
                } else {
                    s.run(&mut metrics).unwrap();
                }
            })
        };
        for trace in [false, true] {
            let (short, long) = (count(3.0, trace), count(30.0, trace));
            assert_eq!(
                short, long,
                "{name} (trace: {trace}): {short} allocations in 3 s, {long} in 30 s"
            );
        }
    }
}

/// An actuated plant (each catalog actuator on the differential drive) allocates nothing per
/// RK4 step or per output, and a run with one allocates only at setup.
#[test]
fn actuated_plants_allocate_nothing_per_step() {
    use wmr::core::Actuator;
    use wmr::plants::Actuated;
    let actuators = catalog_laws::<Box<dyn Actuator>>(Kind::Actuator);
    assert!(actuators.len() >= 3, "dc_motor, lag, saturation");
    let disturbances = builtin::builtin("paper-asmdc").unwrap().disturbances;
    let state = PlantState {
        pose: Pose::new(0.3, 0.4, 0.2),
        nu: Vec2::new(0.2, 0.1),
    };
    for (name, actuator) in actuators {
        let plant = Actuated::new(Box::new(DifferentialDrive::default()), actuator);
        let mut z = [0.0; wmr::core::MAX_INTERNAL];
        let z = &mut z[..plant.internal_names().len()];
        let mut out = [0.0; wmr::core::MAX_OUTPUTS];
        let out = &mut out[..plant.output_names().len()];
        let n = allocations(|| {
            let mut x = state;
            for j in 0..100 {
                let t = 10.0 + j as f64 * 1e-4;
                let d = StagePerturbations {
                    start: Perturbation::at(&disturbances, t),
                    mid: Perturbation::at(&disturbances, t + 5e-5),
                    end: Perturbation::at(&disturbances, t + 1e-4),
                };
                let u = plant.actuate(&Vec2::new(0.1, -0.1));
                x = rk4_step(&plant, t, 1e-4, &x, z, &u, &d);
                plant.outputs(t, &x, z, &u, out);
            }
            black_box((x, &out));
        });
        assert_eq!(n, 0, "actuator {name}: {n} allocations in 100 steps");
    }
    let count = |t_end: f64| {
        let mut s = builtin::builtin("paper-asmdc").unwrap();
        s.plant = Box::new(Actuated::new(
            Box::new(DifferentialDrive::default()),
            Box::new(wmr::plants::actuator::DcMotor {
                control: wmr::plants::actuator::Control::Pi,
                ..Default::default()
            }),
        ));
        s.sim.t_end = t_end;
        s.windows.clear();
        let mut metrics = Metrics::new(&[]);
        let mut t = Trace::new();
        allocations(|| {
            s.run(&mut (&mut metrics, &mut t)).unwrap();
        })
    };
    assert_eq!(
        count(0.5),
        count(5.0),
        "a run with DC motors allocates only at setup"
    );
}

/// Every sensor and estimator of the catalog measures and estimates without allocating
/// (each started or built once, outside the count).
#[test]
fn no_sensor_or_estimator_step_allocates() {
    use wmr::core::sensing::{EstimatorSetup, EstimatorSpec, Measurements, Sensor, Truth};
    let h = 1e-3;
    let sensors = catalog_laws::<Box<dyn Sensor>>(Kind::Sensor);
    assert!(sensors.len() >= 4, "{} sensors", sensors.len());
    let mut runs: Vec<_> = sensors.iter().map(|(_, s)| s.start(h)).collect();
    let truth = |k: u64| Truth {
        k,
        t: k as f64 * h,
        pose: Pose::new(0.3e-3 * k as f64, 0.0, 0.01 * k as f64),
        nu: Vec2::new(0.3, 0.1),
        wheel_angles: Vec2::new(0.01 * k as f64, 0.009 * k as f64),
        wheel_speeds: Vec2::new(10.0, 9.0),
    };
    let mut measured = Vec::with_capacity(200);
    let n = allocations(|| {
        for k in 0..200 {
            let mut m = Measurements::default();
            for r in runs.iter_mut() {
                r.measure(black_box(&truth(k)), &mut m);
            }
            measured.push(m);
        }
    });
    assert_eq!(n, 0, "200 samples of every sensor");
    assert!(measured.iter().any(|m| m.pose_fix.is_some()), "fixes came");
    let setup = EstimatorSetup {
        control_period: h,
        nominal: Some(wmr::NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
        initial: PlantState::default(),
    };
    for (name, spec) in catalog_laws::<Box<dyn EstimatorSpec>>(Kind::EstimatorSpec) {
        let mut e = spec.build(&setup).unwrap();
        let n = allocations(|| {
            for (k, m) in measured.iter().enumerate() {
                black_box(e.estimate(k as f64 * h, black_box(m)));
            }
        });
        assert_eq!(n, 0, "estimator {name}: {n} allocations in 200 steps");
    }
}
