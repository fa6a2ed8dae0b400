use crate::Friction;
use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative, positive, ConfigError, Field};
use wmr_core::plant::unknown_parameter;
use wmr_core::{
    NominalModel, Perturbation, Plant, PlantState, Pose, Schedule, UncertainParameters, Vec2,
};

/// The controller's model of the robot: constant nominal parameters, from which `E0` (eq 11)
/// and `E0^-1` (eq 17) are built.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalParameters {
    /// `m`, total mass (kg).
    pub mass: f64,
    /// `I`, moment of inertia about the vertical axis through the axle centre (kg m^2).
    pub inertia: f64,
    /// `r`, wheel radius (m).
    pub wheel_radius: f64,
    /// `b`, HALF the distance between the wheels (m).
    pub half_track: f64,
}

impl NominalParameters {
    /// The paper's robot (section 4): m = 4 kg, I = 3.75 kg m^2, r = 0.03 m, b = 0.15 m.
    pub const PAPER: Self = Self {
        mass: 4.0,
        inertia: 3.75,
        wheel_radius: 0.03,
        half_track: 0.15,
    };

    /// The controller's model `E0`, `E0^-1` (eqs 11, 17) built from these parameters.
    pub fn model(&self) -> NominalModel {
        NominalModel::differential_drive(
            self.mass,
            self.inertia,
            self.wheel_radius,
            self.half_track,
        )
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive(Field::key("mass"), self.mass, "the mass")?;
        positive(Field::key("inertia"), self.inertia, "the moment of inertia")?;
        positive(
            Field::key("wheel_radius"),
            self.wheel_radius,
            "the wheel radius",
        )?;
        positive(
            Field::key("half_track"),
            self.half_track,
            "the half wheel separation b",
        )?;
        Ok(())
    }
}

/// The robot's true parameters, each a [`Schedule`] (constant, step or ramp in time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActualParameters {
    /// The mass m (kg, eqs 10, 11).
    pub mass: Schedule,
    /// The moment of inertia I about the vertical axis (kg m^2, eqs 10, 11).
    pub inertia: Schedule,
    /// The wheel radius r (m).
    pub wheel_radius: Schedule,
    /// Half the distance between the wheels, b (m).
    pub half_track: Schedule,
}

impl ActualParameters {
    /// The paper's varied robot (section 4): m = 6 kg, I = 5 kg m^2 from t = 0, r and b as
    /// nominal (docs/model.md pins the variation to hold from the start).
    pub const PAPER: Self = Self {
        mass: Schedule::Constant(6.0),
        inertia: Schedule::Constant(5.0),
        wheel_radius: Schedule::Constant(0.03),
        half_track: Schedule::Constant(0.15),
    };

    fn validate(&self) -> Result<(), ConfigError> {
        for (name, s, what) in [
            (
                "mass",
                &self.mass,
                "the mass (its smallest scheduled value)",
            ),
            (
                "inertia",
                &self.inertia,
                "the moment of inertia (its smallest scheduled value)",
            ),
            (
                "wheel_radius",
                &self.wheel_radius,
                "the wheel radius (its smallest scheduled value)",
            ),
            (
                "half_track",
                &self.half_track,
                "the half wheel separation b (its smallest scheduled value)",
            ),
        ] {
            s.validate().map_err(|e| e.within(name))?;
            positive(Field::key(name), s.min(), what)?;
        }
        Ok(())
    }
}

impl From<NominalParameters> for ActualParameters {
    fn from(p: NominalParameters) -> Self {
        Self {
            mass: p.mass.into(),
            inertia: p.inertia.into(),
            wheel_radius: p.wheel_radius.into(),
            half_track: p.half_track.into(),
        }
    }
}

