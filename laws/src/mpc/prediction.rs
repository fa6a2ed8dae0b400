//! The condensed prediction of the linearized tracking-error model (Klancar and Skrjanc
//! 2007): `e_{j+1} = A_j e_j + B u_j` stacked over the horizon as `E = Phi e_0 + Gamma U`,
//! and the QP cost `1/2 U' P U + q' U` it gives. Dense matrices in faer, allocated once.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

/// Reference velocities along the horizon: `v_r, w_r` at `t_k + j h`, j = 0..N-1.
pub struct Horizon<'a> {
    /// `v_r` per sample (m/s).
    pub vr: &'a [f64],
    /// `w_r` per sample (rad/s).
    pub wr: &'a [f64],
}

/// Workspace of the condensed problem for horizon `n`: every matrix is sized in
/// [`Condensed::new`] and overwritten in place each step.
#[derive(Clone, Debug)]
pub struct Condensed {
    n: usize,
    h: f64,
    q: [f64; 3],
    r: [f64; 2],
    /// `Gamma` (3N x 2N): response of the stacked errors to the stacked inputs.
    gamma: Mat<f64>,
    /// `Qbar Gamma` (3N x 2N).
    q_gamma: Mat<f64>,
    /// `Phi e_0` (3N x 1): the free response.
    free: Mat<f64>,
    /// `P = 2 (Gamma' Qbar Gamma + Rbar)` (2N x 2N).
    pub p: Mat<f64>,
    /// `q = 2 Gamma' Qbar Phi e_0` (2N x 1).
    pub lin: Mat<f64>,
}

impl Condensed {
    /// The workspace for horizon `n`, period `h`, error weights `q` and input weights `r`.
    pub fn new(n: usize, h: f64, q: [f64; 3], r: [f64; 2]) -> Self {
        Self {
            n,
            h,
            q,
            r,
            gamma: Mat::zeros(3 * n, 2 * n),
            q_gamma: Mat::zeros(3 * n, 2 * n),
            free: Mat::zeros(3 * n, 1),
            p: Mat::zeros(2 * n, 2 * n),
            lin: Mat::zeros(2 * n, 1),
        }
    }

    /// `A_j = I + h [[0, w_r, 0], [-w_r, 0, v_r], [0, 0, 0]]` applied to `x`.
    #[inline]
    fn step(&self, vr: f64, wr: f64, x: [f64; 3]) -> [f64; 3] {
        let h = self.h;
        [
            x[0] + h * wr * x[1],
            x[1] - h * wr * x[0] + h * vr * x[2],
            x[2],
        ]
    }

    /// Fills `P` and `q` for the error `e0` now and the reference velocities along the
    /// horizon. `B = h [[1, 0], [0, 0], [0, 1]]`: `u = (v_r cos e3 - v, w_r - w)`.
    pub fn update(&mut self, e0: [f64; 3], hz: &Horizon) {
        let (n, h) = (self.n, self.h);
        // Free response Phi e0.
        let mut x = e0;
        for j in 0..n {
            x = self.step(hz.vr[j], hz.wr[j], x);
            for (r, &xi) in x.iter().enumerate() {
                self.free[(3 * j + r, 0)] = xi;
            }
        }
        // Gamma, column by column: input channel c at step i enters through B, then
        // propagates through A_{i+1}, ..., A_{N-1}.
        for i in 0..n {
            for c in 0..2 {
                let col = 2 * i + c;
                for row in 0..3 * i {
                    self.gamma[(row, col)] = 0.0;
                }
                let mut x = if c == 0 { [h, 0.0, 0.0] } else { [0.0, 0.0, h] };
                for j in i..n {
                    if j > i {
                        x = self.step(hz.vr[j], hz.wr[j], x);
                    }
                    for (r, &xi) in x.iter().enumerate() {
                        self.gamma[(3 * j + r, col)] = xi;
                    }
                }
            }
        }
        for row in 0..3 * n {
            let w = self.q[row % 3];
            for col in 0..2 * n {
                self.q_gamma[(row, col)] = w * self.gamma[(row, col)];
            }
        }
        matmul(
            self.p.as_mut(),
            Accum::Replace,
            self.gamma.transpose(),
            self.q_gamma.as_ref(),
            2.0,
            Par::Seq,
        );
        for i in 0..2 * n {
            self.p[(i, i)] += 2.0 * self.r[i % 2];
        }
        matmul(
            self.lin.as_mut(),
            Accum::Replace,
            self.q_gamma.transpose(),
            self.free.as_ref(),
            2.0,
            Par::Seq,
        );
    }

