//! Backstepping + ASMDC written by hand for speed, bench-only: plain `f64`s, one `sin_cos`
//! per angle, the gains as constants, no traits, no channels beyond what the law needs. The
//! bench `step/pair/fast_inlined_backstepping+asmdc` times it beside the framework's pair, so
//! their ratio is the cost of the abstraction.

use crate::straight_line::{B, BETA, DT as H, EPS, I0, K1, K2, K3, M0, R, RHO};
use std::f64::consts::{FRAC_2_PI, PI};

/// `E0^-1 = (r / 2b) [[b m, I], [b m, -I]]` for the paper's nominal robot.
const C: f64 = R / (2.0 * B);
const BM: f64 = B * M0;

/// The law's state: `z = int e_c` and `gamma_hat`.
#[derive(Clone, Copy, Default)]
pub struct State {
    pub z: [f64; 2],
    pub g: [f64; 2],
}

/// Pose `(x, y, phi)`, velocity `(v, w)`, reference `(x_r, y_r, phi_r, v_r, w_r, v_r', w_r')`.
#[inline]
pub fn step(st: &mut State, q: &[f64; 5], r: &[f64; 7]) -> [f64; 2] {
    let [x, y, phi, v, w] = *q;
    let [xr, yr, phir, vr, wr, vr_dot, wr_dot] = *r;
    let (s, c) = phi.sin_cos();
    let (dx, dy) = (xr - x, yr - y);
    let (e1, e2) = (c * dx + s * dy, -s * dx + c * dy);
    let mut e3 = phir - phi;
    if e3 > PI || e3 <= -PI {
        e3 -= 2.0 * PI * ((e3 - PI) / (2.0 * PI)).ceil();
    }
    let (s3, c3) = e3.sin_cos();
    let (e1d, e2d, e3d) = (-v + w * e2 + vr * c3, -w * e1 + vr * s3, wr - w);
    let vc = vr * c3 + K1 * e1;
    let wc = wr + K2 * vr * e2 + K3 * vr * s3;
    let vcd = vr_dot * c3 - vr * s3 * e3d + K1 * e1d;
    let wcd = wr_dot + K2 * (vr_dot * e2 + vr * e2d) + K3 * (vr_dot * s3 + vr * c3 * e3d);
    let ec = [vc - v, wc - w];
    let sv = [ec[0] + BETA * st.z[0], ec[1] + BETA * st.z[1]];
    let o = [
        FRAC_2_PI * (sv[0] / EPS).atan(),
        FRAC_2_PI * (sv[1] / EPS).atan(),
    ];
    let a0 = vcd + BETA * ec[0] + st.g[0] * o[0];
    let a1 = wcd + BETA * ec[1] + st.g[1] * o[1];
    for i in 0..2 {
        st.z[i] += H * ec[i];
        st.g[i] += H * RHO * sv[i] * o[i];
    }
    [C * (BM * a0 + I0 * a1), C * (BM * a0 - I0 * a1)]
}
