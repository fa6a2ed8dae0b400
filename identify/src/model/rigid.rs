//! The rigid differential drive with friction (docs/model.md, eqs 10-11, "Friction" eqs F1-F3,
//! "Identification" eqs I1-I7): with the wheel radius `r`, half-track `b` and wheel inertia
//! `J` known from the base scenario,
//!
//! ```text
//! (m + 2 J / r^2)     v' = (tau_r + tau_l) / r   - d_v v - c_v tanh(v / v_c)
//! (I + 2 J b^2 / r^2) w' = b (tau_r - tau_l) / r - d_w w - c_w tanh(w / w_c)
//! ```
//!
//! The two axes decouple: each is one problem `M y' = u - d y - c tanh(y / y_c)` in its
//! velocity `y` (`v` or `w`), generalised force `u` and parameters `(M, d, c)`, with `y_c`
//! (`coulomb_speed_v`, `coulomb_speed_w`) taken from the base's `friction` table (or the
//! plant's defaults). For each axis:
//!
//! 1. the filtered regression (eq I3): the state-variable filter on both sides,
//!    `M (s F y) + d (F y) + c F tanh(y / y_c) = F u`, solved by scaled least squares; an
//!    unexcited or ill-conditioned problem is refused, naming the parameters and the motion
//!    that fixes it;
//! 2. the output-error refinement (eq I4): the axis simulated on the log's inputs from the
//!    estimated initial velocity, `(M, d, c, y_0)` by Levenberg-Marquardt;
//! 3. the sandwich covariance of the refined estimate (eqs I5-I7) and its Student-t intervals;
//! 4. a friction coefficient whose interval reaches zero is held at 0 and the axis refitted
//!    (the weakest first, one at a time; reported in `not_estimated`); a mass or inertia
//!    whose interval reaches zero is refused as undetermined, a negative one as a sign
//!    convention error.

use crate::error::IdentifyError;
use crate::identification::{Diagnostics, Estimate, Identification, OutputFit};
use crate::log::Log;
use crate::method::{
    least_squares, refine, rms, sandwich, simulate, Deficient, Failure, Hold, Output,
    OutputErrorModel, Regressor, Settings, StateVariableFilter,
};
use crate::model::{Known, ModelKind};
use crate::options::Options;
use crate::signal::Signal;
use nalgebra::DMatrix;
use serde::Deserialize;
use wmr_plants::Friction;

/// The model's parameters, in the order of its estimates.
pub const NAMES: [&str; 6] = [
    "mass",
    "inertia",
    "viscous_v",
    "viscous_w",
    "coulomb_v",
    "coulomb_w",
];

/// The filter's corner (Hz): above the rigid body's mechanical bandwidth for the slow
/// excitation a drive log has, low enough to reject the velocity noise; never above a tenth
/// of the log's Nyquist frequency.
pub const FILTER_HZ: f64 = 2.0;

/// The filter's damping (critical).
pub const FILTER_DAMPING: f64 = 1.0;

