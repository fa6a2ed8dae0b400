//! `wmr.Estimator`: a scenario's `[estimator]` as a robot runs it, one call per control
//! sample with that sample's measurements: the very runtime of `wmr-controllers` the simulator
//! runs, built by the plug-in for the plant's nominal geometry, the control period and the
//! initial state, as a run builds it.

use crate::errors;
use crate::scenario::PyScenario;
use pyo3::prelude::*;
use std::sync::Mutex;
use wmr_core::sensing::{Estimator, EstimatorSetup, Measurements, PoseFix};
use wmr_core::{Pose, Vec2};

/// A pose `(x, y, phi)` and a body velocity `(v, w)` as Python tuples.
type PoseNu = ((f64, f64, f64), (f64, f64));
/// A row of a 3x3 matrix as a Python tuple.
type Row = (f64, f64, f64);

/// A running estimator (`perfect`, `odometry`, `ekf`) built from a scenario's `[estimator]`.
#[pyclass(name = "Estimator", module = "wmr")]
pub struct PyEstimator {
    /// In a mutex only to be `Sync`, as a Python object must be: the `&mut self` of each
    /// call reaches it by `get_mut`, which never locks.
    estimator: Mutex<Box<dyn Estimator + Send>>,
    /// The pose covariance of the last step, row by row; None before a step or for an
    /// estimator that keeps none.
    covariance: Option<[[f64; 3]; 3]>,
}

/// A `ConfigError` (a `ValueError`) naming the argument `name` of `step`.
fn refused(name: &str, value: f64, rule: &str) -> PyErr {
    errors::config_error(
        Some(name.to_string()),
        format!(
            "`{name}` is {value:?}: {rule}; the step was refused and the estimator left as it was"
        ),
    )
}

/// Refuses a non-finite number of the argument `name`.
fn finite(name: &str, values: &[f64]) -> PyResult<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&v) => Err(refused(
            name,
            v,
            "a measurement must be finite (pass None when the sensor gave nothing)",
        )),
        None => Ok(()),
    }
}

/// The estimator in its mutex (a panic in an earlier step leaves it as it was).
fn running(m: &mut Mutex<Box<dyn Estimator + Send>>) -> &mut Box<dyn Estimator + Send> {
    m.get_mut().unwrap_or_else(|p| p.into_inner())
}

fn pose((x, y, phi): (f64, f64, f64)) -> Pose {
    Pose::new(x, y, phi)
}

#[pymethods]
impl PyEstimator {
    /// The estimator of `scenario`'s `[estimator]`, for its plant's nominal geometry, its
    /// control period and its initial state; `ValueError` if the scenario has none.
    #[new]
    fn new(scenario: PyRef<'_, PyScenario>) -> PyResult<Self> {
        let s = scenario.load()?;
        let Some(spec) = &s.estimator else {
            return Err(errors::config_error(
                Some("estimator".into()),
                format!(
                    "scenario `{}` has no [estimator]; add one with the sensors it needs, e.g. \
                     s[\"estimator\"] = {{\"type\": \"odometry\"}} with an `encoders` sensor \
                     in s[\"sensors\"] (`wmr.plugins()` lists the estimators)",
                    s.name
                ),
            ));
        };
        let estimator = spec
            .build(&EstimatorSetup {
                control_period: s.sim.control_period(),
                nominal: s.plant.nominal_model(),
                initial: s.initial.state(),
            })
            .map_err(|e| errors::config(&e.within("estimator")))?;
        Ok(Self {
            estimator: Mutex::new(estimator),
            covariance: None,
        })
    }

    /// The estimate at sample time `t` (s) from the measurements of that sample (each None
    /// when its sensor gave nothing new): the encoders' `wheel_angles` `(theta_r, theta_l)`
    /// (rad), the `gyro`'s yaw rate (rad/s), an absolute `pose_fix` `(x, y, phi)` taken
    /// `pose_fix_age` seconds before `t`, a full-state measurement `state` `((x, y, phi), (v,
    /// w))`. Returns `((x, y, phi), (v, w))`. A non-finite number, or a negative age, raises
    /// `ConfigError` (a `ValueError`) naming the argument, and changes nothing.
    #[pyo3(signature = (t, wheel_angles=None, gyro=None, pose_fix=None, pose_fix_age=0.0, state=None))]
    fn step(
        &mut self,
        t: f64,
        wheel_angles: Option<(f64, f64)>,
        gyro: Option<f64>,
        pose_fix: Option<(f64, f64, f64)>,
        pose_fix_age: f64,
        state: Option<PoseNu>,
    ) -> PyResult<PoseNu> {
        finite("t", &[t])?;
        if let Some((a, b)) = wheel_angles {
            finite("wheel_angles", &[a, b])?;
        }
        if let Some(g) = gyro {
            finite("gyro", &[g])?;
        }
        if let Some((x, y, phi)) = pose_fix {
            finite("pose_fix", &[x, y, phi])?;
            finite("pose_fix_age", &[pose_fix_age])?;
            if pose_fix_age < 0.0 {
                return Err(refused(
                    "pose_fix_age",
                    pose_fix_age,
                    "a fix's age (s before `t`) must be >= 0",
                ));
            }
        }
        if let Some(((x, y, phi), (v, w))) = state {
            finite("state", &[x, y, phi, v, w])?;
        }
        let measured = Measurements {
            state: state.map(|(p, (v, w))| (pose(p), Vec2::new(v, w))),
            wheel_angles: wheel_angles.map(|(a, b)| Vec2::new(a, b)),
            gyro,
            pose_fix: pose_fix.map(|p| PoseFix {
                pose: pose(p),
                age: pose_fix_age,
            }),
        };
        let e = running(&mut self.estimator).estimate(t, &measured);
        self.covariance = e.pose_covariance;
        Ok(((e.pose.x, e.pose.y, e.pose.phi), (e.nu[0], e.nu[1])))
    }

    /// The covariance of the last step's pose estimate `(x, y, phi)` as a 3x3 nested tuple
    /// (row by row), or None (before a step, or for an estimator that keeps none: `perfect`,
    /// `odometry`).
    #[getter]
    fn pose_covariance(&self) -> Option<(Row, Row, Row)> {
        let row = |r: [f64; 3]| (r[0], r[1], r[2]);
        self.covariance.map(|[a, b, c]| (row(a), row(b), row(c)))
    }

    /// Forgets every state: the estimator as it was built.
    fn reset(&mut self) {
        running(&mut self.estimator).reset();
        self.covariance = None;
    }
}
