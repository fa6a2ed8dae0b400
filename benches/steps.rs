//! Per-step cost of every law, of the paper pair through the framework's traits against two
//! hand-inlined versions, of one plant RK4 step, of a whole paper scenario, of its trace CSV and of
//! Monte Carlo.
//!
//! `cargo bench` (all) or `cargo bench -- step/pair` (a group). Targets and measured values:
//! PERFORMANCE.md.
//!
//! Controllers are timed over a recorded stretch of the paper run (1000 consecutive samples
//! from t = 12 s, disturbance on), built afresh for each pass over it: every step sees a
//! realistic, changing input, and no integrator drifts over millions of identical samples.
//! Only the steps are timed (building is not).

#[path = "support/inlined.rs"]
mod inlined;
#[path = "support/recorded.rs"]
mod recorded;
#[path = "../tests/support/straight_line.rs"]
mod straight_line;

use criterion::{criterion_group, criterion_main, Bencher, Criterion, Throughput};
use recorded::{hand_step, kinematic_input, pose, recording, reference};
use std::hint::black_box;
use std::time::{Duration, Instant};
use wmr::batch;
use wmr::controllers::{Asmdc, Backstepping, Build};
use wmr::core::cascade;
use wmr::core::catalog::{self, Kind};
use wmr::core::plant::{rk4_step, StagePerturbations};
use wmr::core::trace::stream_csv;
use wmr::laws::Law;
use wmr::laws::{Inner, QpSolver, TorqueQp};
use wmr::plants::DifferentialDrive;
use wmr::studies::builtin;
use wmr::{
    Cascade, CascadeController, CascadeOutput, DynamicController, DynamicInput, DynamicLaw,
    KinematicController, KinematicLaw, Metrics, Perturbation, Sample, Setup, Trace, Vec2,
};

/// Times `step` per sample over `samples`, with a state from `fresh()` for each pass.
fn per_step<S, T>(
    b: &mut Bencher,
    samples: &[Sample],
    fresh: impl Fn() -> S,
    mut step: impl FnMut(&mut S, &Sample) -> T,
) {
    b.iter_custom(|iters| {
        let (mut total, mut done) = (Duration::ZERO, 0u64);
        while done < iters {
            let mut state = fresh();
            let n = ((iters - done) as usize).min(samples.len());
            let start = Instant::now();
            for s in &samples[..n] {
                // The output is kept where the step wrote it: moving it into `black_box`
                // would copy it, and reading back a just-written output as wider words
                // than it was written with stalls store forwarding (harness, not step).
                let out = step(&mut state, black_box(s));
                black_box(&out);
            }
            total += start.elapsed();
            done += n as u64;
        }
        total
    });
}

fn setup() -> Setup {
    builtin::builtin("paper-asmdc").unwrap().setup()
}

/// Every example of every law of `kind` in the catalog, by name.
fn catalog_laws<T: serde::de::DeserializeOwned>(kind: Kind) -> Vec<(&'static str, T)> {
    catalog::examples(kind).unwrap()
}

/// The catalog's torque laws, plus the QP law with a 0.05 N m limit that binds at every
/// recorded sample (both solvers).
fn dynamic_laws() -> Vec<(&'static str, Box<dyn DynamicLaw>)> {
    let mut laws: Vec<_> = catalog_laws::<Box<dyn DynamicLaw>>(Kind::DynamicLaw)
        .into_iter()
        .filter(|(_, l)| l.build(&setup()).is_ok())
        .collect();
    for (name, solver) in [
        ("torque_qp_exact_active", QpSolver::Exact),
        ("torque_qp_clarabel_active", QpSolver::Clarabel),
    ] {
        let mut q = TorqueQp::new(Inner::Asmdc(Asmdc::PAPER), 0.05);
        q.solver = solver;
        laws.push((name, Box::new(Law(q))));
    }
    laws
}