    /// The predicted errors `Phi e0 + Gamma U` (3N), for checks.
    pub fn predict(&self, u: &[f64]) -> Vec<f64> {
        (0..3 * self.n)
            .map(|row| {
                self.free[(row, 0)]
                    + (0..2 * self.n)
                        .map(|col| self.gamma[(row, col)] * u[col])
                        .sum::<f64>()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Matrix3x2, Vector2, Vector3};

    fn setup() -> (Condensed, Vec<f64>, Vec<f64>, [f64; 3], Vec<f64>) {
        let n = 6;
        let mut c = Condensed::new(n, 0.1, [3.0, 5.0, 0.7], [0.2, 0.4]);
        let vr: Vec<f64> = (0..n).map(|j| 0.3 + 0.01 * j as f64).collect();
        let wr: Vec<f64> = (0..n).map(|j| -0.2 + 0.05 * j as f64).collect();
        let e0 = [0.1, -0.2, 0.3];
        c.update(e0, &Horizon { vr: &vr, wr: &wr });
        let u: Vec<f64> = (0..2 * n)
            .map(|i| ((i * 7 % 5) as f64 - 2.0) * 0.1)
            .collect();
        (c, vr, wr, e0, u)
    }

    /// `e_{j+1} = A_j e_j + B u_j` stepped by hand with nalgebra.
    fn propagate(vr: &[f64], wr: &[f64], e0: [f64; 3], u: &[f64]) -> Vec<Vector3<f64>> {
        let h = 0.1;
        let b = Matrix3x2::new(h, 0.0, 0.0, 0.0, 0.0, h);
        let mut e = Vector3::from(e0);
        let mut out = Vec::new();
        for j in 0..vr.len() {
            let a = Matrix3::new(
                1.0,
                h * wr[j],
                0.0,
                -h * wr[j],
                1.0,
                h * vr[j],
                0.0,
                0.0,
                1.0,
            );
            e = a * e + b * Vector2::new(u[2 * j], u[2 * j + 1]);
            out.push(e);
        }
        out
    }

    #[test]
    fn condensed_prediction_matches_stepping_the_model() {
        let (c, vr, wr, e0, u) = setup();
        let stacked = c.predict(&u);
        for (j, e) in propagate(&vr, &wr, e0, &u).iter().enumerate() {
            for r in 0..3 {
                assert!(
                    (stacked[3 * j + r] - e[r]).abs() < 1e-14,
                    "step {j} row {r}"
                );
            }
        }
    }

    #[test]
    fn condensed_cost_equals_the_stage_sum_up_to_a_constant() {
        // J(U) = sum e' Q e + u' R u; the QP gives 1/2 U' P U + q' U = J(U) - J0 for all U.
        let (c, vr, wr, e0, u) = setup();
        let stage = |u: &[f64]| -> f64 {
            let es = propagate(&vr, &wr, e0, u);
            let q = [3.0, 5.0, 0.7];
            let r = [0.2, 0.4];
            es.iter()
                .map(|e| (0..3).map(|i| q[i] * e[i] * e[i]).sum::<f64>())
                .sum::<f64>()
                + u.iter()
                    .enumerate()
                    .map(|(i, x)| r[i % 2] * x * x)
                    .sum::<f64>()
        };
        let qp = |u: &[f64]| -> f64 {
            let n = u.len();
            let mut f = 0.0;
            for i in 0..n {
                f += c.lin[(i, 0)] * u[i];
                for j in 0..n {
                    f += 0.5 * u[i] * c.p[(i, j)] * u[j];
                }
            }
            f
        };
        let zero = vec![0.0; u.len()];
        let j0 = stage(&zero);
        for scale in [1.0, -0.5, 3.0] {
            let us: Vec<f64> = u.iter().map(|x| x * scale).collect();
            assert!((qp(&us) - (stage(&us) - j0)).abs() < 1e-12, "scale {scale}");
        }
    }
}
