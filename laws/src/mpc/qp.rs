//! The MPC's QP in clarabel: `min 1/2 U' P U + q' U  s.t.  G U <= b`, with the dense upper
//! triangle of `P` and a constraint matrix `G` whose pattern and values are fixed per run;
//! each step only `P`'s values, `q` and `b` are updated (no new solver).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use faer::Mat;

/// clarabel set up once per run for the MPC's QP, updated in place each step.
pub struct MpcQp {
    solver: DefaultSolver<f64>,
    /// Values of P's upper triangle, column-major, the order clarabel stores them in.
    p_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
}

impl MpcQp {
    /// Sets up the solver for `nv` variables and the constraint rows `g` (each row a list of
    /// `(column, value)`); `p` gives the initial Hessian.
    pub fn build(p: &Mat<f64>, g: &[Vec<(usize, f64)>], b: &[f64]) -> Result<Self, String> {
        let nv = p.nrows();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut values = Vec::new();
        for j in 0..nv {
            for i in 0..=j {
                rowval.push(i);
                values.push(p[(i, j)]);
            }
            colptr.push(rowval.len());
        }
        let pm = CscMatrix::new(nv, nv, colptr, rowval, values.clone());
        let (mut i_idx, mut j_idx, mut v) = (Vec::new(), Vec::new(), Vec::new());
        for (row, entries) in g.iter().enumerate() {
            for &(col, val) in entries {
                i_idx.push(row);
                j_idx.push(col);
                v.push(val);
            }
        }
        let a = CscMatrix::new_from_triplets(g.len(), nv, i_idx, j_idx, v);
        let settings = crate::clarabel_qp::reference_settings()?;
        let q = vec![0.0; nv];
        let solver = DefaultSolver::new(&pm, &q, &a, b, &[NonnegativeConeT(g.len())], settings)
            .map_err(|e| e.to_string())?;
        Ok(Self {
            solver,
            p_values: values,
            q,
            b: b.to_vec(),
        })
    }

    /// Solves with the Hessian `p`, linear term `lin` (a column) and bounds `b`; the
    /// minimizer, or `None` if the solver did not converge.
    pub fn solve(&mut self, p: &Mat<f64>, lin: &Mat<f64>, b: &[f64]) -> Option<&[f64]> {
        let s = &mut self.solver;
        let nv = p.nrows();
        let mut k = 0;
        for j in 0..nv {
            for i in 0..=j {
                self.p_values[k] = p[(i, j)];
                k += 1;
            }
        }
        for i in 0..nv {
            self.q[i] = lin[(i, 0)];
        }
        s.update_P(&self.p_values).ok()?;
        s.update_q(&self.q).ok()?;
        self.b.copy_from_slice(b);
        s.update_b(&self.b).ok()?;
        s.solve();
        match s.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Some(&s.solution.x),
            _ => None,
        }
    }
}
