//! A primal active-set method for `min 1/2 x' P x + q' x` over the interval chains of
//! [`super::constraints`]: per variable `blo_k <= x_k <= bhi_k`, per same-channel difference
//! `dlo_k <= x_k - x_{k-2} <= dhi_k`.
//!
//! # Working set and equality-constrained subproblems (null-space method)
//!
//! A working set `W` is a side (lower `-1`, upper `+1`, or `0`: not in `W`) for every bound
//! and every difference. Active differences chain same-channel neighbours into runs
//! ("components"); a component holding an active bound is fixed, one without has a single
//! free parameter `t` with `x_j = t + o_j` (`o_j` the partial sums of the active
//! differences' values). Hence a basis `Z` of the null space of `W`'s normals is explicit:
//! one 0/1 column per free component, columns with disjoint supports (`Z'Z` diagonal, so
//! `Z` is perfectly conditioned up to the component sizes <= N). The subproblem reduces to
//! the SPD system `(Z' P Z) t = -Z' (P x_fix + q)`, of the size of the free components,
//! solved by a fresh Cholesky factorization at each iteration: O(N^2) to form plus
//! `n_f^3 / 6`. Why this rather than a range-space Schur complement `G_W P^{-1} G_W'` on a
//! Cholesky factor of `P`: no orthogonalization or factor updating is needed (nothing
//! accumulates rounding over iterations), the factor shrinks as constraints become active
//! instead of growing, and the multipliers follow from `Z` exactly by O(N) partial sums
//! along each component. `Z' P Z >= 2 min(r) Z'Z` keeps the pivots away from zero. The
//! price is a fresh `O(n_f^3)` factorization per iteration instead of `O(N^2)` updates,
//! which only matters for long iteration sequences at large N (after a jump).
//!
//! Linear independence of `W` is structural: at most one bound per component (differences
//! never close a cycle on a chain). Candidates that would break it are never added (a
//! bound inside a fixed component, a difference joining two fixed components); such
//! constraints are constant along the step anyway.
//!
//! # Iteration
//!
//! From a feasible `x` with `W` active at `x`: solve the subproblem on `W` for `x_W`; if
//! `x_W` is feasible take it, else step to the first blocking constraint and add it. At a
//! subproblem solution, if every multiplier has the right sign within the dual tolerance
//! the point is optimal, else the most wrong-signed one leaves `W`. The objective never
//! increases, so the current iterate is the best feasible one. One iteration = one
//! subproblem solve (a factorization).
//!
//! # Start
//!
//! The candidate working set (the previous solve's, shifted) is tried first: its
//! subproblem solution, if feasible, is the starting point (and, when its multipliers have
//! the right signs, the answer: one iteration). Otherwise two feasible points are built with
//! the chain clamp of [`Intervals::clamp_into`]: from that solution, and from the
//! unconstrained minimizer (one more subproblem; the answer itself if feasible); the one of
//! lower objective is the start, with the constraints active there as the working set. The
//! second candidate keeps a working set made stale by a jump from costing more than a
//! cold start.

use super::constraints::Intervals;
use super::Outcome;

/// No free parameter: the variable lies in a fixed component.
const FIXED: usize = usize::MAX;
/// Free, not numbered yet.
const PENDING: usize = usize::MAX - 1;

/// Tolerances of the active-set solve (see [`super::Tolerances`] for the public values).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tols {
    /// Primal feasibility and activity, absolute (input units).
    pub feas: f64,
    /// Multiplier sign, absolute (cost per input unit).
    pub dual: f64,
}

/// Preallocated workspace.
#[derive(Clone, Debug)]
pub(crate) struct ActiveSet {
    nv: usize,
    /// Free-parameter index of each variable, or [`FIXED`].
    free: Vec<usize>,
    /// Subproblem solution.
    pub xw: Vec<f64>,
    /// Gradient workspace.
    g: Vec<f64>,
    /// Reduced Hessian (upper triangle) / its Cholesky factor `U`, row-major, stride `nf`.
    h: Vec<f64>,
    /// Reduced right-hand side / solution.
    t: Vec<f64>,
    /// Signed multipliers of bounds and differences: `P x + q + sum mu n = 0`, with `n`
    /// the unit vector `e_k` (bounds) or `e_k - e_{k-2}` (differences); `mu >= 0` on an
    /// upper side, `<= 0` on a lower one.
    pub mub: Vec<f64>,
    pub mud: Vec<f64>,
    /// Scratch copy of the candidate working set's bounds.
    bs0: Vec<i8>,
    /// A second candidate start.
    xc: Vec<f64>,
}

