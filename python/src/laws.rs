//! Laws written in Python, adapted to the controller traits of `wmr-controllers`: the
//! simulator calls them at every control step like its own laws, attaching to the
//! interpreter (taking the GIL) for the call only. A Python exception cannot unwind through
//! the simulator, so the adapter keeps it with the time of the step and returns a non-finite
//! output, which stops the run at that step; the caller re-raises it (see [`Failure`]).

use numpy::PyArray2;
use pyo3::exceptions::PyTypeError;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use wmr_core::{
    Channels, DynamicController, DynamicInput, DynamicOutput, InputKind, KinematicController,
    KinematicInput, KinematicOutput, Mat2, Setup, Vec2, VelocityCommand,
};

/// What a law is built for, as `build(self, setup)` sees it.
#[pyclass(name = "Setup", module = "wmr", frozen)]
pub struct PySetup {
    /// The control period h (s): the step of the law's own forward-Euler state updates.
    #[pyo3(get)]
    control_period: f64,
    /// What the plant's input means: `"torque"` (wheel torques, N m) or `"velocity"`.
    #[pyo3(get)]
    input: &'static str,
    e0: Option<[[f64; 2]; 2]>,
    e0_inv: Option<[[f64; 2]; 2]>,
}

fn rows(m: &Mat2) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

fn matrix<'py>(py: Python<'py>, m: &Option<[[f64; 2]; 2]>) -> Option<Bound<'py, PyArray2<f64>>> {
    m.map(|m| {
        PyArray2::from_vec2(py, &[m[0].to_vec(), m[1].to_vec()])
            .expect("two rows of two values are a 2x2 array")
    })
}

impl PySetup {
    pub fn of(s: &Setup) -> Self {
        Self {
            control_period: s.control_period,
            input: match s.input {
                InputKind::Torque => "torque",
                InputKind::Velocity => "velocity",
                InputKind::Voltage => "voltage",
            },
            e0: s.nominal.map(|n| rows(&n.e)),
            e0_inv: s.nominal.map(|n| rows(&n.e_inv)),
        }
    }
}

#[pymethods]
impl PySetup {
    /// `E0` of the plant's nominal model `nu' = E0 tau` (eq 11), a 2x2 float64 array; None
    /// for a plant without one (a velocity plant).
    #[getter]
    fn e0<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.e0)
    }

    /// `E0^-1` (eq 17), a 2x2 float64 array; None for a plant without a nominal model.
    #[getter]
    fn e0_inv<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.e0_inv)
    }

    fn __repr__(&self) -> String {
        format!(
            "wmr.Setup(control_period={:?}, input={:?}, e0={:?}, e0_inv={:?})",
            self.control_period, self.input, self.e0, self.e0_inv
        )
    }
}

/// The first exception a Python law raised, with where and when.
pub struct Failure {
    pub error: PyErr,
    /// `"kinematic law's command()"`, say.
    pub place: &'static str,
    /// Time of the control step (s).
    pub t: f64,
}

impl Failure {
    /// The exception, with a note naming the law and the time of the step.
    pub fn into_err(self, py: Python<'_>) -> PyErr {
        let note = format!("raised by the {} at t = {} s", self.place, self.t);
        match self.error.add_note(py, note) {
            Ok(()) => self.error,
            Err(e) => e,
        }
    }
}

/// Calls `law.build(setup)` if the law has a `build` method.
fn build(py: Python<'_>, law: &Bound<'_, PyAny>, setup: &Setup) -> PyResult<()> {
    if law.hasattr(intern!(py, "build"))? {
        law.call_method1(intern!(py, "build"), (PySetup::of(setup),))?;
    }
    Ok(())
}

/// Checks that `law` has the step method `method`, naming the keyword it was passed as.
fn check(law: &Bound<'_, PyAny>, method: &str, keyword: &str) -> PyResult<()> {
    if law.getattr(method).is_ok_and(|m| m.is_callable()) {
        return Ok(());
    }
    let kind = law.get_type().name().map_or("?".into(), |n| n.to_string());
    Err(PyTypeError::new_err(format!(
        "{keyword}=: a `{kind}` has no method `{method}`; give an object with a `{method}` \
         method (see help(wmr.run))"
    )))
}