/// One axis of the body: `M y' = u - d y - c tanh(y / y_c)`.
struct Axis<'a> {
    /// The parameters' names: `[M, d, c]`.
    names: [&'static str; 3],
    /// Their units.
    units: [&'static str; 3],
    /// The velocity's signal (`v` or `w`).
    signal: Signal,
    /// Its unit's acceleration, for messages.
    accel_unit: &'static str,
    /// The measured velocity.
    measured: &'a [f64],
    /// The generalised force `u` at each sample (held over the step).
    force: Vec<f64>,
    /// What the wheels add to `M` (`2 J / r^2` or `2 J b^2 / r^2`).
    extra: f64,
    /// `y_c`, the Coulomb smoothing speed.
    speed: f64,
    /// Which parameters are held, with their values (the base's for `--fix`, 0 for a
    /// friction coefficient not distinguishable from zero).
    held: [Option<f64>; 3],
    /// The motion that determines `M`.
    motion: &'static str,
}

/// The fit of one axis.
struct AxisFit {
    /// `[M, d, c]` (the held ones at their values).
    theta: [f64; 3],
    /// Standard errors and intervals of the free parameters, by index into `theta`.
    free: Vec<(usize, f64, [f64; 2])>,
    /// The simulated velocity at the estimate.
    simulated: Vec<f64>,
    /// Condition number, bandwidth, iterations, samples used.
    condition_number: f64,
    bandwidth: usize,
    iterations: usize,
    samples_used: usize,
    /// Each regressor's RMS: `[s F y, F y, F tanh]`.
    excitation: [f64; 3],
    /// The parameters held at zero by the friction rule, with why.
    zeroed: Vec<(String, String)>,
}

/// The output-error model of one axis: `theta` is the free parameters, then `y_0`.
struct AxisModel<'a, 'b> {
    axis: &'b Axis<'a>,
    free: Vec<usize>,
    dt: f64,
}

impl AxisModel<'_, '_> {
    /// `[M, d, c]` at `theta`.
    fn full(&self, theta: &[f64]) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (i, v) in p.iter_mut().enumerate() {
            *v = self.axis.held[i].unwrap_or(0.0);
        }
        for (j, &i) in self.free.iter().enumerate() {
            p[i] = theta[j];
        }
        p
    }
}

impl OutputErrorModel for AxisModel<'_, '_> {
    fn states(&self) -> usize {
        1
    }

    fn parameters(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .free
            .iter()
            .map(|&i| self.axis.names[i].to_string())
            .collect();
        names.push(format!("{}(0)", self.axis.signal));
        names
    }

    fn samples(&self) -> usize {
        self.axis.measured.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn rates(&self, p: &[f64], x: &[f64], k: usize, f: &mut [f64], fx: &mut [f64], fp: &mut [f64]) {
        let [m, d, c] = self.full(p);
        let mass = m + self.axis.extra;
        let y = x[0];
        let th = (y / self.axis.speed).tanh();
        let rate = (self.axis.force[k] - d * y - c * th) / mass;
        f[0] = rate;
        fx[0] = -(d + c * (1.0 - th * th) / self.axis.speed) / mass;
        for (j, &i) in self.free.iter().enumerate() {
            fp[j] = match i {
                0 => -rate / mass,
                1 => -y / mass,
                _ => -th / mass,
            };
        }
        fp[self.free.len()] = 0.0;
    }

    fn initial(&self, theta: &[f64], x0: &mut [f64], s0: &mut [f64]) {
        x0[0] = theta[self.free.len()];
        s0.fill(0.0);
        s0[self.free.len()] = 1.0;
    }

    fn outputs(&self) -> Vec<Output<'_>> {
        vec![Output {
            state: 0,
            measured: self.axis.measured,
            weight: 1.0,
        }]
    }

    fn admissible(&self, theta: &[f64]) -> bool {
        self.full(theta)[0] + self.axis.extra > 0.0
    }
}