impl ActiveSet {
    pub fn new(nv: usize) -> Self {
        Self {
            nv,
            free: vec![0; nv],
            xw: vec![0.0; nv],
            g: vec![0.0; nv],
            h: vec![0.0; nv * nv],
            t: vec![0.0; nv],
            mub: vec![0.0; nv],
            mud: vec![0.0; nv],
            bs0: vec![0; nv],
            xc: vec![0.0; nv],
        }
    }

    /// Drops constraints that would make `W` dependent: in each component, every bound but
    /// one (the first whose side `prefer` shares, else the first). Differences are kept.
    fn prune(&self, bs: &mut [i8], ds: &[i8], prefer: Option<&[i8]>) {
        let nv = self.nv;
        for ch in 0..2 {
            let mut k = ch;
            while k < nv {
                let s = k;
                let mut e = k;
                while e + 2 < nv && ds[e + 2] != 0 {
                    e += 2;
                }
                // Choose the bound to keep: the first preferred one, else the first one.
                let mut keep = None;
                if let Some(pref) = prefer {
                    let mut j = s;
                    while j <= e {
                        if bs[j] != 0 && pref[j] == bs[j] {
                            keep = Some(j);
                            break;
                        }
                        j += 2;
                    }
                }
                let mut j = s;
                while j <= e {
                    if bs[j] != 0 {
                        match keep {
                            None => keep = Some(j),
                            Some(kj) if kj != j => bs[j] = 0,
                            _ => {}
                        }
                    }
                    j += 2;
                }
                k = e + 2;
            }
        }
    }

    /// Solves the subproblem on `W = (bs, ds)` into `xw`, and records which variables are
    /// fixed. False if the reduced Hessian's factorization broke down (not expected:
    /// `Z' P Z` is SPD with eigenvalues >= 2 min(r)).
    fn eqp(&mut self, p: &[f64], q: &[f64], iv: &Intervals, bs: &[i8], ds: &[i8]) -> bool {
        let nv = self.nv;
        let mut nf = 0;
        for ch in 0..2 {
            let mut k = ch;
            while k < nv {
                let s = k;
                let mut e = k;
                let mut o = 0.0;
                let mut fix: Option<f64> = None;
                loop {
                    if e != s {
                        o += if ds[e] > 0 { iv.dhi[e] } else { iv.dlo[e] };
                    }
                    self.xw[e] = o;
                    if bs[e] != 0 && fix.is_none() {
                        let beta = if bs[e] > 0 { iv.bhi[e] } else { iv.blo[e] };
                        fix = Some(beta - o);
                    }
                    if e + 2 < nv && ds[e + 2] != 0 {
                        e += 2;
                    } else {
                        break;
                    }
                }
                let mut j = s;
                match fix {
                    Some(t0) => {
                        while j <= e {
                            self.xw[j] += t0;
                            self.free[j] = FIXED;
                            j += 2;
                        }
                    }
                    None => {
                        while j <= e {
                            self.free[j] = PENDING;
                            j += 2;
                        }
                    }
                }
                k = e + 2;
            }
        }
        // Number the free components in the order of their first variables, so that with
        // no constraint in W the numbering is the identity.
        #[allow(clippy::needless_range_loop)] // reads `free[k - 2]` while writing `free[k]`
        for k in 0..nv {
            if self.free[k] == PENDING {
                if k >= 2 && ds[k] != 0 {
                    self.free[k] = self.free[k - 2];
                } else {
                    self.free[k] = nf;
                    nf += 1;
                }
            }
        }
        if nf == 0 {
            return true;
        }
        // g = P x_fix + q (P symmetric: use rows for columns).
        self.g.copy_from_slice(q);
        for k in 0..nv {
            let xk = self.xw[k];
            if xk != 0.0 {
                let row = &p[k * nv..(k + 1) * nv];
                for (gi, &pik) in self.g.iter_mut().zip(row) {
                    *gi += pik * xk;
                }
            }
        }
        // H = Z' P Z (upper triangle), rhs = -Z' g.
        let h = &mut self.h[..nf * nf];
        let t = &mut self.t[..nf];
        if nf == nv {
            // No constraint in W: Z = I.
            h.copy_from_slice(p);
            for (ti, gi) in t.iter_mut().zip(&self.g) {
                *ti = -gi;
            }
        } else {
            h.fill(0.0);
            t.fill(0.0);
            for i in 0..nv {
                let fi = self.free[i];
                if fi == FIXED {
                    continue;
                }
                t[fi] -= self.g[i];
                let row = &p[i * nv..(i + 1) * nv];
                let hrow = &mut h[fi * nf..(fi + 1) * nf];
                for (&fk, &pik) in self.free.iter().zip(row) {
                    if fk >= fi && fk != FIXED {
                        hrow[fk] += pik;
                    }
                }
            }
        }
        if !cholesky(h, nf) {
            return false;
        }
        cholesky_solve(h, nf, t);
        for k in 0..nv {
            let fk = self.free[k];
            if fk != FIXED {
                self.xw[k] += t[fk];
            }
        }
        true
    }

