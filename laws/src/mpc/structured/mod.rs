//! The structured solver of the LTV model-predictive kinematic controller
//! (Klancar and Skrjanc 2007): O(N^2) condensing of the tracking-error prediction
//! ([`condense`]) and a warm-started primal active-set solver for its QP (below).
//!
//! # The problem
//!
//! Each control sample, with the tracking error `e0 = (e1, e2, e3)` (m, m, rad), the
//! reference velocities `v_r,j` (m/s), `w_r,j` (rad/s) at the stages j = 0..N-1 of the
//! prediction step `T` (s) and the previous command `last = (v, w)`:
//!
//! ```text
//! min_U  sum_{j=1..N} e_j' Q e_j + sum_{j=0..N-1} u_j' R u_j
//!        e_{j+1} = A_j e_j + B u_j,
//!        A_j = I + T [[0, w_r,j, 0], [-w_r,j, 0, v_r,j], [0, 0, 0]],  B = T [[1,0],[0,0],[0,1]]
//! s.t.   lo_ch <= nu_j,ch <= hi_ch,
//!        |nu_j,ch - nu_{j-1},ch| <= accel_max_ch T   (j >= 1),
//!        |nu_0,ch - last_ch|     <= accel_max_ch h   (h: the control period),
//! ```
//!
//! where `nu_j = c_j - u_j` is the commanded velocity, `c_j = (v_r,j cos e3, w_r,j)` (the
//! heading error frozen at its current value) and `U = (u1_0, u2_0, u1_1, u2_1, ...)` (2N).
//! Condensed: `min 1/2 U' P U + q' U  s.t.  G U <= b`, with `P = 2 (Gamma' Qbar Gamma + Rbar)`,
//! `q = 2 Gamma' Qbar Phi e0` (the scaling of [`super::Condensed`]) and the 8N
//! rows of [`constraint_rows`].
//!
//! # The QP and its solver
//!
//! The constraints of the two channels are decoupled intervals on `u_j` and on
//! `u_j - u_{j-1}`: chains. Feasibility is decided exactly in O(N) by propagating the
//! reachable intervals forwards, and a feasible point near any guess found by a backward
//! pass and a forward clamp. The active-set method (the private `active_set` module's
//! documentation has the details) solves each equality-constrained subproblem by an explicit null-space basis
//! (one 0/1 column per free run of linked variables) and a Cholesky factorization of the
//! reduced Hessian `Z' P Z`; multipliers follow by partial sums. It is warm-started from the
//! previous solution and working set (see [`Solver::solve`]).
//!
//! Tolerances ([`Tolerances`]): primal feasibility `1e-9` absolute (m/s, rad/s); multiplier
//! sign `1e-9 * max(1, |q|_inf, max_i P_ii)` (cost per m/s or rad/s). Complementarity is
//! exact by construction (inactive rows get a zero multiplier, active rows hold with
//! equality up to rounding), and stationarity holds up to rounding (the multipliers solve
//! it exactly given the subproblem's solution).
//!
//! [`Solver::solve`] does not allocate; every buffer is sized in [`Solver::new`].

mod active_set;
pub mod condense;
mod constraints;

pub use constraints::{constraint_rows, ConstraintRow};

use active_set::{ActiveSet, Tols};
use condense::Condenser;
use constraints::{fill_b, Intervals};
use std::fmt;

/// Primal feasibility tolerance (absolute, in the inputs' units, m/s or rad/s): the plan
/// satisfies every row of `G U <= b` within it, and a problem whose constraint chain is
/// empty by more than it is reported [`Outcome::Infeasible`].
pub const FEASIBILITY_TOL: f64 = 1e-9;

/// Relative multiplier-sign tolerance: multipliers may be negative by at most
/// `DUAL_TOL_REL * max(1, |q|_inf, max_i P_ii)`.
pub const DUAL_TOL_REL: f64 = 1e-9;

