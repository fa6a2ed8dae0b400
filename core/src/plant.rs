//! The plant: a continuous-time system whose state lives apart from it, in [`PlantState`].

use crate::disturbance::{Level, Perturbation};
use crate::error::ConfigError;
use dyn_clone::DynClone;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;
pub use wmr_controllers::{InputKind, NominalModel};
use wmr_controllers::{Pose, Vec2};

/// The state of a wheeled robot: pose `q` (eq 2) and body velocity `nu = (v, w)` (eq 1).
/// Also used for its time derivative `(x', y', phi', v', w')`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantState {
    /// The pose `q = (x, y, phi)` (eq 2).
    pub pose: Pose,
    /// The body velocity `nu = (v, w)` (eq 1).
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

/// A continuous-time plant `x' = f(t, x, u, d)` with the state [`PlantState`]. Only
/// [`Plant::derivative`] is required.
///
/// At each sample the simulator turns the law's command into the input the actuators deliver
/// ([`Plant::actuate`]), holds that constant over the control period and integrates `f` by
/// classic RK4, calling `derivative` at each stage time with the disturbances evaluated there.
#[typetag::serde(tag = "type")]
pub trait Plant: DynClone + Debug + Send + Sync {
    /// `x'` at time `t` for the applied input `u` (see [`Plant::actuate`]) and the summed
    /// disturbances `d` at `t`.
    fn derivative(&self, t: f64, x: &PlantState, u: &Vec2, d: &Perturbation) -> PlantState;

    /// The input the actuators deliver when the law commands `u`: `u` itself unless the plant
    /// models its actuators (saturation, say).
    fn actuate(&self, u: &Vec2) -> Vec2 {
        *u
    }

    /// Whether [`Plant::actuate`] can change the input; traces then also record the applied
    /// input.
    fn models_actuators(&self) -> bool {
        false
    }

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

    /// Where exogenous signals enter this plant's equations: the disturbance levels its
    /// `derivative` uses (both, unless the plant says otherwise). A scenario that puts a
    /// disturbance elsewhere is refused rather than silently ignored.
    fn disturbance_levels(&self) -> &'static [Level] {
        &[Level::Acceleration, Level::Torque]
    }

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// Opt-in capability for uncertainty studies: the plant's actual parameters that a Monte
    /// Carlo study may scale. `None` (the default) for a plant that has none; a plant author
    /// who does not care about Monte Carlo ignores it.
    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        None
    }
}

dyn_clone::clone_trait_object!(Plant);

/// A plant's actual (true) parameters that an uncertainty study may scale by a factor,
/// leaving the controller's nominal model alone. See [`Plant::uncertain`].
pub trait UncertainParameters {
    /// The names a study may scale (`mass`, `inertia`, ... for the differential drive).
    fn names(&self) -> &'static [&'static str];

    /// Multiplies the actual parameter `name` by `factor`; refuses an unknown name, listing
    /// the known ones.
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError>;
}

/// The error of [`UncertainParameters::scale`] for a name the plant does not know.
pub fn unknown_parameter(name: &str, known: &[&str]) -> ConfigError {
    let known = if known.is_empty() {
        "this plant has no uncertain parameters".to_string()
    } else {
        format!("known: {}", known.join(", "))
    };
    ConfigError::at(
        name,
        format!("not an uncertain parameter of the plant ({known})"),
    )
}

/// The disturbances at the three distinct RK4 stage times of one step: `t`, `t + h/2`, `t + h`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StagePerturbations {
    /// At `t`.
    pub start: Perturbation,
    /// At `t + h/2` (both middle stages).
    pub mid: Perturbation,
    /// At `t + h`.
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
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Heading phi (rad).
    pub phi: f64,
    /// Linear velocity v (m/s).
    pub v: f64,
    /// Angular velocity w (rad/s).
    pub w: f64,
}

impl Initial {
    /// The plant state this sets: pose `(x, y, phi)`, body velocity `(v, w)`.
    pub fn state(&self) -> PlantState {
        PlantState {
            pose: Pose::new(self.x, self.y, self.phi),
            nu: Vec2::new(self.v, self.w),
        }
    }

    /// Refuses a non-finite value, and a heading beyond [`crate::error::MAX_ANGLE`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        match self.state().first_non_finite() {
            None => crate::error::angle("phi", self.phi),
            Some((name, v)) => Err(ConfigError::at(
                name,
                format!("must be a finite number, got {v}"),
            )),
        }
    }
}
