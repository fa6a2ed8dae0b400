//! A straight-line implementation of docs/model.md's paper scenario with backstepping + ASMDC,
//! written from docs/model.md alone with plain `f64`s: no framework types, no traits. The tests
//! compare the framework's `paper-asmdc` trace with it row by row; the benches time its
//! control step against the framework's, so the abstraction overhead is a ratio.

#![allow(dead_code)]

use std::f64::consts::PI;

// Nominal model (the controller's E0).
pub const M0: f64 = 4.0;
pub const I0: f64 = 3.75;
pub const R: f64 = 0.03;
pub const B: f64 = 0.15;
// Actual plant.
pub const M_ACT: f64 = 6.0;
pub const I_ACT: f64 = 5.0;
// Gains.
pub const K1: f64 = 10.0;
pub const K2: f64 = 25.0;
pub const K3: f64 = 10.0;
pub const BETA: f64 = 5.0;
pub const EPS: f64 = 0.05;
pub const RHO: f64 = 50.0;
pub const DT: f64 = 1e-3;
pub const STEPS: usize = 30_000;

/// `(x_r, y_r, phi_r, v_r, w_r, v_r', w_r')` of eq 4 at `t`.
#[derive(Clone, Copy, Debug)]
pub struct Ref {
    pub xr: f64,
    pub yr: f64,
    pub phir: f64,
    pub vr: f64,
    pub wr: f64,
    pub vr_dot: f64,
    pub wr_dot: f64,
}

pub fn reference(t: f64) -> Ref {
    let om = 0.2 * PI;
    let xd = 0.2;
    let yd = 0.25 * om * (om * t).cos();
    let ydd = -0.25 * om * om * (om * t).sin();
    let yddd = -0.25 * om * om * om * (om * t).cos();
    // x_r'' = x_r''' = 0.
    let vr = (xd * xd + yd * yd).sqrt();
    let cross = xd * ydd;
    let vr_dot = yd * ydd / vr;
    Ref {
        xr: 0.2 * t + 0.3,
        yr: 0.5 + 0.25 * (om * t).sin(),
        phir: yd.atan2(xd),
        vr,
        wr: cross / (vr * vr),
        vr_dot,
        wr_dot: xd * yddd / (vr * vr) - 2.0 * cross * vr_dot / (vr * vr * vr),
    }
}

/// Plant state `(x, y, phi, v, w)` and controller state `(z1, z2, g1, g2)`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Loop {
    pub q: [f64; 5],
    pub z: [f64; 2],
    pub g: [f64; 2],
}

/// One row of the trace, as docs/model.md lays it out.
#[derive(Clone, Copy, Debug, Default)]
pub struct Row {
    pub t: f64,
    pub q: [f64; 5],
    pub e: [f64; 3],
    pub vc: f64,
    pub wc: f64,
    pub tau: [f64; 2],
    pub s: [f64; 2],
    pub g: [f64; 2],
    pub l1: f64,
}

fn wrap(a: f64) -> f64 {
    let mut a = a;
    while a > PI {
        a -= 2.0 * PI;
    }
    while a <= -PI {
        a += 2.0 * PI;
    }
    a
}

impl Loop {
    /// The controller at one sample: computes the torques from the state and the reference,
    /// then advances `z` and `gamma_hat` by forward Euler.
    #[inline]
    pub fn control(&mut self, t: f64, r: &Ref) -> Row {
        let [x, y, phi, v, w] = self.q;
        let (dx, dy) = (r.xr - x, r.yr - y);
        let e1 = phi.cos() * dx + phi.sin() * dy;
        let e2 = -phi.sin() * dx + phi.cos() * dy;
        let e3 = wrap(r.phir - phi);
        let vc = r.vr * e3.cos() + K1 * e1;
        let wc = r.wr + K2 * r.vr * e2 + K3 * r.vr * e3.sin();
        let e1d = -v + w * e2 + r.vr * e3.cos();
        let e2d = -w * e1 + r.vr * e3.sin();
        let e3d = r.wr - w;
        let vcd = r.vr_dot * e3.cos() - r.vr * e3.sin() * e3d + K1 * e1d;
        let wcd = r.wr_dot
            + K2 * (r.vr_dot * e2 + r.vr * e2d)
            + K3 * (r.vr_dot * e3.sin() + r.vr * e3.cos() * e3d);
        let ec = [vc - v, wc - w];
        let s = [ec[0] + BETA * self.z[0], ec[1] + BETA * self.z[1]];
        let o = [
            2.0 / PI * (s[0] / EPS).atan(),
            2.0 / PI * (s[1] / EPS).atan(),
        ];
        let a = [
            vcd + BETA * ec[0] + self.g[0] * o[0],
            wcd + BETA * ec[1] + self.g[1] * o[1],
        ];
        // E0^-1 = (r / 2b) [[b m, I], [b m, -I]]
        let c = R / (2.0 * B);
        let tau = [
            c * (B * M0 * a[0] + I0 * a[1]),
            c * (B * M0 * a[0] - I0 * a[1]),
        ];
        let row = Row {
            t,
            q: self.q,
            e: [e1, e2, e3],
            vc,
            wc,
            tau,
            s,
            g: self.g,
            l1: 0.5 * (e1 * e1 + e2 * e2) + (1.0 - e3.cos()) / K2,
        };
        for i in 0..2 {
            self.z[i] += DT * ec[i];
            self.g[i] += DT * RHO * s[i] * o[i];
        }
        row
    }

    /// The plant's `q'` with the paper's disturbance (2 sin 3t, 2 cos 3t) for t > 10.
    fn f(t: f64, q: &[f64; 5], tau: &[f64; 2]) -> [f64; 5] {
        let (dv, dw) = if t > 10.0 {
            (2.0 * (3.0 * t).sin(), 2.0 * (3.0 * t).cos())
        } else {
            (0.0, 0.0)
        };
        [
            q[3] * q[2].cos(),
            q[3] * q[2].sin(),
            q[4],
            (tau[0] + tau[1]) / (R * M_ACT) + dv,
            B * (tau[0] - tau[1]) / (R * I_ACT) + dw,
        ]
    }

    /// One RK4 step of the plant over `[t, t + DT)` with `tau` held.
    pub fn integrate(&mut self, t: f64, tau: &[f64; 2]) {
        let q = self.q;
        let add = |a: &[f64; 5], h: f64, k: &[f64; 5]| -> [f64; 5] {
            std::array::from_fn(|i| a[i] + h * k[i])
        };
        let k1 = Self::f(t, &q, tau);
        let k2 = Self::f(t + DT / 2.0, &add(&q, DT / 2.0, &k1), tau);
        let k3 = Self::f(t + DT / 2.0, &add(&q, DT / 2.0, &k2), tau);
        let k4 = Self::f(t + DT, &add(&q, DT, &k3), tau);
        self.q =
            std::array::from_fn(|i| q[i] + DT / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
}

/// The whole 30 s run: rows k = 0..=30000.
pub fn run() -> Vec<Row> {
    let mut l = Loop::default();
    let mut rows = Vec::with_capacity(STEPS + 1);
    for k in 0..=STEPS {
        let t = k as f64 * DT;
        let row = l.control(t, &reference(t));
        rows.push(row);
        if k < STEPS {
            l.integrate(t, &row.tau);
        }
    }
    rows
}