/// Configuration of a [`Solver`]; the same quantities as wmr's `LtvMpc` plus the control
/// period and an iteration cap.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Horizon `N` (stages), >= 1.
    pub horizon: usize,
    /// Prediction step `T` (s), > 0.
    pub step: f64,
    /// Control period `h` (s), > 0: the stage-0 rate limit is `accel_max * h`, and the warm
    /// start is shifted by `round(h / T)` stages.
    pub control_period: f64,
    /// `Q = diag(q)` on `(e1 [m], e2 [m], e3 [rad])`, each >= 0.
    pub q: [f64; 3],
    /// `R = diag(r)` on `u = (u1 [m/s], u2 [rad/s])`, each > 0.
    pub r: [f64; 2],
    /// Bounds `[low, high]` on the commanded linear velocity `v` (m/s), low < high.
    pub v_range: [f64; 2],
    /// Bounds `[low, high]` on the commanded angular velocity `w` (rad/s), low < high.
    pub w_range: [f64; 2],
    /// Largest `|v'|` (m/s^2) and `|w'|` (rad/s^2) of the command, each > 0.
    pub accel_max: [f64; 2],
    /// Cap on the active-set iterations (subproblem solves) per [`Solver::solve`], >= 1.
    /// A few more than `N` is ample with warm starts; `4 N + 20` is a safe default.
    pub max_iterations: usize,
}

impl Default for Settings {
    /// wmr's `LtvMpc` defaults (N = 10, T = 0.1 s, Q = diag(10, 10, 1), R = diag(0.1, 0.1),
    /// v in [-1, 1] m/s, w in [-4, 4] rad/s, accel_max = (5, 20)) at a 1 ms control period,
    /// with a cap of 60 iterations.
    fn default() -> Self {
        Self {
            horizon: 10,
            step: 0.1,
            control_period: 1e-3,
            q: [10.0, 10.0, 1.0],
            r: [0.1, 0.1],
            v_range: [-1.0, 1.0],
            w_range: [-4.0, 4.0],
            accel_max: [5.0, 20.0],
            max_iterations: 60,
        }
    }
}

/// A rejected [`Settings`] field and why.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingsError {
    /// The field's name.
    pub field: &'static str,
    /// What is wrong with it.
    pub message: String,
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for SettingsError {}

impl Settings {
    /// Checks every field's documented range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let err = |field, message: String| Err(SettingsError { field, message });
        if self.horizon == 0 {
            return err("horizon", "must be >= 1".into());
        }
        for (field, v) in [("step", self.step), ("control_period", self.control_period)] {
            if !(v > 0.0 && v.is_finite()) {
                return err(field, format!("must be finite and > 0, got {v}"));
            }
        }
        if !self.q.iter().all(|&v| v >= 0.0 && v.is_finite()) {
            return err("q", format!("must be finite and >= 0, got {:?}", self.q));
        }
        for (field, v) in [("r", &self.r[..]), ("accel_max", &self.accel_max[..])] {
            if !v.iter().all(|&v| v > 0.0 && v.is_finite()) {
                return err(field, format!("must be finite and > 0, got {v:?}"));
            }
        }
        for (field, [lo, hi]) in [("v_range", self.v_range), ("w_range", self.w_range)] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return err(
                    field,
                    format!("needs finite [low, high], low < high, got [{lo}, {hi}]"),
                );
            }
        }
        if self.max_iterations == 0 {
            return err("max_iterations", "must be >= 1".into());
        }
        Ok(())
    }
}

/// How a [`Solver::solve`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Optimal within the [`Tolerances`]: [`Solver::plan`] is the QP's minimizer.
    Solved,
    /// Stopped at [`Settings::max_iterations`] (or, not expected in practice, on a broken
    /// factorization, which needs `cond(P)` near 1e16): the plan is the best feasible iterate
    /// (feasible within [`FEASIBILITY_TOL`], not certified optimal).
    IterationCap,
    /// The constraints cannot all hold (in practice: `last` lies farther than
    /// `accel_max h` from the velocity range). The plan is zero (the feedforward), the warm
    /// start is kept.
    Infeasible,
    /// `vr` or `wr` does not have `N` entries, or an input is not finite. The plan is zero,
    /// `P`, `q`, `b` are not updated, the warm start is kept.
    InvalidInput,
}

