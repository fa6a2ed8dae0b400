//! The plant: a continuous-time system whose state lives apart from it, in [`PlantState`].

pub use crate::command_path::CommandPath;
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

/// The most internal states a plant may carry (motor currents, wheel speeds, lag states...).
pub const MAX_INTERNAL: usize = 16;

/// The most derived outputs (trace columns such as wheel torque or slip) a plant may report.
pub const MAX_OUTPUTS: usize = 16;

/// A continuous-time plant `(x', z') = f(t, x, z, u, d)`: the rigid state `x` of
/// [`PlantState`] (pose and body velocity, which the laws see) and the plant's own internal
/// states `z` (none unless [`Plant::internal_names`] names some). Only [`Plant::derivative`]
/// is required.
///
/// At each sample the simulator turns the law's command into the input the actuators deliver
/// ([`Plant::command_path`], then [`Plant::actuate`]), holds that constant over the control
/// period and integrates `f` by classic RK4 over `x` and `z` together, calling `derivative`
/// at each stage time with the disturbances evaluated there.
///
/// A plant with internal states, here a first-order lag `z' = (u - z) / tau` between the
/// command and a point mass's force (a plug-in author's template):
///
/// ```
/// use serde::{Deserialize, Serialize};
/// use wmr_core::{Perturbation, Plant, PlantState, Pose, Vec2};
///
/// #[derive(Clone, Debug, Serialize, Deserialize)]
/// struct LaggedMass { mass: f64, tau: f64 }
///
/// #[typetag::serde(name = "lagged_mass")]
/// impl Plant for LaggedMass {
///     fn derivative(&self, _t: f64, x: &PlantState, z: &[f64], u: &Vec2, _d: &Perturbation,
///                   dz: &mut [f64]) -> PlantState {
///         dz[0] = (u[0] - z[0]) / self.tau; // the force lags the command
///         PlantState {
///             pose: Pose::new(x.nu[0], 0.0, 0.0),
///             nu: Vec2::new(z[0] / self.mass, 0.0),
///         }
///     }
///     fn internal_names(&self) -> Vec<&'static str> {
///         vec!["force"]
///     }
/// }
///
/// let plant = LaggedMass { mass: 2.0, tau: 0.1 };
/// let (x, z) = (PlantState::default(), [1.0]);
/// let mut dz = [0.0];
/// let f = plant.derivative(0.0, &x, &z, &Vec2::new(3.0, 0.0), &Perturbation::default(), &mut dz);
/// assert_eq!((f.nu[0], dz[0]), (0.5, 20.0));
/// ```
#[typetag::serde(tag = "type")]
pub trait Plant: DynClone + Debug + Send + Sync {
    /// `x'` at time `t` for the internal states `z`, the applied input `u` (see
    /// [`Plant::actuate`]) and the summed disturbances `d` at `t`; writes `z'` into `dz`
    /// (`z` and `dz` have the length of [`Plant::internal_names`], empty for a plant
    /// without internal states).
    fn derivative(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState;

    /// The names of the internal states, in the order of `z` (trace columns); at most
    /// [`MAX_INTERNAL`]. None by default. Called once per run.
    fn internal_names(&self) -> Vec<&'static str> {
        Vec::new()
    }

    /// The internal states at the start of a run from the rigid initial state `x` (wheels
    /// rolling without slip, motors at rest...): zero unless the plant says otherwise.
    fn initial_internal(&self, x: &PlantState, z: &mut [f64]) {
        let _ = x;
        z.fill(0.0);
    }

    /// The angular speeds `(omega_r, omega_l)` of the right and left wheels (rad/s), for a
    /// plant that has wheels: what motors, encoders and odometry see. `None` by default.
    fn wheel_speeds(&self, t: f64, x: &PlantState, z: &[f64]) -> Option<Vec2> {
        let _ = (t, x, z);
        None
    }

    /// Adds the inertia `j` (kg m^2, about each wheel's axle) that a drive train puts on every
    /// wheel (a motor's rotor through its gear, `N^2 J_m`). Called once, when an actuator is
    /// composed with the plant; refused by default (a plant that does not model it).
    fn add_rotor_inertia(&mut self, j: f64) -> Result<(), ConfigError> {
        let _ = j;
        Err(ConfigError::at(
            "type",
            "this plant does not model the inertia a motor adds to its wheels; set the \
             actuator's rotor_inertia to 0 or use a plant that has wheels",
        ))
    }

