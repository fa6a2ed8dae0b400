//! The differential drive whose wheels slip: wheel speeds and the body's lateral velocity are
//! states, the ground acts through the traction model at each wheel (docs/model.md, "Wheel
//! slip").

use crate::chassis;
use crate::traction::{dissipation, Traction, GRAVITY};
use crate::{ActualParameters, NominalParameters};
use serde::{Deserialize, Serialize};
use wmr_core::error::ConfigError;
use wmr_core::{NominalModel, Perturbation, Plant, PlantState, UncertainParameters, Vec2};

/// A differential-drive robot with wheel inertia and wheel-ground slip:
///
/// ```text
/// x' = v cos(phi) - v_y sin(phi),  y' = v sin(phi) + v_y cos(phi),  phi' = w
/// m (v' - w v_y) = F_rx + F_lx,    m (v_y' + w v) = F_ry + F_ly,    I w' = b (F_rx - F_lx)
/// J omega_i' = tau_i - r F_ix                                         (i = r, l)
/// F_i = traction(V_s,i, m g / 2),  V_s,r = (v + b w - r omega_r, v_y),  V_s,l = (v - b w - r omega_l, v_y)
/// ```
///
/// `nu = (v, w)` stays the body's forward and yaw rates at the axle centre (the centre of
/// mass); the lateral velocity `v_y`, zero for the no-slip robot, is an internal state beside
/// the wheel speeds `omega_r, omega_l`. The acceleration disturbance adds to `nu'`, the torque
/// disturbance to the wheel torques. As the slip stiffnesses grow and `J` shrinks this tends
/// to [`DifferentialDrive`](crate::DifferentialDrive) with the same actual parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlipDrive {
    /// The parameters the laws are designed with (`E0`, eq 11, as for the no-slip robot).
    pub nominal: NominalParameters,
    /// The robot's true mass, inertia, wheel radius and half track.
    pub actual: ActualParameters,
    /// `J`, each wheel's inertia about its axle (kg m^2), with any drive train on it.
    pub wheel_inertia: f64,
    /// The wheel-floor contact.
    pub traction: Traction,
}

impl Default for SlipDrive {
    /// The paper's robot (nominal and varied actual parameters of section 4) on rubber wheels
    /// of 0.1 kg (`J = m_w r^2 / 2 = 4.5e-5 kg m^2`) on a dry floor.
    fn default() -> Self {
        Self {
            nominal: NominalParameters::PAPER,
            actual: ActualParameters::PAPER,
            wheel_inertia: 4.5e-5,
            traction: Traction::RUBBER_ON_FLOOR,
        }
    }
}

/// The quantities of one evaluation: slip velocities and forces at both wheels.
struct Contact {
    slip: [Vec2; 2],
    force: [Vec2; 2],
}

impl SlipDrive {
    /// The slip velocities and traction forces at the right and left wheels at `t`.
    #[inline]
    fn contact(&self, t: f64, x: &PlantState, z: &[f64]) -> Contact {
        let a = &self.actual;
        let (r, b) = (a.wheel_radius.at(t), a.half_track.at(t));
        let normal = 0.5 * a.mass.at(t) * GRAVITY;
        let (v, w, v_y) = (x.nu[0], x.nu[1], z[2]);
        let slip = [
            Vec2::new(v + b * w - r * z[0], v_y),
            Vec2::new(v - b * w - r * z[1], v_y),
        ];
        let force = [
            self.traction.force(slip[0], normal),
            self.traction.force(slip[1], normal),
        ];
        Contact { slip, force }
    }
}

#[typetag::serde(name = "slip_drive")]
impl Plant for SlipDrive {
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
        let a = &self.actual;
        let (m, i, r, b) = (
            a.mass.at(t),
            a.inertia.at(t),
            a.wheel_radius.at(t),
            a.half_track.at(t),
        );
        let Contact {
            force: [fr, fl], ..
        } = self.contact(t, x, z);
        chassis::drive(u, d, [fr[0], fl[0]], r, self.wheel_inertia, dz);
        let total = (fr + fl, b * (fr[0] - fl[0]));
        chassis::motion(x, z, total, (m, i), d, dz)
    }

    fn internal_names(&self) -> Vec<&'static str> {
        chassis::INTERNAL.to_vec()
    }

    /// Rolling without slip: `r omega = v +- b w`, no lateral velocity.
    fn initial_internal(&self, x: &PlantState, z: &mut [f64]) {
        chassis::rolling(&self.actual, x, z);
    }

    fn wheel_speeds(&self, _t: f64, _x: &PlantState, z: &[f64]) -> Option<Vec2> {
        Some(Vec2::new(z[0], z[1]))
    }

    /// `J += j`: the drive train turns with the wheel.
    fn add_rotor_inertia(&mut self, j: f64) -> Result<(), ConfigError> {
        chassis::add_inertia(&mut self.wheel_inertia, j)
    }

    fn output_names(&self) -> Vec<&'static str> {
        vec![
            "slip_r",
            "slip_l",
            "traction_r",
            "traction_l",
            "lateral_force_r",
            "lateral_force_l",
            "slip_power",
        ]
    }

    /// Longitudinal slip velocities `V_sx` (m/s), longitudinal and lateral traction forces
    /// (N) per wheel, and the power the slip dissipates (W).
    fn outputs(&self, t: f64, x: &PlantState, z: &[f64], _u: &Vec2, out: &mut [f64]) {
        let Contact { slip, force } = self.contact(t, x, z);
        out[..7].copy_from_slice(&[
            slip[0][0],
            slip[1][0],
            force[0][0],
            force[1][0],
            force[0][1],
            force[1][1],
            dissipation(force[0], slip[0]) + dissipation(force[1], slip[1]),
        ]);
    }

    fn nominal_model(&self) -> Option<NominalModel> {
        Some(self.nominal.model())
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let wheel = (
            "wheel_inertia",
            self.wheel_inertia,
            "the wheel inertia (kg m^2)",
        );
        chassis::validate(&self.nominal, &self.actual, wheel, &self.traction)
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for SlipDrive {
    fn names(&self) -> &'static [&'static str] {
        &[
            "mass",
            "inertia",
            "wheel_radius",
            "half_track",
            "wheel_inertia",
            "slip_stiffness",
            "lateral_stiffness",
            "friction",
        ]
    }

    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "wheel_inertia" => self.wheel_inertia *= factor,
            _ => {
                let known = self.names();
                return chassis::scale(&mut self.actual, &mut self.traction, (name, factor), known);
            }
        }
        Ok(())
    }
}

wmr_core::register_plugin!(Plant,
    "differential drive with wheel inertia and slip: per-wheel traction, linear in the slip velocity, saturated at mu N",
    "slip_drive" => SlipDrive::default());
