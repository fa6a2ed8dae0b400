//! The sandwich covariance of a (nonlinear) least-squares estimate, consistent under
//! heteroscedastic and autocorrelated errors (docs/model.md, "Identification", eq I5):
//!
//! ```text
//! cov(theta) = (J'J)^-1 S (J'J)^-1,   g_t = sum_j J_jt' r_jt  (the score of sample t)
//! ```
//!
//! `S`, the long-run variance of the scores, by Newey-West's Bartlett-kernel estimator
//! (Newey, West, Econometrica 55(3), 1987) after AR(1) prewhitening of each score (Andrews,
//! Monahan, Econometrica 60(4), 1992, with a diagonal VAR(1)), its lag window from Andrews' AR(1) plug-in rule (Andrews,
//! Econometrica 59(3), 1991, eq 6.4 with the Bartlett kernel's `1.1447 (alpha T)^(1/3)`).

use nalgebra::DMatrix;

/// The largest prewhitening AR(1) coefficient (Andrews, Monahan 1992, sec. 3: a nearly
/// unit-root fit would make the recolouring explode).
const MAX_PREWHITEN: f64 = 0.97;

/// The covariance of an estimate and how it was estimated.
#[derive(Clone, Debug, PartialEq)]
pub struct Covariance {
    /// `cov(theta)`, `p x p`.
    pub matrix: DMatrix<f64>,
    /// The Bartlett lag window after prewhitening (samples).
    pub bandwidth: usize,
    /// The samples whose scores were summed.
    pub samples: usize,
}

impl Covariance {
    /// The standard error of parameter `i`.
    pub fn std_error(&self, i: usize) -> f64 {
        self.matrix[(i, i)].max(0.0).sqrt()
    }

    /// The two-sided interval `value -+ t_{(1 + confidence)/2}(T - p) se_i` at the confidence
    /// level `confidence` (Student's t with the samples less the parameters as degrees of
    /// freedom, [`super::quantile::student_t`]).
    pub fn interval(&self, i: usize, value: f64, confidence: f64) -> [f64; 2] {
        let dof = (self.samples as f64 - self.matrix.nrows() as f64).max(1.0);
        let half = super::quantile::student_t(0.5 + 0.5 * confidence, dof) * self.std_error(i);
        [value - half, value + half]
    }
}

/// The sandwich covariance of the least-squares estimate whose Jacobian (or regressor
/// matrix) is `jacobian` and residuals `residuals`, rows output-major over `outputs` outputs
/// of equally many samples (the scores of one time sample are summed over the outputs).
/// `None` when `J'J` is singular.
pub fn sandwich(jacobian: &DMatrix<f64>, residuals: &[f64], outputs: usize) -> Option<Covariance> {
    let p = jacobian.ncols();
    let outputs = outputs.max(1);
    let samples = jacobian.nrows() / outputs;
    let mut scores = DMatrix::zeros(p, samples);
    for j in 0..outputs {
        for t in 0..samples {
            let row = j * samples + t;
            for c in 0..p {
                scores[(c, t)] += jacobian[(row, c)] * residuals[row];
            }
        }
    }
    let (long_run, bandwidth) = long_run_variance(&scores)?;
    let bread = jacobian.tr_mul(jacobian).try_inverse()?;
    let matrix = &bread * long_run * &bread;
    Some(Covariance {
        matrix,
        bandwidth,
        samples,
    })
}

