//! The C ABI never hands back a non-finite number as a result, and a refused step changes
//! nothing, for every law of the ABI (`every_law` must create with every constructor of the
//! header; setup values and torque-QP limits outside their documented ranges: `ranges.rs`):
//! - NaN, +inf or -inf in any input field: `WMR_ERROR_NONFINITE_INPUT`, the field named, the
//!   output struct untouched, and the following steps bit for bit those of a twin controller
//!   that never saw the bad sample;
//! - a heading beyond `WMR_MAX_ANGLE`, or any number beyond `WMR_MAX_INPUT`: `WMR_ERROR_INPUT_RANGE`, likewise;
//! - a step whose output or next state would overflow: `WMR_ERROR_NONFINITE_OUTPUT`, the
//!   state restored (the twin agrees afterwards).

#[path = "support/laws.rs"]
mod laws;

use laws::*;
use std::collections::BTreeSet;
use std::ptr::{null, null_mut};
use wmr_capi::*;

/// The paths of the kinematic input's numbers, in the order of `kin_floats`.
#[rustfmt::skip]
const KIN_FIELDS: [&str; 13] = [
    "input.t", "input.pose.x", "input.pose.y", "input.pose.phi", "input.nu[0]", "input.nu[1]",
    "input.reference.pose.x", "input.reference.pose.y", "input.reference.pose.phi",
    "input.reference.nu[0]", "input.reference.nu[1]",
    "input.reference.nu_dot[0]", "input.reference.nu_dot[1]",
];

/// The paths of the dynamic input's numbers, in the order of `dyn_floats`.
const DYN_FIELDS: [&str; 7] = [
    "input.t",
    "input.nu[0]",
    "input.nu[1]",
    "input.nu_c[0]",
    "input.nu_c[1]",
    "input.nu_c_dot[0]",
    "input.nu_c_dot[1]",
];

/// The functions the committed header declares (the header test keeps it current) whose
/// names end with `suffix`.
fn exported(suffix: &str) -> BTreeSet<String> {
    include_str!("../include/wmr.h")
        .lines()
        .filter(|line| !line.trim_start().starts_with('*') && !line.trim_start().starts_with("/*"))
        .filter_map(|line| {
            let start = line.find("wmr_")?;
            let name = &line[start..line[start..].find('(')? + start];
            name.chars()
                .all(|c| c.is_ascii_lowercase() || c == '_')
                .then(|| name.to_string())
        })
        .filter(|name| name.ends_with(suffix))
        .collect()
}

fn kin_input(v: &[f64]) -> WmrKinematicInput {
    let pose = |x, y, phi| WmrPose { x, y, phi };
    WmrKinematicInput {
        t: v[0],
        pose: pose(v[1], v[2], v[3]),
        nu: [v[4], v[5]],
        reference: WmrReference {
            pose: pose(v[6], v[7], v[8]),
            nu: [v[9], v[10]],
            nu_dot: [v[11], v[12]],
        },
    }
}

fn dyn_input(v: &[f64]) -> WmrDynamicInput {
    WmrDynamicInput {
        t: v[0],
        nu: [v[1], v[2]],
        nu_c: [v[3], v[4]],
        nu_c_dot: [v[5], v[6]],
    }
}

/// A recognizable value for the output struct's numbers, so that a test sees whether a step
/// wrote it.
const SENTINEL: f64 = -12345.678;

fn kin_output(v: &[f64]) -> WmrKinematicOutput {
    WmrKinematicOutput {
        nu_c: [v[0], v[1]],
        nu_c_dot: [v[2], v[3]],
        error: [v[4], v[5], v[6]],
        channels: [v[7], v[8], v[9], v[10], v[11], v[12]],
        n_channels: v[13] as u32,
    }
}

fn kin_output_floats(o: &WmrKinematicOutput) -> Vec<f64> {
    let mut v = vec![o.nu_c[0], o.nu_c[1], o.nu_c_dot[0], o.nu_c_dot[1]];
    v.extend_from_slice(&o.error);
    v.extend_from_slice(&o.channels);
    v.push(f64::from(o.n_channels));
    v
}

fn dyn_output(v: &[f64]) -> WmrDynamicOutput {
    WmrDynamicOutput {
        tau: [v[0], v[1]],
        channels: [v[2], v[3], v[4], v[5], v[6], v[7]],
        n_channels: v[8] as u32,
    }
}

