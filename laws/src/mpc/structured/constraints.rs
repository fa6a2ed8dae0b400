//! The constraint rows `G U <= b` of the MPC's QP, their per-variable interval form, and the
//! exact O(N) feasibility decision and feasible-point construction on the interval chains.
//!
//! Row order (the same as `rows` in wmr's `controllers/src/mpc/mod.rs`): for stage j and
//! channel ch (0: v, 1: w), with `k = 2 j + ch`, rows `4k .. 4k+4` are
//!
//! ```text
//! 4k:    u_k           <= b    (nu_j,ch >= lo_ch)
//! 4k+1: -u_k           <= b    (nu_j,ch <= hi_ch)
//! 4k+2:  u_k - u_{k-2} <= b    (rate, upper; for j = 0: u_k alone, |nu_0 - last| <= a h)
//! 4k+3: -(u_k - u_{k-2}) <= b  (rate, lower; for j = 0: -u_k alone)
//! ```

/// One row `a' U <= b_i` of `G`: `a' U = sign * (U[var] - U[prev])`, `U[prev]` omitted when
/// `prev` is `None`. `sign` is `+1` or `-1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintRow {
    /// `+1.0` or `-1.0`.
    pub sign: f64,
    /// Index into `U` of the `+sign` term.
    pub var: usize,
    /// Index into `U` of the `-sign` term (the same channel one stage earlier), if any.
    pub prev: Option<usize>,
}

impl ConstraintRow {
    /// `a' U`.
    pub fn dot(&self, u: &[f64]) -> f64 {
        match self.prev {
            Some(p) => self.sign * (u[self.var] - u[p]),
            None => self.sign * u[self.var],
        }
    }

    /// The row's nonzero entries `(column, value)` (one or two).
    pub fn terms(&self) -> impl Iterator<Item = (usize, f64)> {
        let first = Some((self.var, self.sign));
        let second = self.prev.map(|p| (p, -self.sign));
        first.into_iter().chain(second)
    }
}

/// The 8N rows of `G` for horizon `n`, in the order of the module doc.
pub fn constraint_rows(n: usize) -> Vec<ConstraintRow> {
    let mut g = Vec::with_capacity(8 * n);
    for j in 0..n {
        for ch in 0..2 {
            let k = 2 * j + ch;
            let prev = if j == 0 { None } else { Some(k - 2) };
            for (sign, prev) in [(1.0, None), (-1.0, None), (1.0, prev), (-1.0, prev)] {
                g.push(ConstraintRow { sign, var: k, prev });
            }
        }
    }
    g
}

/// Fills `b` (8N) for the offsets `c` (2N: `c_j = (v_r,j cos e3, w_r,j)`, `nu_j = c_j - u_j`),
/// the bounds `lim = [v_range, w_range]`, the per-stage rate steps `rate_t = accel_max * T`
/// and for stage 0 `rate_h = accel_max * h`, and the previous command `last`; exactly as
/// `LtvMpc::bounds` in wmr does.
pub(crate) fn fill_b(
    b: &mut [f64],
    c: &[f64],
    lim: [[f64; 2]; 2],
    rate_t: [f64; 2],
    rate_h: [f64; 2],
    last: [f64; 2],
) {
    let n = c.len() / 2;
    for j in 0..n {
        for ch in 0..2 {
            let k = 2 * j + ch;
            let base = 4 * k;
            let ck = c[k];
            // lo <= c - u <= hi  <=>  c - hi <= u <= c - lo.
            b[base] = ck - lim[ch][0];
            b[base + 1] = -(ck - lim[ch][1]);
            let (d, step) = if j == 0 {
                (ck - last[ch], rate_h[ch])
            } else {
                (ck - c[k - 2], rate_t[ch])
            };
            b[base + 2] = d + step;
            b[base + 3] = step - d;
        }
    }
}

/// The constraints as intervals per variable and per difference, with the rows they came
/// from (to report multipliers per row).
#[derive(Clone, Debug)]
pub(crate) struct Intervals {
    /// `blo[k] <= U[k] <= bhi[k]` (for stage 0 the intersection of the two boxes).
    pub blo: Vec<f64>,
    pub bhi: Vec<f64>,
    /// Rows giving `blo`, `bhi`.
    pub blo_row: Vec<usize>,
    pub bhi_row: Vec<usize>,
    /// `dlo[k] <= U[k] - U[k-2] <= dhi[k]`, k >= 2 (entries 0, 1 unused).
    pub dlo: Vec<f64>,
    pub dhi: Vec<f64>,
    /// Chain workspaces: forward-reachable and feasible intervals per variable.
    rlo: Vec<f64>,
    rhi: Vec<f64>,
    flo: Vec<f64>,
    fhi: Vec<f64>,
}