/// Identifies the rigid model's parameters from `log` (see the module's documentation).
pub fn identify(
    log: &Log,
    known: &Known,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    for name in &options.fixed {
        if !NAMES.contains(&name.as_str()) {
            return Err(IdentifyError::Option {
                option: "--fix".into(),
                message: format!(
                    "the rigid model has no parameter `{}`; its parameters are {}",
                    wmr_core::error::printable(name),
                    NAMES.join(", ")
                ),
            });
        }
    }
    let signal = |s: Signal, why: &str| {
        log.get(s).ok_or_else(|| IdentifyError::MissingSignal {
            source_name: log.source().into(),
            model: ModelKind::Rigid.name().into(),
            signal: s.name().into(),
            why: why.into(),
            present: log.signal_list(),
        })
    };
    let v = signal(
        Signal::V,
        "the forward velocity the body's equation integrates",
    )?;
    let w = signal(Signal::W, "the yaw rate the body's equation integrates")?;
    let tau_r = signal(Signal::TauR, "the right wheel's torque, the body's input")?;
    let tau_l = signal(Signal::TauL, "the left wheel's torque, the body's input")?;
    let body = &known.body_path;
    let friction = friction(known)?;
    let base = |name: &str| -> Result<f64, IdentifyError> {
        match name {
            "mass" | "inertia" => known.number(&format!("{body}.actual.{name}")),
            "viscous_v" => Ok(friction.viscous_v),
            "viscous_w" => Ok(friction.viscous_w),
            "coulomb_v" => Ok(friction.coulomb_v),
            _ => Ok(friction.coulomb_w),
        }
    };
    let (r, b, j) = (known.wheel_radius, known.half_track, known.wheel_inertia);
    let mut axes = Vec::new();
    for (names, units, sig, y, speed, extra, accel_unit, motion) in [
        (
            ["mass", "viscous_v", "coulomb_v"],
            ["kg", "N s/m", "N"],
            Signal::V,
            v,
            friction.coulomb_speed_v,
            2.0 * j / (r * r),
            "m/s^2",
            "accelerate and brake, forward and backward (torque steps on both wheels together)",
        ),
        (
            ["inertia", "viscous_w", "coulomb_w"],
            ["kg m^2", "N m s/rad", "N m"],
            Signal::W,
            w,
            friction.coulomb_speed_w,
            2.0 * j * b * b / (r * r),
            "rad/s^2",
            "turn both ways with changing turning torque (opposite torque steps on the wheels)",
        ),
    ] {
        let force = tau_r
            .iter()
            .zip(tau_l)
            .map(|(tr, tl)| {
                if sig == Signal::V {
                    (tr + tl) / r
                } else {
                    b * (tr - tl) / r
                }
            })
            .collect();
        let mut held = [None; 3];
        for (hold, name) in held.iter_mut().zip(names) {
            if options.fixed.iter().any(|f| f == name) {
                *hold = Some(base(name)?);
            }
        }
        axes.push(Axis {
            names,
            units,
            signal: sig,
            accel_unit,
            measured: y,
            force,
            extra,
            speed,
            held,
            motion,
        });
    }
    let hz = FILTER_HZ.min(0.05 / log.dt());
    let filter =
        StateVariableFilter::new(2.0 * std::f64::consts::PI * hz, FILTER_DAMPING, log.dt());
    let mut fits = Vec::new();
    for axis in &mut axes {
        fits.push(fit_axis(log, axis, &filter, options)?);
    }
    let mut estimates = Vec::new();
    let mut not_estimated = Vec::new();
    let mut excitation = Vec::new();
    for i in 0..3 {
        for (axis, fit) in axes.iter().zip(&fits) {
            let name = axis.names[i];
            excitation.push((name.to_string(), fit.excitation[i]));
            if let Some(&(_, se, interval)) = fit.free.iter().find(|f| f.0 == i) {
                let fields = if i == 0 {
                    vec![
                        format!("{body}.nominal.{name}"),
                        format!("{body}.actual.{name}"),
                    ]
                } else {
                    vec![format!("{body}.friction.{name}")]
                };
                estimates.push(Estimate {
                    name: name.into(),
                    unit: axis.units[i].into(),
                    value: fit.theta[i],
                    std_error: se,
                    interval,
                    fields,
                    montecarlo: Some(name.into()),
                });
            } else if options.fixed.iter().any(|f| f == name) {
                not_estimated.push((
                    name.to_string(),
                    format!(
                        "held at the base scenario's value {} {} (--fix)",
                        axis.held[i].unwrap_or(0.0),
                        axis.units[i]
                    ),
                ));
            }
        }
    }
    for fit in &fits {
        not_estimated.extend(fit.zeroed.iter().cloned());
    }
    // The fixed ones stay in the model's order; the zeroed ones follow.
    excitation.sort_by_key(|(n, _)| NAMES.iter().position(|m| m == n));
    let condition_number = fits.iter().map(|f| f.condition_number).fold(0.0, f64::max);
    let bandwidth = fits.iter().map(|f| f.bandwidth).max().unwrap_or(0);
    let iterations = fits.iter().map(|f| f.iterations).sum();
    let samples_used = fits.iter().map(|f| f.samples_used).min().unwrap_or(0);
    let method = format!(
        "filtered regression (2nd-order state-variable filter, {hz:.3} Hz, damping {FILTER_DAMPING}){}; \
         Newey-West covariance (Bartlett kernel, AR(1) prewhitened), bandwidth {} (v) and {} (w) samples",
        if options.refine {
            format!(
                " refined by output error (Levenberg-Marquardt, {} + {} iterations)",
                fits[0].iterations, fits[1].iterations
            )
        } else {
            String::new()
        },
        fits[0].bandwidth,
        fits[1].bandwidth
    );
    let output_fits = axes
        .iter()
        .zip(&fits)
        .map(|(axis, fit)| OutputFit {
            signal: axis.signal,
            measured: axis.measured.to_vec(),
            residual_rms: rms(&axis
                .measured
                .iter()
                .zip(&fit.simulated)
                .map(|(m, s)| m - s)
                .collect::<Vec<_>>()),
            simulated: fit.simulated.clone(),
        })
        .collect();
    Ok(Identification {
        model: ModelKind::Rigid,
        source: log.source().into(),
        estimates,
        time: (0..log.len()).map(|k| log.time(k)).collect(),
        fits: output_fits,
        diagnostics: Diagnostics {
            samples: log.len(),
            samples_used,
            dt: log.dt(),
            condition_number,
            excitation,
            method,
            iterations,
            bandwidth,
        },
        confidence: options.confidence,
        not_estimated,
    })
}

