//! One stage of a filtered linear regression as the DC-motor and slip models stack it
//! (docs/model.md, "Identification of DC motors and slip"): several equations per sample,
//! each unknown's column over all of them (equation-major), the parameters `--fix` holds
//! moved to the target at the base's values, the least-squares solution, its sandwich
//! covariance summed per sample over the equations, and the estimates with their intervals.

use crate::error::IdentifyError;
use crate::identification::{Diagnostics, Estimate, Identification, OutputFit};
use crate::log::Log;
use crate::method::covariance::{sandwich, Covariance};
use crate::method::filter::StateVariableFilter;
use crate::method::quantile::student_t;
use crate::method::regression::{least_squares, rms, LinearFit, Regressor};
use crate::model::{Known, ModelKind};
use crate::options::Options;
use crate::signal::Signal;
use nalgebra::DMatrix;

/// The filter's corner (Hz): above a drive's motion, below a 1 kHz log's noise; never above
/// a tenth of the log's Nyquist frequency (`0.05 / dt`).
pub const FILTER_HZ: f64 = 5.0;

/// The filter's damping (critical).
pub const FILTER_DAMPING: f64 = 1.0;

/// The state-variable filter (docs/model.md eq I2) the DC-motor and slip models apply on the
/// log's step `dt`.
pub fn filter(dt: f64) -> StateVariableFilter {
    let hz = FILTER_HZ.min(0.05 / dt);
    StateVariableFilter::new(2.0 * std::f64::consts::PI * hz, FILTER_DAMPING, dt)
}

/// The first sample the fit uses: the filter's start-up (its response to its start decayed,
/// [`StateVariableFilter::start_up`]); refused, naming the model's parameters `names`, when
/// the log does not outlast it by [`crate::log::MIN_SAMPLES`].
pub fn start(svf: &StateVariableFilter, log: &Log, names: &[&str]) -> Result<usize, IdentifyError> {
    let start = svf.start_up();
    if start + crate::log::MIN_SAMPLES > log.len() {
        return Err(IdentifyError::Unidentifiable {
            source_name: log.source().to_string(),
            parameters: names.join(", "),
            reason: format!(
                "the log's {} samples ({:.3} s) do not outlast the filter's start-up of {start} \
                 samples by {}",
                log.len(),
                log.len() as f64 * log.dt(),
                crate::log::MIN_SAMPLES
            ),
            fix: format!(
                "log at least {:.1} s of motion",
                (start + 10 * crate::log::MIN_SAMPLES) as f64 * log.dt()
            ),
        });
    }
    Ok(start)
}

/// The filter in words, for [`Diagnostics::method`].
pub fn describe(svf: &StateVariableFilter) -> String {
    format!(
        "2nd-order state-variable filter, {:.3} Hz, damping {FILTER_DAMPING}",
        svf.bandwidth() / (2.0 * std::f64::consts::PI)
    )
}

/// What a model found, before it becomes an [`Identification`].
pub struct Found {
    /// The estimates.
    pub estimates: Vec<Estimate>,
    /// The output fits.
    pub fits: Vec<OutputFit>,
    /// The parameters not estimated, with why.
    pub not_estimated: Vec<(String, String)>,
    /// The largest condition number of the stages' scaled regressors.
    pub condition_number: f64,
    /// Each regressor's RMS, by parameter.
    pub excitation: Vec<(String, f64)>,
    /// The method, in words.
    pub method: String,
    /// The largest Newey-West lag window.
    pub bandwidth: usize,
}

impl Found {
    /// The identification of `model` from `log`, its samples from `start` on used.
    pub fn identification(
        self,
        model: ModelKind,
        log: &Log,
        start: usize,
        options: &Options,
    ) -> Identification {
        Identification {
            model,
            source: log.source().to_string(),
            estimates: self.estimates,
            time: (start..log.len()).map(|k| log.time(k)).collect(),
            fits: self.fits,
            diagnostics: Diagnostics {
                samples: log.len(),
                samples_used: log.len() - start,
                dt: log.dt(),
                condition_number: self.condition_number,
                excitation: self.excitation,
                method: self.method,
                iterations: 0,
                bandwidth: self.bandwidth,
            },
            confidence: options.confidence,
            not_estimated: self.not_estimated,
        }
    }
}

