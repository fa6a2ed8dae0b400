//! The torque-limited law's box QP through clarabel's interior-point solver: set up once per
//! run (the Hessian is constant), then only `q` and `b` are updated each step.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT,
    SolverStatus,
};
use std::fmt;
use wmr_controllers::box_qp::{self, BoxQpSolver};
use wmr_controllers::error::{BuildError, Field};
use wmr_controllers::{Mat2, Vec2};

/// The settings of every clarabel solver of the laws, the reference options: quiet, presolve
/// off (so that a solver set up once can be updated in place), tolerances tightened to 1e-12
/// (the defaults, and even 1e-10, leave ~1e-6 errors on badly scaled instances).
pub(crate) fn reference_settings() -> Result<DefaultSettings<f64>, String> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .tol_ktratio(1e-10)
        .build()
        .map_err(|e| e.to_string())
}

/// A clarabel solver of `min 1/2 tau' H tau - g' tau  s.t.  [I; -I] tau <= [l; l]` for one
/// `H`. Should the interior point fail to converge on a step, the exact answer is used.
pub struct ClarabelBoxQp {
    solver: DefaultSolver<f64>,
    h: Mat2,
}

impl fmt::Debug for ClarabelBoxQp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ClarabelBoxQp").field("h", &self.h).finish()
    }
}

impl ClarabelBoxQp {
    /// Sets up the solver for Hessian `h`: presolve off (so that `q` and `b` can be updated),
    /// quiet, tolerances tightened to 1e-12 (the defaults leave ~1e-6 errors on badly scaled
    /// instances).
    pub fn new(h: &Mat2) -> Result<Self, BuildError> {
        let refuse = |_| BuildError::Unsupported {
            field: Field::key("solver"),
            reason: "clarabel could not set up this QP; use solver = \"exact\"",
        };
        // Upper triangle of H, column by column: (0,0); (0,1), (1,1). The off-diagonal entry
        // is kept even when zero, so the pattern never changes.
        let p = CscMatrix::new(
            2,
            2,
            vec![0, 1, 3],
            vec![0, 0, 1],
            vec![h[(0, 0)], h[(0, 1)], h[(1, 1)]],
        );
        let a = CscMatrix::new(
            4,
            2,
            vec![0, 2, 4],
            vec![0, 2, 1, 3],
            vec![1.0, -1.0, 1.0, -1.0],
        );
        let settings = reference_settings().map_err(refuse)?;
        let solver = DefaultSolver::new(
            &p,
            &[0.0, 0.0],
            &a,
            &[1.0; 4],
            &[NonnegativeConeT(4)],
            settings,
        )
        .map_err(|e| refuse(e.to_string()))?;
        Ok(Self { solver, h: *h })
    }

    /// The minimizer for linear term `g` and limits `l`, or `None` when the solver did not
    /// converge.
    pub fn try_solve(&mut self, g: &Vec2, l: &Vec2) -> Option<Vec2> {
        let s = &mut self.solver;
        // Index-value pairs over fixed arrays: clarabel's update that needs no Vec.
        let (q, b) = ([-g[0], -g[1]], [l[0], l[1], l[0], l[1]]);
        s.update_q(&[0usize, 1].iter().zip(q.iter())).ok()?;
        s.update_b(&[0usize, 1, 2, 3].iter().zip(b.iter())).ok()?;
        s.solve();
        match s.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                Some(Vec2::new(s.solution.x[0], s.solution.x[1]))
            }
            _ => None,
        }
    }
}

impl BoxQpSolver for ClarabelBoxQp {
    fn solve(&mut self, g: &Vec2, l: &Vec2) -> Vec2 {
        self.try_solve(g, l)
            .unwrap_or_else(|| box_qp::solve(&self.h, g, l))
    }
}