/// What a [`Solver::solve`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Status {
    /// How it ended.
    pub outcome: Outcome,
    /// Active-set iterations: equality-constrained subproblems solved (each a Cholesky
    /// factorization of the reduced Hessian); 0 for `Infeasible` and `InvalidInput`.
    pub iterations: usize,
}

/// The tolerances in force in the last solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Primal feasibility, absolute (m/s, rad/s): [`FEASIBILITY_TOL`].
    pub feasibility: f64,
    /// Multiplier sign, absolute (cost per m/s or rad/s):
    /// `DUAL_TOL_REL * max(1, |q|_inf, max_i P_ii)`.
    pub dual: f64,
}

/// The condensed MPC problem and its warm-started active-set solver for one horizon. All
/// storage is allocated in [`Solver::new`]; [`Solver::solve`] allocates nothing.
#[derive(Clone, Debug)]
pub struct Solver {
    settings: Settings,
    n: usize,
    shift: usize,
    condenser: Condenser,
    rows: Vec<ConstraintRow>,
    b: Vec<f64>,
    c: Vec<f64>,
    iv: Intervals,
    qp: ActiveSet,
    u: Vec<f64>,
    lambda: Vec<f64>,
    bs: Vec<i8>,
    ds: Vec<i8>,
    warm: bool,
    warm_u: Vec<f64>,
    warm_bs: Vec<i8>,
    warm_ds: Vec<i8>,
    tol: Tolerances,
    status: Status,
}

impl Solver {
    /// A solver for `settings` (validated), with every buffer allocated (O(N^2) memory).
    pub fn new(settings: &Settings) -> Result<Self, SettingsError> {
        settings.validate()?;
        let n = settings.horizon;
        let nv = 2 * n;
        let shift = (settings.control_period / settings.step).round();
        let shift = if shift >= n as f64 { n } else { shift as usize };
        Ok(Self {
            settings: settings.clone(),
            n,
            shift,
            condenser: Condenser::new(n, settings.step, settings.q, settings.r),
            rows: constraint_rows(n),
            b: vec![0.0; 8 * n],
            c: vec![0.0; nv],
            iv: Intervals::new(nv),
            qp: ActiveSet::new(nv),
            u: vec![0.0; nv],
            lambda: vec![0.0; 8 * n],
            bs: vec![0; nv],
            ds: vec![0; nv],
            warm: false,
            warm_u: vec![0.0; nv],
            warm_bs: vec![0; nv],
            warm_ds: vec![0; nv],
            tol: Tolerances {
                feasibility: FEASIBILITY_TOL,
                dual: DUAL_TOL_REL,
            },
            status: Status {
                outcome: Outcome::InvalidInput,
                iterations: 0,
            },
        })
    }

