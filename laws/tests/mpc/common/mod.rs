//! Shared test helpers: a dense reference of the condensing (stepping the model), an
//! independent construction of `G`, `b`, a clarabel solve of the same QP, a KKT checker, and
//! a reproducible generator of instances like a robot tracking a curved path.
#![allow(dead_code, clippy::needless_range_loop)]

pub mod scenario;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use wmr_laws::mpc::structured::Settings;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// `e_{j+1} = A_j e_j + B u_j`, stepped by hand.
pub fn step(t: f64, vr: f64, wr: f64, e: [f64; 3], u: [f64; 2]) -> [f64; 3] {
    // A = [[1, T w, 0], [-T w, 1, T v], [0, 0, 1]], B = T [[1, 0], [0, 0], [0, 1]].
    [
        e[0] + t * wr * e[1] + t * u[0],
        -t * wr * e[0] + e[1] + t * vr * e[2],
        e[2] + t * u[1],
    ]
}

/// The predicted errors e_1..e_N for plan `u`.
pub fn simulate(t: f64, vr: &[f64], wr: &[f64], e0: [f64; 3], u: &[f64]) -> Vec<[f64; 3]> {
    let mut e = e0;
    (0..vr.len())
        .map(|j| {
            e = step(t, vr[j], wr[j], e, [u[2 * j], u[2 * j + 1]]);
            e
        })
        .collect()
}

/// The stage cost sum e' Q e + u' R u.
pub fn stage_cost(s: &Settings, vr: &[f64], wr: &[f64], e0: [f64; 3], u: &[f64]) -> f64 {
    let es = simulate(s.step, vr, wr, e0, u);
    es.iter()
        .map(|e| (0..3).map(|i| s.q[i] * e[i] * e[i]).sum::<f64>())
        .sum::<f64>()
        + u.iter()
            .enumerate()
            .map(|(i, x)| s.r[i % 2] * x * x)
            .sum::<f64>()
}

/// Dense reference: Gamma by stepping unit inputs, Phi e0 by stepping e0, then
/// P = 2 (Gamma' Qbar Gamma + Rbar), q = 2 Gamma' Qbar Phi e0 by plain triple loops.
pub fn reference_condense(
    s: &Settings,
    vr: &[f64],
    wr: &[f64],
    e0: [f64; 3],
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = vr.len();
    let nv = 2 * n;
    let zero = vec![0.0; nv];
    let free: Vec<f64> = simulate(s.step, vr, wr, e0, &zero).concat();
    let zero_e = [0.0; 3];
    let mut gamma = vec![vec![0.0; nv]; 3 * n];
    for col in 0..nv {
        let mut u = vec![0.0; nv];
        u[col] = 1.0;
        let es = simulate(s.step, vr, wr, zero_e, &u).concat();
        for row in 0..3 * n {
            gamma[row][col] = es[row];
        }
    }
    let mut p = vec![vec![0.0; nv]; nv];
    let mut q = vec![0.0; nv];
    for i in 0..nv {
        for k in 0..nv {
            let mut acc = 0.0;
            for row in 0..3 * n {
                acc += gamma[row][i] * s.q[row % 3] * gamma[row][k];
            }
            p[i][k] = 2.0 * acc;
        }
        p[i][i] += 2.0 * s.r[i % 2];
        let mut acc = 0.0;
        for row in 0..3 * n {
            acc += gamma[row][i] * s.q[row % 3] * free[row];
        }
        q[i] = 2.0 * acc;
    }
    (p, q)
}

