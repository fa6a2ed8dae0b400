//! The bench scenario, shared with the tests: successive 1 ms samples of a robot tracking
//! the paper's sinusoid `x_r = 0.2 t + 0.3`, `y_r = 0.5 + 0.25 sin(0.2 pi t)` in closed loop
//! with this crate's controller.

use wmr_laws::mpc::structured::{Outcome, Settings, Solver};

/// The control period (s).
pub const H: f64 = 1e-3;
/// The length of a run (s).
pub const SECONDS: f64 = 6.0;

/// One control sample's data.
pub struct Sample {
    pub e0: [f64; 3],
    pub vr: Vec<f64>,
    pub wr: Vec<f64>,
    pub cos_e3: f64,
    pub last: [f64; 2],
}

/// The reference pose and velocities at t.
pub fn reference(t: f64) -> ([f64; 3], [f64; 2]) {
    let a = 0.2 * std::f64::consts::PI;
    let (xd, yd) = (0.2, 0.25 * a * (a * t).cos());
    let (xdd, ydd) = (0.0, -0.25 * a * a * (a * t).sin());
    let v2 = xd * xd + yd * yd;
    (
        [0.2 * t + 0.3, 0.5 + 0.25 * (a * t).sin(), yd.atan2(xd)],
        [v2.sqrt(), (xd * ydd - yd * xdd) / v2],
    )
}

fn wrap(a: f64) -> f64 {
    let p = std::f64::consts::PI;
    (a + p).rem_euclid(2.0 * p) - p
}

/// Closed-loop samples at h = 1 ms for horizon n: the reference over the horizon is
/// extrapolated to first order from (nu_r, nu_r') at the sample, as wmr's LtvMpc does.
/// `offset`: the initial pose error (x [m], y [m], heading [rad]) of the robot.
pub fn scenario(s: &Settings, offset: [f64; 3]) -> Vec<Sample> {
    let n = s.horizon;
    let mut solver = Solver::new(s).unwrap();
    let (p0, _) = reference(0.0);
    let mut pose = [p0[0] + offset[0], p0[1] + offset[1], p0[2] + offset[2]];
    let mut last: Option<[f64; 2]> = None;
    let mut out = Vec::new();
    let steps = (SECONDS / H) as usize;
    for k in 0..steps {
        let t = k as f64 * H;
        let (pr, nur) = reference(t);
        let d = 1e-5;
        let (_, nup) = reference(t + d);
        let (_, num) = reference((t - d).max(0.0));
        let nud = [
            (nup[0] - num[0]) / (t + d - (t - d).max(0.0)),
            (nup[1] - num[1]) / (t + d - (t - d).max(0.0)),
        ];
        let (dx, dy) = (pr[0] - pose[0], pr[1] - pose[1]);
        let (c, sn) = (pose[2].cos(), pose[2].sin());
        let e0 = [c * dx + sn * dy, -sn * dx + c * dy, wrap(pr[2] - pose[2])];
        let vr: Vec<f64> = (0..n)
            .map(|j| nur[0] + j as f64 * s.step * nud[0])
            .collect();
        let wr: Vec<f64> = (0..n)
            .map(|j| nur[1] + j as f64 * s.step * nud[1])
            .collect();
        let c3 = e0[2].cos();
        let l = last.unwrap_or([nur[0] * c3, nur[1]]);
        let st = solver.solve(e0, &vr, &wr, c3, l);
        assert_eq!(st.outcome, Outcome::Solved);
        let nu = solver.command();
        out.push(Sample {
            e0,
            vr,
            wr,
            cos_e3: c3,
            last: l,
        });
        last = Some(nu);
        // The robot follows the command exactly (Euler, h).
        pose[0] += H * nu[0] * pose[2].cos();
        pose[1] += H * nu[0] * pose[2].sin();
        pose[2] += H * nu[1];
    }
    out
}
