//! What the estimators' C entry points refuse, and that a refusal changes nothing: setup
//! values and EKF parameters outside their rules or ranges (code, field, value in the
//! message), NULL arguments, and a step's non-finite or out-of-range measurement (code, field,
//! the estimate left as it was, and the next steps bit for bit those of a twin that never saw
//! the bad sample); a measurement whose flag is off is not read.

#[path = "support/estimators.rs"]
mod support;

use std::ptr::{null, null_mut};
use support::*;
use wmr_capi::*;
use wmr_controllers::Ekf;

/// A refused value: the field it names, how to set it, the value.
type SetupCase = (&'static str, fn(&mut WmrEstimatorSetup, f64), f64);
/// A refused EKF parameter: the field, how to spoil it.
type EkfCase = (&'static str, fn(&mut WmrEkfParams));

fn ekf_table() -> toml::Table {
    toml::Table::try_from(Ekf::default())
        .map(|mut t| {
            t.insert("type".into(), "ekf".into());
            t
        })
        .unwrap()
}

fn refused(setup: &WmrEstimatorSetup, params: &WmrEkfParams) -> WmrError {
    let mut err = WmrError::default();
    // SAFETY: valid structs.
    let h = unsafe { wmr_ekf_new(setup, params, &mut err) };
    assert!(h.is_null(), "{setup:?} {params:?} accepted");
    err
}

#[test]
fn bad_setups_are_refused_by_field_for_every_estimator() {
    let ekf = WmrEkfParams::from(Ekf::default());
    let cases: [SetupCase; 9] = [
        ("setup.control_period", |s, v| s.control_period = v, 0.0),
        ("setup.control_period", |s, v| s.control_period = v, 11.0),
        ("setup.wheel_radius", |s, v| s.wheel_radius = v, f64::NAN),
        ("setup.half_track", |s, v| s.half_track = v, -0.1),
        ("setup.half_track", |s, v| s.half_track = v, 101.0),
        ("setup.pose.x", |s, v| s.pose.x = v, f64::INFINITY),
        ("setup.pose.phi", |s, v| s.pose.phi = v, 2e6),
        ("setup.nu[1]", |s, v| s.nu[1] = v, f64::NAN),
        ("setup.nu[0]", |s, v| s.nu[0] = v, -2e9),
    ];
    for (field, set, value) in cases {
        let mut s = SETUP;
        set(&mut s, value);
        let err = refused(&s, &ekf);
        assert_eq!(err.code, WMR_ERROR_PARAMETER, "{field}");
        assert_eq!(err.field_str(), field);
        assert!(
            err.message_str().contains(&format!("{value:?}")),
            "{}",
            err.message_str()
        );
        let mut e2 = WmrError::default();
        let odometry = WmrOdometryParams { use_gyro: 1 };
        // SAFETY: valid structs.
        unsafe {
            assert!(wmr_perfect_new(&s, &mut e2).is_null(), "perfect: {field}");
            assert_eq!(e2.field_str(), field);
            assert!(
                wmr_odometry_new(&s, &odometry, &mut e2).is_null(),
                "odometry: {field}"
            );
            assert_eq!(e2.field_str(), field);
        }
    }
}

#[test]
fn bad_ekf_parameters_are_refused_by_field() {
    let base = WmrEkfParams::from(Ekf::default());
    let cases: [EkfCase; 6] = [
        ("encoder_std", |p| p.encoder_std = 0.0),
        ("gyro_std", |p| p.gyro_std = f64::NAN),
        ("gyro_bias_walk", |p| p.gyro_bias_walk = -1e-3),
        ("pose_std[1]", |p| p.pose_std[1] = 0.0),
        ("initial_std[5]", |p| p.initial_std[5] = 1e300),
        ("slip_std[0]", |p| p.slip_std[0] = f64::INFINITY),
    ];
    for (field, set) in cases {
        let mut p = base;
        set(&mut p);
        let err = refused(&SETUP, &p);
        assert_eq!(
            (err.code, err.field_str().as_str()),
            (WMR_ERROR_PARAMETER, field)
        );
        assert!(
            err.message_str().starts_with(&format!("`{field}`")),
            "{}",
            err.message_str()
        );
    }
    // NULL arguments are named; a NULL `err` is allowed.
    // SAFETY: NULL pointers are part of the contract.
    unsafe {
        let mut err = WmrError::default();
        assert!(wmr_ekf_new(&SETUP, null(), &mut err).is_null());
        assert_eq!(
            (err.code, err.field_str().as_str()),
            (WMR_ERROR_NULL_ARGUMENT, "params")
        );
        assert!(wmr_odometry_new(null(), &WmrOdometryParams::default(), &mut err).is_null());
        assert_eq!(err.field_str(), "setup");
        assert!(wmr_perfect_new(null(), null_mut()).is_null());
        let mut out = WmrEstimate::default();
        let m = measured(0);
        assert_eq!(
            wmr_estimator_step(null_mut(), 0.0, &m, &mut out),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(wmr_estimator_reset(null_mut()), WMR_ERROR_NULL_ARGUMENT);
        wmr_estimator_free(null_mut());
        let h = c_estimator(&ekf_table(), &SETUP).unwrap();
        assert_eq!(
            wmr_estimator_step(h.0, 0.0, null(), &mut out),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(h.last_error().field_str(), "measurements");
        assert_eq!(
            wmr_estimator_step(h.0, 0.0, &m, null_mut()),
            WMR_ERROR_NULL_ARGUMENT
        );
        assert_eq!(h.last_error().field_str(), "estimate");
    }
}

/// Sets number `k` of a step's input (0: `t`, then the measurements in the order of the
/// paths below) to `v`; returns `t`.
fn corrupt(m: &mut WmrMeasurements, t: f64, k: usize, v: f64) -> f64 {
    match k {
        0 => return v,
        1 => m.state_pose.x = v,
        2 => m.state_pose.y = v,
        3 => m.state_pose.phi = v,
        4 => m.state_nu[0] = v,
        5 => m.state_nu[1] = v,
        6 => m.wheel_angles[0] = v,
        7 => m.wheel_angles[1] = v,
        8 => m.gyro = v,
        9 => m.pose_fix.x = v,
        10 => m.pose_fix.y = v,
        11 => m.pose_fix.phi = v,
        _ => m.pose_fix_age = v,
    }
    t
}

#[rustfmt::skip]
const PATHS: [&str; 13] = [
    "t", "measurements.state_pose.x", "measurements.state_pose.y",
    "measurements.state_pose.phi", "measurements.state_nu[0]", "measurements.state_nu[1]",
    "measurements.wheel_angles[0]", "measurements.wheel_angles[1]", "measurements.gyro",
    "measurements.pose_fix.x", "measurements.pose_fix.y", "measurements.pose_fix.phi",
    "measurements.pose_fix_age",
];

/// Each bad value of each field, and the code it gets.
fn bad_values(k: usize) -> Vec<(f64, i32)> {
    let mut v = vec![
        (f64::NAN, WMR_ERROR_NONFINITE_INPUT),
        (f64::INFINITY, WMR_ERROR_NONFINITE_INPUT),
        (f64::NEG_INFINITY, WMR_ERROR_NONFINITE_INPUT),
        (2e9, WMR_ERROR_INPUT_RANGE),
    ];
    if k == 3 || k == 11 {
        v.push((-2e6, WMR_ERROR_INPUT_RANGE));
    }
    if k == 12 {
        v.push((-0.01, WMR_ERROR_INPUT_RANGE));
    }
    v
}

#[test]
fn a_bad_measurement_is_refused_and_changes_nothing() {
    let table = ekf_table();
    for (k, path) in PATHS.iter().enumerate() {
        for (bad, code) in bad_values(k) {
            let (a, b) = (
                c_estimator(&table, &SETUP).unwrap(),
                c_estimator(&table, &SETUP).unwrap(),
            );
            let (mut out_a, mut out_b) = (WmrEstimate::default(), WmrEstimate::default());
            let at = 19; // a sample with a pose fix
            for i in 0..60 {
                let (t, m) = (i as f64 * H, measured(i));
                if i == at {
                    let mut worse = m;
                    let t_bad = corrupt(&mut worse, t, k, bad);
                    let before = out_a;
                    assert_eq!(a.step(t_bad, &worse, &mut out_a), code, "{} = {bad}", *path);
                    assert_eq!(out_a, before, "the estimate was written");
                    let err = a.last_error();
                    assert_eq!((err.code, err.field_str().as_str()), (code, *path));
                    assert!(
                        err.message_str().contains("refused"),
                        "{}",
                        err.message_str()
                    );
                }
                assert_eq!(a.step(t, &m, &mut out_a), WMR_OK);
                assert_eq!(b.step(t, &m, &mut out_b), WMR_OK);
                assert_eq!(
                    out_a, out_b,
                    "{} = {bad}: the refused step changed the EKF",
                    *path
                );
            }
            assert_eq!(a.last_error().code, WMR_OK);
        }
    }
}

#[test]
fn an_absent_measurement_is_not_read() {
    let table = ekf_table();
    let (a, b) = (
        c_estimator(&table, &SETUP).unwrap(),
        c_estimator(&table, &SETUP).unwrap(),
    );
    let (mut out_a, mut out_b) = (WmrEstimate::default(), WmrEstimate::default());
    for i in 0..40 {
        let (t, m) = (i as f64 * H, measured(i));
        let mut garbage = m;
        if m.has_pose_fix == 0 {
            garbage.pose_fix = WmrPose {
                x: f64::NAN,
                y: 1e300,
                phi: f64::INFINITY,
            };
            garbage.pose_fix_age = -1.0;
        }
        assert_eq!(a.step(t, &garbage, &mut out_a), WMR_OK, "sample {i}");
        assert_eq!(b.step(t, &m, &mut out_b), WMR_OK);
        assert_eq!(out_a, out_b);
        assert_eq!(out_a.has_covariance, 1);
    }
}
