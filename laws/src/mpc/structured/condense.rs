//! Condensing of the tracking-error prediction into the dense QP cost
//! `1/2 U' P U + q' U` in O(N^2), exploiting the stage structure.
//!
//! The error model (Klancar and Skrjanc 2007, Euler at the prediction step `T`) is
//!
//! ```text
//! e_{j+1} = A_j e_j + B u_j,   A_j = I + T [[0, w_r,j, 0], [-w_r,j, 0, v_r,j], [0, 0, 0]],
//!                              B   = T [[1, 0], [0, 0], [0, 1]],
//! ```
//!
//! and the cost `sum_{m=1..N} e_m' Q e_m + sum_{j=0..N-1} u_j' R u_j`. With the transition
//! `Phi(m, l) = A_{m-1} ... A_l` (`Phi(l, l) = I`), `e_m = Phi(m, 0) e_0 + sum_{i<m}
//! Phi(m, i+1) B u_i`, so for `i <= k` the `(i, k)` block of `P = 2 (Gamma' Qbar Gamma + Rbar)`
//! is
//!
//! ```text
//! P_ik = 2 B' Phi(k+1, i+1)' W_k B,   W_k = sum_{m=k+1..N} Phi(m, k+1)' Q Phi(m, k+1),
//! W_{N-1} = Q,   W_k = Q + A_{k+1}' W_{k+1} A_{k+1},
//! ```
//!
//! (plus `2 R` on the diagonal blocks), computed column block by column block with
//! `M <- A_i' M` starting from `M = W_k B`. The linear term `q = 2 Gamma' Qbar Phi e_0` comes
//! from the costate `s_{N-1} = Q x_N`, `s_k = Q x_{k+1} + A_{k+1}' s_{k+1}` of the free
//! response `x_m = Phi(m, 0) e_0`: `q_k = 2 B' s_k`. Every product uses the sparsity of `A_j`
//! (two off-diagonal entries and one in the third column) and of `B` (a scaled selection).
//! Cost: about `15 N^2` flops for `P`, O(N) for `q`.

/// A symmetric 3x3 matrix, row-major (all nine entries kept for simple code).
type M3 = [[f64; 3]; 3];

/// Workspace and result of the condensing for one horizon; sized once in [`Condenser::new`]
/// and overwritten in place by [`Condenser::condense`] (which does not allocate).
#[derive(Clone, Debug)]
pub struct Condenser {
    n: usize,
    t: f64,
    q: [f64; 3],
    r: [f64; 2],
    /// `W_k`, k = 0..N-1.
    w: Vec<M3>,
    /// The free response `x_{j+1} = Phi(j+1, 0) e_0`, j = 0..N-1.
    free: Vec<[f64; 3]>,
    /// `P`, 2N x 2N, row-major, symmetric (both triangles filled).
    p: Vec<f64>,
    /// `q`, 2N.
    lin: Vec<f64>,
}

/// `A' y` for `A = I + T [[0, w, 0], [-w, 0, v], [0, 0, 0]]` (`a = T w`, `b = T v`).
#[inline(always)]
fn at_mul(a: f64, b: f64, y: [f64; 3]) -> [f64; 3] {
    [y[0] - a * y[1], a * y[0] + y[1], b * y[1] + y[2]]
}

impl Condenser {
    /// A workspace for horizon `n` (stages), prediction step `t` (s), state weights `q`
    /// (`Q = diag(q)`, on `(e1 [m], e2 [m], e3 [rad])`) and input weights `r` (`R = diag(r)`,
    /// on `u = (u1 [m/s], u2 [rad/s])`). Allocates `O(n^2)`; nothing is allocated later.
    pub fn new(n: usize, t: f64, q: [f64; 3], r: [f64; 2]) -> Self {
        Self {
            n,
            t,
            q,
            r,
            w: vec![[[0.0; 3]; 3]; n],
            free: vec![[0.0; 3]; n],
            p: vec![0.0; 4 * n * n],
            lin: vec![0.0; 2 * n],
        }
    }

    /// The horizon `N` (stages).
    pub fn horizon(&self) -> usize {
        self.n
    }

