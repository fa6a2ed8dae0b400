//! A body (any torque plant with wheels) driven through an actuator on each wheel: the plant
//! `type = "actuated"`, with `[plant.body]` and `[plant.actuator]`.

use crate::actuator::Saturation;
use crate::DifferentialDrive;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;
use wmr_core::actuator::Actuator;
use wmr_core::disturbance::Level;
use wmr_core::plant::unknown_parameter;
use wmr_core::{
    CommandPath, ConfigError, InputKind, NominalModel, Perturbation, Plant, PlantState,
    UncertainParameters, Vec2, MAX_INTERNAL, MAX_OUTPUTS,
};

/// The prefix of the actuator's Monte Carlo names (`motor.resistance`).
pub const ACTUATOR_PREFIX: &str = "motor.";

/// The plant as written: the body and its actuator.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatedSpec {
    /// The rigid body and its wheels (`differential_drive`, say), a torque plant that reports
    /// its wheel speeds.
    pub body: Box<dyn Plant>,
    /// The drive on each wheel.
    pub actuator: Box<dyn Actuator>,
}

/// A body driven through an actuator per wheel. Its internal states are the body's, then the
/// actuator's; its input is what the actuator takes; its nominal model is the body's (the
/// laws do not know the actuator). Each derivative asks the body for its wheel speeds, the
/// actuator for the wheel torques at them, and the body for the motion those torques give.
/// Built once from [`ActuatedSpec`]: the body then carries the actuator's rotor inertia.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(from = "ActuatedSpec", into = "ActuatedSpec")]
pub struct Actuated {
    /// As written (what serializes back, and what Monte Carlo scales along with `body`).
    spec: ActuatedSpec,
    /// The body with the actuator's rotor inertia added (when it takes it).
    body: Box<dyn Plant>,
    /// How many of the internal states are the body's.
    n_body: usize,
    /// How many of the outputs are the body's.
    n_body_outputs: usize,
    /// The Monte Carlo names: the body's, then the actuator's with [`ACTUATOR_PREFIX`].
    names: &'static [&'static str],
}

impl From<ActuatedSpec> for Actuated {
    /// Adds the actuator's rotor inertia to the body; a body that refuses it is kept as it
    /// is, and [`Plant::validate`] reports the refusal.
    fn from(mut spec: ActuatedSpec) -> Self {
        let mut body = dyn_clone::clone_box(&*spec.body);
        let j = spec.actuator.rotor_inertia();
        if j != 0.0 {
            let _ = body.add_rotor_inertia(j);
        }
        let mut names: Vec<String> = Vec::new();
        if let Some(u) = spec.body.uncertain() {
            names.extend(u.names().iter().map(|n| n.to_string()));
        }
        if let Some(u) = spec.actuator.uncertain() {
            names.extend(u.names().iter().map(|n| format!("{ACTUATOR_PREFIX}{n}")));
        }
        Self {
            n_body: body.internal_names().len(),
            n_body_outputs: body.output_names().len(),
            names: interned(names),
            spec,
            body,
        }
    }
}

impl From<Actuated> for ActuatedSpec {
    fn from(p: Actuated) -> Self {
        p.spec
    }
}

/// The one `'static` copy of a list of names (each distinct list leaked once).
fn interned(names: Vec<String>) -> &'static [&'static str] {
    static SEEN: Mutex<Vec<&'static [&'static str]>> = Mutex::new(Vec::new());
    let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(s) = seen.iter().find(|s| s.iter().eq(names.iter())) {
        return s;
    }
    let list: Vec<&'static str> = names
        .into_iter()
        .map(|n| &*Box::leak(n.into_boxed_str()))
        .collect();
    let list: &'static [&'static str] = Box::leak(list.into_boxed_slice());
    seen.push(list);
    list
}

impl Actuated {
    /// The plant `body` driven through `actuator`.
    pub fn new(body: Box<dyn Plant>, actuator: Box<dyn Actuator>) -> Self {
        ActuatedSpec { body, actuator }.into()
    }

    /// The wheel speeds, zero for a body that reports none (refused by validate).
    #[inline]
    fn omega(&self, t: f64, x: &PlantState, z_body: &[f64]) -> Vec2 {
        self.body
            .wheel_speeds(t, x, z_body)
            .unwrap_or_else(Vec2::zeros)
    }
}

#[typetag::serde(name = "actuated")]
impl Plant for Actuated {
    #[inline]
    fn derivative(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState {
        let (zb, za) = z.split_at(self.n_body);
        let (dzb, dza) = dz.split_at_mut(self.n_body);
        let omega = self.omega(t, x, zb);
        let tau = self.spec.actuator.torque(t, u, &omega, za, dza);
        self.body.derivative(t, x, zb, &tau, d, dzb)
    }

    fn internal_names(&self) -> Vec<&'static str> {
        let mut names = self.body.internal_names();
        names.extend(self.spec.actuator.internal_names());
        names
    }

    fn initial_internal(&self, x: &PlantState, z: &mut [f64]) {
        let (zb, za) = z.split_at_mut(self.n_body);
        self.body.initial_internal(x, zb);
        let omega = self.omega(0.0, x, zb);
        self.spec.actuator.initial_internal(&omega, za);
    }

