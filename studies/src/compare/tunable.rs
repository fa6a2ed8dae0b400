//! Which gains of each torque law the tuned comparison searches, and within which bounds:
//! one entry per example of the plug-in catalog (`smdc`, `smdc_atan`, `asmdc`, ...), by the
//! example's name.
//!
//! The table lives with the study, not with the laws' registrations, because bounds are a
//! choice about a robot and a task (how large a switching gain the paper's 4 kg robot and its
//! 2 m/s^2 disturbance make sensible), not a property of the law; the catalog's examples stay
//! scenario-free. `studies/tests/compare_tuned.rs` checks that every torque law of the catalog
//! has an entry, so a new law cannot silently drop out of the tuned comparison.
//!
//! Every bound holds the law's own validity conditions over the whole box (positive gains;
//! super-twisting's `k1 > sqrt(k2)` by `k1 >= 9 > sqrt(80)`), and the catalog's default lies
//! inside it (the search starts there). Gains span one to two decades each, searched in their
//! logarithm; the backstepping gains and the QP law's torque limit stay fixed (the limit is
//! the actuator's, not a gain).

use wmr_core::tune::{Parameter, Scale};

fn log(path: &str, low: f64, high: f64) -> Parameter {
    Parameter {
        path: path.to_string(),
        low,
        high,
        scale: Scale::Log,
    }
}

/// The parameters of the catalog example `law` (paths into the scenario, both channels of a
/// per-channel gain tied), or `None` for a law the table does not know.
pub fn parameters(law: &str) -> Option<Vec<Parameter>> {
    // The sliding laws' shared surface gain beta (1/s) and boundary layer eps (m/s, rad/s).
    let beta = |path: &str| log(path, 0.5, 50.0);
    let eps = |path: &str| log(path, 0.005, 1.0);
    Some(match law {
        "smdc" => vec![log("dynamic.k", 0.5, 20.0), beta("dynamic.beta")],
        "smdc_atan" => vec![
            log("dynamic.k", 0.5, 20.0),
            beta("dynamic.beta"),
            eps("dynamic.switching.eps"),
        ],
        "asmdc" => vec![
            beta("dynamic.beta"),
            eps("dynamic.eps"),
            log("dynamic.rho", 1.0, 500.0),
        ],
        "computed_torque" => vec![
            log("dynamic.kp", 1.0, 100.0),
            log("dynamic.ki", 0.1, 1000.0),
        ],
        "super_twisting" => vec![
            beta("dynamic.beta"),
            log("dynamic.k1", 9.0, 60.0),
            log("dynamic.k2", 1.0, 80.0),
        ],
        "torque_qp" => vec![
            beta("dynamic.law.beta"),
            eps("dynamic.law.eps"),
            log("dynamic.law.rho", 1.0, 500.0),
        ],
        _ => return None,
    })
}
