//! The C ABI from the Rust side (refused parameters: `refusals.rs`, ranges: `ranges.rs`): a
//! reset equals a fresh create; every law's outputs through the ABI equal the
//! wmr-controllers controller's bit for bit on random inputs; NULL arguments are refused
//! without crashing.

#[path = "support/laws.rs"]
mod laws;

use laws::*;
use std::ptr::{null, null_mut};
use wmr_capi::*;
use wmr_controllers::{
    Asmdc, Backstepping, Build, ComputedTorque, Exact, Motor, PurePursuit, Smdc, SuperTwisting,
    Switching, TorqueQp,
};

impl Law {
    /// The wmr-controllers controller these parameters build, as a boxed step function.
    fn rust(&self) -> Stepper {
        let setup = rust_setup();
        // Each step draws its input from the rng and returns (ABI input as floats, outputs).
        match self {
            Law::WmrBacksteppingParams(p) => {
                let c = Backstepping {
                    k1: p.k1,
                    k2: p.k2,
                    k3: p.k3,
                }
                .build(&setup)
                .unwrap();
                kin_stepper(c)
            }
            Law::WmrPurePursuitParams(p) => kin_stepper(
                PurePursuit {
                    lookahead: p.lookahead,
                    k_s: p.k_s,
                }
                .build(&setup)
                .unwrap(),
            ),
            Law::WmrSmdcParams(p) => dyn_stepper(smdc(p).build(&setup).unwrap()),
            Law::WmrAsmdcParams(p) => dyn_stepper(asmdc(p).build(&setup).unwrap()),
            Law::WmrSuperTwistingParams(p) => dyn_stepper(
                SuperTwisting {
                    beta: p.beta,
                    k1: p.k1,
                    k2: p.k2,
                }
                .build(&setup)
                .unwrap(),
            ),
            Law::WmrComputedTorqueParams(p) => {
                dyn_stepper(ComputedTorque { kp: p.kp, ki: p.ki }.build(&setup).unwrap())
            }
            Law::WmrTorqueQpParams(p) => {
                let params = TorqueQp {
                    law: (),
                    tau_max: p.tau_max,
                    motor: (p.motor.enabled != 0).then_some(Motor {
                        stall_torque: p.motor.stall_torque,
                        free_speed: p.motor.free_speed,
                    }),
                    weights: p.weights,
                    lambda: p.lambda,
                    solver: Exact::Exact,
                };
                match p.inner {
                    WMR_INNER_SMDC => dyn_stepper(
                        params
                            .with(smdc(&p.smdc), Exact::Exact)
                            .build(&setup)
                            .unwrap(),
                    ),
                    _ => dyn_stepper(
                        params
                            .with(asmdc(&p.asmdc), Exact::Exact)
                            .build(&setup)
                            .unwrap(),
                    ),
                }
            }
            // A law added later is checked through its catalog examples (`examples()`).
            #[allow(unreachable_patterns)]
            other => panic!(
                "no hand-written Rust controller for {}",
                other.constructor()
            ),
        }
    }
}

fn smdc(p: &WmrSmdcParams) -> Smdc {
    Smdc {
        beta: p.beta,
        k: p.k,
        switching: match p.switching {
            WMR_SWITCHING_SGN => Switching::Sgn,
            _ => Switching::Atan { eps: p.eps },
        },
    }
}