fn dyn_output_floats(o: &WmrDynamicOutput) -> Vec<f64> {
    let mut v = vec![o.tau[0], o.tau[1]];
    v.extend_from_slice(&o.channels);
    v.push(f64::from(o.n_channels));
    v
}

/// The handle's input fields and the next random input, as floats.
fn random_input(h: &Handle, rng: &mut Rng, k: usize) -> (&'static [&'static str], Vec<f64>) {
    match h {
        Handle::Kin(_) => (&KIN_FIELDS, kin_floats(&kinematic_input(rng, k))),
        Handle::Dyn(_) => (&DYN_FIELDS, dyn_floats(&dynamic_input(rng, k))),
    }
}

/// One step of `h` on `input` into the output `out` (as floats, written back): the code.
fn step(h: &Handle, input: &[f64], out: &mut Vec<f64>) -> i32 {
    // SAFETY: a live handle and valid pointers.
    unsafe {
        match *h {
            Handle::Kin(p) => {
                let mut o = kin_output(out);
                let code = wmr_kinematic_step(p, &kin_input(input), &mut o);
                *out = kin_output_floats(&o);
                code
            }
            Handle::Dyn(p) => {
                let mut o = dyn_output(out);
                let code = wmr_dynamic_step(p, &dyn_input(input), &mut o);
                *out = dyn_output_floats(&o);
                code
            }
        }
    }
}

/// `wmr_*_step_error` of `h`.
fn step_error(h: &Handle) -> WmrError {
    let mut err = new_error();
    // SAFETY: a live handle and a writable error.
    let code = unsafe {
        match *h {
            Handle::Kin(p) => wmr_kinematic_step_error(p, &mut err),
            Handle::Dyn(p) => wmr_dynamic_step_error(p, &mut err),
        }
    };
    assert_eq!(code, WMR_OK);
    err
}

fn sentinel(h: &Handle) -> Vec<f64> {
    let mut v = vec![
        SENTINEL;
        match h {
            Handle::Kin(_) => 14,
            Handle::Dyn(_) => 9,
        }
    ];
    // `n_channels`, a u32.
    *v.last_mut().unwrap() = 77.0;
    v
}

/// Steps twins of `law` on the same 30 random inputs, then the first alone on the random
/// input `corrupt` turns bad, which must return `code` and leave the output untouched, then
/// both on 30 more random inputs, which must agree bit for bit. Returns the step error of
/// the refused step.
fn refused_step_changes_nothing(
    name: &str,
    law: &Law,
    code: i32,
    corrupt: impl Fn(&mut [f64]),
) -> WmrError {
    let (a, b) = (law.handle(), law.handle());
    let (mut rng_a, mut rng_b) = (Rng(11), Rng(11));
    let (mut out_a, mut out_b) = (sentinel(&a), sentinel(&b));
    for k in 0..30 {
        let (_, i) = random_input(&a, &mut rng_a, k);
        assert_eq!(step(&a, &i, &mut out_a), WMR_OK, "{name}, step {k}");
        let (_, i) = random_input(&b, &mut rng_b, k);
        assert_eq!(step(&b, &i, &mut out_b), WMR_OK, "{name}, step {k}");
    }
    // A random input of its own, not drawn from the twins' sequence.
    let (_, mut bad) = random_input(&a, &mut Rng(5), 30);
    corrupt(&mut bad);
    let mut out = sentinel(&a);
    assert_eq!(step(&a, &bad, &mut out), code, "{name}: {bad:?}");
    assert_eq!(
        bits(&out),
        bits(&sentinel(&a)),
        "{name}: the output was written"
    );
    let err = step_error(&a);
    assert_eq!(err.code, code, "{name}");
    for k in 30..60 {
        let (_, i) = random_input(&a, &mut rng_a, k);
        assert_eq!(step(&a, &i, &mut out_a), WMR_OK, "{name}, step {k}");
        let (_, i) = random_input(&b, &mut rng_b, k);
        assert_eq!(step(&b, &i, &mut out_b), WMR_OK, "{name}, step {k}");
        assert_eq!(
            bits(&out_a),
            bits(&out_b),
            "{name}, step {k}: the refused step changed the controller"
        );
    }
    err
}