fn laws(c: &mut Criterion) {
    let samples = recording();
    let setup = setup();
    let mut g = c.benchmark_group("step");
    for (name, law) in catalog_laws::<Box<dyn KinematicLaw>>(Kind::KinematicLaw) {
        g.bench_function(format!("kinematic/{name}"), |b| {
            per_step(
                b,
                &samples,
                || law.build(&setup).unwrap(),
                |k, s| k.command(&kinematic_input(s)),
            )
        });
    }
    // The dynamic laws are fed the paper's backstepping command at each sample.
    let mut bs = Backstepping::PAPER.build(&setup).unwrap();
    let commands: Vec<_> = samples
        .iter()
        .map(|s| bs.command(&kinematic_input(s)).command)
        .collect();
    for (name, law) in dynamic_laws() {
        g.bench_function(format!("dynamic/{name}"), |b| {
            per_step(
                b,
                &samples,
                || law.build(&setup).unwrap(),
                |d, s| {
                    d.control(&DynamicInput {
                        t: s.t,
                        nu: s.state.nu,
                        command: commands[s.k as usize - samples[0].k as usize],
                    })
                },
            )
        });
    }
    // The paper pair: as scenario files run it (the scenario's cascade, built as runs build
    // it: one monomorphized controller behind one trait object), as two trait objects (what any
    // pair of plug-ins runs as), and with static dispatch (a `Simulator` of concrete types).
    let paper = builtin::builtin("paper-asmdc").unwrap();
    let (kin, dynamic) = (Law(Backstepping::PAPER), Law(Asmdc::PAPER));
    g.bench_function("pair/backstepping+asmdc", |b| {
        per_step(
            b,
            &samples,
            || paper.controller().unwrap(),
            |c, s| cascade_step(&mut **c, s),
        )
    });
    g.bench_function("pair/boxed_pair/backstepping+asmdc", |b| {
        per_step(
            b,
            &samples,
            || cascade::pair(&kin, &dynamic, &setup).unwrap(),
            cascade_step,
        )
    });
    // The same cascade fed one operating point a thousand times (the previous benches'
    // setting: libm on the same arguments, every branch predicted).
    let one_point = vec![samples[0]; samples.len()];
    g.bench_function("pair/one_point/backstepping+asmdc", |b| {
        per_step(
            b,
            &one_point,
            || paper.controller().unwrap(),
            |c, s| cascade_step(&mut **c, s),
        )
    });
    g.bench_function("pair/one_point/fast_inlined_backstepping+asmdc", |b| {
        per_step(b, &one_point, inlined::State::default, |st, s| {
            inlined::step(st, &pose(s), &reference(s))
        })
    });
    g.bench_function("pair/static/backstepping+asmdc", |b| {
        per_step(
            b,
            &samples,
            || Cascade {
                kinematic: Backstepping::PAPER.build(&setup).unwrap(),
                dynamic: Asmdc::PAPER.build(&setup).unwrap(),
            },
            cascade_step,
        )
    });
    {
        // All compute the same law: check it once before timing.
        let s = &samples[0];
        let by_hand = inlined::step(&mut inlined::State::default(), &pose(s), &reference(s));
        let fused = cascade_step(&mut *paper.controller().unwrap(), s).dynamic.u;
        let boxed = cascade_step(&mut cascade::pair(&kin, &dynamic, &setup).unwrap(), s)
            .dynamic
            .u;
        assert_eq!(fused, boxed);
        for (f, h) in fused.iter().zip(by_hand) {
            assert!((f - h).abs() < 1e-12 * (1.0 + h.abs()), "{f} vs {h}");
        }
    }
    g.bench_function("pair/fast_inlined_backstepping+asmdc", |b| {
        per_step(b, &samples, inlined::State::default, |st, s| {
            inlined::step(st, &pose(s), &reference(s))
        })
    });
    g.bench_function("pair/hand_inlined_backstepping+asmdc", |b| {
        per_step(b, &samples, straight_line::Loop::default, hand_step)
    });
    g.finish();
}

