//! The output-error refinement (docs/model.md, "Identification", eq I4): simulate the model
//! on the log's inputs and minimise the weighted sum of squared output errors over its
//! parameters by Levenberg-Marquardt (Levenberg, Q. Appl. Math. 2(2), 1944; Marquardt, "An
//! algorithm for least-squares estimation of nonlinear parameters", SIAM J. Appl. Math.
//! 11(2), 1963; Nocedal, Wright, "Numerical optimization", 2nd ed., ch. 10).
//!
//! The model is an ODE `x' = f(x, u_k, theta)` with the input of sample `k` held over
//! `[t_k, t_k+1)` (zero-order hold), integrated by classic RK4 on the log's step: for a log of
//! `wmr`'s own plant at its step this is the plant's own integration. The Jacobian of the
//! outputs comes from the forward sensitivities `S = dx/dtheta`, `S' = f_x S + f_theta`,
//! integrated by the same RK4 stages, which makes it the exact derivative of the discrete
//! simulation.

use super::regression::{Deficient, Scaled};
use nalgebra::{DMatrix, DVector};
use std::fmt;

/// A continuous-time model with its derivatives, simulated on a log's inputs.
pub trait OutputErrorModel {
    /// The state's dimension `n`.
    fn states(&self) -> usize;

    /// The parameters' names, in `theta`'s order (`p` of them, the initial state's included
    /// when the fit estimates it).
    fn parameters(&self) -> Vec<String>;

    /// The samples `N` of the simulation (the log's).
    fn samples(&self) -> usize;

    /// The log's step (s).
    fn dt(&self) -> f64;

    /// `f(x, u_k, theta)` into `dx` (`n`), `df/dx` into `fx` (`n x n`, row-major) and
    /// `df/dtheta` into `ft` (`n x p`, row-major), with the input of sample `k` held.
    fn rates(
        &self,
        theta: &[f64],
        x: &[f64],
        k: usize,
        dx: &mut [f64],
        fx: &mut [f64],
        ft: &mut [f64],
    );

    /// The initial state `x_0` into `x0` and `dx_0/dtheta` into `s0` (`n x p`, row-major).
    fn initial(&self, theta: &[f64], x0: &mut [f64], s0: &mut [f64]);

    /// The measured outputs: each a state's index, its measured samples (`N`) and the weight
    /// of its squared errors (e.g. the inverse of its noise variance).
    fn outputs(&self) -> Vec<Output<'_>>;

    /// Whether `theta` is in the model's domain (positive masses, say); a step that leaves
    /// it is rejected as if it had increased the cost.
    fn admissible(&self, theta: &[f64]) -> bool {
        let _ = theta;
        true
    }
}

/// One measured output of an [`OutputErrorModel`].
#[derive(Clone, Copy, Debug)]
pub struct Output<'a> {
    /// The state it measures.
    pub state: usize,
    /// Its measured samples.
    pub measured: &'a [f64],
    /// The weight of its squared errors.
    pub weight: f64,
}

/// A model's simulation on its inputs, with the outputs' sensitivities.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Each output's simulated samples, in [`OutputErrorModel::outputs`]' order.
    pub outputs: Vec<Vec<f64>>,
    /// `d output / d theta`: rows output-major (`output j, sample k` is row `j N + k`),
    /// one column per parameter.
    pub jacobian: DMatrix<f64>,
}

/// Simulates `model` at `theta` by RK4 with its forward sensitivities.
pub fn simulate<M: OutputErrorModel + ?Sized>(model: &M, theta: &[f64]) -> Simulation {
    let (n, p, samples, h) = (model.states(), theta.len(), model.samples(), model.dt());
    let outputs = model.outputs();
    let mut x = vec![0.0; n];
    let mut s = vec![0.0; n * p];
    model.initial(theta, &mut x, &mut s);
    let mut sim = vec![Vec::with_capacity(samples); outputs.len()];
    let mut jacobian = DMatrix::zeros(outputs.len() * samples, p);
    // Stage buffers: state, sensitivity, and their rates at each of the four stages.
    let (mut xs, mut ss) = (vec![0.0; n], vec![0.0; n * p]);
    let mut kx = vec![vec![0.0; n]; 4];
    let mut ks = vec![vec![0.0; n * p]; 4];
    let (mut fx, mut ft) = (vec![0.0; n * n], vec![0.0; n * p]);
    for k in 0..samples {
        for (j, o) in outputs.iter().enumerate() {
            sim[j].push(x[o.state]);
            for c in 0..p {
                jacobian[(j * samples + k, c)] = s[o.state * p + c];
            }
        }
        if k + 1 == samples {
            break;
        }
        for stage in 0..4 {
            let a = [0.0, 0.5 * h, 0.5 * h, h][stage];
            for i in 0..n {
                xs[i] = x[i]
                    + if stage == 0 {
                        0.0
                    } else {
                        a * kx[stage - 1][i]
                    };
            }
            for i in 0..n * p {
                ss[i] = s[i]
                    + if stage == 0 {
                        0.0
                    } else {
                        a * ks[stage - 1][i]
                    };
            }
            model.rates(theta, &xs, k, &mut kx[stage], &mut fx, &mut ft);
            // S' = f_x S + f_theta.
            for i in 0..n {
                for c in 0..p {
                    ks[stage][i * p + c] =
                        ft[i * p + c] + (0..n).map(|l| fx[i * n + l] * ss[l * p + c]).sum::<f64>();
                }
            }
        }
        for i in 0..n {
            x[i] += h / 6.0 * (kx[0][i] + 2.0 * kx[1][i] + 2.0 * kx[2][i] + kx[3][i]);
        }
        for i in 0..n * p {
            s[i] += h / 6.0 * (ks[0][i] + 2.0 * ks[1][i] + 2.0 * ks[2][i] + ks[3][i]);
        }
    }
    Simulation {
        outputs: sim,
        jacobian,
    }
}

