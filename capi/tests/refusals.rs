//! Refused parameters of every law of the C ABI give the right code, field and message, and
//! NULL.

#[path = "support/laws.rs"]
mod laws;

use laws::*;
use wmr_capi::*;
use wmr_controllers::{Asmdc, Build};

/// What a refused parameter must give: NULL, the code, the field, and the sentence that
/// wmr-controllers' BuildError displays.
fn refused(law: Law, setup: &WmrSetup, code: i32, field: &str, message_start: &str) -> String {
    let mut err = new_error();
    assert!(
        law.create(setup, &mut err).is_none(),
        "`{field}` should be refused"
    );
    assert_eq!(err.code, code, "{}", err.message_str());
    assert_eq!(err.field_str(), field);
    let m = err.message_str();
    assert!(
        m.starts_with(message_start),
        "message {m:?} should start with {message_start:?}"
    );
    m
}

#[test]
fn refused_parameters_give_code_field_and_message() {
    // The brief's example, and it is exactly BuildError's Display.
    let m = refused(
        Law::WmrAsmdcParams(WmrAsmdcParams {
            rho: [50.0, -50.0],
            ..ASMDC
        }),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "rho[1]",
        "`rho[1]`: the adaptation gain rho of eq 24 must be > 0, got -50.0; give a positive value",
    );
    let rust = Asmdc {
        rho: [50.0, -50.0],
        ..Asmdc::PAPER
    }
    .build(&rust_setup())
    .unwrap_err();
    assert_eq!(m, rust.to_string());

    // The torque QP's inner law: under `law.`.
    let mut p = qp(WMR_INNER_ASMDC);
    p.asmdc.rho[1] = -50.0;
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "law.rho[1]",
        "`law.rho[1]`: the adaptation gain rho of eq 24 must be > 0",
    );
    let mut p = qp(WMR_INNER_SMDC);
    p.smdc.eps[0] = 0.0;
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "law.switching.eps[0]",
        "`law.switching.eps[0]`: the boundary-layer width eps of eq 23 must be > 0",
    );
    let mut p = qp(WMR_INNER_ASMDC);
    p.motor = WmrMotorParams {
        enabled: 1,
        stall_torque: 2.0,
        free_speed: -1.0,
    };
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "motor.free_speed",
        "`motor.free_speed`: the no-load wheel speed (rad/s) must be > 0, got -1.0",
    );
    // A disabled motor's values are not read.
    p.motor.enabled = 0;
    assert!(Law::WmrTorqueQpParams(p)
        .create(&SETUP, &mut new_error())
        .is_some());

    // Unsupported: clarabel is not built here.
    let mut p = qp(WMR_INNER_ASMDC);
    p.solver = WMR_QP_SOLVER_CLARABEL;
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_UNSUPPORTED,
        "solver",
        "`solver`: only the exact solver is built without std",
    );

    // Kind values from C outside their range.
    refused(
        Law::WmrSmdcParams(WmrSmdcParams {
            switching: 7,
            ..SMDC_ATAN
        }),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "switching",
        "`switching`: the switching kind (WMR_SWITCHING_SGN = 0, WMR_SWITCHING_ATAN = 1) must be \
         0..=1, got 7",
    );
    let mut p = qp(9);
    p.inner = 9;
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "inner",
        "`inner`: the inner-law kind",
    );
    let mut p = qp(WMR_INNER_SMDC);
    p.solver = 2;
    refused(
        Law::WmrTorqueQpParams(p),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "solver",
        "`solver`: the QP solver",
    );

    // NaN and stability conditions.
    refused(
        Law::WmrBacksteppingParams(WmrBacksteppingParams {
            k1: 10.0,
            k2: f64::NAN,
            k3: 10.0,
        }),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "k2",
        "`k2`: must be a finite number, got NaN",
    );
    refused(
        Law::WmrSuperTwistingParams(WmrSuperTwistingParams {
            beta: 5.0,
            k1: [9.5, 1.0],
            k2: [44.0, 44.0],
        }),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "k1[1]",
        "`k1[1]`: the condition k1 > sqrt(k2) of the super-twisting algorithm fails",
    );
    refused(
        Law::WmrPurePursuitParams(WmrPurePursuitParams {
            lookahead: 0.3,
            k_s: -1.0,
        }),
        &SETUP,
        WMR_ERROR_PARAMETER,
        "k_s",
        "`k_s`: the along-track gain (1/s) must be >= 0, got -1.0",
    );

    // The setup.
    refused(
        Law::WmrAsmdcParams(ASMDC),
        &WmrSetup { mass: 0.0, ..SETUP },
        WMR_ERROR_PARAMETER,
        "setup.mass",
        "`setup.mass`: the nominal mass m (kg) must be > 0, got 0.0",
    );
    refused(
        Law::WmrBacksteppingParams(WmrBacksteppingParams {
            k1: 1.0,
            k2: 1.0,
            k3: 1.0,
        }),
        &WmrSetup {
            control_period: -1e-3,
            ..SETUP
        },
        WMR_ERROR_PARAMETER,
        "setup.control_period",
        "`setup.control_period`: the control period (s) must be > 0",
    );
    // A kinematic law reads no nominal model: an all-zero one is fine.
    let kin_only = WmrSetup {
        control_period: 0.01,
        ..WmrSetup::default()
    };
    assert!(Law::WmrPurePursuitParams(WmrPurePursuitParams {
        lookahead: 0.3,
        k_s: 0.0
    })
    .create(&kin_only, &mut new_error())
    .is_some());
}
