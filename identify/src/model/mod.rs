//! The models a log can identify, and what the base scenario fixes for them.
//!
//! - [`rigid`]: the rigid differential drive (docs/model.md, eqs 10-11 with "Friction"):
//!   mass, inertia, and viscous and Coulomb friction per axis, from `v`, `w`, `tau_r`,
//!   `tau_l`.
//! - [`dc_motor`]: a drive with `dc_motor` actuators: the motors' resistance, constant and
//!   friction from `voltage_*`, `i_*` (and wheel or body speeds), then the body as above.
//! - [`slip`]: the slip drive: the longitudinal slip stiffness from `omega_r`, `omega_l`,
//!   `v`, `w` and the torques.

pub mod dc_motor;
pub mod rigid;
pub mod slip;

use crate::error::IdentifyError;
use serde::{Deserialize, Serialize};
use std::fmt;
use wmr_core::Scenario;

/// Which model [`crate::identify`] fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The rigid differential drive ([`rigid`]).
    Rigid,
    /// DC motors driving the body ([`dc_motor`]).
    DcMotor,
    /// Wheels that slip ([`slip`]).
    Slip,
}

impl ModelKind {
    /// Every model, in the order `--model` lists them.
    pub const ALL: [ModelKind; 3] = [ModelKind::Rigid, ModelKind::DcMotor, ModelKind::Slip];

    /// Its name (`rigid`, `dc_motor`, `slip`: the value of `--model`).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Rigid => "rigid",
            ModelKind::DcMotor => "dc_motor",
            ModelKind::Slip => "slip",
        }
    }

    /// The model of name `name`; the error lists the names.
    pub fn from_name(name: &str) -> Result<ModelKind, IdentifyError> {
        ModelKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .ok_or_else(|| IdentifyError::Option {
                option: "--model".into(),
                message: format!(
                    "unknown model `{}`; choose one of rigid, dc_motor, slip",
                    wmr_core::error::printable(name)
                ),
            })
    }

    /// The model of `base`'s plant: `dc_motor` for an `actuated` plant with a `dc_motor`
    /// actuator, `slip` for a `slip_drive` body, `rigid` for a `differential_drive`;
    /// refused (naming the plant type) for the others.
    pub fn for_scenario(base: &Scenario) -> Result<ModelKind, IdentifyError> {
        let plant = Known::plant_table(base);
        let ty = |t: Option<&toml::Value>| {
            t.and_then(|t| t.get("type"))
                .and_then(|t| t.as_str())
                .unwrap_or("")
                .to_string()
        };
        let outer = ty(Some(&plant));
        let (body, actuator) = if outer == "actuated" {
            (ty(plant.get("body")), ty(plant.get("actuator")))
        } else {
            (outer.clone(), String::new())
        };
        if actuator == "dc_motor" {
            return Ok(ModelKind::DcMotor);
        }
        match body.as_str() {
            "slip_drive" => Ok(ModelKind::Slip),
            "differential_drive" => Ok(ModelKind::Rigid),
            _ => Err(IdentifyError::Scenario {
                scenario: base.name.clone(),
                message: format!(
                    "`wmr identify` has no model of the plant `{outer}`{}; it identifies a \
                     `differential_drive`, a `slip_drive`, or an `actuated` plant with a \
                     `dc_motor` actuator",
                    if actuator.is_empty() {
                        String::new()
                    } else {
                        format!(" (body `{body}`, actuator `{actuator}`)")
                    }
                ),
            }),
        }
    }
}

impl fmt::Display for ModelKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What the base scenario fixes and the log does not estimate: the geometry, and the plant's
/// TOML table (each model reads the constants it takes as known from it).
#[derive(Clone, Debug, PartialEq)]
pub struct Known {
    /// The base scenario's name.
    pub scenario: String,
    /// The model fitted.
    pub kind: ModelKind,
    /// The base scenario's whole TOML tree ([`Scenario::tree`]).
    pub tree: toml::Value,
    /// The dotted path of the body's table: `plant`, or `plant.body` for an `actuated` plant.
    pub body_path: String,
    /// `r`, the wheel radius (m), from the body's `actual` parameters.
    pub wheel_radius: f64,
    /// `b`, the half-track (m), from the body's `actual` parameters.
    pub half_track: f64,
    /// `J`, each wheel's inertia about its axle (kg m^2), 0 when the body has none.
    pub wheel_inertia: f64,
}

impl Known {
    /// The plant table of `base`'s TOML tree.
    fn plant_table(base: &Scenario) -> toml::Value {
        base.tree()
            .get("plant")
            .cloned()
            .unwrap_or(toml::Value::Table(Default::default()))
    }

    /// Reads the geometry of `base`'s plant for `kind`; refused, naming the field, when the
    /// base has no such body.
    pub fn of(base: &Scenario, kind: ModelKind) -> Result<Known, IdentifyError> {
        let tree = base.tree();
        let plant = Known::plant_table(base);
        let refuse = |message: String| IdentifyError::Scenario {
            scenario: base.name.clone(),
            message,
        };
        let (body, body_path) = if plant.get("type").and_then(|t| t.as_str()) == Some("actuated") {
            (
                plant
                    .get("body")
                    .cloned()
                    .unwrap_or(toml::Value::Table(Default::default())),
                "plant.body".to_string(),
            )
        } else {
            (plant.clone(), "plant".to_string())
        };
        let actual = body.get("actual").ok_or_else(|| {
            refuse(format!(
                "`{body_path}` has no `actual` parameters table; the {kind} model takes the \
                 geometry (wheel_radius, half_track) from it"
            ))
        })?;
        let number = |key: &str| -> Result<f64, IdentifyError> {
            // A schedule (a table) has no one value: the geometry must be constant.
            actual
                .get(key)
                .and_then(toml::Value::as_float)
                .ok_or_else(|| {
                    refuse(format!(
                        "`{body_path}.actual.{key}` must be a constant number for `wmr identify` \
                     (the geometry is taken as known)"
                    ))
                })
        };
        Ok(Known {
            scenario: base.name.clone(),
            kind,
            wheel_radius: number("wheel_radius")?,
            half_track: number("half_track")?,
            wheel_inertia: body
                .get("wheel_inertia")
                .and_then(toml::Value::as_float)
                .unwrap_or(0.0),
            body_path,
            tree,
        })
    }

    /// The value at a dotted path of the base's tree (e.g. `plant.actuator.gear_ratio`).
    pub fn value(&self, path: &str) -> Option<&toml::Value> {
        path.split('.').try_fold(&self.tree, |t, key| t.get(key))
    }

    /// The number at a dotted path; refused, naming the path, when absent or not a number.
    pub fn number(&self, path: &str) -> Result<f64, IdentifyError> {
        self.value(path)
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .ok_or_else(|| IdentifyError::Scenario {
                scenario: self.scenario.clone(),
                message: format!(
                    "the {} model takes `{path}` as known, but the scenario has no number there",
                    self.kind
                ),
            })
    }
}