impl Intervals {
    pub fn new(nv: usize) -> Self {
        let z = || vec![0.0; nv];
        Self {
            blo: z(),
            bhi: z(),
            blo_row: vec![0; nv],
            bhi_row: vec![0; nv],
            dlo: z(),
            dhi: z(),
            rlo: z(),
            rhi: z(),
            flo: z(),
            fhi: z(),
        }
    }

    /// Reads the intervals off `b` (rows in the module's order).
    pub fn load_b(&mut self, b: &[f64]) {
        let nv = self.blo.len();
        for k in 0..nv {
            let base = 4 * k;
            let (mut hi, mut hi_row) = (b[base], base);
            let (mut lo, mut lo_row) = (-b[base + 1], base + 1);
            if k < 2 {
                // Stage 0: the rate rows bound U[k] alone; keep the tighter of each side
                // (ties go to the range row).
                if b[base + 2] < hi {
                    hi = b[base + 2];
                    hi_row = base + 2;
                }
                if -b[base + 3] > lo {
                    lo = -b[base + 3];
                    lo_row = base + 3;
                }
                self.dlo[k] = f64::NEG_INFINITY;
                self.dhi[k] = f64::INFINITY;
            } else {
                self.dhi[k] = b[base + 2];
                self.dlo[k] = -b[base + 3];
            }
            self.bhi[k] = hi;
            self.bhi_row[k] = hi_row;
            self.blo[k] = lo;
            self.blo_row[k] = lo_row;
        }
    }

    /// Decides feasibility exactly by forward propagation of the reachable intervals along
    /// each channel's chain, then intersects them backwards into the exact projections
    /// `F_j` of the feasible set on each variable. Empty by more than `tol` means
    /// infeasible (returns false); empty by less (rounding) collapses to the midpoint.
    pub fn propagate(&mut self, tol: f64) -> bool {
        let nv = self.blo.len();
        for ch in 0..2 {
            // Forward: R_0 = B_0, R_j = (R_{j-1} + D_j) & B_j.
            let mut k = ch;
            while k < nv {
                let (mut lo, mut hi) = (self.blo[k], self.bhi[k]);
                if k >= 2 {
                    lo = lo.max(self.rlo[k - 2] + self.dlo[k]);
                    hi = hi.min(self.rhi[k - 2] + self.dhi[k]);
                }
                if lo > hi + tol || lo.is_nan() || hi.is_nan() {
                    return false;
                }
                if lo > hi {
                    let m = 0.5 * (lo + hi);
                    (lo, hi) = (m, m);
                }
                self.rlo[k] = lo;
                self.rhi[k] = hi;
                k += 2;
            }
            // Backward: F_last = R_last, F_j = R_j & (F_{j+1} - D_{j+1}).
            let last = ch + 2 * ((nv - 1 - ch) / 2);
            self.flo[last] = self.rlo[last];
            self.fhi[last] = self.rhi[last];
            let mut k = last;
            while k >= ch + 2 {
                let j = k - 2;
                let mut lo = self.rlo[j].max(self.flo[k] - self.dhi[k]);
                let mut hi = self.rhi[j].min(self.fhi[k] - self.dlo[k]);
                if lo > hi {
                    let m = 0.5 * (lo + hi);
                    (lo, hi) = (m, m);
                }
                self.flo[j] = lo;
                self.fhi[j] = hi;
                k = j;
            }
        }
        true
    }

    /// A feasible point near `w`, into `x`: along each chain, `x_j` is `w_j` clamped to
    /// `F_j` intersected with the window the rate constraint leaves after `x_{j-1}` (never
    /// empty, since `F_{j-1}` is the exact projection). Not the Euclidean projection, but
    /// feasible and equal to `w` wherever `w` is. Needs [`Intervals::propagate`] first.
    pub fn clamp_into(&self, w: &[f64], x: &mut [f64]) {
        let nv = self.blo.len();
        for k in 0..nv {
            let (mut lo, mut hi) = (self.flo[k], self.fhi[k]);
            if k >= 2 {
                lo = lo.max(x[k - 2] + self.dlo[k]);
                hi = hi.min(x[k - 2] + self.dhi[k]);
            }
            // Not f64::clamp, which panics on lo > hi.
            x[k] = if lo > hi {
                0.5 * (lo + hi)
            } else {
                w[k].max(lo).min(hi)
            };
        }
    }
}