/// The refinement's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The most Levenberg-Marquardt steps.
    pub max_iterations: usize,
    /// Converged when a step moves each parameter's fit `|delta_i| sqrt((J'J)_ii)` by less
    /// than this fraction of the residual norm `sqrt(cost)` (about `tolerance sqrt(N)` of
    /// its standard error), or lowers the cost by less than `tolerance^2` of it.
    pub tolerance: f64,
}

impl Settings {
    /// The defaults with the iteration limit of `options` ([`crate::Options::max_iterations`]).
    pub fn of(options: &crate::Options) -> Settings {
        Settings {
            max_iterations: options.max_iterations,
            ..Settings::default()
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 50,
            tolerance: 1e-6,
        }
    }
}

/// The refined fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Refined {
    /// The parameters.
    pub theta: Vec<f64>,
    /// The simulation at `theta`.
    pub simulation: Simulation,
    /// The weighted residuals `sqrt(w_j) (measured - simulated)`, rows as the Jacobian's.
    pub residuals: Vec<f64>,
    /// The weighted Jacobian `sqrt(w_j) d simulated / d theta`.
    pub jacobian: DMatrix<f64>,
    /// The weighted cost `sum r^2`.
    pub cost: f64,
    /// The steps taken.
    pub iterations: usize,
    /// The condition number of the column-scaled weighted Jacobian at `theta`.
    pub condition_number: f64,
}

/// Why the refinement failed.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The Jacobian at the start or the end does not determine the parameters.
    Deficient(Deficient),
    /// No step from `theta` lowers the cost within the model's domain, or the simulation is
    /// not finite.
    Diverged(String),
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Deficient(d) => write!(
                f,
                "the output-error Jacobian does not determine {} (condition number {:.3e})",
                d.parameters.join(", "),
                d.condition_number
            ),
            Failure::Diverged(m) => f.write_str(m),
        }
    }
}