fn asmdc(p: &WmrAsmdcParams) -> Asmdc {
    Asmdc {
        beta: p.beta,
        eps: p.eps,
        rho: p.rho,
        gamma0: p.gamma0,
        sigma: p.sigma,
        dead_zone: p.dead_zone,
    }
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

#[test]
fn abi_outputs_equal_the_rust_controllers_bit_for_bit() {
    let hand = hand_cases().into_iter().map(|(name, law)| {
        let rust = law.rust();
        (name, law, rust)
    });
    let cases: Vec<_> = hand.chain(examples()).collect();
    // The catalog's examples of the built laws with a C struct are among them.
    let from_catalog = cases.iter().filter(|(n, ..)| n.starts_with("catalog "));
    assert!(from_catalog.count() >= 7);
    for (name, law, mut rust) in cases {
        let abi = law.handle();
        let (mut rng_a, mut rng_r) = (Rng(7), Rng(7));
        let mut saturated = 0;
        for k in 0..400 {
            let (in_a, out_a) = abi.step(&mut rng_a, k);
            let (in_r, out_r) = rust(&mut rng_r, k);
            assert_eq!(bits(&in_a), bits(&in_r), "{name}: same input");
            assert_eq!(
                bits(&out_a),
                bits(&out_r),
                "{name}, step {k}: ABI {out_a:?} != Rust {out_r:?}"
            );
            if name.starts_with("torque_qp") && out_a.last() == Some(&1.0) {
                saturated += 1;
            }
        }
        if name.starts_with("torque_qp") {
            // The comparison covers both branches of the QP law.
            assert!(saturated > 10 && saturated < 390, "{name}: {saturated}");
        }
    }
}

#[test]
fn channel_names_are_the_controllers() {
    let expect: &[(&str, &[&str])] = &[
        ("backstepping", &["L1"]),
        ("pure_pursuit", &["kappa"]),
        ("smdc_sgn", &["s1", "s2"]),
        ("asmdc", &["s1", "s2", "gamma1", "gamma2"]),
        ("computed_torque", &["ec1", "ec2"]),
        ("torque_qp_smdc", &["s1", "s2", "saturated"]),
        (
            "torque_qp_asmdc",
            &["s1", "s2", "gamma1", "gamma2", "saturated"],
        ),
    ];
    for (name, law) in every_law() {
        let h = law.handle();
        let names = h.channel_names();
        // The count agrees with what a step reports.
        let (_, out) = h.step(&mut Rng(1), 0);
        let n_out = out.len() - if matches!(h, Handle::Kin(_)) { 7 } else { 2 };
        assert_eq!(names.len(), n_out, "{name}: {names:?}");
        if let Some((_, e)) = expect.iter().find(|(n, _)| *n == name) {
            assert_eq!(names, *e, "{name}");
        }
    }
}

#[test]
fn reset_equals_a_fresh_create() {
    for (name, law) in every_law() {
        let used = law.handle();
        let mut rng = Rng(99);
        for k in 0..100 {
            used.step(&mut rng, k);
        }
        used.reset();
        let fresh = law.handle();
        let (mut rng_u, mut rng_f) = (Rng(3), Rng(3));
        for k in 0..100 {
            let (_, a) = used.step(&mut rng_u, k);
            let (_, b) = fresh.step(&mut rng_f, k);
            assert_eq!(bits(&a), bits(&b), "{name}, step {k} after reset");
        }
    }
    // And the reset matters: a stateful law that is NOT reset answers differently.
    let law = Law::WmrAsmdcParams(ASMDC);
    let (used, fresh) = (law.handle(), law.handle());
    for k in 0..100 {
        used.step(&mut Rng(k as u64), k);
    }
    let (_, a) = used.step(&mut Rng(5), 0);
    let (_, b) = fresh.step(&mut Rng(5), 0);
    assert_ne!(bits(&a), bits(&b));
}

#[test]
fn success_clears_the_error_and_a_null_error_pointer_is_fine() {
    let mut err = new_error();
    let h = Law::WmrAsmdcParams(ASMDC).create(&SETUP, &mut err);
    assert!(h.is_some());
    assert_eq!(err.code, WMR_OK);
    assert_eq!(err.field_str(), "");
    assert_eq!(err.message_str(), "");
    let bad = WmrAsmdcParams {
        beta: -1.0,
        ..ASMDC
    };
    // SAFETY: valid pointers, and NULL for `err`.
    let p = unsafe { wmr_asmdc_new(&SETUP, &bad, null_mut()) };
    assert!(p.is_null());
}

#[test]
fn error_strings_are_terminated_within_their_arrays() {
    let mut err = new_error();
    let law = Law::WmrSuperTwistingParams(WmrSuperTwistingParams {
        beta: 5.0,
        k1: [1.0, 9.5],
        k2: [44.0, 44.0],
    });
    assert!(law.create(&SETUP, &mut err).is_none());
    assert!(err.field.contains(&0));
    assert!(err.message.contains(&0));
    // The whole sentence fits, fix included: nothing was cut.
    let m = err.message_str();
    assert!(m.starts_with("`k1[0]`: the condition k1 > sqrt(k2)"), "{m}");
    assert!(m.ends_with("raise k1 or lower k2"), "{m}");
}

#[test]
fn null_arguments_are_refused_without_crashing() {
    let mut err = new_error();
    // SAFETY (whole test): every pointer is NULL or valid.
    unsafe {
        let bs = WmrBacksteppingParams {
            k1: 1.0,
            k2: 1.0,
            k3: 1.0,
        };
        assert!(wmr_backstepping_new(null(), &bs, &mut err).is_null());
        assert_eq!(err.code, WMR_ERROR_NULL_ARGUMENT);
        assert_eq!(err.field_str(), "setup");
        assert!(err.message_str().contains("`setup` is NULL"));
        assert!(wmr_asmdc_new(&SETUP, null(), &mut err).is_null());
        assert_eq!(
            (err.code, err.field_str().as_str()),
            (WMR_ERROR_NULL_ARGUMENT, "params")
        );
        let kinematic: [fn(&mut WmrError) -> bool; 2] = [
            |e| wmr_pure_pursuit_new(&SETUP, null(), e).is_null(),
            |e| wmr_backstepping_new(&SETUP, null(), e).is_null(),
        ];
        for f in kinematic {
            let mut err = new_error();
            assert!(f(&mut err));
            assert_eq!(err.code, WMR_ERROR_NULL_ARGUMENT);
        }
        let dynamic: [fn(&mut WmrError) -> bool; 5] = [
            |e| wmr_smdc_new(&SETUP, null(), e).is_null(),
            |e| wmr_super_twisting_new(&SETUP, null(), e).is_null(),
            |e| wmr_computed_torque_new(&SETUP, null(), e).is_null(),
            |e| wmr_torque_qp_new(&SETUP, null(), e).is_null(),
            |e| wmr_torque_qp_new(null(), &qp(WMR_INNER_SMDC), e).is_null(),
        ];
        for f in dynamic {
            let mut err = new_error();
            assert!(f(&mut err));
            assert_eq!(err.code, WMR_ERROR_NULL_ARGUMENT);
        }
        assert!(wmr_asmdc_new(null(), null(), null_mut()).is_null());

        let k = wmr_backstepping_new(&SETUP, &bs, &mut err);
        let d = wmr_asmdc_new(&SETUP, &ASMDC, &mut err);
        assert!(!k.is_null() && !d.is_null());
        let (ki, di) = (
            kinematic_input(&mut Rng(1), 0),
            dynamic_input(&mut Rng(1), 0),
        );
        let (mut ko, mut dout) = (WmrKinematicOutput::default(), WmrDynamicOutput::default());
        assert_eq!(
            wmr_kinematic_step(null_mut(), &ki, &mut ko),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(
            wmr_kinematic_step(k, null(), &mut ko),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(
            wmr_kinematic_step(k, &ki, null_mut()),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(
            wmr_dynamic_step(null_mut(), &di, &mut dout),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(
            wmr_dynamic_step(d, null(), &mut dout),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(
            wmr_dynamic_step(d, &di, null_mut()),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(wmr_kinematic_reset(null_mut()), WMR_ERROR_NULL_ARGUMENT);
        assert_eq!(wmr_dynamic_reset(null_mut()), WMR_ERROR_NULL_ARGUMENT);
        assert!(wmr_kinematic_channel_name(null(), 0).is_null());
        assert!(wmr_dynamic_channel_name(null(), 0).is_null());
        assert!(wmr_kinematic_channel_name(k, 1).is_null());
        assert!(wmr_dynamic_channel_name(d, 4).is_null());
        assert!(wmr_dynamic_channel_name(d, u32::MAX).is_null());
        wmr_kinematic_free(null_mut());
        wmr_dynamic_free(null_mut());

        // A refused step changed nothing: the handle still answers as a fresh one.
        let fresh = wmr_asmdc_new(&SETUP, &ASMDC, &mut err);
        let (mut a, mut b) = (WmrDynamicOutput::default(), WmrDynamicOutput::default());
        assert_eq!(wmr_dynamic_step(d, &di, &mut a), WMR_OK);
        assert_eq!(wmr_dynamic_step(fresh, &di, &mut b), WMR_OK);
        assert_eq!(a, b);
        wmr_kinematic_free(k);
        wmr_dynamic_free(d);
        wmr_dynamic_free(fresh);
    }
}