#[test]
fn every_constructor_and_step_of_the_abi_is_covered() {
    let mut covered: BTreeSet<String> = every_law()
        .iter()
        .map(|(_, law)| law.constructor().to_string())
        .collect();
    // The estimators' constructors and step: their checks are tests/estimator_refusals.rs's.
    covered.extend(["wmr_perfect_new", "wmr_odometry_new", "wmr_ekf_new"].map(String::from));
    assert_eq!(
        exported("_new"),
        covered,
        "every `wmr_<law>_new` of capi/include/wmr.h needs a law in tests/support/laws.rs's \
         every_law() (and its checks here)"
    );
    let steps: BTreeSet<String> = [
        "wmr_dynamic_step",
        "wmr_estimator_step",
        "wmr_kinematic_step",
    ]
    .map(String::from)
    .into();
    assert_eq!(
        exported("_step"),
        steps,
        "a new step entry point needs the checks of capi/src/step.rs and tests here"
    );
}

#[test]
fn a_non_finite_input_is_refused_and_changes_nothing() {
    for (name, law) in every_law() {
        let h = law.handle();
        let (fields, _) = random_input(&h, &mut Rng(1), 0);
        for (k, field) in fields.iter().enumerate() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let err = refused_step_changes_nothing(
                    &format!("{name}, {field} = {bad}"),
                    &law,
                    WMR_ERROR_NONFINITE_INPUT,
                    |i| i[k] = bad,
                );
                assert_eq!(err.field_str(), *field, "{name}");
                let m = err.message_str();
                assert!(
                    m.starts_with(&format!("`{field}` is {bad:?}: a step needs finite inputs")),
                    "{name}: {m}"
                );
                assert!(m.contains("state untouched"), "{m}");
            }
        }
    }
}

#[test]
fn the_torque_qp_refuses_nan_instead_of_giving_zero_torque() {
    // Before, a NaN velocity made every edge of the box QP NaN and the law answered 0 N m.
    for (name, law) in every_law()
        .into_iter()
        .filter(|(_, l)| matches!(l, Law::WmrTorqueQpParams(_)))
    {
        let h = law.handle();
        let mut out = sentinel(&h);
        let i = [0.0, f64::NAN, 0.0, 0.2, 0.0, 0.0, 0.0];
        assert_eq!(step(&h, &i, &mut out), WMR_ERROR_NONFINITE_INPUT, "{name}");
        assert_eq!(
            out[..2],
            [SENTINEL, SENTINEL],
            "{name}: a torque was written"
        );
    }
}

#[test]
fn a_heading_beyond_the_limit_is_refused() {
    assert_eq!(WMR_MAX_ANGLE, 1e6);
    for (name, law) in every_law() {
        let h = law.handle();
        let Handle::Kin(_) = h else { continue };
        for (k, field) in [(3, "input.pose.phi"), (8, "input.reference.pose.phi")] {
            for phi in [1e17, -1e17, 1.000_001e6, 1e300] {
                let err = refused_step_changes_nothing(
                    &format!("{name}, {field} = {phi}"),
                    &law,
                    WMR_ERROR_INPUT_RANGE,
                    |i| i[k] = phi,
                );
                assert_eq!(err.field_str(), field);
                let m = err.message_str();
                assert!(
                    m.starts_with(&format!("`{field}` is {phi:?} rad, beyond WMR_MAX_ANGLE")),
                    "{m}"
                );
            }
            // The limit itself is accepted.
            for phi in [1e6, -1e6] {
                let (_, mut i) = random_input(&h, &mut Rng(2), 0);
                i[k] = phi;
                assert_eq!(step(&h, &i, &mut sentinel(&h)), WMR_OK, "{name}: {phi}");
            }
        }
    }
}