/// The differential-drive robot of docs/model.md:
///
/// ```text
/// x' = v cos(phi),  y' = v sin(phi),  phi' = w                       (eq 1)
/// nu' = E(t) (tau + tau_d) + delta,  E = (1/r) [[1/m, 1/m], [b/I, -b/I]]   (eqs 10, 11, 19)
/// ```
///
/// `E(t)` uses the ACTUAL parameters at `t`; the controller gets `E0` from the NOMINAL ones.
///
/// With `torque_limit`, the motors saturate whatever the law asks: the applied torque is
/// `clamp(u_i, -limit, limit) + tau_d` (the torque disturbance acts after the motor). The
/// trace records the law's `u` and the applied `clamp(u_i, -limit, limit)`.
///
/// With a wheel inertia `J` about each axle (`wheel_inertia`, plus what an actuator's rotor
/// adds, [`Plant::add_rotor_inertia`]), the general model's mass matrix (Sarkar, Yun, Kumar,
/// "Control of mechanical systems with rolling constraints", IJRR 13(1) 1994; Fierro, Lewis,
/// "Control of a nonholonomic mobile robot: backstepping kinematics into dynamics", JRS
/// 14(3) 1997) adds the wheels' kinetic energy `J (omega_r^2 + omega_l^2) / 2` with
/// `omega_{r,l} = (v +- b w) / r`:
///
/// ```text
/// v' = (tau_r + tau_l) / (r m + 2 J / r),  w' = b (tau_r - tau_l) / (r I + 2 J b^2 / r)
/// ```
///
/// With `J = 0` (the default) the formula above runs unchanged.
///
/// With `friction` ([`Friction`]: viscous and Coulomb on each axis), the force
/// `F_f(v)` and moment `M_f(w)` act against the motion:
///
/// ```text
/// (r m + 2 J / r) v' = tau_r + tau_l - r F_f(v),  (r I + 2 J b^2 / r) w' = b (tau_r - tau_l) - r M_f(w)
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DifferentialDrive {
    /// The parameters the laws are designed with (`E0` and `E0^-1`, eq 17).
    pub nominal: NominalParameters,
    /// The robot's true parameters, which the simulation integrates.
    pub actual: ActualParameters,
    /// Actuator saturation per wheel (N m), none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<f64>,
    /// `J`, the inertia of each wheel and its drive train about the axle (kg m^2), 0 by
    /// default (the paper's massless wheels).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub wheel_inertia: f64,
    /// Viscous and Coulomb friction on the body's axes, none by default (the paper's robot).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<Friction>,
}

/// Whether `x` is zero (the default left out of a written table).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for DifferentialDrive {
    /// The paper's scenario: nominal model and the varied plant of section 4.
    fn default() -> Self {
        Self {
            nominal: NominalParameters::PAPER,
            actual: ActualParameters::PAPER,
            torque_limit: None,
            wheel_inertia: 0.0,
            friction: None,
        }
    }
}

impl DifferentialDrive {
    /// A robot whose actual parameters equal the nominal ones.
    pub fn exact(nominal: NominalParameters) -> Self {
        Self {
            nominal,
            actual: nominal.into(),
            torque_limit: None,
            wheel_inertia: 0.0,
            friction: None,
        }
    }
}

#[typetag::serde(name = "differential_drive")]
impl Plant for DifferentialDrive {
    #[inline]
    fn derivative(
        &self,
        t: f64,
        x: &PlantState,
        _z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        _dz: &mut [f64],
    ) -> PlantState {
        let a = &self.actual;
        let (m, i, r, b) = (
            a.mass.at(t),
            a.inertia.at(t),
            a.wheel_radius.at(t),
            a.half_track.at(t),
        );
        let tau = u + d.torque;
        let (s, c) = x.pose.phi.sin_cos();
        let v = x.nu[0];
        let j = self.wheel_inertia;
        let nu = if let Some(f) = &self.friction {
            let (force, moment) = f.resist(v, x.nu[1]);
            Vec2::new(
                (tau[0] + tau[1] - r * force) / (r * m + 2.0 * j / r),
                (b * (tau[0] - tau[1]) - r * moment) / (r * i + 2.0 * j * b * b / r),
            )
        } else if j == 0.0 {
            Vec2::new((tau[0] + tau[1]) / (r * m), b * (tau[0] - tau[1]) / (r * i))
        } else {
            Vec2::new(
                (tau[0] + tau[1]) / (r * m + 2.0 * j / r),
                b * (tau[0] - tau[1]) / (r * i + 2.0 * j * b * b / r),
            )
        };
        PlantState {
            pose: Pose::new(v * c, v * s, x.nu[1]),
            nu: nu + d.accel,
        }
    }