/// The base's friction table (`{body}.friction`), or the plant's defaults.
fn friction(known: &Known) -> Result<Friction, IdentifyError> {
    let path = format!("{}.friction", known.body_path);
    let Some(table) = known.value(&path) else {
        return Ok(Friction::default());
    };
    let refuse = |e: String| IdentifyError::Scenario {
        scenario: known.scenario.clone(),
        message: format!("`{path}`: {e}"),
    };
    let f = Friction::deserialize(table.clone()).map_err(|e| refuse(e.to_string()))?;
    f.validate().map_err(|e| refuse(e.to_string()))?;
    Ok(f)
}

/// Fits one axis: regression, refinement, covariance, and the friction and mass rules.
fn fit_axis(
    log: &Log,
    axis: &mut Axis<'_>,
    filter: &StateVariableFilter,
    options: &Options,
) -> Result<AxisFit, IdentifyError> {
    let source = log.source();
    let y = axis.measured;
    let fy = filter.apply(y, Hold::Linear);
    let tanh: Vec<f64> = y.iter().map(|y| (y / axis.speed).tanh()).collect();
    let ft = filter.apply(&tanh, Hold::Linear).value;
    let fu = filter.apply(&axis.force, Hold::Zero).value;
    let start = filter.start_up().min(y.len().saturating_sub(y.len() / 2));
    let columns: [&[f64]; 3] = [&fy.derivative[start..], &fy.value[start..], &ft[start..]];
    let excitation = [rms(columns[0]), rms(columns[1]), rms(columns[2])];
    let mut zeroed = Vec::new();
    loop {
        let free: Vec<usize> = (0..3).filter(|&i| axis.held[i].is_none()).collect();
        let target: Vec<f64> = (start..y.len())
            .map(|k| {
                let mut t = fu[k] - axis.extra * fy.derivative[k];
                for (held, column) in axis.held.iter().zip(&columns) {
                    if let Some(v) = held {
                        t -= v * column[k - start];
                    }
                }
                t
            })
            .collect();
        if free.is_empty() {
            return held_axis(log, axis, options, excitation, zeroed);
        }
        let regressors: Vec<Regressor<'_>> = free
            .iter()
            .map(|&i| Regressor {
                name: axis.names[i],
                values: columns[i],
            })
            .collect();
        let linear = least_squares(&regressors, &target)
            .map_err(|d| deficient(source, axis, &d, &excitation))?;
        let singular = || IdentifyError::Fit {
            source_name: source.into(),
            message: format!(
                "the covariance of {} is singular; {}",
                free.iter()
                    .map(|&i| axis.names[i])
                    .collect::<Vec<_>>()
                    .join(", "),
                axis.motion
            ),
        };
        // The regression's own covariance (its residuals are filtered, so its lag window is
        // long): for the intervals when not refined, and for the mass rule when the
        // regression's mass is not positive (the refinement cannot start from there).
        let linear_covariance = || {
            let x = DMatrix::from_fn(target.len(), free.len(), |k, j| regressors[j].values[k]);
            sandwich(&x, &linear.residuals, 1).ok_or_else(singular)
        };
        if free.first() == Some(&0) && linear.theta[0] <= 0.0 {
            let interval = linear_covariance()?.interval(0, linear.theta[0], options.confidence);
            mass_rule(
                source,
                axis,
                linear.theta[0],
                interval,
                options,
                &excitation,
            )?;
        }
        let mut theta: Vec<f64> = linear.theta.clone();
        theta.push(y[0]);
        let model = AxisModel {
            axis,
            free: free.clone(),
            dt: log.dt(),
        };
        let (theta, covariance, simulated, condition_number, iterations, used) = if options.refine {
            let refined = refine(&model, &theta, Settings::of(options))
                .map_err(|f| failure(source, axis, f, &excitation))?;
            let cov = sandwich(&refined.jacobian, &refined.residuals, 1).ok_or_else(singular)?;
            (
                refined.theta,
                cov,
                refined.simulation.outputs[0].clone(),
                refined.condition_number,
                refined.iterations,
                y.len(),
            )
        } else {
            let sim = simulate(&model, &theta).outputs[0].clone();
            (
                theta,
                linear_covariance()?,
                sim,
                linear.condition_number,
                0,
                target.len(),
            )
        };
        let intervals: Vec<(usize, f64, [f64; 2])> = free
            .iter()
            .enumerate()
            .map(|(j, &i)| {
                (
                    i,
                    covariance.std_error(j),
                    covariance.interval(j, theta[j], options.confidence),
                )
            })
            .collect();
        // The friction rule: the weakest coefficient whose interval reaches zero is held at 0.
        let weakest = intervals
            .iter()
            .filter(|(i, _, [lo, _])| *i > 0 && *lo <= 0.0)
            .min_by(|a, b| t_ratio(&theta, &free, a).total_cmp(&t_ratio(&theta, &free, b)));
        if let Some(&(i, _, [lo, hi])) = weakest {
            let value = theta[free.iter().position(|&f| f == i).unwrap_or(0)];
            zeroed.push((
                axis.names[i].to_string(),
                format!(
                    "not distinguishable from zero: its estimate {value:.4e} {} has the {:.0}% \
                     interval [{lo:.4e}, {hi:.4e}]; held at 0",
                    axis.units[i],
                    100.0 * options.confidence
                ),
            ));
            axis.held[i] = Some(0.0);
            continue;
        }
        if let Some(&(0, _, interval)) = intervals.first() {
            mass_rule(source, axis, theta[0], interval, options, &excitation)?;
        }
        return Ok(AxisFit {
            theta: model.full(&theta),
            free: intervals,
            simulated,
            condition_number,
            bandwidth: covariance.bandwidth,
            iterations,
            samples_used: used,
            excitation,
            zeroed,
        });
    }
}