/// `S = sum_t sum_s E[g_t g_s']` from the scores (columns of `g`, one per sample): each
/// score prewhitened by its own AR(1), `e_t,a = g_t,a - rho_a g_t-1,a` (a diagonal VAR(1):
/// Andrews and Monahan's full VAR(1) can fit a spurious near-unit root across scores that
/// share one noise sequence, and its recolouring then inflates the variance many-fold), the
/// Bartlett-weighted sum of `e`'s autocovariances up to the plug-in lag, recoloured by
/// `S_ab = S^e_ab / ((1 - rho_a) (1 - rho_b))`. Returns it and the lag.
pub fn long_run_variance(g: &DMatrix<f64>) -> Option<(DMatrix<f64>, usize)> {
    let (p, n) = g.shape();
    if n < 3 {
        return None;
    }
    // Samples as rows: each score a contiguous column.
    let g = g.transpose();
    let now = g.rows(1, n - 1);
    let before = g.rows(0, n - 1);
    let rho: Vec<f64> = (0..p)
        .map(|a| {
            let xx = before.column(a).norm_squared();
            if xx > 0.0 {
                (now.column(a).dot(&before.column(a)) / xx).clamp(-MAX_PREWHITEN, MAX_PREWHITEN)
            } else {
                0.0
            }
        })
        .collect();
    let mut e = now.into_owned();
    for (a, r) in rho.iter().enumerate() {
        e.column_mut(a).axpy(-r, &before.column(a), 1.0);
    }
    let lag = bandwidth(&e);
    let m = e.nrows();
    let mut s = e.tr_mul(&e);
    for l in 1..=lag.min(m.saturating_sub(1)) {
        let w = 1.0 - l as f64 / (lag as f64 + 1.0);
        let gamma = e.rows(l, m - l).tr_mul(&e.rows(0, m - l));
        s += (&gamma + gamma.transpose()) * w;
    }
    for a in 0..p {
        for b in 0..p {
            s[(a, b)] /= (1.0 - rho[a]) * (1.0 - rho[b]);
        }
    }
    Some((s, lag))
}

/// Andrews' (1991) AR(1) plug-in lag for the Bartlett kernel: each column `a` of `e` (one
/// row per sample) fitted by
/// an AR(1) with coefficient `rho_a`, weighted by the inverse of its innovation variance
/// squared (so the rule does not depend on the parameters' units),
/// `alpha = sum 4 rho^2 / ((1 - rho)^6 (1 + rho)^2) / sum 1 / (1 - rho)^4`,
/// lag `= floor(1.1447 (alpha T)^(1/3))`.
pub fn bandwidth(e: &DMatrix<f64>) -> usize {
    let (n, p) = e.shape();
    if n < 3 {
        return 0;
    }
    let (mut num, mut den) = (0.0, 0.0);
    for a in 0..p {
        let x = e.view((0, a), (n - 1, 1));
        let y = e.view((1, a), (n - 1, 1));
        let xx = x.norm_squared();
        if xx <= 0.0 || xx.is_nan() {
            continue;
        }
        let rho = (x.dot(&y) / xx).clamp(-MAX_PREWHITEN, MAX_PREWHITEN);
        num += 4.0 * rho * rho / ((1.0 - rho).powi(6) * (1.0 + rho).powi(2));
        den += 1.0 / (1.0 - rho).powi(4);
    }
    if den <= 0.0 || den.is_nan() {
        return 0;
    }
    let alpha = num / den;
    ((1.1447 * (alpha * n as f64).cbrt()).floor() as usize).min(n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn the_long_run_variance_of_an_ar1_mean_is_its_closed_form() {
        // g_t = rho g_t-1 + u_t, var(u) = 1: sum_t,s E[g_t g_s] -> n / (1 - rho)^2.
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        let (rho, n, reps) = (0.9, 4000, 200);
        let mut ratio = 0.0;
        for _ in 0..reps {
            let mut g = DMatrix::zeros(1, n);
            let mut x = 0.0;
            for t in 0..n {
                let u: f64 = StandardNormal.sample(&mut rng);
                x = rho * x + u;
                g[(0, t)] = x;
            }
            let (s, lag) = long_run_variance(&g).unwrap();
            assert!(lag < 40, "{lag}");
            ratio += s[(0, 0)] / (n as f64 / (1.0f64 - rho).powi(2)) / reps as f64;
        }
        assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
    }

    #[test]
    fn with_white_errors_the_sandwich_is_the_classical_covariance() {
        // y = X b + e with iid e of sigma 0.3, over two outputs of 3000 samples: the
        // sandwich tends to sigma^2 (X'X)^-1.
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(5);
        let (n, sigma) = (6000, 0.3);
        let x = DMatrix::from_fn(n, 2, |i, j| {
            ((i as f64) * (0.013 + 0.02 * j as f64)).sin() + j as f64
        });
        let e: Vec<f64> = (0..n)
            .map(|_| {
                let z: f64 = StandardNormal.sample(&mut rng);
                sigma * z
            })
            .collect();
        let c = sandwich(&x, &e, 2).unwrap();
        let classical = x.tr_mul(&x).try_inverse().unwrap() * (sigma * sigma);
        for i in 0..2 {
            let ratio = c.std_error(i) / classical[(i, i)].sqrt();
            assert!((ratio - 1.0).abs() < 0.1, "{i}: {ratio}");
        }
        assert_eq!(c.samples, 3000);
    }
}
