//! Linear least squares `y = X theta + e` with column scaling and the excitation diagnostics
//! (docs/model.md, "Identification", eq I3): each column of `X` is divided by its RMS (the
//! regressor's excitation), the scaled matrix is factored by the SVD, and a condition number
//! beyond [`MAX_CONDITION`] (or a column without excitation) is refused, naming the
//! parameters of the weakly determined directions (Golub, Van Loan, "Matrix computations",
//! 4th ed., sec. 5.5: rank-deficient least squares).

use nalgebra::{DMatrix, DVector};

/// The largest condition number of the column-scaled regressor (or Jacobian) matrix that is
/// accepted. Beyond it, a relative error `eps` in the data can move the scaled estimate by
/// `1e4 eps`: the parameters are not separately determined by the log, whatever the noise.
pub const MAX_CONDITION: f64 = 1e4;

/// A regressor: the parameter it multiplies and its samples.
#[derive(Clone, Copy, Debug)]
pub struct Regressor<'a> {
    /// The parameter's name.
    pub name: &'a str,
    /// The column of `X`.
    pub values: &'a [f64],
}

/// The solution of a well-conditioned problem.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearFit {
    /// `theta`, in the regressors' order.
    pub theta: Vec<f64>,
    /// `e = y - X theta`.
    pub residuals: Vec<f64>,
    /// The condition number of the column-scaled `X`.
    pub condition_number: f64,
    /// Each regressor's RMS (its excitation), in the regressors' order.
    pub excitation: Vec<f64>,
}

/// Why a problem was refused: the parameters of the directions the data do not determine.
#[derive(Clone, Debug, PartialEq)]
pub struct Deficient {
    /// The parameters involved (a column without excitation, or the large components of the
    /// right singular vectors whose singular values fall below `sigma_max / MAX_CONDITION`).
    pub parameters: Vec<String>,
    /// The condition number of the column-scaled matrix (infinite for an unexcited column).
    pub condition_number: f64,
    /// Each regressor's RMS, in the regressors' order.
    pub excitation: Vec<f64>,
}

/// The RMS of `x`.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The column-scaled SVD of a matrix: its scales (column RMS), singular values and right
/// singular vectors; shared by the regression and the output-error fit's diagnostics.
pub struct Scaled {
    /// Each column's RMS.
    pub scale: Vec<f64>,
    /// The thin SVD of `X diag(1/scale)`.
    pub svd: nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Scaled {
    /// Scales the columns of `x` (`names` in their order) and factors the result; refused
    /// when a column has no excitation or the condition number exceeds [`MAX_CONDITION`].
    pub fn factor(mut x: DMatrix<f64>, names: &[&str]) -> Result<Scaled, Deficient> {
        let n = x.nrows().max(1) as f64;
        let scale: Vec<f64> = x
            .column_iter()
            .map(|c| (c.norm_squared() / n).sqrt())
            .collect();
        let largest = scale.iter().cloned().fold(0.0, f64::max);
        let unexcited: Vec<String> = names
            .iter()
            .zip(&scale)
            .filter(|(_, &s)| s <= 1e-12 * largest || s <= 0.0 || s.is_nan())
            .map(|(n, _)| n.to_string())
            .collect();
        if !unexcited.is_empty() {
            return Err(Deficient {
                parameters: unexcited,
                condition_number: f64::INFINITY,
                excitation: scale,
            });
        }
        for (mut c, s) in x.column_iter_mut().zip(&scale) {
            c /= *s;
        }
        let svd = x.svd(true, true);
        let s = Scaled { scale, svd };
        let kappa = s.condition_number();
        if kappa > MAX_CONDITION || kappa.is_nan() {
            let v_t = s.svd.v_t.as_ref().expect("the SVD was asked for V");
            let floor = s.svd.singular_values.max() / MAX_CONDITION;
            let mut parameters = Vec::new();
            for (i, sigma) in s.svd.singular_values.iter().enumerate() {
                if *sigma < floor || !sigma.is_finite() {
                    for (j, name) in names.iter().enumerate() {
                        let name = name.to_string();
                        if v_t[(i, j)].abs() > 0.25 && !parameters.contains(&name) {
                            parameters.push(name);
                        }
                    }
                }
            }
            return Err(Deficient {
                parameters,
                condition_number: kappa,
                excitation: s.scale,
            });
        }
        Ok(s)
    }

    /// `sigma_max / sigma_min` of the scaled matrix.
    pub fn condition_number(&self) -> f64 {
        let sv = &self.svd.singular_values;
        sv.max() / sv.min()
    }

    /// The least-squares solution of `X theta = y` in the original (unscaled) parameters.
    pub fn solve(&self, y: &DVector<f64>) -> Vec<f64> {
        let z = self
            .svd
            .solve(y, 0.0)
            .expect("the SVD holds U and V and the tolerance is non-negative");
        z.iter().zip(&self.scale).map(|(z, s)| z / s).collect()
    }
}

/// Solves `target = sum_j theta_j columns[j] + e` by least squares (eq I3); refused, naming
/// the parameters, when the columns do not determine them.
pub fn least_squares(columns: &[Regressor<'_>], target: &[f64]) -> Result<LinearFit, Deficient> {
    let n = target.len();
    let x = DMatrix::from_fn(n, columns.len(), |i, j| columns[j].values[i]);
    let names: Vec<&str> = columns.iter().map(|c| c.name).collect();
    let scaled = Scaled::factor(x, &names)?;
    let y = DVector::from_column_slice(target);
    let theta = scaled.solve(&y);
    let residuals = (0..n)
        .map(|i| {
            target[i]
                - columns
                    .iter()
                    .zip(&theta)
                    .map(|(c, t)| c.values[i] * t)
                    .sum::<f64>()
        })
        .collect();
    Ok(LinearFit {
        theta,
        residuals,
        condition_number: scaled.condition_number(),
        excitation: scaled.scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The regressors of `(name, column)` pairs.
    fn regressors<'a>(named: &[(&'a str, &'a [f64])]) -> Vec<Regressor<'a>> {
        named
            .iter()
            .map(|&(name, values)| Regressor { name, values })
            .collect()
    }

    #[test]
    fn an_exact_linear_relation_is_recovered_and_collinear_columns_are_named() {
        let a: Vec<f64> = (0..200).map(|k| (k as f64 * 0.1).sin()).collect();
        let b: Vec<f64> = (0..200).map(|k| 1e3 * (k as f64 * 0.37).cos()).collect();
        let y: Vec<f64> = a.iter().zip(&b).map(|(a, b)| 2.5 * a - 4e-3 * b).collect();
        let fit = least_squares(&regressors(&[("a", &a), ("b", &b)]), &y).unwrap();
        assert!((fit.theta[0] - 2.5).abs() < 1e-12 && (fit.theta[1] + 4e-3).abs() < 1e-15);
        assert!((fit.excitation[1] - 1e3 / 2f64.sqrt()).abs() < 30.0);
        // c = 3 a: the direction (3, -1)/sqrt(10) in scaled terms is undetermined.
        let c: Vec<f64> = a.iter().map(|a| 3.0 * a).collect();
        let e = least_squares(&regressors(&[("a", &a), ("b", &b), ("c", &c)]), &y).unwrap_err();
        assert_eq!(e.parameters, ["a", "c"]);
        let zero = vec![0.0; 200];
        let e = least_squares(&regressors(&[("a", &a), ("z", &zero)]), &y).unwrap_err();
        assert_eq!(
            (e.parameters, e.condition_number),
            (vec!["z".to_string()], f64::INFINITY)
        );
    }
}