/// The fit of an axis whose parameters are all held: only its initial velocity is fitted
/// (when refining), for the simulated output.
fn held_axis(
    log: &Log,
    axis: &Axis<'_>,
    options: &Options,
    excitation: [f64; 3],
    zeroed: Vec<(String, String)>,
) -> Result<AxisFit, IdentifyError> {
    let model = AxisModel {
        axis,
        free: Vec::new(),
        dt: log.dt(),
    };
    let start = [axis.measured[0]];
    let (theta, condition_number, iterations) = if options.refine {
        let refined = refine(&model, &start, Settings::of(options))
            .map_err(|f| failure(log.source(), axis, f, &excitation))?;
        (refined.theta, refined.condition_number, refined.iterations)
    } else {
        (start.to_vec(), 1.0, 0)
    };
    Ok(AxisFit {
        theta: model.full(&theta),
        free: Vec::new(),
        simulated: simulate(&model, &theta).outputs.swap_remove(0),
        condition_number,
        bandwidth: 0,
        iterations,
        samples_used: axis.measured.len(),
        excitation,
        zeroed,
    })
}

/// `|estimate| / standard error` of a free parameter (the friction rule's ordering).
fn t_ratio(theta: &[f64], free: &[usize], (i, se, _): &(usize, f64, [f64; 2])) -> f64 {
    let j = free.iter().position(|f| f == i).unwrap_or(0);
    theta[j].abs() / se.max(f64::MIN_POSITIVE)
}