    /// Fills `P` and `q` for the current error `e0 = (e1 [m], e2 [m], e3 [rad])` and the
    /// reference velocities along the horizon, `vr[j]` (m/s) and `wr[j]` (rad/s) for
    /// j = 0..N-1 (stage j uses `A_j`). Panics if `vr` or `wr` is shorter than `N`.
    pub fn condense(&mut self, e0: [f64; 3], vr: &[f64], wr: &[f64]) {
        let (n, t) = (self.n, self.t);
        let (vr, wr) = (&vr[..n], &wr[..n]);
        let q = self.q;
        // Free response.
        let mut x = e0;
        for j in 0..n {
            let (a, b) = (t * wr[j], t * vr[j]);
            x = [x[0] + a * x[1], x[1] - a * x[0] + b * x[2], x[2]];
            self.free[j] = x;
        }
        // W_k backwards, and the costate s_k with q_k = 2 B' s_k = 2 T (s_k0, s_k2).
        let mut wk: M3 = [[q[0], 0.0, 0.0], [0.0, q[1], 0.0], [0.0, 0.0, q[2]]];
        let xn = self.free[n - 1];
        let mut s = [q[0] * xn[0], q[1] * xn[1], q[2] * xn[2]];
        self.w[n - 1] = wk;
        self.lin[2 * (n - 1)] = 2.0 * t * s[0];
        self.lin[2 * (n - 1) + 1] = 2.0 * t * s[2];
        for k in (0..n - 1).rev() {
            let (a, b) = (t * wr[k + 1], t * vr[k + 1]);
            // C = W A (columns of A: (1, -a, 0), (a, 1, 0), (0, b, 1)).
            let mut c: M3 = [[0.0; 3]; 3];
            for (ci, wi) in c.iter_mut().zip(wk.iter()) {
                ci[0] = wi[0] - a * wi[1];
                ci[1] = a * wi[0] + wi[1];
                ci[2] = b * wi[1] + wi[2];
            }
            // W_k = Q + A' C, column by column with A' y.
            let mut next: M3 = [[0.0; 3]; 3];
            for col in 0..3 {
                let y = at_mul(a, b, [c[0][col], c[1][col], c[2][col]]);
                for (row, &yr) in y.iter().enumerate() {
                    next[row][col] = yr;
                }
            }
            for (i, qi) in q.iter().enumerate() {
                next[i][i] += qi;
            }
            // Symmetrize against rounding drift.
            #[allow(clippy::needless_range_loop)] // reads and writes the pair (i, j), (j, i)
            for i in 0..3 {
                for j in 0..i {
                    let m = 0.5 * (next[i][j] + next[j][i]);
                    next[i][j] = m;
                    next[j][i] = m;
                }
            }
            wk = next;
            self.w[k] = wk;
            let xk = self.free[k];
            let st = at_mul(a, b, s);
            s = [
                q[0] * xk[0] + st[0],
                q[1] * xk[1] + st[1],
                q[2] * xk[2] + st[2],
            ];
            self.lin[2 * k] = 2.0 * t * s[0];
            self.lin[2 * k + 1] = 2.0 * t * s[2];
        }
        // P, column block k, rows blocks i = k down to 0.
        let nv = 2 * n;
        let two_t = 2.0 * t;
        for k in 0..n {
            let w = &self.w[k];
            // M = W_k B: columns T W[:,0] and T W[:,2].
            let mut m0 = [t * w[0][0], t * w[1][0], t * w[2][0]];
            let mut m1 = [t * w[0][2], t * w[1][2], t * w[2][2]];
            let mut i = k;
            loop {
                // 2 B' M = 2 T [[M00, M01], [M20, M21]].
                let blk = [
                    [two_t * m0[0], two_t * m1[0]],
                    [two_t * m0[2], two_t * m1[2]],
                ];
                for (a, row) in blk.iter().enumerate() {
                    for (b, &v) in row.iter().enumerate() {
                        self.p[(2 * i + a) * nv + 2 * k + b] = v;
                        self.p[(2 * k + b) * nv + 2 * i + a] = v;
                    }
                }
                if i == 0 {
                    break;
                }
                let (a, b) = (t * wr[i], t * vr[i]);
                m0 = at_mul(a, b, m0);
                m1 = at_mul(a, b, m1);
                i -= 1;
            }
            // Diagonal block: symmetric by construction up to rounding; make it exact.
            let d = 2 * k;
            let off = 0.5 * (self.p[d * nv + d + 1] + self.p[(d + 1) * nv + d]);
            self.p[d * nv + d + 1] = off;
            self.p[(d + 1) * nv + d] = off;
            self.p[d * nv + d] += 2.0 * self.r[0];
            self.p[(d + 1) * nv + d + 1] += 2.0 * self.r[1];
        }
    }

    /// `P = 2 (Gamma' Qbar Gamma + Rbar)`: 2N x 2N, row-major, symmetric positive definite
    /// (both triangles stored), on `U = (u1_0, u2_0, u1_1, u2_1, ...)`; units of cost per
    /// (input unit)^2.
    pub fn p(&self) -> &[f64] {
        &self.p
    }

    /// `q = 2 Gamma' Qbar Phi e_0` (2N), the linear term of the cost.
    pub fn q(&self) -> &[f64] {
        &self.lin
    }

    /// The free response `Phi(j+1, 0) e_0`, j = 0..N-1: the predicted errors with `U = 0`.
    pub fn free_response(&self) -> &[[f64; 3]] {
        &self.free
    }
}