/// `G` (8N x 2N, dense) and `b`, written from the constraint definitions in terms of the
/// commanded velocity `nu_j = c_j - u_j` (independently of the crate's code).
pub fn reference_constraints(
    s: &Settings,
    vr: &[f64],
    wr: &[f64],
    cos_e3: f64,
    last: [f64; 2],
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = vr.len();
    let nv = 2 * n;
    let c = |j: usize, ch: usize| if ch == 0 { vr[j] * cos_e3 } else { wr[j] };
    let lim = [s.v_range, s.w_range];
    let mut g = Vec::new();
    let mut b = Vec::new();
    for j in 0..n {
        for ch in 0..2 {
            let k = 2 * j + ch;
            let mut row = vec![0.0; nv];
            // nu >= lo  <=>  u <= c - lo.
            row[k] = 1.0;
            g.push(row.clone());
            b.push(c(j, ch) - lim[ch][0]);
            // nu <= hi  <=>  -u <= hi - c.
            row[k] = -1.0;
            g.push(row.clone());
            b.push(lim[ch][1] - c(j, ch));
            // nu_j - nu_prev <= a dt  <=>  -(u_j - u_prev) <= a dt - (c_j - c_prev), and
            // nu_j - nu_prev >= -a dt <=>  (u_j - u_prev) <= a dt + (c_j - c_prev).
            let (dc, lim_d) = if j == 0 {
                (c(0, ch) - last[ch], s.accel_max[ch] * s.control_period)
            } else {
                (c(j, ch) - c(j - 1, ch), s.accel_max[ch] * s.step)
            };
            let mut row = vec![0.0; nv];
            row[k] = 1.0;
            if j > 0 {
                row[k - 2] = -1.0;
            }
            g.push(row.clone());
            b.push(lim_d + dc);
            for v in row.iter_mut() {
                *v = -*v;
            }
            g.push(row);
            b.push(lim_d - dc);
        }
    }
    (g, b)
}

pub enum Clarabel {
    Solved(Vec<f64>, SolverStatus),
    Infeasible,
    Other(SolverStatus),
}

/// Solves `min 1/2 U'PU + q'U s.t. G U <= b` with clarabel as wmr's qp.rs sets it up
/// (dense upper triangle of P, nonnegative cone, presolve off), tolerances at `tol`.
pub fn clarabel(p: &[Vec<f64>], q: &[f64], g: &[Vec<f64>], b: &[f64], tol: f64) -> Clarabel {
    let nv = q.len();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut values = Vec::new();
    for j in 0..nv {
        for i in 0..=j {
            rowval.push(i);
            values.push(0.5 * (p[i][j] + p[j][i]));
        }
        colptr.push(rowval.len());
    }
    let pm = CscMatrix::new(nv, nv, colptr, rowval, values);
    let (mut ii, mut jj, mut vv) = (Vec::new(), Vec::new(), Vec::new());
    for (r, row) in g.iter().enumerate() {
        for (c, &v) in row.iter().enumerate() {
            if v != 0.0 {
                ii.push(r);
                jj.push(c);
                vv.push(v);
            }
        }
    }
    let a = CscMatrix::new_from_triplets(g.len(), nv, ii, jj, vv);
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .max_iter(400)
        .build()
        .unwrap();
    let mut solver =
        DefaultSolver::new(&pm, q, &a, b, &[NonnegativeConeT(g.len())], settings).unwrap();
    solver.solve();
    let st = solver.solution.status;
    match st {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Clarabel::Solved(solver.solution.x.clone(), st)
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Clarabel::Infeasible
        }
        other => Clarabel::Other(other),
    }
}

