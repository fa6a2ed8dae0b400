//! The setup and the torque-QP limits of the C ABI have documented ranges: a value outside
//! is refused at creation (code, field and message), the bounds themselves accepted, for every
//! law of the ABI.

#[path = "support/laws.rs"]
mod laws;

use laws::*;
use wmr_capi::*;

/// `law` on `setup` must be refused with `setup.<field>` and the value in the message.
fn setup_refused(name: &str, law: &Law, setup: &WmrSetup, field: &str, value: f64) {
    let mut err = new_error();
    assert!(
        law.create(setup, &mut err).is_none(),
        "{name}: {field} = {value:?} was accepted"
    );
    assert_eq!(err.code, WMR_ERROR_PARAMETER, "{name}");
    assert_eq!(err.field_str(), format!("setup.{field}"), "{name}");
    let m = err.message_str();
    assert!(m.contains(&format!("got {value:?}")), "{name}: {m}");
}

fn accepted(name: &str, law: &Law, setup: &WmrSetup) {
    let mut err = new_error();
    assert!(
        law.create(setup, &mut err).is_some(),
        "{name}: {setup:?} refused: {}",
        err.message_str()
    );
}

#[test]
fn the_control_period_has_a_range_for_every_law() {
    for (name, law) in every_law() {
        for bad in [
            1e308,
            0.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            9.9e-7,
            10.000_001,
        ] {
            let setup = WmrSetup {
                control_period: bad,
                ..SETUP
            };
            setup_refused(name, &law, &setup, "control_period", bad);
        }
        for ok in [1e-6, 10.0] {
            let setup = WmrSetup {
                control_period: ok,
                ..SETUP
            };
            accepted(name, &law, &setup);
        }
    }
    // The message says the range and the fix.
    let mut err = new_error();
    let law = Law::WmrAsmdcParams(ASMDC);
    let setup = WmrSetup {
        control_period: 1e308,
        ..SETUP
    };
    assert!(law.create(&setup, &mut err).is_none());
    assert_eq!(
        err.message_str(),
        "`setup.control_period`: the control period (s) must be in [1e-6, 10.0], got 1e308; \
         give a value in that range"
    );
}

#[test]
fn the_nominal_model_has_ranges_for_every_dynamic_law() {
    type Set = fn(&mut WmrSetup, f64);
    let values: [(&str, Set, f64, f64); 4] = [
        ("mass", |s, v| s.mass = v, 1e-3, 1e6),
        ("inertia", |s, v| s.inertia = v, 1e-6, 1e7),
        ("wheel_radius", |s, v| s.wheel_radius = v, 1e-3, 100.0),
        ("half_track", |s, v| s.half_track = v, 1e-3, 100.0),
    ];
    for (name, law) in every_law() {
        let kinematic = law.is_kinematic();
        for (field, set, min, max) in values {
            let with = |v| {
                let mut s = SETUP;
                set(&mut s, v);
                s
            };
            for bad in [min * 0.999, max * 1.001, 1e308, 0.0, -1.0, f64::NAN] {
                if kinematic {
                    // A kinematic law reads no nominal model.
                    accepted(name, &law, &with(bad));
                } else {
                    setup_refused(name, &law, &with(bad), field, bad);
                }
            }
            for ok in [min, max] {
                accepted(name, &law, &with(ok));
            }
        }
    }
}

#[test]
fn the_torque_qp_limits_have_ranges() {
    type Set = fn(&mut WmrTorqueQpParams, f64);
    let limits: [(&str, Set, f64, f64); 6] = [
        ("tau_max", |p, v| p.tau_max = v, 1e-6, 1e7),
        (
            "motor.stall_torque",
            |p, v| p.motor.stall_torque = v,
            1e-6,
            1e7,
        ),
        ("motor.free_speed", |p, v| p.motor.free_speed = v, 1e-3, 1e6),
        ("weights[0]", |p, v| p.weights[0] = v, 1e-6, 1e6),
        ("weights[1]", |p, v| p.weights[1] = v, 1e-6, 1e6),
        ("lambda", |p, v| p.lambda = v, 0.0, 1e6),
    ];
    for inner in [WMR_INNER_SMDC, WMR_INNER_ASMDC] {
        let mut base = qp(inner);
        base.motor = WmrMotorParams {
            enabled: 1,
            stall_torque: 1.5,
            free_speed: 40.0,
        };
        for (field, set, min, max) in limits {
            let with = |v| {
                let mut p = base;
                set(&mut p, v);
                Law::WmrTorqueQpParams(p)
            };
            for bad in [min * 0.999 - 1e-300, max * 1.001, 1e308, f64::NAN] {
                let mut err = new_error();
                assert!(
                    with(bad).create(&SETUP, &mut err).is_none(),
                    "{field} = {bad:?} accepted"
                );
                assert_eq!(err.code, WMR_ERROR_PARAMETER);
                assert_eq!(err.field_str(), field);
                assert!(err.message_str().contains(&format!("got {bad:?}")));
            }
            for ok in [min, max] {
                accepted(field, &with(ok), &SETUP);
            }
        }
    }
}