    fn wheel_speeds(&self, t: f64, x: &PlantState, z: &[f64]) -> Option<Vec2> {
        self.body.wheel_speeds(t, x, &z[..self.n_body])
    }

    fn output_names(&self) -> Vec<&'static str> {
        let mut names = self.body.output_names();
        names.extend(self.spec.actuator.output_names());
        names
    }

    fn outputs(&self, t: f64, x: &PlantState, z: &[f64], u: &Vec2, out: &mut [f64]) {
        let (zb, za) = z.split_at(self.n_body);
        let (ob, oa) = out.split_at_mut(self.n_body_outputs);
        self.body.outputs(t, x, zb, u, ob);
        self.spec
            .actuator
            .outputs(t, u, &self.omega(t, x, zb), za, oa);
    }

    fn command_path(&self) -> CommandPath {
        self.spec.actuator.command_path()
    }

    #[inline]
    fn actuate(&self, u: &Vec2) -> Vec2 {
        self.spec.actuator.actuate(u)
    }

    fn models_actuators(&self) -> bool {
        true
    }

    fn input_kind(&self) -> InputKind {
        self.spec.actuator.input_kind()
    }

    fn hold(&self, x: &mut PlantState, u: &Vec2) {
        self.body.hold(x, u);
    }

    fn nominal_model(&self) -> Option<NominalModel> {
        self.body.nominal_model()
    }

    fn disturbance_levels(&self) -> &'static [Level] {
        self.body.disturbance_levels()
    }

    /// The body's and the actuator's checks, then the pairing: at most [`MAX_INTERNAL`]
    /// states and [`MAX_OUTPUTS`] outputs in all, a torque body with wheel speeds, no
    /// actuators of its own, that takes the rotor inertia.
    fn validate(&self) -> Result<(), ConfigError> {
        let body = &*self.spec.body;
        body.validate().map_err(|e| e.within("body"))?;
        self.spec
            .actuator
            .validate()
            .map_err(|e| e.within("actuator"))?;
        let (n_z, n_out) = (self.internal_names().len(), self.output_names().len());
        if n_z > MAX_INTERNAL || n_out > MAX_OUTPUTS {
            return Err(ConfigError::at(
                "type",
                format!(
                    "the body and the actuator have {n_z} internal states and {n_out} outputs \
                     together; at most {MAX_INTERNAL} and {MAX_OUTPUTS} are supported: use a \
                     simpler actuator (a `lag` or `dc_motor` with control = \"ideal\")"
                ),
            )
            .within("actuator"));
        }
        let refuse = |msg: &str| Err(ConfigError::at("type", msg).within("body"));
        if body.input_kind() != InputKind::Torque {
            return refuse(
                "the actuator drives wheel torques, but this body takes another input (a \
                 velocity plant such as `unicycle`); use a torque plant with wheels such as \
                 `differential_drive`",
            );
        }
        if body
            .wheel_speeds(
                0.0,
                &PlantState::default(),
                &[0.0; MAX_INTERNAL][..self.n_body],
            )
            .is_none()
        {
            return refuse(
                "this body reports no wheel speeds, which the actuator needs; use a plant with \
                 wheels such as `differential_drive`",
            );
        }
        if body.models_actuators() || !body.command_path().is_identity() {
            return refuse(
                "this body models its own actuators (a torque_limit, say); remove them and put \
                 them in [plant.actuator] (type = \"saturation\" is a torque limit)",
            );
        }
        let j = self.spec.actuator.rotor_inertia();
        if j != 0.0 {
            dyn_clone::clone_box(body)
                .add_rotor_inertia(j)
                .map_err(|e| e.within("body"))?;
        }
        Ok(())
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for Actuated {
    fn names(&self) -> &'static [&'static str] {
        self.names
    }

    /// The actuator's parameter for a `motor.` name, else the body's (both the written and
    /// the built body, which differ only by the rotor inertia).
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        let unknown = || unknown_parameter(name, self.names);
        if let Some(rest) = name.strip_prefix(ACTUATOR_PREFIX) {
            let u = self.spec.actuator.uncertain().ok_or_else(unknown)?;
            if !u.names().contains(&rest) {
                return Err(unknown());
            }
            // A known name's own refusal (a delay given in seconds, say) names the fix.
            return u
                .scale(rest, factor)
                .map_err(|e| ConfigError::at(name, e.message()));
        }
        let u = self.spec.body.uncertain().ok_or_else(unknown)?;
        u.scale(name, factor).map_err(|_| unknown())?;
        let built = self.body.uncertain().ok_or_else(unknown)?;
        built.scale(name, factor)
    }
}

wmr_core::register_plugin!(Plant,
"a torque plant with wheels (body) driven through an actuator on each wheel (actuator): DC motor, lag, saturation",
"actuated" => Actuated::new(
    Box::new(DifferentialDrive::default()),
    Box::new(crate::actuator::DcMotor::default()),
),
"actuated_saturation" => Actuated::new(
    Box::new(DifferentialDrive::default()),
    Box::new(Saturation { torque_limit: 2.0, motor: None, command: Default::default() }),
));