    /// The settings this solver was built with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Condenses and solves the QP of one control sample.
    ///
    /// - `e0`: the tracking error `(e1 [m], e2 [m], e3 [rad])` now;
    /// - `vr`, `wr`: the reference velocities (m/s, rad/s) at stages j = 0..N-1 (exactly N
    ///   entries each);
    /// - `cos_e3`: `cos(e3)`, frozen over the horizon (`c_j = (vr[j] cos_e3, wr[j])`);
    /// - `last`: the previous sample's command `(v [m/s], w [rad/s])`.
    ///
    /// Warm start: the previous successful plan and working set, shifted by
    /// `round(h / T)` stages (the tail repeats the last stage). With `h < T / 2` the shift
    /// is 0: the next solve comes only `h` later, when the optimal plan over the same
    /// stage grid has barely moved, so the unshifted plan is the better guess. The previous
    /// working set is first tried as it is (one subproblem solve; if its solution is
    /// feasible the method continues from there, usually finishing at once); otherwise
    /// the method starts from a feasible point near that solution, with the constraints
    /// active there as the working set. Call [`Solver::reset_warm_start`] after a jump
    /// (new run, reference switch).
    pub fn solve(
        &mut self,
        e0: [f64; 3],
        vr: &[f64],
        wr: &[f64],
        cos_e3: f64,
        last: [f64; 2],
    ) -> Status {
        let n = self.n;
        let nv = 2 * n;
        let finite = e0
            .iter()
            .chain(vr)
            .chain(wr)
            .chain(&last)
            .all(|v| v.is_finite())
            && cos_e3.is_finite();
        if vr.len() != n || wr.len() != n || !finite {
            return self.give_up(Outcome::InvalidInput);
        }
        let s = &self.settings;
        for j in 0..n {
            self.c[2 * j] = vr[j] * cos_e3;
            self.c[2 * j + 1] = wr[j];
        }
        self.condenser.condense(e0, vr, wr);
        let rate_t = [s.accel_max[0] * s.step, s.accel_max[1] * s.step];
        let rate_h = [
            s.accel_max[0] * s.control_period,
            s.accel_max[1] * s.control_period,
        ];
        fill_b(
            &mut self.b,
            &self.c,
            [s.v_range, s.w_range],
            rate_t,
            rate_h,
            last,
        );
        let max_iterations = s.max_iterations;
        self.iv.load_b(&self.b);
        if !self.iv.propagate(FEASIBILITY_TOL) {
            return self.give_up(Outcome::Infeasible);
        }
        let (p, q) = (self.condenser.p(), self.condenser.q());
        let mut scale: f64 = 1.0;
        for (i, qi) in q.iter().enumerate() {
            scale = scale.max(qi.abs()).max(p[i * nv + i]);
        }
        self.tol.dual = DUAL_TOL_REL * scale;
        // Warm start: shifted plan and working set, or zero and the empty set.
        if self.warm && self.shift < n {
            let sh = 2 * self.shift;
            for k in 0..nv {
                let src = if k + sh < nv { k + sh } else { nv - 2 + k % 2 };
                self.u[k] = self.warm_u[src];
                self.bs[k] = if k + sh < nv { self.warm_bs[k + sh] } else { 0 };
                self.ds[k] = if k + sh < nv { self.warm_ds[k + sh] } else { 0 };
            }
        } else if self.warm {
            for k in 0..nv {
                self.u[k] = self.warm_u[nv - 2 + k % 2];
            }
            self.bs.fill(0);
            self.ds.fill(0);
        } else {
            self.u.fill(0.0);
            self.bs.fill(0);
            self.ds.fill(0);
        }
        let (outcome, iterations) = self.qp.solve(
            p,
            q,
            &self.iv,
            &mut self.u,
            &mut self.bs,
            &mut self.ds,
            max_iterations,
            Tols {
                feas: FEASIBILITY_TOL,
                dual: self.tol.dual,
            },
        );
        // Multipliers per row of G (only meaningful for Solved; zero-width intervals take
        // the side the multiplier's sign asks for).
        self.lambda.fill(0.0);
        if outcome == Outcome::Solved {
            for k in 0..nv {
                let iv = &self.iv;
                let mu = self.qp.mub[k];
                match self.bs[k] {
                    0 => {}
                    side => {
                        let upper = if iv.bhi[k] <= iv.blo[k] {
                            mu >= 0.0
                        } else {
                            side > 0
                        };
                        if upper {
                            self.lambda[iv.bhi_row[k]] = mu;
                        } else {
                            self.lambda[iv.blo_row[k]] = -mu;
                        }
                    }
                }
                if k >= 2 && self.ds[k] != 0 {
                    let mu = self.qp.mud[k];
                    let upper = if iv.dhi[k] <= iv.dlo[k] {
                        mu >= 0.0
                    } else {
                        self.ds[k] > 0
                    };
                    if upper {
                        self.lambda[4 * k + 2] = mu;
                    } else {
                        self.lambda[4 * k + 3] = -mu;
                    }
                }
            }
        }
        self.warm_u.copy_from_slice(&self.u);
        self.warm_bs.copy_from_slice(&self.bs);
        self.warm_ds.copy_from_slice(&self.ds);
        self.warm = true;
        self.status = Status {
            outcome,
            iterations,
        };
        self.status
    }