pub fn mat_vec(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|r| r.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

pub fn inf_norm(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// KKT residuals of `(u, lambda)` for `min 1/2 u'Pu + q'u s.t. G u <= b`.
#[derive(Debug, Clone, Copy)]
pub struct Kkt {
    /// `|P u + q + G' lambda|_inf`.
    pub stationarity: f64,
    /// `max(G u - b)^+`.
    pub primal: f64,
    /// `max(-lambda)^+`.
    pub dual: f64,
    /// `max |lambda_i (b_i - G_i u)|`.
    pub complementarity: f64,
}

pub fn kkt(p: &[Vec<f64>], q: &[f64], g: &[Vec<f64>], b: &[f64], u: &[f64], l: &[f64]) -> Kkt {
    let nv = q.len();
    let mut r = mat_vec(p, u);
    for i in 0..nv {
        r[i] += q[i];
    }
    for (row, &li) in g.iter().zip(l) {
        for i in 0..nv {
            r[i] += row[i] * li;
        }
    }
    let gu = mat_vec(g, u);
    let mut primal: f64 = 0.0;
    let mut dual: f64 = 0.0;
    let mut comp: f64 = 0.0;
    for i in 0..b.len() {
        primal = primal.max(gu[i] - b[i]);
        dual = dual.max(-l[i]);
        comp = comp.max((l[i] * (b[i] - gu[i])).abs());
    }
    Kkt {
        stationarity: inf_norm(&r),
        primal,
        dual,
        complementarity: comp,
    }
}

pub fn objective(p: &[Vec<f64>], q: &[f64], u: &[f64]) -> f64 {
    let pu = mat_vec(p, u);
    (0..u.len()).map(|i| u[i] * (0.5 * pu[i] + q[i])).sum()
}

/// The dual scale the crate documents: max(1, |q|_inf, max P_ii).
pub fn dual_scale(p: &[Vec<f64>], q: &[f64]) -> f64 {
    let mut s: f64 = 1.0;
    for i in 0..q.len() {
        s = s.max(q[i].abs()).max(p[i][i]);
    }
    s
}

/// One sample's data.
#[derive(Clone, Debug)]
pub struct Sample {
    pub e0: [f64; 3],
    pub vr: Vec<f64>,
    pub wr: Vec<f64>,
    pub cos_e3: f64,
    pub last: [f64; 2],
}

/// Random settings: horizons 1..=20, T in [0.05, 0.2], h among 1 ms, 10 ms, T/3, T,
/// weights random (state weights sometimes zero), velocity bounds sometimes tight (so that
/// they bind), rate limits sometimes tight.
pub fn random_settings(rng: &mut ChaCha8Rng) -> Settings {
    let horizons = [1, 2, 3, 5, 8, 10, 10, 12, 15, 20];
    let horizon = horizons[rng.random_range(0..horizons.len())];
    let step = rng.random_range(0.05..0.2);
    let control_period = match rng.random_range(0..4) {
        0 => 0.001,
        1 => 0.01,
        2 => step / 3.0,
        _ => step,
    };
    let mut q = [0.0; 3];
    for qi in q.iter_mut() {
        *qi = if rng.random_bool(0.15) {
            0.0
        } else {
            rng.random_range(0.1..30.0)
        };
    }
    let r = [rng.random_range(0.01..1.0), rng.random_range(0.01..1.0)];
    let v_range = if rng.random_bool(0.5) {
        [-1.0, 1.0]
    } else {
        [rng.random_range(-0.3..0.15), rng.random_range(0.2..0.5)]
    };
    let w_range = if rng.random_bool(0.5) {
        [-4.0, 4.0]
    } else {
        [rng.random_range(-1.0..-0.1), rng.random_range(0.1..1.0)]
    };
    let accel_max = if rng.random_bool(0.5) {
        [5.0, 20.0]
    } else {
        [rng.random_range(0.2..2.0), rng.random_range(0.5..5.0)]
    };
    Settings {
        horizon,
        step,
        control_period,
        q,
        r,
        v_range,
        w_range,
        accel_max,
        max_iterations: 500,
    }
}

/// Reference velocities of a curved path, extrapolated to first order along the horizon
/// (as wmr's LtvMpc does): v_r in [0.1, 0.5] m/s, w_r in [-1.5, 1.5] rad/s.
pub fn random_reference(rng: &mut ChaCha8Rng, s: &Settings) -> (Vec<f64>, Vec<f64>) {
    let (v0, w0) = (rng.random_range(0.1..0.5), rng.random_range(-1.5..1.5));
    let (dv, dw) = (rng.random_range(-0.3..0.3), rng.random_range(-2.0..2.0));
    let vr = (0..s.horizon)
        .map(|j| v0 + dv * j as f64 * s.step)
        .collect();
    let wr = (0..s.horizon)
        .map(|j| w0 + dw * j as f64 * s.step)
        .collect();
    (vr, wr)
}

/// Signed distance of `x` beyond `[lo, hi]` minus the stage-0 rate step (> 0: infeasible).
pub fn infeasibility_margin(x: f64, lo: f64, hi: f64, step: f64) -> f64 {
    let d = if x > hi {
        x - hi
    } else if x < lo {
        lo - x
    } else {
        0.0
    };
    d - step
}

/// A random sample for `s`. The previous command is the feedforward plus an offset, and
/// with probability `p_infeasible` it is pushed out of reach of the velocity range. Samples
/// within 1e-4 of the feasibility boundary are redrawn (neither solver can be expected
/// to agree there).
pub fn random_sample(rng: &mut ChaCha8Rng, s: &Settings, p_infeasible: f64) -> Sample {
    loop {
        let (vr, wr) = random_reference(rng, s);
        let big = rng.random_bool(0.3);
        let m = if big { 1.0 } else { 0.25 };
        let e0: [f64; 3] = [
            rng.random_range(-m..m),
            rng.random_range(-m..m),
            rng.random_range(-0.6..0.6),
        ];
        let cos_e3 = e0[2].cos();
        let c0 = [vr[0] * cos_e3, wr[0]];
        let lim = [s.v_range, s.w_range];
        let mut last = [0.0; 2];
        for ch in 0..2 {
            let a = s.accel_max[ch] * s.step;
            last[ch] = (c0[ch] + rng.random_range(-a..a)).clamp(lim[ch][0], lim[ch][1]);
        }
        if rng.random_bool(p_infeasible) {
            let ch = rng.random_range(0..2);
            let a = s.accel_max[ch] * s.control_period;
            let d = rng.random_range(0.01..0.3);
            last[ch] = if rng.random_bool(0.5) {
                lim[ch][1] + a + d
            } else {
                lim[ch][0] - a - d
            };
        }
        let ok = (0..2).all(|ch| {
            let a = s.accel_max[ch] * s.control_period;
            infeasibility_margin(last[ch], lim[ch][0], lim[ch][1], a).abs() > 1e-4
        });
        if ok {
            return Sample {
                e0,
                vr,
                wr,
                cos_e3,
                last,
            };
        }
    }
}

/// The next sample of a sequence: time moves on by h (the reference is shifted by h along
/// its first-order profile), the error drifts a little, `last` is the command just
/// applied. With probability `p_jump` something jumps instead (reference velocities, the
/// error, or `last`, possibly out of reach: infeasible), so that the warm start is
/// infeasible for the new bounds.
pub fn next_sample(
    rng: &mut ChaCha8Rng,
    s: &Settings,
    prev: &Sample,
    applied: [f64; 2],
    p_jump: f64,
) -> Sample {
    let n = s.horizon;
    let h = s.control_period;
    let slope = |x: &[f64]| {
        if n > 1 {
            (x[1] - x[0]) / s.step
        } else {
            0.0
        }
    };
    let (dv, dw) = (slope(&prev.vr), slope(&prev.wr));
    let mut vr: Vec<f64> = prev.vr.iter().map(|v| v + dv * h).collect();
    let mut wr: Vec<f64> = prev.wr.iter().map(|w| w + dw * h).collect();
    let mut e0 = prev.e0;
    for e in e0.iter_mut() {
        *e += rng.random_range(-0.002..0.002);
    }
    let mut last = applied;
    if rng.random_bool(p_jump) {
        match rng.random_range(0..4) {
            3 => {
                // Out of reach of the velocity range: infeasible.
                let ch = rng.random_range(0..2);
                let lim = [s.v_range, s.w_range][ch];
                let a = s.accel_max[ch] * h + rng.random_range(0.01..0.3);
                last[ch] = if rng.random_bool(0.5) {
                    lim[1] + a
                } else {
                    lim[0] - a
                };
            }
            0 => {
                let (a, b) = (rng.random_range(-0.2..0.2), rng.random_range(-1.0..1.0));
                vr.iter_mut().for_each(|v| *v += a);
                wr.iter_mut().for_each(|w| *w += b);
            }
            1 => {
                e0 = [
                    rng.random_range(-0.8..0.8),
                    rng.random_range(-0.8..0.8),
                    rng.random_range(-0.6..0.6),
                ];
            }
            _ => {
                last[0] += rng.random_range(-0.3..0.3);
                last[1] += rng.random_range(-1.0..1.0);
            }
        }
    }
    // Keep away from the feasibility boundary (see `random_sample`).
    let lim = [s.v_range, s.w_range];
    for ch in 0..2 {
        let a = s.accel_max[ch] * s.control_period;
        let m = infeasibility_margin(last[ch], lim[ch][0], lim[ch][1], a);
        if m.abs() <= 1e-4 {
            last[ch] = 0.5 * (lim[ch][0] + lim[ch][1]);
        }
    }
    Sample {
        e0,
        vr,
        wr,
        cos_e3: e0[2].cos(),
        last,
    }
}
