//! Per-step cost of every law, of the paper pair through the framework's traits against a
//! hand-inlined version, of one plant RK4 step, and of a whole paper scenario.
//!
//! `cargo bench` (all) or `cargo bench -- step/pair` (a group). Targets and measured values:
//! PERFORMANCE.md.

#[path = "support/inlined.rs"]
mod inlined;
#[path = "../tests/support/straight_line.rs"]
mod straight_line;

use criterion::Throughput;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use wmr::controllers::{
    Asmdc, Backstepping, ComputedTorque, Inner, LtvMpc, PurePursuit, QpSolver, Smdc, SuperTwisting,
    Switching, TorqueQp,
};
use wmr::core::plant::{rk4_step, StagePerturbations};
use wmr::plants::DifferentialDrive;
use wmr::studies::builtin;
use wmr::studies::montecarlo;
use wmr::{
    DynamicInput, DynamicLaw, KinematicInput, KinematicLaw, Metrics, Perturbation, Plant,
    PlantState, Pose, PoseError, RefSample, Reference, Setup, Trace, Vec2,
};

/// A mid-run operating point of the paper scenario (t = 12 s, disturbance on).
struct Point {
    t: f64,
    state: PlantState,
    reference: RefSample,
}

fn point() -> Point {
    let t = 12.0;
    let reference = wmr::core::reference::Sinusoid::default().sample(t);
    let p = reference.pose;
    let state = PlantState {
        pose: Pose::new(p.x - 0.002, p.y + 0.001, p.phi + 0.01),
        nu: reference.nu + Vec2::new(0.003, -0.02),
    };
    Point {
        t,
        state,
        reference,
    }
}

fn setup() -> Setup {
    let plant = DifferentialDrive::default();
    Setup {
        control_period: 1e-3,
        input: plant.input_kind(),
        nominal: plant.nominal_model(),
    }
}

fn dynamic_laws() -> Vec<(&'static str, Box<dyn DynamicLaw>)> {
    vec![
        ("smdc", Box::new(Smdc::default())),
        (
            "smdc_atan",
            Box::new(Smdc::new(
                5.0,
                [2.0, 2.0],
                Switching::Atan { eps: [0.05, 0.05] },
            )),
        ),
        ("asmdc", Box::new(Asmdc::default())),
        ("super_twisting", Box::new(SuperTwisting::default())),
        ("computed_torque", Box::new(ComputedTorque::default())),
        (
            "torque_qp_inactive",
            Box::new(TorqueQp::new(Inner::Asmdc(Asmdc::default()), 5.0)),
        ),
        // A 0.05 N m limit binds at this operating point: the QP is solved every step.
        ("torque_qp_exact_active", Box::new(limited(QpSolver::Exact))),
        (
            "torque_qp_clarabel_active",
            Box::new(limited(QpSolver::Clarabel)),
        ),
    ]
}

fn limited(solver: QpSolver) -> TorqueQp {
    let mut q = TorqueQp::new(Inner::Asmdc(Asmdc::default()), 0.05);
    q.solver = solver;
    q
}

fn kinematic_laws() -> Vec<(&'static str, Box<dyn KinematicLaw>)> {
    vec![
        ("backstepping", Box::new(Backstepping::default())),
        ("pure_pursuit", Box::new(PurePursuit::default())),
        ("ltv_mpc", Box::new(LtvMpc::default())),
    ]
}