#[test]
fn a_finite_glitch_beyond_the_input_bound_is_refused_and_changes_nothing() {
    // `nu[0] = 1e200` is finite, yet taken by an adaptive law it would raise its gains for
    // good: every number of an input is bounded by WMR_MAX_INPUT = 1e9.
    assert_eq!(WMR_MAX_INPUT, 1e9);
    for (name, law) in every_law() {
        let h = law.handle();
        let (fields, _) = random_input(&h, &mut Rng(1), 0);
        for (k, field) in fields.iter().enumerate() {
            let angle = field.ends_with(".phi");
            for bad in [1e200, -1.0000001e9, f64::MAX] {
                let err = refused_step_changes_nothing(
                    &format!("{name}, {field} = {bad:e}"),
                    &law,
                    WMR_ERROR_INPUT_RANGE,
                    |i| i[k] = bad,
                );
                assert_eq!(err.field_str(), *field, "{name}");
                let m = err.message_str();
                let says = if angle {
                    "WMR_MAX_ANGLE"
                } else {
                    "WMR_MAX_INPUT"
                };
                assert!(
                    m.starts_with(&format!("`{field}` is ")) && m.contains(says),
                    "{name}: {m}"
                );
            }
        }
    }
}

#[test]
fn an_overflowing_step_is_refused_and_the_state_restored() {
    // Huge (valid) gains on ordinary inputs: e1 = 3 m times k1 = 1.7e308 overflows.
    let law = Law::WmrBacksteppingParams(WmrBacksteppingParams {
        k1: 1.7e308,
        k2: 1.0,
        k3: 1.0,
    });
    let h = law.handle();
    let mut i = vec![0.0; 13];
    i[6] = 3.0;
    let mut out = sentinel(&h);
    assert_eq!(step(&h, &i, &mut out), WMR_ERROR_NONFINITE_OUTPUT);
    assert_eq!(bits(&out), bits(&sentinel(&h)));
    assert_eq!(step_error(&h).field_str(), "output.nu_c[0]");
}

#[test]
fn a_step_whose_next_state_would_overflow_is_refused_and_undone() {
    // gamma_hat += rho s o h with rho = 1e306, s ~ 2e5 (o ~ 1), h = 1e-3: 2e308, +inf in the
    // state, while this step's torque (from the gamma_hat before, ~1e305) is finite.
    let law = Law::WmrAsmdcParams(WmrAsmdcParams {
        rho: [1e306, 1e306],
        ..ASMDC
    });
    let err = refused_step_changes_nothing(
        "asmdc, rho = 1e306",
        &law,
        WMR_ERROR_NONFINITE_OUTPUT,
        |i| i[3] = 2e5,
    );
    assert_eq!(err.field_str(), "state");
    assert!(
        err.message_str()
            .starts_with("the controller's state (an integral, an adaptive gain) would become"),
        "{}",
        err.message_str()
    );
}

#[test]
fn the_step_error_follows_the_last_step_and_the_reset() {
    let law = Law::WmrAsmdcParams(ASMDC);
    let h = law.handle();
    let good = [0.0, 0.1, 0.0, 0.2, 0.0, 0.0, 0.0];
    let mut bad = good;
    bad[2] = f64::NAN;
    let mut out = sentinel(&h);
    assert_eq!(step(&h, &good, &mut out), WMR_OK);
    let e = step_error(&h);
    assert_eq!(
        (e.code, e.field_str(), e.message_str()),
        (WMR_OK, "".into(), "".into())
    );
    assert_eq!(step(&h, &bad, &mut out), WMR_ERROR_NONFINITE_INPUT);
    assert_eq!(step_error(&h).field_str(), "input.nu[1]");
    h.reset();
    assert_eq!(step_error(&h).code, WMR_OK);
    assert_eq!(step(&h, &bad, &mut out), WMR_ERROR_NONFINITE_INPUT);
    assert_eq!(step(&h, &good, &mut out), WMR_OK);
    assert_eq!(step_error(&h).code, WMR_OK);
    // A NULL input is remembered too; NULL arguments of the query itself are refused.
    let Handle::Dyn(p) = h else { unreachable!() };
    // SAFETY: a live handle; NULL where NULL is tested.
    unsafe {
        assert_eq!(
            wmr_dynamic_step(p, null(), &mut WmrDynamicOutput::default()),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(step_error(&h).field_str(), "input");
        assert_eq!(
            wmr_dynamic_step_error(p, null_mut()),
            WMR_ERROR_NULL_ARGUMENT
        );
        let mut e = new_error();
        assert_eq!(
            wmr_dynamic_step_error(null(), &mut e),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(e.field_str(), "handle");
        assert_eq!(
            wmr_kinematic_step_error(null(), &mut e),
            WMR_ERROR_NULL_ARGUMENT
        );
    }
}