    /// `((v + b w) / r, (v - b w) / r)` with the actual `r`, `b` at `t` (rolling without
    /// slip).
    fn wheel_speeds(&self, t: f64, x: &PlantState, _z: &[f64]) -> Option<Vec2> {
        let (r, b) = (self.actual.wheel_radius.at(t), self.actual.half_track.at(t));
        Some(Vec2::new(
            (x.nu[0] + b * x.nu[1]) / r,
            (x.nu[0] - b * x.nu[1]) / r,
        ))
    }

    fn add_rotor_inertia(&mut self, j: f64) -> Result<(), ConfigError> {
        non_negative(Field::key("rotor_inertia"), j, "the rotor inertia (kg m^2)")?;
        self.wheel_inertia += j;
        Ok(())
    }

    fn nominal_model(&self) -> Option<NominalModel> {
        Some(self.nominal.model())
    }

    /// The motors saturate at `torque_limit` per wheel, whatever the law asks.
    #[inline]
    fn actuate(&self, u: &Vec2) -> Vec2 {
        match self.torque_limit {
            None => *u,
            Some(l) => Vec2::new(u[0].clamp(-l, l), u[1].clamp(-l, l)),
        }
    }

    fn models_actuators(&self) -> bool {
        self.torque_limit.is_some()
    }

    fn validate(&self) -> Result<(), ConfigError> {
        self.nominal.validate().map_err(|e| e.within("nominal"))?;
        if let Some(l) = self.torque_limit {
            positive(
                Field::key("torque_limit"),
                l,
                "the actuator torque limit (N m)",
            )?;
        }
        non_negative(
            Field::key("wheel_inertia"),
            self.wheel_inertia,
            "the wheel inertia (kg m^2)",
        )?;
        if let Some(f) = &self.friction {
            f.validate().map_err(|e| e.within("friction"))?;
        }
        self.actual.validate().map_err(|e| e.within("actual"))
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for DifferentialDrive {
    /// The actual parameters', then the friction's ([`Friction::NAMES`]).
    fn names(&self) -> &'static [&'static str] {
        &[
            "mass",
            "inertia",
            "wheel_radius",
            "half_track",
            "viscous_v",
            "viscous_w",
            "coulomb_v",
            "coulomb_w",
        ]
    }

    /// Scales an actual parameter's schedule, or a friction coefficient (a robot without
    /// friction keeps none: a factor on zero is zero).
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        if !Friction::NAMES.contains(&name) {
            return self
                .actual
                .scale(name, factor)
                .map_err(|_| unknown_parameter(name, self.names()));
        }
        match &mut self.friction {
            Some(f) => f.scale(name, factor),
            None => Ok(()),
        }
    }
}

impl UncertainParameters for ActualParameters {
    fn names(&self) -> &'static [&'static str] {
        &["mass", "inertia", "wheel_radius", "half_track"]
    }

    /// Every value of the parameter's schedule times `factor` (its times unchanged).
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        let s = match name {
            "mass" => &mut self.mass,
            "inertia" => &mut self.inertia,
            "wheel_radius" => &mut self.wheel_radius,
            "half_track" => &mut self.half_track,
            _ => return Err(unknown_parameter(name, self.names())),
        };
        *s = s.scaled(factor);
        Ok(())
    }
}

