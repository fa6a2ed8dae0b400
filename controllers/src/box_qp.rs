//! The exact solver of the two-variable box QP of the torque-limited law:
//! `min 1/2 tau' H tau - g' tau  s.t.  |tau_i| <= l_i`, `H` symmetric positive definite.

use crate::signal::{Mat2, Vec2};

/// The objective `1/2 tau' H tau - g' tau`.
#[inline]
pub fn objective(h: &Mat2, g: &Vec2, tau: &Vec2) -> f64 {
    0.5 * tau.dot(&(h * tau)) - g.dot(tau)
}

/// The unconstrained minimizer `H^-1 g`, in closed form.
#[inline]
pub fn unconstrained(h: &Mat2, g: &Vec2) -> Vec2 {
    let det = h[(0, 0)] * h[(1, 1)] - h[(0, 1)] * h[(1, 0)];
    Vec2::new(
        (h[(1, 1)] * g[0] - h[(0, 1)] * g[1]) / det,
        (h[(0, 0)] * g[1] - h[(1, 0)] * g[0]) / det,
    )
}

/// Whether `tau` lies in the box `|tau_i| <= l_i`.
#[inline]
pub fn inside(tau: &Vec2, l: &Vec2) -> bool {
    tau[0].abs() <= l[0] && tau[1].abs() <= l[1]
}

/// The exact minimizer over the box. If `H^-1 g` is outside it, the minimizer of the convex
/// objective lies on the boundary; on each of the four edges (`tau_i = +-l_i`) the
/// restriction is a convex parabola in `tau_j`, minimized by its stationary point clamped to
/// `[-l_j, l_j]`. The best of the four edge minimizers is the answer (corners included).
/// If no edge's objective is below +inf (a NaN in `g` or `H`), the answer is NaN, never a
/// made-up torque such as zero.
#[inline]
pub fn solve(h: &Mat2, g: &Vec2, l: &Vec2) -> Vec2 {
    let free = unconstrained(h, g);
    if inside(&free, l) {
        return free;
    }
    let mut best = Vec2::repeat(f64::NAN);
    let mut best_f = f64::INFINITY;
    for i in 0..2 {
        let j = 1 - i;
        for sign in [-1.0, 1.0] {
            let ti = sign * l[i];
            let tj = ((g[j] - h[(j, i)] * ti) / h[(j, j)]).clamp(-l[j], l[j]);
            let mut tau = Vec2::zeros();
            tau[i] = ti;
            tau[j] = tj;
            let f = objective(h, g, &tau);
            if f < best_f {
                best_f = f;
                best = tau;
            }
        }
    }
    best
}

/// A solver of the torque-limited law's box QP for one Hessian `H`, fixed per run.
pub trait BoxQpSolver {
    /// The minimizer of `1/2 tau' H tau - g' tau` over `|tau_i| <= l_i`.
    fn solve(&mut self, g: &Vec2, l: &Vec2) -> Vec2;
}

/// [`solve`] for a fixed `H`: exact, allocation-free, tens of nanoseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactBoxQp {
    /// The Hessian `H`.
    pub h: Mat2,
}

impl BoxQpSolver for ExactBoxQp {
    #[inline]
    fn solve(&mut self, g: &Vec2, l: &Vec2) -> Vec2 {
        solve(&self.h, g, l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inactive_limits_give_the_unconstrained_minimizer() {
        let h = Mat2::new(4.0, 1.0, 1.0, 3.0);
        let g = Vec2::new(1.0, 2.0);
        let t = solve(&h, &g, &Vec2::new(10.0, 10.0));
        // H t = g by hand: t = (1/11) (3 - 2, 8 - 1).
        assert!((t - Vec2::new(1.0 / 11.0, 7.0 / 11.0)).norm() < 1e-15);
    }

    #[test]
    fn diagonal_hessian_clamps_each_variable() {
        // Separable: the box minimizer is the clamped unconstrained one.
        let h = Mat2::new(2.0, 0.0, 0.0, 5.0);
        let g = Vec2::new(10.0, -1.0);
        let t = solve(&h, &g, &Vec2::new(1.0, 1.0));
        assert_eq!(t, Vec2::new(1.0, -0.2));
    }

    #[test]
    fn coupled_case_matches_a_fine_grid_search() {
        let h = Mat2::new(3.0, 2.5, 2.5, 3.0);
        let g = Vec2::new(8.0, -1.0);
        let l = Vec2::new(1.0, 0.5);
        let t = solve(&h, &g, &l);
        let mut best = f64::INFINITY;
        for a in 0..=400 {
            for b in 0..=400 {
                let p = Vec2::new(-1.0 + a as f64 * 0.005, -0.5 + b as f64 * 0.0025);
                best = best.min(objective(&h, &g, &p));
            }
        }
        assert!(inside(&t, &l));
        assert!(objective(&h, &g, &t) <= best + 1e-12);
        assert!(objective(&h, &g, &t) > best - 1e-3, "the grid comes close");
    }

    #[test]
    fn a_non_finite_problem_gives_nan_not_a_torque() {
        let h = Mat2::new(2.0, 0.0, 0.0, 5.0);
        let l = Vec2::new(1.0, 1.0);
        // NaN in either component of g (a NaN input through the law's desired acceleration);
        // before, every edge's objective was NaN, none won, and the answer was zero torque.
        for g in [Vec2::new(f64::NAN, 1.0), Vec2::new(1.0, f64::NAN)] {
            let t = solve(&h, &g, &l);
            assert!(t[0].is_nan() && t[1].is_nan(), "{g:?} gave {t:?}");
        }
    }
}