/// An unknown of a stage: what it is, where it is written, and its regressor.
pub struct Unknown {
    /// The estimate's name (the `--fix` name).
    pub name: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// The scenario fields it is written to.
    pub fields: Vec<String>,
    /// The plant's Monte Carlo name for it.
    pub montecarlo: Option<String>,
    /// The dotted path of its value in the base (what `--fix` holds it at).
    pub base: String,
    /// Its column, equation-major: equation `j`, sample `t` at `j * samples + t`.
    pub column: Vec<f64>,
}

impl Unknown {
    /// The body's mass or inertia (`key`, unit `unit`), written to both its nominal and
    /// actual parameters, its Monte Carlo name `key`.
    pub fn body(known: &Known, key: &'static str, unit: &'static str, column: Vec<f64>) -> Unknown {
        Unknown {
            name: key,
            unit,
            fields: vec![
                format!("{}.nominal.{key}", known.body_path),
                format!("{}.actual.{key}", known.body_path),
            ],
            montecarlo: Some(key.to_string()),
            base: format!("{}.actual.{key}", known.body_path),
            column,
        }
    }
}

impl Unknown {
    /// The floor's longitudinal slip stiffness `C_x` (`{body}.traction.slip_stiffness`, Monte
    /// Carlo name `slip_stiffness`).
    pub fn slip_stiffness(known: &Known, column: Vec<f64>) -> Unknown {
        let field = format!("{}.traction.slip_stiffness", known.body_path);
        Unknown {
            name: "slip_stiffness",
            unit: "N s/m",
            fields: vec![field.clone()],
            montecarlo: Some("slip_stiffness".into()),
            base: field,
            column,
        }
    }
}

/// The largest relative standard error of a slip stiffness accepted: beyond it (a 95%
/// interval wider than about +-20%) the slip velocity is too small against its noise to
/// determine the stiffness.
pub const MAX_RELATIVE_ERROR: f64 = 0.1;

/// Whether unknown `i` of `solved` (a slip stiffness) is determined: estimated, positive,
/// its standard error at most [`MAX_RELATIVE_ERROR`] of it; else why not.
pub fn determined(solved: &Solved, i: usize) -> Result<(), String> {
    let Some(fi) = solved.free_index(i) else {
        return Ok(());
    };
    let (c, se) = (solved.value[i], solved.covariance.std_error(fi));
    if c > 0.0 && se <= MAX_RELATIVE_ERROR * c {
        return Ok(());
    }
    Err(format!(
        "C_x = {c:.4e} N s/m with a standard error of {se:.3e} ({:.0}%, at most {:.0}% is \
         accepted)",
        100.0 * se / c.abs(),
        100.0 * MAX_RELATIVE_ERROR
    ))
}

/// A stage's equations: the target and the unknowns, `equations` per sample.
pub struct Stage {
    /// The target, equation-major like the columns.
    pub target: Vec<f64>,
    /// The unknowns.
    pub unknowns: Vec<Unknown>,
    /// The equations per sample.
    pub equations: usize,
    /// The motion that would determine a deficient stage's parameters.
    pub fix: &'static str,
}

/// A solved stage.
pub struct Solved {
    /// Every unknown's value, in the stage's order (a fixed one at the base's value).
    pub value: Vec<f64>,
    /// Whether each unknown was estimated (not fixed).
    pub free: Vec<bool>,
    /// The free unknowns' fit.
    pub fit: LinearFit,
    /// The free unknowns' covariance, in their order.
    pub covariance: Covariance,
    /// The free unknowns' names and excitation.
    pub excitation: Vec<(String, f64)>,
}

impl Solved {
    /// The free unknowns' position among the free ones of unknown `i`, if estimated.
    pub fn free_index(&self, i: usize) -> Option<usize> {
        self.free[i].then(|| self.free[..i].iter().filter(|f| **f).count())
    }

    /// The estimates of `stage`'s free unknowns, their standard errors the covariance's,
    /// with `dof` degrees of freedom.
    pub fn estimates(&self, stage: &Stage, dof: f64, options: &Options) -> Vec<Estimate> {
        (0..stage.unknowns.len())
            .filter_map(|i| {
                let fi = self.free_index(i)?;
                let se = self.covariance.std_error(fi);
                Some(estimate(
                    &stage.unknowns[i],
                    self.value[i],
                    se,
                    dof,
                    options,
                ))
            })
            .collect()
    }
}