fn laws(c: &mut Criterion) {
    let p = point();
    let mut g = c.benchmark_group("step");
    for (name, mut law) in kinematic_laws() {
        law.prepare(1e-3).unwrap();
        g.bench_function(format!("kinematic/{name}"), |b| {
            b.iter(|| {
                let error = PoseError::between(&p.reference.pose, &p.state.pose);
                let input = KinematicInput {
                    t: p.t,
                    pose: p.state.pose,
                    nu: p.state.nu,
                    reference: &p.reference,
                    error,
                };
                black_box(law.command(black_box(&input)))
            })
        });
    }
    let mut kin: Box<dyn KinematicLaw> = Box::new(Backstepping::default());
    kin.prepare(1e-3).unwrap();
    let command = {
        let error = PoseError::between(&p.reference.pose, &p.state.pose);
        kin.command(&KinematicInput {
            t: p.t,
            pose: p.state.pose,
            nu: p.state.nu,
            reference: &p.reference,
            error,
        })
        .command
    };
    for (name, mut law) in dynamic_laws() {
        law.prepare(&setup()).unwrap();
        let input = DynamicInput {
            t: p.t,
            nu: p.state.nu,
            command,
        };
        g.bench_function(format!("dynamic/{name}"), |b| {
            b.iter(|| {
                // Reset first, so that integrators do not drift over 10^8 identical samples
                // (a wound-up law would time a different branch: a saturated QP, say).
                law.reset();
                black_box(law.control(black_box(&input)))
            })
        });
    }
    // The same pair through the traits with static dispatch, as a `Simulator` built from
    // concrete types runs it.
    let (mut bs, mut asmdc) = (Backstepping::default(), Asmdc::default());
    asmdc.prepare(&setup()).unwrap();
    g.bench_function("pair/static/backstepping+asmdc", |b| {
        b.iter(|| pair_step(&mut bs, &mut asmdc, &p))
    });
    for (name, mut law) in dynamic_laws()
        .into_iter()
        .filter(|(n, _)| *n == "smdc" || *n == "asmdc")
    {
        law.prepare(&setup()).unwrap();
        g.bench_function(format!("pair/backstepping+{name}"), |b| {
            b.iter(|| pair_step(&mut *kin, &mut *law, &p))
        });
    }
    let mut inlined = straight_line::Loop {
        q: [
            p.state.pose.x,
            p.state.pose.y,
            p.state.pose.phi,
            p.state.nu[0],
            p.state.nu[1],
        ],
        ..Default::default()
    };
    let r = &p.reference;
    let sl_ref = straight_line::Ref {
        xr: r.pose.x,
        yr: r.pose.y,
        phir: r.pose.phi,
        vr: r.nu[0],
        wr: r.nu[1],
        vr_dot: r.nu_dot[0],
        wr_dot: r.nu_dot[1],
    };
    let q = [
        p.state.pose.x,
        p.state.pose.y,
        p.state.pose.phi,
        p.state.nu[0],
        p.state.nu[1],
    ];
    let rr = [
        r.pose.x,
        r.pose.y,
        r.pose.phi,
        r.nu[0],
        r.nu[1],
        r.nu_dot[0],
        r.nu_dot[1],
    ];
    let mut fast = inlined::State::default();
    {
        // Both compute the same law: check it once before timing.
        let mut asmdc = Asmdc::default();
        asmdc.prepare(&setup()).unwrap();
        let error = PoseError::between(&r.pose, &p.state.pose);
        let k = kin.command(&KinematicInput {
            t: p.t,
            pose: p.state.pose,
            nu: p.state.nu,
            reference: r,
            error,
        });
        let framework = asmdc.control(&DynamicInput {
            t: p.t,
            nu: p.state.nu,
            command: k.command,
        });
        let by_hand = inlined::step(&mut fast, &q, &rr);
        for (f, h) in framework.u.iter().zip(by_hand) {
            assert!((f - h).abs() < 1e-12 * (1.0 + h.abs()), "{f} vs {h}");
        }
    }
    g.bench_function("pair/fast_inlined_backstepping+asmdc", |b| {
        b.iter(|| {
            fast = inlined::State::default();
            black_box(inlined::step(&mut fast, black_box(&q), black_box(&rr)))
        })
    });
    g.bench_function("pair/hand_inlined_backstepping+asmdc", |b| {
        b.iter(|| {
            (inlined.z, inlined.g) = ([0.0; 2], [0.0; 2]);
            black_box(inlined.control(black_box(p.t), black_box(&sl_ref)))
        })
    });
    g.finish();
}

/// One controller step of the pair at the operating point, generic over the laws.
#[inline]
fn pair_step<K: KinematicLaw + ?Sized, D: DynamicLaw + ?Sized>(
    kin: &mut K,
    law: &mut D,
    p: &Point,
) -> wmr::DynamicOutput {
    law.reset();
    let (pose, nu, reference) = (
        black_box(p.state.pose),
        black_box(p.state.nu),
        black_box(&p.reference),
    );
    let error = PoseError::between(&reference.pose, &pose);
    let k = kin.command(&KinematicInput {
        t: p.t,
        pose,
        nu,
        reference,
        error,
    });
    black_box(law.control(&DynamicInput {
        t: p.t,
        nu,
        command: k.command,
    }))
}

fn plant(c: &mut Criterion) {
    let p = point();
    let plant = DifferentialDrive::default();
    let disturbances = builtin::builtin("paper-asmdc").unwrap().disturbances;
    let u = Vec2::new(0.4, -0.3);
    let at = |t: f64| Perturbation::at(&disturbances, t);
    c.bench_function("plant/rk4_step/differential_drive", |b| {
        b.iter(|| {
            let t = black_box(p.t);
            // As the simulator does: the start value is carried from the previous step.
            let d = StagePerturbations {
                start: Perturbation::default(),
                mid: at(t + 5e-4),
                end: at(t + 1e-3),
            };
            black_box(rk4_step(&plant, t, 1e-3, black_box(&p.state), &u, &d))
        })
    });
}

fn scenario(c: &mut Criterion) {
    let s = builtin::builtin("paper-asmdc").unwrap();
    let mut g = c.benchmark_group("scenario/paper_asmdc_30s");
    g.sample_size(20);
    g.bench_function("trace", |b| {
        b.iter(|| {
            let mut t = Trace::new();
            s.run(&mut t).unwrap();
            black_box(t.len())
        })
    });
    g.bench_function("metrics_only", |b| {
        b.iter(|| {
            let mut m = Metrics::new(&s.windows);
            s.run(&mut m).unwrap();
            black_box(m.window("all"))
        })
    });
    g.finish();
}

/// Monte Carlo throughput (runs per second) of 32 paper-asmdc runs on 1 and 2 threads.
fn monte_carlo(c: &mut Criterion) {
    let s = builtin::builtin("paper-asmdc").unwrap();
    let spec = montecarlo::spec_with(&s, Some(32), Some(1), None, None);
    let mut g = c.benchmark_group("montecarlo/paper_asmdc_30s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(spec.runs));
    for threads in [1, 2] {
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(montecarlo::run(&s, &spec, Some(threads), false).unwrap()))
        });
    }
    g.finish();
}

fn short() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
}

criterion_group! {
    name = benches;
    config = short();
    targets = laws, plant, scenario, monte_carlo
}
criterion_main!(benches);
