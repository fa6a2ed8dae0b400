//! Shared by the estimator tests of the C ABI: a setup, a handle freed on drop, the C
//! constructor of a catalog example, and a measured sequence.
// Each test file uses part of it.
#![allow(dead_code)]

use wmr_capi::*;
use wmr_controllers::{Ekf, Odometry};

pub const H: f64 = 0.01;
pub const SETUP: WmrEstimatorSetup = WmrEstimatorSetup {
    control_period: H,
    wheel_radius: 0.03,
    half_track: 0.15,
    pose: WmrPose {
        x: 0.5,
        y: -0.2,
        phi: 0.3,
    },
    nu: [0.1, 0.05],
};

/// A C estimator handle, freed on drop.
pub struct Handle(pub *mut WmrEstimator);

impl Drop for Handle {
    fn drop(&mut self) {
        // SAFETY: from a constructor, freed once.
        unsafe { wmr_estimator_free(self.0) }
    }
}

impl Handle {
    pub fn step(&self, t: f64, m: &WmrMeasurements, out: &mut WmrEstimate) -> i32 {
        // SAFETY: a live handle and valid structs.
        unsafe { wmr_estimator_step(self.0, t, m, out) }
    }

    pub fn last_error(&self) -> WmrError {
        let mut err = WmrError::default();
        // SAFETY: a live handle and a writable error.
        assert_eq!(
            unsafe { wmr_estimator_step_error(self.0, &mut err) },
            WMR_OK
        );
        err
    }
}

/// The C handle of the catalog example `table` (`type` says which constructor), or the error.
pub fn c_estimator(
    table: &toml::Table,
    setup: &WmrEstimatorSetup,
) -> Result<Handle, Box<WmrError>> {
    let mut params = table.clone();
    let kind = params
        .remove("type")
        .and_then(|t| t.as_str().map(String::from));
    let mut err = WmrError::default();
    let value = toml::Value::Table(params);
    // SAFETY: valid structs and a writable error.
    let h = unsafe {
        match kind.as_deref() {
            Some("perfect") => wmr_perfect_new(setup, &mut err),
            Some("odometry") => {
                let p: WmrOdometryParams = value.try_into::<Odometry>().unwrap().into();
                wmr_odometry_new(setup, &p, &mut err)
            }
            Some("ekf") => {
                let p: WmrEkfParams = value.try_into::<Ekf>().unwrap().into();
                wmr_ekf_new(setup, &p, &mut err)
            }
            other => panic!("the estimator {other:?} has no C constructor in this test"),
        }
    };
    if h.is_null() {
        Err(Box::new(err))
    } else {
        assert_eq!(err.code, WMR_OK);
        Ok(Handle(h))
    }
}

/// Sample `k` of a robot driving a wavy arc with slipping wheels: 1024-count encoders
/// (missing every 37th sample), a biased gyro, a pose fix three samples late every 10th
/// sample, and a full-state measurement.
pub fn measured(k: usize) -> WmrMeasurements {
    let t = k as f64 * H;
    // Closed-form truth: v = 0.5 + 0.2 sin t, w = 0.3 cos(0.7 t), integrated exactly for
    // the heading and by the midpoint sum for the position (any smooth path will do).
    let phi = |t: f64| 0.3 + 0.3 / 0.7 * (0.7 * t).sin();
    let s = |t: f64| 0.5 * t + 0.2 * (1.0 - t.cos());
    let q = std::f64::consts::TAU / 1024.0;
    let quantize = |x: f64| (x / q).floor() * q;
    let (r, b) = (SETUP.wheel_radius, SETUP.half_track);
    let slip = 1.0 + 0.02 * (3.0 * t).sin();
    let theta_r = slip * (s(t) + b * (phi(t) - 0.3)) / r;
    let theta_l = (s(t) - b * (phi(t) - 0.3)) / r;
    let pose_at = |t: f64| {
        let (mut x, mut y) = (0.5, -0.2);
        let n = (t / H).round() as usize;
        for i in 0..n {
            let mid = (i as f64 + 0.5) * H;
            let ds = s(mid + 0.5 * H) - s(mid - 0.5 * H);
            x += ds * phi(mid).cos();
            y += ds * phi(mid).sin();
        }
        WmrPose { x, y, phi: phi(t) }
    };
    let late = (k.saturating_sub(3)) as f64 * H;
    let fix = pose_at(late);
    WmrMeasurements {
        has_state: 1,
        state_pose: pose_at(t),
        state_nu: [0.5 + 0.2 * t.sin(), 0.3 * (0.7 * t).cos()],
        has_wheel_angles: u32::from(k % 37 != 5),
        wheel_angles: [quantize(theta_r), quantize(theta_l)],
        has_gyro: 1,
        gyro: 0.3 * (0.7 * t).cos() + 0.01 + 0.004 * (13.0 * t).sin(),
        has_pose_fix: u32::from(k % 10 == 9),
        pose_fix: WmrPose {
            x: fix.x + 0.003 * (5.0 * t).sin(),
            y: fix.y - 0.002,
            phi: fix.phi + 0.004,
        },
        pose_fix_age: t - late,
    }
}
