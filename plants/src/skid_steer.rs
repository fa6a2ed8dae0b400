//! The four-wheel skid-steer robot: one torque per side, every wheel skidding on the floor by
//! the traction model, so that it turns about instantaneous centres of rotation (ICRs) outside
//! its wheel tracks (docs/model.md, "Skid steering").

use crate::chassis;
use crate::traction::{dissipation, Traction, GRAVITY};
use crate::{ActualParameters, NominalParameters};
use serde::{Deserialize, Serialize};
use wmr_core::error::{positive, ConfigError, Field};
use wmr_core::{NominalModel, Perturbation, Plant, PlantState, UncertainParameters, Vec2};

/// Below this yaw rate (rad/s) the robot is not turning: its ICRs are at infinity and the ICR
/// outputs read 0.
const NOT_TURNING: f64 = 1e-6;

/// A four-wheel skid-steer robot (Kozlowski & Pazderski 2004): centre of mass at the
/// geometric centre, wheels at `(+-a, +-c)` in the body frame (`x` forward, `y` left), the two
/// wheels of a side geared together and driven by one torque. The body and the sides are
/// rigid bodies; each wheel `i` at `(x_i, y_i)` slips at
/// `V_s,i = (v - w y_i - r omega_side, v_y + w x_i)` and the floor pushes it with the traction
/// force `F_i` of [`Traction`], with the normal load `m g / 4`:
///
/// ```text
/// m (v' - w v_y) = sum F_ix,   m (v_y' + w v) = sum F_iy,   I w' = sum (x_i F_iy - y_i F_ix)
/// J_s omega_R' = tau_R - r (F_FR,x + F_RR,x),   J_s omega_L' = tau_L - r (F_FL,x + F_RL,x)
/// ```
///
/// Turning makes every wheel skid sideways, so the lateral forces resist the turn; the ICRs
/// of the treads lie outside the tracks (Mandow et al. 2007) and, spinning in place in the
/// linear range, at `y = +- c (1 + (C_y / C_x) (a / c)^2)`. `nu = (v, w)` is the body's
/// forward and yaw rates at its centre; the lateral velocity `v_y` and the side speeds
/// `omega_R, omega_L` are internal states. The controller's `E0` is the differential drive's
/// with the nominal `m, I, r` and the half track `c`, the lever arm of the traction forces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkidSteer {
    /// The parameters the laws are designed with; `half_track` is the effective `b = c`.
    pub nominal: NominalParameters,
    /// The robot's true mass, inertia, wheel radius and half track `c` (m).
    pub actual: ActualParameters,
    /// `a`, half the distance between the front and rear axles (m).
    pub half_wheelbase: f64,
    /// `J_s`, the inertia of one side's drive train (both wheels, gearing) about the axles
    /// (kg m^2).
    pub side_inertia: f64,
    /// The wheel-floor contact, the same at all four wheels.
    pub traction: Traction,
}

impl Default for SkidSteer {
    /// A skid-steer of the paper's robot's size: [`SkidSteer::NOMINAL`], a = 0.1 m, two 0.1 kg
    /// wheels per side (`J_s = 9e-5 kg m^2`), rubber on a dry floor; actual parameters as
    /// nominal.
    fn default() -> Self {
        Self {
            nominal: Self::NOMINAL,
            actual: Self::NOMINAL.into(),
            half_wheelbase: 0.1,
            side_inertia: 9e-5,
            traction: Traction::RUBBER_ON_FLOOR,
        }
    }
}

impl SkidSteer {
    /// A 4 kg body of 0.3 m by 0.36 m, `I = m (L^2 + W^2) / 12 = 0.1 kg m^2`, on wheels of
    /// r = 0.03 m at c = 0.15 m either side of the centre.
    pub const NOMINAL: NominalParameters = NominalParameters {
        mass: 4.0,
        inertia: 0.1,
        wheel_radius: 0.03,
        half_track: 0.15,
    };
}

/// The wheels' positions `(x_i / a, y_i / c)` and sides (0 right, 1 left): front right, rear
/// right, front left, rear left.
const WHEELS: [(f64, f64, usize); 4] = [
    (1.0, -1.0, 0),
    (-1.0, -1.0, 0),
    (1.0, 1.0, 1),
    (-1.0, 1.0, 1),
];

/// The quantities of one evaluation at the four wheels, in the order of [`WHEELS`].
struct Contact {
    slip: [Vec2; 4],
    force: [Vec2; 4],
}

