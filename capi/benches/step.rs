//! Per-step cost of the C ABI's steps (`wmr_kinematic_step`, `wmr_dynamic_step`) against the
//! wmr-controllers controller they wrap, called directly: what the boundary (argument and
//! finiteness checks, the saved state) adds to a step.
//!
//! `cargo bench -p wmr-capi --bench step` (or `-- capi/dynamic/asmdc`, a group).
//!
//! Each controller is timed over 1000 consecutive samples of a smooth tracking run (the
//! reference on the paper's sinusoid, the robot a few centimetres and degrees off it), built
//! afresh for each pass, so that no integrator drifts over millions of identical samples.
//! Only the steps are timed.

#[path = "../tests/support/laws.rs"]
mod laws;

use criterion::{criterion_group, criterion_main, Bencher, Criterion};
use laws::{qp, ASMDC, SETUP};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::{Duration, Instant};
use wmr_capi::*;
use wmr_controllers::{
    Asmdc, Build, DynamicController, DynamicInput, InputKind, NominalModel, Setup, TorqueQp, Vec2,
    VelocityCommand,
};

const SAMPLES: usize = 1000;

/// The kinematic inputs of the run: the reference `x_r = 0.3 + 0.2 t`,
/// `y_r = 0.5 + 0.25 sin(0.2 pi t)` from t = 12 s, the robot off it by a few cm and degrees.
fn kinematic_inputs() -> Vec<WmrKinematicInput> {
    (0..SAMPLES)
        .map(|k| {
            let t = 12.0 + k as f64 * 1e-3;
            let (a, om) = (0.25, 0.2 * PI);
            let (s, c) = (om * t).sin_cos();
            let (yd, ydd) = (a * om * c, -a * om * om * s);
            let v2 = 0.04 + yd * yd;
            let phi = yd.atan2(0.2);
            let wobble = (3.0 * t).sin();
            WmrKinematicInput {
                t,
                pose: WmrPose {
                    x: 0.3 + 0.2 * t - 0.02 * wobble,
                    y: 0.5 + a * s + 0.03 * wobble,
                    phi: phi + 0.05 * wobble,
                },
                nu: [v2.sqrt() * 0.98, 0.2 * ydd / v2 + 0.1 * wobble],
                reference: WmrReference {
                    pose: WmrPose {
                        x: 0.3 + 0.2 * t,
                        y: 0.5 + a * s,
                        phi,
                    },
                    nu: [v2.sqrt(), 0.2 * ydd / v2],
                    nu_dot: [yd * ydd / v2.sqrt(), 0.0],
                },
            }
        })
        .collect()
}

/// The dynamic inputs: the backstepping command of each kinematic input, and its velocity.
fn dynamic_inputs(kin: &[WmrKinematicInput]) -> Vec<WmrDynamicInput> {
    let params = WmrBacksteppingParams {
        k1: 10.0,
        k2: 25.0,
        k3: 10.0,
    };
    // SAFETY (here and below): valid pointers to live structs; each handle is freed once.
    let h = unsafe { wmr_backstepping_new(&SETUP, &params, std::ptr::null_mut()) };
    let inputs = kin
        .iter()
        .map(|i| {
            let mut o = WmrKinematicOutput::default();
            assert_eq!(unsafe { wmr_kinematic_step(h, i, &mut o) }, WMR_OK);
            WmrDynamicInput {
                t: i.t,
                nu: i.nu,
                nu_c: o.nu_c,
                nu_c_dot: o.nu_c_dot,
            }
        })
        .collect();
    unsafe { wmr_kinematic_free(h) };
    inputs
}

/// Times `step` per sample over `inputs`, with a state from `fresh()` for each pass.
fn per_step<S, I, T>(
    b: &mut Bencher,
    inputs: &[I],
    fresh: impl Fn() -> S,
    mut step: impl FnMut(&mut S, &I) -> T,
    free: impl Fn(S),
) {
    b.iter_custom(|iters| {
        let (mut total, mut done) = (Duration::ZERO, 0u64);
        while done < iters {
            let mut state = fresh();
            let n = ((iters - done) as usize).min(inputs.len());
            let start = Instant::now();
            for i in &inputs[..n] {
                let out = step(&mut state, black_box(i));
                black_box(&out);
            }
            total += start.elapsed();
            done += n as u64;
            free(state);
        }
        total
    });
}

/// A dynamic handle's C step, on a fresh handle from `new` per pass.
fn c_dynamic(b: &mut Bencher, inputs: &[WmrDynamicInput], new: impl Fn() -> *mut WmrDynamic) {
    per_step(
        b,
        inputs,
        || (new(), WmrDynamicOutput::default()),
        |(h, o), i| {
            let code = unsafe { wmr_dynamic_step(*h, i, o) };
            (code, o.tau[0])
        },
        |(h, _)| unsafe { wmr_dynamic_free(h) },
    );
}

/// The wmr-controllers controller, stepped directly on the same inputs.
fn rust_dynamic<C: DynamicController>(
    b: &mut Bencher,
    inputs: &[WmrDynamicInput],
    fresh: impl Fn() -> C,
) {
    per_step(
        b,
        inputs,
        fresh,
        |c, i| {
            c.control(&DynamicInput {
                t: i.t,
                nu: Vec2::from(i.nu),
                command: VelocityCommand {
                    nu_c: Vec2::from(i.nu_c),
                    nu_c_dot: Vec2::from(i.nu_c_dot),
                },
            })
        },
        drop,
    );
}

fn steps(c: &mut Criterion) {
    let kin = kinematic_inputs();
    let dyn_inputs = dynamic_inputs(&kin);
    let rust_setup = Setup {
        control_period: SETUP.control_period,
        input: InputKind::Torque,
        nominal: Some(NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
    };
    let mut g = c.benchmark_group("capi");
    g.bench_function("kinematic/backstepping", |b| {
        let params = WmrBacksteppingParams {
            k1: 10.0,
            k2: 25.0,
            k3: 10.0,
        };
        per_step(
            b,
            &kin,
            || {
                let h = unsafe { wmr_backstepping_new(&SETUP, &params, std::ptr::null_mut()) };
                (h, WmrKinematicOutput::default())
            },
            |(h, o), i| {
                let code = unsafe { wmr_kinematic_step(*h, i, o) };
                (code, o.nu_c[0])
            },
            |(h, _)| unsafe { wmr_kinematic_free(h) },
        )
    });
    g.bench_function("dynamic/asmdc", |b| {
        c_dynamic(b, &dyn_inputs, || unsafe {
            wmr_asmdc_new(&SETUP, &ASMDC, std::ptr::null_mut())
        })
    });
    g.bench_function("dynamic/torque_qp_asmdc", |b| {
        // The paper's ASMDC limited to 0.3 N m: the limit binds on part of the run.
        let p = WmrTorqueQpParams {
            tau_max: 0.3,
            ..qp(WMR_INNER_ASMDC)
        };
        c_dynamic(b, &dyn_inputs, || unsafe {
            wmr_torque_qp_new(&SETUP, &p, std::ptr::null_mut())
        })
    });
    g.bench_function("rust/asmdc", |b| {
        rust_dynamic(b, &dyn_inputs, || Asmdc::PAPER.build(&rust_setup).unwrap())
    });
    g.bench_function("rust/torque_qp_asmdc", |b| {
        rust_dynamic(b, &dyn_inputs, || {
            TorqueQp::<Asmdc>::new(Asmdc::PAPER, 0.3)
                .build(&rust_setup)
                .unwrap()
        })
    });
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
    targets = steps
}
criterion_main!(benches);