/// The mass (or inertia) rule: refused as negative when its whole interval is below zero
/// (a sign convention), as undetermined when the interval reaches zero.
fn mass_rule(
    source: &str,
    axis: &Axis<'_>,
    value: f64,
    [lo, hi]: [f64; 2],
    options: &Options,
    excitation: &[f64; 3],
) -> Result<(), IdentifyError> {
    if hi < 0.0 {
        return Err(negative(source, axis, value));
    }
    if lo > 0.0 {
        return Ok(());
    }
    Err(IdentifyError::Unidentifiable {
        source_name: source.into(),
        parameters: axis.names[0].into(),
        reason: format!(
            "its estimate {value:.4e} {} has the {:.0}% interval [{lo:.4e}, {hi:.4e}], which \
             reaches zero (the log's {}' RMS is {:.3e} {})",
            axis.units[0],
            100.0 * options.confidence,
            axis.signal,
            excitation[0],
            axis.accel_unit
        ),
        fix: axis.motion.into(),
    })
}

/// The refusal of a problem the regression does not determine.
fn deficient(source: &str, axis: &Axis<'_>, d: &Deficient, excitation: &[f64; 3]) -> IdentifyError {
    let mass = d.parameters.iter().any(|p| p == axis.names[0]);
    let fix = if mass {
        axis.motion.to_string()
    } else {
        format!(
            "drive at several speeds through both signs of {} so viscous and Coulomb friction \
             differ, or hold them at the base's values with --fix {}",
            axis.signal,
            d.parameters.join(",")
        )
    };
    IdentifyError::Unidentifiable {
        source_name: source.into(),
        parameters: d.parameters.join(", "),
        reason: format!(
            "the column-scaled regressors have condition number {:.3e} (at most {:.0e} is \
             accepted); the log's {}' RMS is {:.3e} {}, its filtered {} RMS {:.3e}",
            d.condition_number,
            crate::method::MAX_CONDITION,
            axis.signal,
            excitation[0],
            axis.accel_unit,
            axis.signal,
            excitation[1]
        ),
        fix,
    }
}

/// The refusal of a negative mass or inertia.
fn negative(source: &str, axis: &Axis<'_>, value: f64) -> IdentifyError {
    IdentifyError::Unidentifiable {
        source_name: source.into(),
        parameters: axis.names[0].into(),
        reason: format!(
            "its estimate is negative ({value:.4e} {}): the torques and {} have opposite \
             signs",
            axis.units[0], axis.signal
        ),
        fix: "check the log's sign conventions: tau_r is the right wheel's torque, tau_l the \
              left's, positive driving forward; v positive forward; w positive \
              counter-clockwise (map the columns with --columns, or negate them)"
            .into(),
    }
}

/// The refusal of a failed refinement.
fn failure(source: &str, axis: &Axis<'_>, f: Failure, excitation: &[f64; 3]) -> IdentifyError {
    match f {
        Failure::Deficient(d) => deficient(source, axis, &d, excitation),
        Failure::Diverged(message) => IdentifyError::Fit {
            source_name: source.into(),
            message: format!(
                "the output-error fit of the {} axis failed: {message}; try refine = false \
                 (the filtered regression alone), or a longer log with more excitation",
                axis.signal
            ),
        },
    }
}