    /// The signed multipliers of `W` at `x` (a subproblem solution), by partial sums of
    /// the gradient along each component.
    fn multipliers(&mut self, p: &[f64], q: &[f64], x: &[f64], bs: &[i8], ds: &[i8]) {
        let nv = self.nv;
        for i in 0..nv {
            self.g[i] = q[i] + dot(&p[i * nv..(i + 1) * nv], x);
        }
        self.mub.fill(0.0);
        self.mud.fill(0.0);
        for ch in 0..2 {
            let mut k = ch;
            while k < nv {
                let s = k;
                let mut e = k;
                while e + 2 < nv && ds[e + 2] != 0 {
                    e += 2;
                }
                let mut pos = None;
                let mut j = s;
                while j <= e {
                    if bs[j] != 0 {
                        pos = Some(j);
                        break;
                    }
                    j += 2;
                }
                let split = pos.unwrap_or(e + 2);
                // Left of the bound: mu_d[j+2] = sum_{i=s..j} g_i.
                let mut sum = 0.0;
                let mut j = s;
                while j < split && j <= e {
                    sum += self.g[j];
                    if j + 2 <= e {
                        self.mud[j + 2] = sum;
                    }
                    j += 2;
                }
                if let Some(pos) = pos {
                    // Right of the bound: mu_d[j] = -sum_{i=j..e} g_i.
                    let mut right = 0.0;
                    let mut j = e;
                    while j > pos {
                        right += self.g[j];
                        self.mud[j] = -right;
                        j -= 2;
                    }
                    self.mub[pos] = -(sum + self.g[pos] + right);
                }
                k = e + 2;
            }
        }
    }