    fn give_up(&mut self, outcome: Outcome) -> Status {
        self.u.fill(0.0);
        self.lambda.fill(0.0);
        self.status = Status {
            outcome,
            iterations: 0,
        };
        self.status
    }

    /// Forgets the warm start: the next solve starts from `U = 0` and an empty working set.
    pub fn reset_warm_start(&mut self) {
        self.warm = false;
    }

    /// The status of the last solve.
    pub fn status(&self) -> Status {
        self.status
    }

    /// The plan `U = (u1_0, u2_0, u1_1, u2_1, ...)` (2N; u1 in m/s, u2 in rad/s) of the last
    /// solve: the minimizer for `Solved`, the best feasible iterate for `IterationCap`, zero
    /// otherwise. The commanded velocities are `nu_j = c_j - u_j`.
    pub fn plan(&self) -> &[f64] {
        &self.u
    }

    /// The command to apply now, `nu_0 = (v_r,0 cos e3 - u1_0, w_r,0 - u2_0)` (m/s, rad/s);
    /// the feedforward `c_0` when the last solve was infeasible.
    pub fn command(&self) -> [f64; 2] {
        [self.c[0] - self.u[0], self.c[1] - self.u[1]]
    }

    /// The command's derivative `(nu_1 - nu_0) / T` (m/s^2, rad/s^2), or `None` for N = 1
    /// (the caller then uses its reference's derivative, as wmr's `LtvMpc` does).
    pub fn command_rate(&self) -> Option<[f64; 2]> {
        if self.n < 2 {
            return None;
        }
        let t = self.settings.step;
        let nu = |j: usize, ch: usize| self.c[2 * j + ch] - self.u[2 * j + ch];
        Some([(nu(1, 0) - nu(0, 0)) / t, (nu(1, 1) - nu(0, 1)) / t])
    }

    /// `P` of the last solve (2N x 2N, row-major, symmetric, both triangles stored).
    pub fn hessian(&self) -> &[f64] {
        self.condenser.p()
    }

    /// `q` of the last solve (2N): the cost is `1/2 U' P U + q' U` (plus a constant).
    pub fn linear_term(&self) -> &[f64] {
        self.condenser.q()
    }

    /// The rows of `G` (8N, order of [`constraint_rows`]); fixed for the horizon.
    pub fn constraint_rows(&self) -> &[ConstraintRow] {
        &self.rows
    }

    /// `b` of the last solve (8N): `G U <= b`.
    pub fn constraint_bounds(&self) -> &[f64] {
        &self.b
    }

    /// Multipliers `lambda >= 0` of the rows of `G` (8N) at the last `Solved` plan, with
    /// `P U + q + G' lambda = 0`; zero for inactive rows, and all zero for other outcomes.
    pub fn multipliers(&self) -> &[f64] {
        &self.lambda
    }

    /// The offsets `c_j = (v_r,j cos e3, w_r,j)` (2N; m/s, rad/s) of the last solve:
    /// `nu_j = c_j - u_j`.
    pub fn offsets(&self) -> &[f64] {
        &self.c
    }

    /// `1/2 U' P U + q' U` at the current plan.
    pub fn objective(&self) -> f64 {
        let nv = 2 * self.n;
        let (p, q) = (self.condenser.p(), self.condenser.q());
        let mut f = 0.0;
        for i in 0..nv {
            let mut s = 0.0;
            for k in 0..nv {
                s += p[i * nv + k] * self.u[k];
            }
            f += self.u[i] * (0.5 * s + q[i]);
        }
        f
    }

    /// The tolerances of the last solve.
    pub fn tolerances(&self) -> Tolerances {
        self.tol
    }

    /// The warm-start shift `round(h / T)` in stages (capped at N).
    pub fn warm_start_shift(&self) -> usize {
        self.shift
    }
}
