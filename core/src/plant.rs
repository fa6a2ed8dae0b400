//! The plant: a continuous-time system whose state lives apart from it, in [`PlantState`].

use crate::disturbance::{Level, Perturbation};
use crate::error::ConfigError;
use crate::types::{Pose, Vec2};
use dyn_clone::DynClone;
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

/// The state of a wheeled robot: pose `q` (eq 2) and body velocity `nu = (v, w)` (eq 1).
/// Also used for its time derivative `(x', y', phi', v', w')`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantState {
    pub pose: Pose,
    pub nu: Vec2,
}

impl PlantState {
    /// `self + h d`, component-wise: one RK4 stage.
    #[inline]
    pub fn add_scaled(&self, h: f64, d: &PlantState) -> PlantState {
        PlantState {
            pose: Pose::new(
                self.pose.x + h * d.pose.x,
                self.pose.y + h * d.pose.y,
                self.pose.phi + h * d.pose.phi,
            ),
            nu: self.nu + d.nu * h,
        }
    }

    /// The first component that is NaN or infinite, by its trace name.
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        [
            ("x", self.pose.x),
            ("y", self.pose.y),
            ("phi", self.pose.phi),
            ("v", self.nu[0]),
            ("w", self.nu[1]),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite())
    }
}

/// What the plant's input `u` means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// Wheel torques `tau = (tau_r, tau_l)` (N m): the dynamic model, eq 10.
    Torque,
    /// Body velocity `(v, w)`, applied exactly (kinematic model, eq 1).
    Velocity,
}

impl InputKind {
    /// Trace column names of the input.
    pub fn columns(self) -> [&'static str; 2] {
        match self {
            InputKind::Torque => ["tau_r", "tau_l"],
            InputKind::Velocity => ["u_v", "u_w"],
        }
    }
}

/// The controller's model of a torque-driven plant: `nu' = E0 tau` (eqs 10, 11) built from the
/// NOMINAL parameters, and its inverse, which the dynamic laws of eqs 17-25 use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalModel {
    /// `E0`.
    pub e: Matrix2<f64>,
    /// `E0^-1`.
    pub e_inv: Matrix2<f64>,
    /// Nominal wheel radius `r` (m) and half-track `b` (m), which map the body velocity to
    /// wheel speeds `omega_{r,l} = (v +- b w) / r` (for speed-dependent motor limits).
    pub wheel_radius: f64,
    pub half_track: f64,
}

impl NominalModel {
    /// Wheel angular speeds `(omega_r, omega_l)` (rad/s) at body velocity `nu`.
    #[inline]
    pub fn wheel_speeds(&self, nu: &Vec2) -> Vec2 {
        let (r, b) = (self.wheel_radius, self.half_track);
        Vec2::new((nu[0] + b * nu[1]) / r, (nu[0] - b * nu[1]) / r)
    }
}

/// A continuous-time plant `x' = f(t, x, u, d)` with the state [`PlantState`]. Only
/// [`Plant::derivative`] is required.
///
/// The simulator holds `u` constant over a control period and integrates `f` by classic RK4,
/// calling `derivative` at each stage time with the disturbances evaluated there.
#[typetag::serde(tag = "type")]
pub trait Plant: DynClone + Debug + Send + Sync {
    /// `x'` at time `t` for input `u` and the summed disturbances `d` at `t`.
    fn derivative(&self, t: f64, x: &PlantState, u: &Vec2, d: &Perturbation) -> PlantState;

    /// What the input means; torque unless the plant says otherwise.
    fn input_kind(&self) -> InputKind {
        InputKind::Torque
    }

    /// Called once at each sample, before integrating with `u` held: a plant whose input acts
    /// instantly (the kinematic unicycle) sets its state from it here.
    fn hold(&self, _x: &mut PlantState, _u: &Vec2) {}

    /// The controller's nominal model, for torque plants that have one.
    fn nominal_model(&self) -> Option<NominalModel> {
        None
    }

    /// Whether a disturbance of this level acts on the plant.
    fn accepts(&self, level: Level) -> bool {
        let _ = level;
        true
    }

    /// Names of the actual (true) parameters that [`Plant::scale_actual`] can vary, for
    /// Monte Carlo studies; none unless the plant says otherwise.
    fn uncertain_parameters(&self) -> &'static [&'static str] {
        &[]
    }

    /// Multiplies the actual parameter `name` by `factor` (the controller's nominal model is
    /// left alone). The default refuses every name.
    fn scale_actual(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        let _ = factor;
        Err(unknown_parameter(name, self.uncertain_parameters()))
    }

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

/// The error of [`Plant::scale_actual`] for a name the plant does not know.
pub fn unknown_parameter(name: &str, known: &[&str]) -> ConfigError {
    let known = if known.is_empty() {
        "this plant has no uncertain parameters".to_string()
    } else {
        format!("known: {}", known.join(", "))
    };
    ConfigError::new(
        name,
        format!("not an uncertain parameter of the plant ({known})"),
    )
}

dyn_clone::clone_trait_object!(Plant);

/// The disturbances at the three distinct RK4 stage times of one step: `t`, `t + h/2`, `t + h`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StagePerturbations {
    pub start: Perturbation,
    pub mid: Perturbation,
    pub end: Perturbation,
}

/// One classic RK4 step of length `h` from `(t, x)` with `u` held, the disturbances taken at
/// each stage time (`d.start` at `t`, `d.mid` at both `t + h/2` stages, `d.end` at `t + h`).
#[inline]
pub fn rk4_step<P: Plant + ?Sized>(
    plant: &P,
    t: f64,
    h: f64,
    x: &PlantState,
    u: &Vec2,
    d: &StagePerturbations,
) -> PlantState {
    let half = 0.5 * h;
    let k1 = plant.derivative(t, x, u, &d.start);
    let k2 = plant.derivative(t + half, &x.add_scaled(half, &k1), u, &d.mid);
    let k3 = plant.derivative(t + half, &x.add_scaled(half, &k2), u, &d.mid);
    let k4 = plant.derivative(t + h, &x.add_scaled(h, &k3), u, &d.end);
    let sixth = h / 6.0;
    PlantState {
        pose: Pose::new(
            x.pose.x + sixth * (k1.pose.x + 2.0 * k2.pose.x + 2.0 * k3.pose.x + k4.pose.x),
            x.pose.y + sixth * (k1.pose.y + 2.0 * k2.pose.y + 2.0 * k3.pose.y + k4.pose.y),
            x.pose.phi
                + sixth * (k1.pose.phi + 2.0 * k2.pose.phi + 2.0 * k3.pose.phi + k4.pose.phi),
        ),
        nu: x.nu + (k1.nu + k2.nu * 2.0 + k3.nu * 2.0 + k4.nu) * sixth,
    }
}

/// The initial state of a run; every field defaults to 0 (the paper's start).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Initial {
    pub x: f64,
    pub y: f64,
    pub phi: f64,
    pub v: f64,
    pub w: f64,
}

impl Initial {
    pub fn state(&self) -> PlantState {
        PlantState {
            pose: Pose::new(self.x, self.y, self.phi),
            nu: Vec2::new(self.v, self.w),
        }
    }

    pub fn validate(&self) -> Result<(), ConfigError> {
        match self.state().first_non_finite() {
            None => Ok(()),
            Some((name, v)) => Err(ConfigError::new(
                name,
                format!("must be a finite number, got {v}"),
            )),
        }
    }
}