wmr_core::register_plugin!(Plant,
    "differential-drive robot nu' = E(t) (tau + tau_d) + delta (eqs 1, 10, 11, 19), nominal and scheduled actual parameters",
    "differential_drive" => DifferentialDrive::default());

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use wmr_core::Mat2;

    #[test]
    fn inverse_times_matrix_is_identity() {
        for p in [
            NominalParameters::PAPER,
            NominalParameters {
                mass: 9.3,
                inertia: 1.1,
                wheel_radius: 0.07,
                half_track: 0.31,
            },
        ] {
            let m = p.model();
            assert_relative_eq!(m.e_inv * m.e, Mat2::identity(), epsilon = 1e-12);
            let inv = m.e.try_inverse().unwrap();
            assert_relative_eq!(inv, m.e_inv, epsilon = 1e-9);
        }
    }

    #[test]
    fn equal_torques_accelerate_straight() {
        let plant = DifferentialDrive::exact(NominalParameters::PAPER);
        let x = PlantState {
            pose: Pose::new(0.0, 0.0, 0.3),
            nu: Vec2::new(2.0, 0.0),
        };
        let d = plant.derivative(
            0.0,
            &x,
            &[],
            &Vec2::new(0.06, 0.06),
            &Perturbation::default(),
            &mut [],
        );
        // v' = 2 tau / (r m) = 0.12 / 0.12 = 1 m/s^2; no turning.
        assert_relative_eq!(d.nu[0], 1.0, epsilon = 1e-12);
        assert_eq!(d.nu[1], 0.0);
        assert_relative_eq!(d.pose.x, 2.0 * 0.3f64.cos(), epsilon = 1e-15);
        assert_relative_eq!(d.pose.y, 2.0 * 0.3f64.sin(), epsilon = 1e-15);
    }

    #[test]
    fn torque_disturbance_acts_like_torque_and_schedule_is_used() {
        let mut plant = DifferentialDrive::default();
        plant.actual.mass = Schedule::Step {
            before: 4.0,
            after: 8.0,
            at: 1.0,
        };
        let x = PlantState::default();
        let d = Perturbation {
            accel: Vec2::new(0.5, -0.5),
            torque: Vec2::new(0.03, 0.0),
        };
        let early = plant.derivative(0.5, &x, &[], &Vec2::new(0.03, 0.0), &d, &mut []);
        let late = plant.derivative(1.5, &x, &[], &Vec2::new(0.03, 0.0), &d, &mut []);
        assert_relative_eq!(early.nu[0], 0.06 / (0.03 * 4.0) + 0.5, epsilon = 1e-12);
        assert_relative_eq!(late.nu[0], 0.06 / (0.03 * 8.0) + 0.5, epsilon = 1e-12);
        assert_relative_eq!(
            early.nu[1],
            0.15 * 0.06 / (0.03 * 5.0) - 0.5,
            epsilon = 1e-12
        );
    }

    #[test]
    fn saturation_clamps_the_motor_torque_before_the_disturbance() {
        let plant = DifferentialDrive {
            torque_limit: Some(0.05),
            ..DifferentialDrive::exact(NominalParameters::PAPER)
        };
        let d = Perturbation {
            accel: Vec2::zeros(),
            torque: Vec2::new(0.01, 0.0),
        };
        let x = PlantState::default();
        let applied = plant.actuate(&Vec2::new(3.0, -0.02));
        assert_eq!(applied, Vec2::new(0.05, -0.02));
        let f = plant.derivative(0.0, &x, &[], &applied, &d, &mut []);
        // (0.05 + 0.01 + (-0.02)) / (r m) with r m = 0.12.
        assert_relative_eq!(f.nu[0], 0.04 / 0.12, epsilon = 1e-12);
        let mut bad = plant.clone();
        bad.torque_limit = Some(0.0);
        assert_eq!(bad.validate().unwrap_err().field(), "torque_limit");
    }

    #[test]
    fn wheel_inertia_adds_the_wheels_kinetic_energy() {
        // With J on each axle, the torques' power tau . omega is the rate of
        // (m v^2 + I w^2 + J (omega_r^2 + omega_l^2)) / 2, omega = ((v + b w)/r, (v - b w)/r).
        let mut plant = DifferentialDrive::default();
        let x = PlantState {
            pose: Pose::new(0.0, 0.0, 0.4),
            nu: Vec2::new(0.3, -0.7),
        };
        let (tau, none) = (Vec2::new(0.11, -0.04), Perturbation::default());
        let old = plant.derivative(0.0, &x, &[], &tau, &none, &mut []);
        plant.add_rotor_inertia(0.0).unwrap();
        assert_eq!(plant.derivative(0.0, &x, &[], &tau, &none, &mut []), old);
        let j = 2e-3;
        plant.add_rotor_inertia(j).unwrap();
        let f = plant.derivative(0.0, &x, &[], &tau, &none, &mut []);
        let (m, i, r, b) = (6.0, 5.0, 0.03, 0.15);
        let w = plant.wheel_speeds(0.0, &x, &[]).unwrap();
        assert_relative_eq!(w[0], (0.3 - b * 0.7) / r, epsilon = 1e-12);
        assert_relative_eq!(w[1], (0.3 + b * 0.7) / r, epsilon = 1e-12);
        let (dwr, dwl) = ((f.nu[0] + b * f.nu[1]) / r, (f.nu[0] - b * f.nu[1]) / r);
        let rate = m * x.nu[0] * f.nu[0] + i * x.nu[1] * f.nu[1] + j * (w[0] * dwr + w[1] * dwl);
        assert_relative_eq!(rate, tau.dot(&w), epsilon = 1e-12);
        assert!(
            f.nu[0].abs() < old.nu[0].abs(),
            "heavier wheels accelerate less"
        );
        assert_eq!(
            plant.add_rotor_inertia(-1.0).unwrap_err().field(),
            "rotor_inertia"
        );
    }

    #[test]
    fn friction_dissipates_its_power_and_scales_by_name() {
        // The torques' power tau . omega minus the friction's F_f v + M_f w is the rate of the
        // kinetic energy (m v^2 + I w^2 + J (omega_r^2 + omega_l^2)) / 2.
        let mut plant = DifferentialDrive {
            wheel_inertia: 1e-3,
            friction: Some(Friction {
                viscous_v: 0.4,
                viscous_w: 0.05,
                coulomb_v: 0.3,
                coulomb_w: 0.02,
                ..Friction::default()
            }),
            ..DifferentialDrive::default()
        };
        let x = PlantState {
            pose: Pose::new(0.0, 0.0, 0.0),
            nu: Vec2::new(0.02, -0.3),
        };
        let tau = Vec2::new(0.2, 0.05);
        let d = plant.derivative(0.0, &x, &[], &tau, &Perturbation::default(), &mut []);
        let (m, i, r, b, j) = (6.0, 5.0, 0.03, 0.15, 1e-3);
        let (v, w) = (0.02, -0.3);
        let friction_power = (0.4 * v + 0.3 * (v / 0.01f64).tanh()) * v
            + (0.05 * w + 0.02 * (w / 0.05f64).tanh()) * w;
        let om = plant.wheel_speeds(0.0, &x, &[]).unwrap();
        let (dwr, dwl) = ((d.nu[0] + b * d.nu[1]) / r, (d.nu[0] - b * d.nu[1]) / r);
        let rate = m * v * d.nu[0] + i * w * d.nu[1] + j * (om[0] * dwr + om[1] * dwl);
        assert_relative_eq!(rate, tau.dot(&om) - friction_power, epsilon = 1e-12);
        assert_eq!(plant.names().len(), 8);
        plant.scale("coulomb_v", 2.0).unwrap();
        assert_eq!(plant.friction.unwrap().coulomb_v, 0.6);
        plant.scale("mass", 0.5).unwrap();
        assert_eq!(plant.actual.mass.at(0.0), 3.0);
        let e = plant.scale("drag", 2.0).unwrap_err();
        assert!(e.message().contains("coulomb_w"), "{e}");
        plant.friction.as_mut().unwrap().coulomb_speed_w = 0.0;
        assert_eq!(
            plant.validate().unwrap_err().field(),
            "friction.coulomb_speed_w"
        );
    }

    #[test]
    fn non_physical_parameters_are_refused_by_name() {
        let mut p = DifferentialDrive::default();
        p.nominal.mass = -4.0;
        let e = p.validate().unwrap_err();
        assert_eq!(e.field(), "nominal.mass");
        assert!(e.message().contains("must be > 0"), "{e}");
        let mut p = DifferentialDrive::default();
        p.actual.inertia = Schedule::Ramp {
            from: 3.0,
            to: 0.0,
            start: 1.0,
            end: 2.0,
        };
        assert_eq!(p.validate().unwrap_err().field(), "actual.inertia");
    }
}