    /// Minimizes from the warm start: `x` holds the candidate plan on entry and the
    /// solution (or the best feasible iterate) on exit; `bs`, `ds` hold the candidate
    /// working set on entry and the final one on exit. `iv` must have been propagated
    /// (feasible). Returns the outcome and the number of subproblem solves.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        p: &[f64],
        q: &[f64],
        iv: &Intervals,
        x: &mut [f64],
        bs: &mut [i8],
        ds: &mut [i8],
        max_iter: usize,
        tol: Tols,
    ) -> (Outcome, usize) {
        let nv = self.nv;
        // Zero-width intervals (lo = hi) may sit on either side; normalize to upper.
        for k in 0..nv {
            if bs[k] != 0 && iv.bhi[k] <= iv.blo[k] {
                bs[k] = 1;
            }
            if k >= 2 && ds[k] != 0 && iv.dhi[k] <= iv.dlo[k] {
                ds[k] = 1;
            }
        }
        ds[..nv.min(2)].fill(0);
        self.prune(bs, ds, None);
        let mut iters = 0;
        if max_iter == 0 {
            let w = &mut self.xw;
            w.copy_from_slice(x);
            iv.clamp_into(w, x);
            bs.fill(0);
            ds.fill(0);
            return (Outcome::IterationCap, 0);
        }
        // Iteration 1: try the candidate working set as it is.
        iters += 1;
        let ok = self.eqp(p, q, iv, bs, ds);
        let mut need_solve;
        if ok && feasible(iv, &self.xw, tol.feas) {
            x.copy_from_slice(&self.xw);
            need_solve = false;
        } else {
            // Candidate start A: a feasible point near the subproblem solution (near the
            // candidate plan if the factorization failed).
            let (w, xx) = (&self.xw, &mut *x);
            if ok {
                iv.clamp_into(w, xx);
            } else {
                self.g.copy_from_slice(xx);
                iv.clamp_into(&self.g, xx);
            }
            self.bs0.copy_from_slice(bs);
            let nonempty = bs.iter().chain(ds.iter()).any(|&v| v != 0);
            let mut done = false;
            if nonempty && iters < max_iter {
                // Candidate B (one more subproblem): the unconstrained minimizer, optimal
                // if feasible, else made feasible the same way. Keep the lower objective:
                // a bad previous working set (after a jump) must not cost more than a
                // cold start.
                let fa = objective(p, q, x, &mut self.g);
                iters += 1;
                bs.fill(0);
                ds.fill(0);
                if self.eqp(p, q, iv, bs, ds) {
                    if feasible(iv, &self.xw, tol.feas) {
                        x.copy_from_slice(&self.xw);
                        done = true;
                    } else {
                        iv.clamp_into(&self.xw, &mut self.xc);
                        if objective(p, q, &self.xc, &mut self.g) < fa {
                            x.copy_from_slice(&self.xc);
                        }
                    }
                }
            }
            need_solve = !done;
            if !done {
                // The working set: every constraint active at the start, at most one bound
                // per component (preferring the candidate set's).
                active_at(iv, x, bs, ds, tol.feas);
                self.prune(bs, ds, Some(&self.bs0));
            }
        }
        loop {
            if need_solve {
                if iters >= max_iter {
                    return (Outcome::IterationCap, iters);
                }
                iters += 1;
                if !self.eqp(p, q, iv, bs, ds) {
                    return (Outcome::IterationCap, iters);
                }
                // Longest feasible step towards xw; the first blocking constraint.
                let mut alpha = 1.0;
                let mut block: Option<(bool, usize, i8)> = None;
                for k in 0..nv {
                    if bs[k] != 0 || self.free[k] == FIXED {
                        continue;
                    }
                    let (v, vn) = (x[k], self.xw[k]);
                    if let Some((a, side)) = ratio(v, vn, iv.blo[k], iv.bhi[k]) {
                        if a < alpha {
                            alpha = a;
                            block = Some((true, k, side));
                        }
                    }
                }
                for k in 2..nv {
                    if ds[k] != 0 || (self.free[k] == FIXED && self.free[k - 2] == FIXED) {
                        continue;
                    }
                    let v = x[k] - x[k - 2];
                    let vn = self.xw[k] - self.xw[k - 2];
                    if let Some((a, side)) = ratio(v, vn, iv.dlo[k], iv.dhi[k]) {
                        if a < alpha {
                            alpha = a;
                            block = Some((false, k, side));
                        }
                    }
                }
                match block {
                    Some((is_bound, k, side)) => {
                        for (xi, wi) in x.iter_mut().zip(&self.xw) {
                            *xi += alpha * (wi - *xi);
                        }
                        if is_bound {
                            bs[k] = side;
                        } else {
                            ds[k] = side;
                        }
                        continue;
                    }
                    None => x.copy_from_slice(&self.xw),
                }
            }
            // x solves the subproblem on W: check the multipliers' signs.
            if bs.iter().chain(ds.iter()).all(|&v| v == 0) {
                self.mub.fill(0.0);
                self.mud.fill(0.0);
                return (Outcome::Solved, iters);
            }
            self.multipliers(p, q, x, bs, ds);
            let mut worst = tol.dual;
            let mut drop: Option<(bool, usize)> = None;
            for k in 0..nv {
                if bs[k] != 0 && iv.bhi[k] > iv.blo[k] {
                    let wrong = -(bs[k] as f64) * self.mub[k];
                    if wrong > worst {
                        worst = wrong;
                        drop = Some((true, k));
                    }
                }
                if k >= 2 && ds[k] != 0 && iv.dhi[k] > iv.dlo[k] {
                    let wrong = -(ds[k] as f64) * self.mud[k];
                    if wrong > worst {
                        worst = wrong;
                        drop = Some((false, k));
                    }
                }
            }
            match drop {
                None => return (Outcome::Solved, iters),
                Some((true, k)) => bs[k] = 0,
                Some((false, k)) => ds[k] = 0,
            }
            need_solve = true;
        }
    }
}