/// Two floats out of a Python sequence; `what` names it in the error.
fn two(v: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec2> {
    let xs: Vec<f64> = v.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{what} must be a sequence of two floats, not {}",
            v.repr().map_or("?".into(), |r| r.to_string())
        ))
    })?;
    match xs[..] {
        [a, b] => Ok(Vec2::new(a, b)),
        _ => Err(PyTypeError::new_err(format!(
            "{what} must be two floats, not {} values",
            xs.len()
        ))),
    }
}

fn pair(v: Vec2) -> (f64, f64) {
    (v[0], v[1])
}

/// A law written in Python and the first exception it raised.
pub struct PyLaw {
    law: Py<PyAny>,
    /// `"dynamic law's control()"`, say: where the exception was raised.
    place: &'static str,
    pub failure: Option<Failure>,
}

impl PyLaw {
    /// Checks that `law` has its step method `method` (named by `keyword=` in the error),
    /// calls its `build(setup)` if it has one, and adapts it; `None` without a law.
    pub fn prepare(
        py: Python<'_>,
        law: Option<&Bound<'_, PyAny>>,
        (keyword, method): (&str, &'static str),
        place: &'static str,
        setup: &Setup,
    ) -> PyResult<Option<Self>> {
        let Some(law) = law else { return Ok(None) };
        check(law, method, keyword)?;
        build(py, law, setup)?;
        Ok(Some(Self {
            law: law.clone().unbind(),
            place,
            failure: None,
        }))
    }

    /// `step` on the law at the step of time `t`, attached to the interpreter; `None` once
    /// the law has raised (the exception kept with `t`).
    fn call<T>(
        &mut self,
        t: f64,
        step: impl FnOnce(Python<'_>, &Bound<'_, PyAny>) -> PyResult<T>,
    ) -> Option<T> {
        if self.failure.is_some() {
            return None;
        }
        match Python::attach(|py| step(py, self.law.bind(py))) {
            Ok(v) => Some(v),
            Err(error) => {
                self.failure = Some(Failure {
                    error,
                    place: self.place,
                    t,
                });
                None
            }
        }
    }
}

/// A dynamic law written in Python: `control(self, t, nu, nu_c, nu_c_dot) -> (u_r, u_l)`.
pub struct PyDynamic(pub PyLaw);

impl DynamicController for PyDynamic {
    fn control(&mut self, x: &DynamicInput) -> DynamicOutput {
        let u = self.0.call(x.t, |py, law| {
            let args = (
                x.t,
                pair(x.nu),
                pair(x.command.nu_c),
                pair(x.command.nu_c_dot),
            );
            let out = law.call_method1(intern!(py, "control"), args)?;
            two(&out, "control()'s result")
        });
        DynamicOutput {
            u: u.unwrap_or(Vec2::repeat(f64::NAN)),
            channels: Channels::NONE,
        }
    }
}

/// A kinematic law written in Python:
/// `command(self, t, pose, nu, ref, error) -> (nu_c, nu_c_dot)`.
pub struct PyKinematic(pub PyLaw);

impl KinematicController for PyKinematic {
    fn command(&mut self, x: &KinematicInput) -> KinematicOutput {
        let command = self.0.call(x.t, |py, law| {
            let (p, r, e) = (x.pose, x.reference, x.error);
            let args = (
                x.t,
                (p.x, p.y, p.phi),
                pair(x.nu),
                ((r.pose.x, r.pose.y, r.pose.phi), pair(r.nu), pair(r.nu_dot)),
                (e.e1, e.e2, e.e3),
            );
            let out = law.call_method1(intern!(py, "command"), args)?;
            let what = "command()'s result";
            let parts = out.cast::<PyTuple>().ok().filter(|t| t.len() == 2);
            let parts = parts.ok_or_else(|| {
                PyTypeError::new_err(format!(
                    "{what} must be a tuple (nu_c, nu_c_dot) of two pairs of floats, not {}",
                    out.repr().map_or("?".into(), |r| r.to_string())
                ))
            })?;
            Ok(VelocityCommand {
                nu_c: two(&parts.get_item(0)?, "command()'s nu_c")?,
                nu_c_dot: two(&parts.get_item(1)?, "command()'s nu_c_dot")?,
            })
        });
        KinematicOutput {
            command: command.unwrap_or(VelocityCommand {
                nu_c: Vec2::repeat(f64::NAN),
                nu_c_dot: Vec2::repeat(f64::NAN),
            }),
            channels: Channels::NONE,
        }
    }
}
