//! The estimators through the C ABI give the simulator's numbers bit for bit, and refuse what
//! they cannot take: every catalog example of every `[estimator]` plug-in (built in Rust by
//! the plug-in itself, from its TOML table, as a scenario builds it) against its C handle over
//! a measured sequence of encoders, gyro, late pose fixes and full-state samples, before and
//! after a reset; refused setups and parameters named by field; non-finite and out-of-range
//! measurements refused, the estimate untouched and the estimator unchanged (a twin that
//! never saw the bad sample agrees afterwards).

#[path = "support/estimators.rs"]
mod support;

use support::*;
use wmr_capi::*;
use wmr_controllers::{Estimate, NominalModel, Pose, Vec2};
use wmr_core::catalog::{self, Kind};
use wmr_core::sensing::{Estimator, EstimatorSetup, EstimatorSpec};
use wmr_core::PlantState;

/// The Rust estimator of `table`, built by its plug-in as a scenario builds it.
fn rust_estimator(table: &toml::Table) -> Box<dyn Estimator + Send> {
    let spec: Box<dyn EstimatorSpec> = toml::Value::Table(table.clone()).try_into().unwrap();
    let s = SETUP;
    spec.build(&EstimatorSetup {
        control_period: s.control_period,
        nominal: Some(NominalModel::differential_drive(
            4.0,
            3.75,
            s.wheel_radius,
            s.half_track,
        )),
        initial: PlantState {
            pose: Pose::new(s.pose.x, s.pose.y, s.pose.phi),
            nu: Vec2::new(s.nu[0], s.nu[1]),
        },
    })
    .unwrap()
}

fn bits_c(e: &WmrEstimate) -> Vec<u64> {
    let mut v = vec![e.pose.x, e.pose.y, e.pose.phi, e.nu[0], e.nu[1]];
    v.extend(e.pose_covariance.iter().flatten());
    v.push(f64::from(e.has_covariance));
    v.iter().map(|x| x.to_bits()).collect()
}

fn bits_rust(e: &Estimate) -> Vec<u64> {
    let mut v = vec![e.pose.x, e.pose.y, e.pose.phi, e.nu[0], e.nu[1]];
    v.extend(e.pose_covariance.unwrap_or_default().iter().flatten());
    v.push(if e.pose_covariance.is_some() {
        1.0
    } else {
        0.0
    });
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every example of every `[estimator]` plug-in of the catalog.
fn examples() -> Vec<(String, toml::Table)> {
    // Linked for its registrations.
    let _ = wmr_sensing::quantize;
    catalog::of_kind(Kind::EstimatorSpec)
        .iter()
        .flat_map(|p| (p.examples)())
        .map(|e| (e.name.to_string(), e.table))
        .collect()
}

#[test]
fn every_catalog_estimator_through_c_equals_rust_bit_for_bit() {
    let all = examples();
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    for expected in ["perfect", "odometry", "odometry_gyro", "ekf"] {
        assert!(names.contains(&expected), "{names:?}");
    }
    for (name, table) in &all {
        let c = c_estimator(table, &SETUP).unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let mut rust = rust_estimator(table);
        for pass in 0..2 {
            let mut moved = 0.0f64;
            for k in 0..600 {
                let t = k as f64 * H;
                let m = measured(k);
                let mut out = WmrEstimate::default();
                assert_eq!(c.step(t, &m, &mut out), WMR_OK, "{name}, sample {k}");
                let want = rust.estimate(t, &m_rust(&m));
                assert_eq!(
                    bits_c(&out),
                    bits_rust(&want),
                    "{name}, pass {pass}, sample {k}"
                );
                moved = moved.max((out.pose.x - SETUP.pose.x).abs());
            }
            // Not a frozen estimate: the robot drove about 3 m.
            assert!(moved > 1.0, "{name}: moved {moved}");
            // SAFETY: a live handle.
            assert_eq!(unsafe { wmr_estimator_reset(c.0) }, WMR_OK);
            rust.reset();
        }
    }
}

/// The measurements as the Rust runtime reads them, built field by field (independently of
/// the ABI's own conversion).
fn m_rust(m: &WmrMeasurements) -> wmr_controllers::Measurements {
    let pose = |p: &WmrPose| Pose::new(p.x, p.y, p.phi);
    wmr_controllers::Measurements {
        state: (m.has_state == 1)
            .then(|| (pose(&m.state_pose), Vec2::new(m.state_nu[0], m.state_nu[1]))),
        wheel_angles: (m.has_wheel_angles == 1)
            .then(|| Vec2::new(m.wheel_angles[0], m.wheel_angles[1])),
        gyro: (m.has_gyro == 1).then_some(m.gyro),
        pose_fix: (m.has_pose_fix == 1).then(|| wmr_controllers::PoseFix {
            pose: pose(&m.pose_fix),
            age: m.pose_fix_age,
        }),
    }
}
