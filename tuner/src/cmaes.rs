//! A small CMA-ES: the standard (mu/mu_w, lambda) evolution strategy with weighted
//! recombination, cumulative step-size adaptation, and rank-one plus rank-mu covariance updates
//! (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016, with its default constants).
//!
//! Ask/tell: [`Cmaes::ask`] samples a generation from a seeded ChaCha8 stream and
//! [`Cmaes::tell`] takes its ranking, so the caller evaluates a generation however it likes
//! (in parallel) and the search is a function of the seed and the ranking alone.

use nalgebra::{DMatrix, DVector};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// The strategy's state.
#[derive(Debug)]
pub struct Cmaes {
    n: usize,
    lambda: usize,
    mu: usize,
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    chi_n: f64,
    mean: DVector<f64>,
    sigma: f64,
    c: DMatrix<f64>,
    b: DMatrix<f64>,
    d: DVector<f64>,
    pc: DVector<f64>,
    ps: DVector<f64>,
    generation: u64,
    rng: ChaCha8Rng,
}

impl Cmaes {
    /// The default population size for `n` variables: `4 + floor(3 ln n)`.
    pub fn default_lambda(n: usize) -> usize {
        4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
    }

    /// A search around `mean` with step size `sigma` and population `lambda` (>= 2), drawing
    /// from ChaCha8 seeded with `seed` on stream `stream`.
    pub fn new(mean: &[f64], sigma: f64, lambda: usize, seed: u64, stream: u64) -> Self {
        let n = mean.len();
        let nf = n as f64;
        let lambda = lambda.max(2);
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - ((i + 1) as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0).powi(2) + mueff));
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self {
            n,
            lambda,
            mu,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n,
            mean: DVector::from_column_slice(mean),
            sigma,
            c: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            pc: DVector::zeros(n),
            ps: DVector::zeros(n),
            generation: 0,
            rng,
        }
    }

    /// The population size (at least 2).
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// The step size `sigma`.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The mean of the search distribution.
    pub fn mean(&self) -> &[f64] {
        self.mean.as_slice()
    }

    /// Completed generations.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The largest standard deviation of the search distribution along any axis.
    pub fn spread(&self) -> f64 {
        self.sigma * self.d.max()
    }

    /// A standard normal draw (Box-Muller on two uniform draws; the second is discarded so a
    /// draw always takes the same two numbers from the stream).
    fn normal(&mut self) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>(); // in (0, 1]
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// The next generation: `lambda` points `mean + sigma B D z`, `z ~ N(0, I)`.
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        (0..self.lambda)
            .map(|_| {
                let z = DVector::from_iterator(self.n, (0..self.n).map(|_| self.normal()));
                let y = &self.b * z.component_mul(&self.d);
                (&self.mean + y * self.sigma).as_slice().to_vec()
            })
            .collect()
    }

    /// Updates the distribution from the generation `points` (as asked) ranked by `order`:
    /// indices into `points`, best first.
    pub fn tell(&mut self, points: &[Vec<f64>], order: &[usize]) {
        assert!(
            order.len() >= self.mu,
            "tell needs at least mu ranked points"
        );
        let n = self.n;
        let old = self.mean.clone();
        let ys: Vec<DVector<f64>> = order[..self.mu]
            .iter()
            .map(|&i| (DVector::from_column_slice(&points[i]) - &old) / self.sigma)
            .collect();
        let mut step = DVector::zeros(n);
        for (w, y) in self.weights.iter().zip(&ys) {
            step += y * *w;
        }
        self.mean = &old + &step * self.sigma;
        // C^(-1/2) step = B D^-1 B^T step.
        let inv_sqrt = &self.b * (self.b.transpose() * &step).component_div(&self.d);
        self.ps =
            &self.ps * (1.0 - self.cs) + inv_sqrt * (self.cs * (2.0 - self.cs) * self.mueff).sqrt();
        let gen = (self.generation + 1) as f64;
        let ps_norm = self.ps.norm();
        let hsig = ps_norm / (1.0 - (1.0 - self.cs).powf(2.0 * gen)).sqrt() / self.chi_n
            < 1.4 + 2.0 / (n as f64 + 1.0);
        let hs = if hsig { 1.0 } else { 0.0 };
        self.pc = &self.pc * (1.0 - self.cc)
            + &step * (hs * (self.cc * (2.0 - self.cc) * self.mueff).sqrt());
        let mut rank_mu = DMatrix::zeros(n, n);
        for (w, y) in self.weights.iter().zip(&ys) {
            rank_mu += y * y.transpose() * *w;
        }
        let rank_one = &self.pc * self.pc.transpose();
        let correction = (1.0 - hs) * self.cc * (2.0 - self.cc);
        self.c = &self.c * (1.0 - self.c1 - self.cmu)
            + (rank_one + &self.c * correction) * self.c1
            + rank_mu * self.cmu;
        self.sigma *= ((self.cs / self.damps) * (ps_norm / self.chi_n - 1.0)).exp();
        self.generation += 1;
        self.decompose();
    }

    /// `C = B D^2 B^T`, keeping `C` symmetric and its eigenvalues positive.
    fn decompose(&mut self) {
        let n = self.n;
        for i in 0..n {
            for j in 0..i {
                let m = 0.5 * (self.c[(i, j)] + self.c[(j, i)]);
                self.c[(i, j)] = m;
                self.c[(j, i)] = m;
            }
        }
        let eig = nalgebra::SymmetricEigen::new(self.c.clone());
        let floor = 1e-20 * eig.eigenvalues.max().max(1e-300);
        self.d = eig.eigenvalues.map(|l| l.max(floor).sqrt());
        self.b = eig.eigenvectors;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn minimize(f: impl Fn(&[f64]) -> f64, x0: &[f64], gens: usize, seed: u64) -> Vec<f64> {
        let mut es = Cmaes::new(x0, 0.5, Cmaes::default_lambda(x0.len()), seed, 0);
        for _ in 0..gens {
            let pts = es.ask();
            let fx: Vec<f64> = pts.iter().map(|p| f(p)).collect();
            let mut order: Vec<usize> = (0..pts.len()).collect();
            order.sort_by(|&a, &b| fx[a].total_cmp(&fx[b]).then(a.cmp(&b)));
            es.tell(&pts, &order);
        }
        es.mean().to_vec()
    }

    #[test]
    fn finds_the_minimum_of_an_ill_conditioned_ellipsoid_and_rosenbrock() {
        let ellipsoid = |x: &[f64]| {
            x.iter()
                .enumerate()
                .map(|(i, v)| 1e3f64.powf(i as f64 / 3.0) * (v - 1.0).powi(2))
                .sum()
        };
        let m = minimize(ellipsoid, &[3.0, -2.0, 0.5, 4.0], 300, 1);
        assert!(m.iter().all(|v| (v - 1.0).abs() < 1e-4), "{m:?}");
        let rosen = |x: &[f64]| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2);
        let m = minimize(rosen, &[-1.2, 1.0], 400, 2);
        assert!(
            (m[0] - 1.0).abs() < 1e-3 && (m[1] - 1.0).abs() < 1e-3,
            "{m:?}"
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_search() {
        let f = |x: &[f64]| x.iter().map(|v| v * v).sum();
        assert_eq!(
            minimize(f, &[1.0, 2.0], 20, 5),
            minimize(f, &[1.0, 2.0], 20, 5)
        );
        assert_ne!(
            minimize(f, &[1.0, 2.0], 20, 5),
            minimize(f, &[1.0, 2.0], 20, 6)
        );
    }
}