    /// The names of the derived outputs the plant reports at each sample (wheel torque,
    /// voltage, slip...), written to the trace after the internal states; at most
    /// [`MAX_OUTPUTS`]. None by default. Called once per run.
    fn output_names(&self) -> Vec<&'static str> {
        Vec::new()
    }

    /// The derived outputs at a sample, in the order of [`Plant::output_names`], for the
    /// state `(x, z)` and the input `u` applied from there.
    fn outputs(&self, t: f64, x: &PlantState, z: &[f64], u: &Vec2, out: &mut [f64]) {
        let _ = (t, x, z, u, out);
    }

    /// What happens to the law's command before [`Plant::actuate`]: a transport delay and a
    /// rate limit, none by default.
    fn command_path(&self) -> CommandPath {
        CommandPath::default()
    }

    /// The input the actuators deliver when the law commands `u`: `u` itself unless the plant
    /// models its actuators (saturation, say).
    fn actuate(&self, u: &Vec2) -> Vec2 {
        *u
    }

    /// Whether [`Plant::command_path`] or [`Plant::actuate`] can change the input; traces
    /// then also record the applied input.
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

/// What [`rk4_step`] integrates: `(x', z')` at `(t, x, z)` for the input `u` held and the
/// disturbances `d`. Every [`Plant`] is one; the simulator also integrates a plant together
/// with states it appends (the wheel angles that encoders read).
pub trait Dynamics {
    /// `x'`, writing `z'` into `dz` (as [`Plant::derivative`]).
    fn rates(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState;
}

impl<P: Plant + ?Sized> Dynamics for P {
    #[inline(always)]
    fn rates(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState {
        self.derivative(t, x, z, u, d, dz)
    }
}

/// One classic RK4 step of length `h` from `(t, x, z)` with `u` held, the disturbances taken
/// at each stage time (`d.start` at `t`, `d.mid` at both `t + h/2` stages, `d.end` at
/// `t + h`). The internal states `z` (empty for most plants) are advanced in place by the
/// same stages; a plant without them takes exactly the arithmetic it took before they existed.
#[inline]
pub fn rk4_step<D: Dynamics + ?Sized>(
    plant: &D,
    t: f64,
    h: f64,
    x: &PlantState,
    z: &mut [f64],
    u: &Vec2,
    d: &StagePerturbations,
) -> PlantState {
    if z.is_empty() {
        return rk4_rigid(plant, t, h, x, u, d);
    }
    rk4_internal(plant, t, h, x, z, u, d)
}

/// [`rk4_step`] for a plant without internal states.
#[inline(always)]
fn rk4_rigid<D: Dynamics + ?Sized>(
    plant: &D,
    t: f64,
    h: f64,
    x: &PlantState,
    u: &Vec2,
    d: &StagePerturbations,
) -> PlantState {
    let half = 0.5 * h;
    let k1 = plant.rates(t, x, &[], u, &d.start, &mut []);
    let k2 = plant.rates(t + half, &x.add_scaled(half, &k1), &[], u, &d.mid, &mut []);
    let k3 = plant.rates(t + half, &x.add_scaled(half, &k2), &[], u, &d.mid, &mut []);
    let k4 = plant.rates(t + h, &x.add_scaled(h, &k3), &[], u, &d.end, &mut []);
    combine(x, h, [&k1, &k2, &k3, &k4])
}

/// [`rk4_step`] for a plant with internal states `z` (at most [`MAX_INTERNAL`]).
#[inline(never)]
fn rk4_internal<D: Dynamics + ?Sized>(
    plant: &D,
    t: f64,
    h: f64,
    x: &PlantState,
    z: &mut [f64],
    u: &Vec2,
    d: &StagePerturbations,
) -> PlantState {
    let n = z.len();
    let half = 0.5 * h;
    // Stage s runs at t + offset[s] from x + offset[s] k_{s-1} (z likewise), as in rk4_rigid.
    let offset = [0.0, half, half, h];
    let perturbation = [&d.start, &d.mid, &d.mid, &d.end];
    let mut k = [[0.0; MAX_INTERNAL]; 4];
    let mut kx = [PlantState::default(); 4];
    let mut stage = [0.0; MAX_INTERNAL];
    stage[..n].copy_from_slice(z);
    let mut xs = *x;
    for s in 0..4 {
        kx[s] = plant.rates(
            t + offset[s],
            &xs,
            &stage[..n],
            u,
            perturbation[s],
            &mut k[s][..n],
        );
        if s < 3 {
            let a = offset[s + 1];
            xs = x.add_scaled(a, &kx[s]);
            for i in 0..n {
                stage[i] = z[i] + a * k[s][i];
            }
        }
    }
    let sixth = h / 6.0;
    for i in 0..n {
        z[i] += sixth * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    }
    let [k1, k2, k3, k4] = &kx;
    combine(x, h, [k1, k2, k3, k4])
}

/// `x + h/6 (k1 + 2 k2 + 2 k3 + k4)`, the RK4 update of the rigid state.
#[inline(always)]
fn combine(x: &PlantState, h: f64, [k1, k2, k3, k4]: [&PlantState; 4]) -> PlantState {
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