/// Step ratio to the bound `[lo, hi]` crossed on the way from `v` to `vn`, and the side.
#[inline]
fn ratio(v: f64, vn: f64, lo: f64, hi: f64) -> Option<(f64, i8)> {
    let (bound, side) = if vn > hi {
        (hi, 1)
    } else if vn < lo {
        (lo, -1)
    } else {
        return None;
    };
    let dv = vn - v;
    // dv has the side's sign unless v itself is (within tolerance) beyond the bound.
    let a = if dv * side as f64 > 0.0 {
        ((bound - v) / dv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some((a, side))
}

/// `1/2 x' P x + q' x` (`g`: scratch).
fn objective(p: &[f64], q: &[f64], x: &[f64], g: &mut [f64]) -> f64 {
    let nv = x.len();
    let mut f = 0.0;
    for i in 0..nv {
        let s = dot(&p[i * nv..(i + 1) * nv], x);
        g[i] = s;
        f += x[i] * (0.5 * s + q[i]);
    }
    f
}

/// Whether `x` satisfies all intervals within `tol`.
fn feasible(iv: &Intervals, x: &[f64], tol: f64) -> bool {
    let nv = x.len();
    for k in 0..nv {
        if !(x[k] >= iv.blo[k] - tol && x[k] <= iv.bhi[k] + tol) {
            return false;
        }
        if k >= 2 {
            let d = x[k] - x[k - 2];
            if !(d >= iv.dlo[k] - tol && d <= iv.dhi[k] + tol) {
                return false;
            }
        }
    }
    true
}

/// The working set of every constraint active at `x` within `tol` (may be dependent:
/// prune afterwards).
fn active_at(iv: &Intervals, x: &[f64], bs: &mut [i8], ds: &mut [i8], tol: f64) {
    let nv = x.len();
    let side = |v: f64, lo: f64, hi: f64| -> i8 {
        if v >= hi - tol {
            1
        } else if v <= lo + tol {
            -1
        } else {
            0
        }
    };
    for k in 0..nv {
        bs[k] = side(x[k], iv.blo[k], iv.bhi[k]);
        ds[k] = if k >= 2 {
            side(x[k] - x[k - 2], iv.dlo[k], iv.dhi[k])
        } else {
            0
        };
    }
}

/// `a . b` with four independent accumulators (instruction-level parallelism; the
/// summation order differs from the naive loop only by rounding).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        acc[0] += x[0] * y[0];
        acc[1] += x[1] * y[1];
        acc[2] += x[2] * y[2];
        acc[3] += x[3] * y[3];
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (x, y) in ar.iter().zip(br) {
        s += x * y;
    }
    s
}

/// In-place Cholesky `H = U' U` of the upper triangle of the `n x n` row-major `h`
/// (the strict lower triangle is ignored and left as it was). Right-looking: each step
/// scales a row and updates the trailing rows by contiguous, independent axpys.
fn cholesky(h: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let (head, tail) = h.split_at_mut((j + 1) * n);
        let rowj = &mut head[j * n..];
        let d = rowj[j];
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let ujj = d.sqrt();
        rowj[j] = ujj;
        let inv = 1.0 / ujj;
        for v in &mut rowj[j + 1..] {
            *v *= inv;
        }
        // A[i][i..] -= U[j][i] U[j][i..] for i > j.
        for i in j + 1..n {
            let uji = rowj[i];
            if uji == 0.0 {
                continue;
            }
            let rowi = &mut tail[(i - j - 1) * n..(i - j) * n];
            for (a, &u) in rowi[i..].iter_mut().zip(&rowj[i..]) {
                *a -= uji * u;
            }
        }
    }
    true
}

/// Solves `U' U t = rhs` in place (`u` from [`cholesky`]).
fn cholesky_solve(u: &[f64], n: usize, t: &mut [f64]) {
    // U' y = rhs: once y_k is known, remove its share from the later entries.
    for k in 0..n {
        let row = &u[k * n..(k + 1) * n];
        let yk = t[k] / row[k];
        t[k] = yk;
        for (ti, &uki) in t[k + 1..].iter_mut().zip(&row[k + 1..]) {
            *ti -= uki * yk;
        }
    }
    // U t = y by rows.
    for i in (0..n).rev() {
        let row = &u[i * n..(i + 1) * n];
        let s = t[i] - dot(&row[i + 1..], &t[i + 1..]);
        t[i] = s / row[i];
    }
}