impl SkidSteer {
    /// The slip velocities and traction forces at the four wheels at `t`.
    #[inline]
    fn contact(&self, t: f64, x: &PlantState, z: &[f64]) -> Contact {
        let act = &self.actual;
        let (r, c, a) = (
            act.wheel_radius.at(t),
            act.half_track.at(t),
            self.half_wheelbase,
        );
        let normal = 0.25 * act.mass.at(t) * GRAVITY;
        let (v, w, v_y) = (x.nu[0], x.nu[1], z[2]);
        let mut out = Contact {
            slip: [Vec2::zeros(); 4],
            force: [Vec2::zeros(); 4],
        };
        for (k, &(xi, yi, side)) in WHEELS.iter().enumerate() {
            out.slip[k] = Vec2::new(v - w * c * yi - r * z[side], v_y + w * a * xi);
            out.force[k] = self.traction.force(out.slip[k], normal);
        }
        out
    }
}

#[typetag::serde(name = "skid_steer")]
impl Plant for SkidSteer {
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
        let act = &self.actual;
        let (m, i, r, c, a) = (
            act.mass.at(t),
            act.inertia.at(t),
            act.wheel_radius.at(t),
            act.half_track.at(t),
            self.half_wheelbase,
        );
        let f = self.contact(t, x, z).force;
        let (mut force, mut moment, mut rim) = (Vec2::zeros(), 0.0, [0.0; 2]);
        for (k, &(xi, yi, s)) in WHEELS.iter().enumerate() {
            force += f[k];
            moment += a * xi * f[k][1] - c * yi * f[k][0];
            rim[s] += f[k][0];
        }
        chassis::drive(u, d, rim, r, self.side_inertia, dz);
        chassis::motion(x, z, (force, moment), (m, i), d, dz)
    }

    fn internal_names(&self) -> Vec<&'static str> {
        chassis::INTERNAL.to_vec()
    }

    /// The side speeds of a robot moving as a differential drive of half track `c`
    /// (`r omega = v +- c w`), no lateral velocity.
    fn initial_internal(&self, x: &PlantState, z: &mut [f64]) {
        chassis::rolling(&self.actual, x, z);
    }

    fn wheel_speeds(&self, _t: f64, _x: &PlantState, z: &[f64]) -> Option<Vec2> {
        Some(Vec2::new(z[0], z[1]))
    }

    /// `J_s += j`: one motor drives each side.
    fn add_rotor_inertia(&mut self, j: f64) -> Result<(), ConfigError> {
        chassis::add_inertia(&mut self.side_inertia, j)
    }

    fn output_names(&self) -> Vec<&'static str> {
        vec![
            "skid_front",
            "skid_rear",
            "x_icr",
            "y_icr",
            "y_icr_r",
            "y_icr_l",
            "slip_power",
        ]
    }

    /// The lateral slip velocities of the front and rear wheels (m/s); the ICR of the body
    /// `(x_icr, y_icr) = (-v_y / w, v / w)` and the `y` of the right and left treads' ICRs,
    /// `(v - r omega) / w` (m, body frame; 0 while `|w| < 1e-6 rad/s`); the power the
    /// slip dissipates (W).
    fn outputs(&self, t: f64, x: &PlantState, z: &[f64], _u: &Vec2, out: &mut [f64]) {
        let Contact { slip, force } = self.contact(t, x, z);
        let (v, w, v_y) = (x.nu[0], x.nu[1], z[2]);
        let r = self.actual.wheel_radius.at(t);
        let icr = |y: f64| if w.abs() < NOT_TURNING { 0.0 } else { y / w };
        let power = (0..4).map(|k| dissipation(force[k], slip[k])).sum();
        out[..7].copy_from_slice(&[
            slip[0][1],
            slip[1][1],
            icr(-v_y),
            icr(v),
            icr(v - r * z[0]),
            icr(v - r * z[1]),
            power,
        ]);
    }

    fn nominal_model(&self) -> Option<NominalModel> {
        Some(self.nominal.model())
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive(
            Field::key("half_wheelbase"),
            self.half_wheelbase,
            "half the distance between the axles a (m)",
        )?;
        let side = (
            "side_inertia",
            self.side_inertia,
            "the inertia of one side's drive train (kg m^2)",
        );
        chassis::validate(&self.nominal, &self.actual, side, &self.traction)
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for SkidSteer {
    fn names(&self) -> &'static [&'static str] {
        &[
            "mass",
            "inertia",
            "wheel_radius",
            "half_track",
            "half_wheelbase",
            "side_inertia",
            "slip_stiffness",
            "lateral_stiffness",
            "friction",
        ]
    }

    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        match name {
            "half_wheelbase" => self.half_wheelbase *= factor,
            "side_inertia" => self.side_inertia *= factor,
            _ => {
                let known = self.names();
                return chassis::scale(&mut self.actual, &mut self.traction, (name, factor), known);
            }
        }
        Ok(())
    }
}

wmr_core::register_plugin!(Plant,
    "four-wheel skid-steer robot, one torque per side, every wheel skidding by the traction model (ICRs outside the tracks)",
    "skid_steer" => SkidSteer::default());