/// One step of a cascade at a sample, generic over the cascade.
#[inline]
fn cascade_step<C: CascadeController + ?Sized>(c: &mut C, s: &Sample) -> CascadeOutput {
    c.control(&kinematic_input(s))
}

/// LTV-MPC per step at N = 5, 10, 20, 40, our structured solver against clarabel, over the
/// recorded stretch (a closed loop of backstepping + ASMDC, so the MPC sees a real error).
fn mpc(c: &mut Criterion) {
    use wmr::laws::{LtvMpc, MpcSolver};
    let samples = recording();
    let setup = setup();
    let mut g = c.benchmark_group("step/kinematic/ltv_mpc_horizon");
    for n in [5, 10, 20, 40] {
        for (name, solver) in [
            ("structured", MpcSolver::Structured),
            ("clarabel", MpcSolver::Clarabel),
        ] {
            let law = LtvMpc {
                horizon: n,
                solver,
                ..LtvMpc::default()
            };
            g.bench_function(format!("{name}/{n}"), |b| {
                per_step(
                    b,
                    &samples,
                    || law.build(&setup).unwrap(),
                    |k, s| k.command(&kinematic_input(s)),
                )
            });
        }
    }
    g.finish();
}

fn plant(c: &mut Criterion) {
    let samples = recording();
    let p = &samples[0];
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
            black_box(rk4_step(
                &plant,
                t,
                1e-3,
                black_box(&p.state),
                &mut [],
                &u,
                &d,
            ))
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

/// The realistic robot (`realistic-asmdc`: DC motors behind a command delay, slipping wheels,
/// encoders, gyro and pose fixes through the EKF), per simulated second: the first second of
/// its run, metrics only.
fn realistic(c: &mut Criterion) {
    let mut s = builtin::builtin("realistic-asmdc").unwrap();
    s.sim.t_end = 1.0;
    s.windows.clear();
    let mut g = c.benchmark_group("scenario/realistic_asmdc");
    g.sample_size(20);
    g.bench_function("per_simulated_second", |b| {
        b.iter(|| {
            let mut m = Metrics::new(&[]);
            s.run(&mut m).unwrap();
            black_box(m.window("all"))
        })
    });
    g.finish();
}

/// The trace's CSV: a recorded paper run formatted (`Trace::write_csv`, all cores), and the
/// run with its trace streamed as `wmr run` does (`stream_csv`: formatting overlaps the
/// simulation), both into `io::sink`.
fn output(c: &mut Criterion) {
    let s = builtin::builtin("paper-asmdc").unwrap();
    let mut trace = Trace::new();
    s.run(&mut trace).unwrap();
    let mut g = c.benchmark_group("output/paper_asmdc_30s");
    g.sample_size(20);
    g.throughput(Throughput::Elements(
        (trace.len() * trace.columns().len()) as u64,
    ));
    g.bench_function("write_csv", |b| {
        b.iter(|| trace.write_csv(std::io::sink()).unwrap())
    });
    g.bench_function("run_streamed", |b| {
        b.iter(|| {
            let (result, out) = stream_csv(std::io::sink(), |stream| s.run(stream));
            result.unwrap();
            out.unwrap()
        })
    });
    g.finish();
}

/// Monte Carlo throughput (runs per second) of 32 paper-asmdc runs on 1 and 2 threads.
fn monte_carlo(c: &mut Criterion) {
    let s = builtin::builtin("paper-asmdc").unwrap();
    let flags = batch::Flags {
        runs: Some(32),
        seed: Some(1),
        ..Default::default()
    };
    let spec = batch::spec_with(&s, &flags).unwrap();
    let mut g = c.benchmark_group("montecarlo/paper_asmdc_30s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(spec.runs));
    for threads in [1, 2] {
        g.bench_function(format!("threads_{threads}"), |b| {
            b.iter(|| black_box(batch::run(&s, &spec, Some(threads), &|| ()).unwrap()))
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
    targets = laws, mpc, plant, scenario, realistic, output, monte_carlo
}
criterion_main!(benches);
