//! `wmr.Scenario`: a scenario held as its TOML value tree, so that item access edits any field
//! by the same paths as `[tune]` (`s["dynamic.rho"] = [60.0, 60.0]`); the tree is loaded back
//! through `wmr_core::Scenario` deserialization and validation when it is run (or
//! `validate()`d), so a refused edit raises `ConfigError` naming the field.

use crate::errors;
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;
use toml::Value;
use wmr_core::tune::path::locate;
use wmr_core::{Scenario, ScenarioError};
use wmr_scenarios::UnknownScenario;

/// A closed-loop experiment: plant, reference, kinematic and dynamic laws, disturbances, time
/// stepping, metric windows, and the optional `[montecarlo]` and `[tune]` tables.
#[pyclass(name = "Scenario", module = "wmr")]
#[derive(Clone)]
pub struct PyScenario {
    tree: Value,
}

impl PyScenario {
    /// The scenario of a loaded, valid `wmr_core::Scenario`.
    pub fn of(s: &Scenario) -> Self {
        Self { tree: s.tree() }
    }

    /// The tree as TOML text: a scenario's own serialization when it loads, else the tree's.
    fn text(&self) -> String {
        toml::to_string(&self.tree).expect("a TOML value tree always serializes")
    }

    /// The scenario the tree describes, deserialized and validated; the error names the field.
    pub fn load(&self) -> PyResult<Scenario> {
        let text = self.text();
        Scenario::from_toml(&text, &format!("scenario `{}`", self.name()))
            .map_err(|e| errors::scenario(&e, Some(&text)))
    }

    fn name(&self) -> String {
        self.tree
            .get("name")
            .and_then(Value::as_str)
            .unwrap_or("(no name)")
            .to_string()
    }
}

#[pymethods]
impl PyScenario {
    /// A built-in scenario by name (`wmr.builtins()` lists them).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        wmr_scenarios::builtin(name)
            .map(|s| Self::of(&s))
            .ok_or_else(|| errors::study(&UnknownScenario::new(name).into()))
    }

    /// Reads, parses and validates a TOML scenario file.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Scenario::from_file(&path)
            .map(|s| Self::of(&s))
            .map_err(|e| {
                let text = match &e {
                    ScenarioError::Parse { .. } => std::fs::read_to_string(&path).ok(),
                    _ => None,
                };
                errors::scenario(&e, text.as_deref())
            })
    }

    /// Parses and validates a scenario from TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Scenario::from_toml(text, "the TOML text")
            .map(|s| Self::of(&s))
            .map_err(|e| errors::scenario(&e, Some(text)))
    }

    /// The scenario as TOML, which `from_toml` reads back to the same scenario.
    fn to_toml(&self) -> String {
        match self.load() {
            Ok(s) => s.to_toml(),
            Err(_) => self.text(),
        }
    }

    /// Loads and validates the scenario as a run would; raises `ConfigError` naming the field.
    fn validate(&self) -> PyResult<()> {
        self.load().map(|_| ())
    }

    /// The scenario's name.
    #[getter(name)]
    fn get_name(&self) -> String {
        self.name()
    }

    /// The value at a TOML path (`"dynamic.rho"`, `"disturbances[0].amplitude"`), as Python
    /// floats, ints, strings, bools, lists and dicts.
    fn __getitem__<'py>(&self, py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyAny>> {
        let mut t = self.tree.clone();
        let v = locate(&mut t, path).map_err(PyKeyError::new_err)?;
        to_python(py, v)
    }

    /// Sets the value at a TOML path; a new key may be added to an existing table. Checked
    /// when the scenario is next run or validated. Refused while a run holds the scenario (a
    /// law written in Python editing the scenario it runs in).
    fn __setitem__(slf: &Bound<'_, Self>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = from_python(value, path)?;
        let mut this = slf.try_borrow_mut().map_err(|_| {
            PyRuntimeError::new_err(format!(
                "s[{path:?}] = ...: the scenario is running (wmr.run, montecarlo or tune holds \
                 it until it returns); a law cannot change it during a run. Edit a copy \
                 (s.copy()) and run that"
            ))
        })?;
        let this = &mut *this;
        if let Ok(slot) = locate(&mut this.tree, path) {
            *slot = value;
            return Ok(());
        }
        let (table, key) = match path.rsplit_once('.') {
            Some((t, k)) => (Some(t), k),
            None => (None, path),
        };
        let missing = locate(&mut this.tree.clone(), path)
            .err()
            .unwrap_or_default();
        if key.is_empty() || key.contains('[') {
            return Err(PyKeyError::new_err(missing));
        }
        let parent = match table {
            Some(t) => locate(&mut this.tree, t).map_err(PyKeyError::new_err)?,
            None => &mut this.tree,
        };
        match parent {
            Value::Table(t) => {
                t.insert(key.to_string(), value);
                Ok(())
            }
            _ => Err(PyKeyError::new_err(missing)),
        }
    }

    /// A copy, whose edits do not change this scenario.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.tree == other.tree
    }

    fn __repr__(&self) -> String {
        format!("wmr.Scenario({:?})", self.name())
    }

    /// Pickles as its TOML text (so that it travels to Dask workers), edits included.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let restore = slf.getattr("_from_tree")?;
        Ok((restore, (slf.borrow().text(),)))
    }

    /// The scenario of a TOML value tree as `__reduce__` wrote it (not validated: edits that
    /// have not been checked yet travel as they are).
    #[staticmethod]
    fn _from_tree(text: &str) -> PyResult<Self> {
        let tree: toml::Table = toml::from_str(text)
            .map_err(|e| PyValueError::new_err(format!("not a scenario tree: {e}")))?;
        Ok(Self {
            tree: Value::Table(tree),
        })
    }
}

/// A TOML value as Python objects.
pub fn to_python<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(x) => PyFloat::new(py, *x).into_any(),
        Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        Value::Array(a) => {
            let items: Vec<Bound<'py, PyAny>> = a
                .iter()
                .map(|e| to_python(py, e))
                .collect::<PyResult<_>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, e) in t {
                d.set_item(k, to_python(py, e)?)?;
            }
            d.into_any()
        }
    })
}

/// Python objects as a TOML value: floats (numpy's included), ints, strings, bools, sequences
/// (lists, tuples, numpy arrays) and dicts with string keys. `path` names the field in errors.
pub fn from_python(v: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(Value::Integer(v.extract().map_err(|_| {
            PyValueError::new_err(format!("`{path}`: {v} does not fit in a 64-bit integer"))
        })?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, e) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                PyTypeError::new_err(format!("`{path}`: a table's keys must be strings"))
            })?;
            let inner = format!("{path}.{k}");
            t.insert(k, from_python(&e, &inner)?);
        }
        return Ok(Value::Table(t));
    }
    // numpy scalars and arrays: through their Python values.
    if v.hasattr("tolist")? && !v.is_instance_of::<PyList>() {
        return from_python(&v.call_method0("tolist")?, path);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .enumerate()
            .map(|(i, e)| from_python(&e?, &format!("{path}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    Err(PyTypeError::new_err(format!(
        "`{path}`: a {} cannot go into a scenario; give a float, an int, a string, a bool, a \
         list or a dict",
        v.get_type().name()?
    )))
}