impl Stage {
    /// Solves the stage by least squares (docs/model.md eq I3) with the sandwich covariance
    /// (eq I5); the unknowns in `options.fixed` are held at the base's values. Refused,
    /// naming the parameters and the fix, when the log does not determine them.
    pub fn solve(
        &self,
        log: &Log,
        known: &Known,
        options: &Options,
    ) -> Result<Solved, IdentifyError> {
        let mut target = self.target.clone();
        let mut value = Vec::with_capacity(self.unknowns.len());
        let mut free = Vec::with_capacity(self.unknowns.len());
        for u in &self.unknowns {
            let fixed = options.fixed.iter().any(|f| f == u.name);
            let v = if fixed {
                known.number(&u.base)?
            } else {
                f64::NAN
            };
            if fixed {
                target
                    .iter_mut()
                    .zip(&u.column)
                    .for_each(|(y, x)| *y -= v * x);
            }
            value.push(v);
            free.push(!fixed);
        }
        let columns: Vec<Regressor<'_>> = self
            .unknowns
            .iter()
            .zip(&free)
            .filter(|(_, f)| **f)
            .map(|(u, _)| Regressor {
                name: u.name,
                values: &u.column,
            })
            .collect();
        let fit = least_squares(&columns, &target).map_err(|d| IdentifyError::Unidentifiable {
            source_name: log.source().to_string(),
            parameters: d.parameters.join(", "),
            reason: format!(
                "their regressors' column-scaled condition number is {:.3e} (at most {:.0e} \
                 is accepted)",
                d.condition_number,
                crate::method::regression::MAX_CONDITION
            ),
            fix: self.fix.to_string(),
        })?;
        let x = DMatrix::from_fn(target.len(), columns.len(), |i, j| columns[j].values[i]);
        let covariance =
            sandwich(&x, &fit.residuals, self.equations).ok_or_else(|| IdentifyError::Fit {
                source_name: log.source().to_string(),
                message: "the regression's covariance is singular; log a longer, more varied \
                          motion"
                    .into(),
            })?;
        let mut k = 0;
        for (v, f) in value.iter_mut().zip(&free) {
            if *f {
                *v = fit.theta[k];
                k += 1;
            }
        }
        let excitation = columns
            .iter()
            .zip(&fit.excitation)
            .map(|(c, e)| (c.name.to_string(), *e))
            .collect();
        Ok(Solved {
            value,
            free,
            fit,
            covariance,
            excitation,
        })
    }
}

/// The estimate of `unknown` with standard error `std_error`: the interval `value +- t
/// std_error`, `t` Student's quantile at `options.confidence` with `dof` degrees of freedom.
pub fn estimate(
    unknown: &Unknown,
    value: f64,
    std_error: f64,
    dof: f64,
    options: &Options,
) -> Estimate {
    let t = student_t(0.5 + 0.5 * options.confidence, dof.max(1.0));
    Estimate {
        name: unknown.name.to_string(),
        unit: unknown.unit.to_string(),
        value,
        std_error,
        interval: [value - t * std_error, value + t * std_error],
        fields: unknown.fields.clone(),
        montecarlo: unknown.montecarlo.clone(),
    }
}

/// The fit of `signal`: its measured samples against the model's.
pub fn output_fit(signal: Signal, measured: &[f64], simulated: Vec<f64>) -> OutputFit {
    let residual: Vec<f64> = measured
        .iter()
        .zip(&simulated)
        .map(|(m, s)| m - s)
        .collect();
    OutputFit {
        signal,
        measured: measured.to_vec(),
        simulated,
        residual_rms: rms(&residual),
    }
}

/// The base's value of each unknown `--fix` holds, for `not_estimated`: `(name, why)`.
pub fn held(stage: &Stage, solved: &Solved) -> Vec<(String, String)> {
    stage
        .unknowns
        .iter()
        .zip(&solved.free)
        .zip(&solved.value)
        .filter(|((_, f), _)| !**f)
        .map(|((u, _), v)| {
            (
                u.name.to_string(),
                format!("held at the base's {} = {v:e} {} (--fix)", u.base, u.unit),
            )
        })
        .collect()
}

/// Refuses a `--fix` name the model does not have, listing its names.
pub fn check_fixed(options: &Options, names: &[&str], model: &str) -> Result<(), IdentifyError> {
    match options.fixed.iter().find(|f| !names.contains(&f.as_str())) {
        None => Ok(()),
        Some(f) => Err(IdentifyError::Option {
            option: "--fix".into(),
            message: format!(
                "the {model} model has no parameter `{}`; its parameters are {}",
                wmr_core::error::printable(f),
                names.join(", ")
            ),
        }),
    }
}