/// The weighted residuals and Jacobian of a simulation.
fn weighted(outputs: &[Output<'_>], sim: &Simulation) -> (Vec<f64>, DMatrix<f64>, f64) {
    let samples = sim.outputs.first().map_or(0, Vec::len);
    let mut r = Vec::with_capacity(outputs.len() * samples);
    let mut jac = sim.jacobian.clone();
    for (j, o) in outputs.iter().enumerate() {
        let sw = o.weight.sqrt();
        r.extend(
            o.measured
                .iter()
                .zip(&sim.outputs[j])
                .map(|(m, s)| sw * (m - s)),
        );
        jac.rows_mut(j * samples, samples).scale_mut(sw);
    }
    let cost = r.iter().map(|x| x * x).sum();
    (r, jac, cost)
}

/// Minimises the weighted squared output error of `model` from `theta0` by
/// Levenberg-Marquardt with Marquardt's scaling: the step solves
/// `(J'J + lambda diag(J'J)) delta = J' r` (by Cholesky), lambda shrinks by 3 after a step
/// that lowers the cost and grows by 10 after one that does not (Nocedal, Wright, sec. 10.3).
pub fn refine<M: OutputErrorModel + ?Sized>(
    model: &M,
    theta0: &[f64],
    settings: Settings,
) -> Result<Refined, Failure> {
    let outputs = model.outputs();
    let names = model.parameters();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let p = theta0.len();
    let mut theta = theta0.to_vec();
    let mut sim = simulate(model, &theta);
    let (mut r, mut jac, mut cost) = weighted(&outputs, &sim);
    if !cost.is_finite() {
        return Err(Failure::Diverged(
            "the model's simulation from the linear estimate is not finite".into(),
        ));
    }
    let mut lambda = 1e-3;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        iterations += 1;
        let jtj = jac.tr_mul(&jac);
        let jtr = jac.tr_mul(&DVector::from_column_slice(&r));
        let mut accepted = false;
        let mut converged = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            for i in 0..p {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-300);
            }
            let Some(chol) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let delta = chol.solve(&jtr);
            let trial: Vec<f64> = theta.iter().zip(delta.iter()).map(|(t, d)| t + d).collect();
            let small = delta.iter().enumerate().all(|(i, d)| {
                d.abs() * jtj[(i, i)].sqrt() <= settings.tolerance * (cost.sqrt() + 1e-300)
            });
            if !model.admissible(&trial) {
                lambda *= 10.0;
                continue;
            }
            let trial_sim = simulate(model, &trial);
            let (tr, tj, tc) = weighted(&outputs, &trial_sim);
            if tc.is_finite() && tc <= cost {
                converged = small || (cost - tc) <= settings.tolerance * settings.tolerance * cost;
                theta = trial;
                sim = trial_sim;
                (r, jac, cost) = (tr, tj, tc);
                lambda = (lambda / 3.0).max(1e-12);
                accepted = true;
                break;
            }
            if small {
                converged = true;
                break;
            }
            lambda *= 10.0;
        }
        if converged {
            break;
        }
        if !accepted {
            return Err(Failure::Diverged(format!(
                "no Levenberg-Marquardt step lowers the output error from {} \
                 (cost {cost:.4e}, lambda {lambda:.1e})",
                names
                    .iter()
                    .zip(&theta)
                    .map(|(n, t)| format!("{n} = {t:.6e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    let scaled = Scaled::factor(jac.clone(), &names).map_err(Failure::Deficient)?;
    Ok(Refined {
        theta,
        simulation: sim,
        residuals: r,
        jacobian: jac,
        cost,
        iterations,
        condition_number: scaled.condition_number(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slice of samples.
    type S = [f64];

    /// `x' = -a x + b u_k`, `x_0 = c`: parameters (a, b, c).
    struct FirstOrder {
        u: Vec<f64>,
        y: Vec<f64>,
        dt: f64,
    }

    impl OutputErrorModel for FirstOrder {
        fn states(&self) -> usize {
            1
        }
        fn parameters(&self) -> Vec<String> {
            vec!["a".into(), "b".into(), "c".into()]
        }
        fn samples(&self) -> usize {
            self.u.len()
        }
        fn dt(&self) -> f64 {
            self.dt
        }
        fn rates(&self, t: &S, x: &S, k: usize, f: &mut S, fx: &mut S, p: &mut S) {
            f[0] = -t[0] * x[0] + t[1] * self.u[k];
            fx[0] = -t[0];
            p.copy_from_slice(&[-x[0], self.u[k], 0.0]);
        }
        fn initial(&self, t: &[f64], x0: &mut [f64], s0: &mut [f64]) {
            x0[0] = t[2];
            s0.copy_from_slice(&[0.0, 0.0, 1.0]);
        }
        fn outputs(&self) -> Vec<Output<'_>> {
            vec![Output {
                state: 0,
                measured: &self.y,
                weight: 1.0,
            }]
        }
    }

    #[test]
    fn the_sensitivities_are_the_simulations_derivative_and_lm_finds_the_truth() {
        let dt = 0.01;
        let u: Vec<f64> = (0..500)
            .map(|k| if (k / 60) % 2 == 0 { 1.0 } else { -0.5 })
            .collect();
        // The exact discrete solution for a held input: x+ = e^(-a h) x + b (1 - e^(-a h)) u / a.
        let (a, b, c): (f64, f64, f64) = (2.0, 3.0, 0.4);
        let mut y = vec![c];
        for k in 0..u.len() - 1 {
            let e = (-a * dt).exp();
            y.push(e * y[k] + b * (1.0 - e) / a * u[k]);
        }
        let model = FirstOrder { u, y, dt };
        let theta = [1.5, 2.0, 0.1];
        let sim = simulate(&model, &theta);
        for c in 0..3 {
            let mut up = theta;
            up[c] += 1e-6;
            let mut down = theta;
            down[c] -= 1e-6;
            let (su, sd) = (simulate(&model, &up), simulate(&model, &down));
            for k in [10, 200, 499] {
                let fd = (su.outputs[0][k] - sd.outputs[0][k]) / 2e-6;
                assert!(
                    (sim.jacobian[(k, c)] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{c} {k}"
                );
            }
        }
        let fit = refine(&model, &theta, Settings::default()).unwrap();
        // RK4 against the exact solution: O(h^4 a^4) relative.
        for (got, want) in fit.theta.iter().zip([a, b, c]) {
            assert!((got - want).abs() < 1e-7 * want, "{got} {want}");
        }
        assert!(fit.iterations < 20);
    }
}
