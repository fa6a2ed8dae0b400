//! The check every built-in reference's tests run: its velocities are the derivatives of its pose.

use super::trajectory::Reference;
use wmr_controllers::RefSample;

/// Central finite-difference check of `phi_r`, `v_r`, `w_r` against the sample's own
/// `nu` and `nu_dot`, and of the position against `v_r (cos phi_r, sin phi_r)`.
pub(crate) fn check_derivatives(r: &dyn Reference, times: &[f64]) {
    let h = 1e-5;
    for &t in times {
        let s = r.sample(t);
        let (a, b) = (r.sample(t - h), r.sample(t + h));
        let d = |f: fn(&RefSample) -> f64| (f(&b) - f(&a)) / (2.0 * h);
        let xd = d(|s| s.pose.x);
        let yd = d(|s| s.pose.y);
        let phid = wmr_controllers::wrap_angle(b.pose.phi - a.pose.phi) / (2.0 * h);
        let tol = 1e-6 * (1.0 + s.nu.norm() + s.nu_dot.norm());
        assert!((xd - s.nu[0] * s.pose.phi.cos()).abs() < tol, "x' at t={t}");
        assert!((yd - s.nu[0] * s.pose.phi.sin()).abs() < tol, "y' at t={t}");
        assert!(
            (phid - s.nu[1]).abs() < tol,
            "phi' = {phid} vs w_r = {} at t={t}",
            s.nu[1]
        );
        assert!((d(|s| s.nu[0]) - s.nu_dot[0]).abs() < tol, "v_r' at t={t}");
        assert!((d(|s| s.nu[1]) - s.nu_dot[1]).abs() < tol, "w_r' at t={t}");
    }
}
