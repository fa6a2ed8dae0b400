//! What a law is built for: the control period, what the plant's input means, and the
//! plant's nominal model.

use crate::error::{BuildError, PlantOffer};
use crate::input_kind::InputKind;
use crate::signal::{Mat2, Vec2};

/// The controller's model of a torque-driven plant: `nu' = E0 tau` (eqs 10, 11) built from the
/// NOMINAL parameters, and its inverse, which the dynamic laws of eqs 17-25 use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalModel {
    /// `E0`.
    pub e: Mat2,
    /// `E0^-1`.
    pub e_inv: Mat2,
    /// Nominal wheel radius `r` (m), which maps body velocity to wheel speed.
    pub wheel_radius: f64,
    /// Nominal half-track `b` (m): HALF the wheel separation.
    pub half_track: f64,
}

impl NominalModel {
    /// The model of the paper's robot type from its nominal parameters: `m` (kg), `I`
    /// (kg m^2), `r` (m), `b` (m). `E0 = (1/r) [[1/m, 1/m], [b/I, -b/I]]` (eq 11) and, in
    /// closed form, `E0^-1 = (r / 2b) [[b m, I], [b m, -I]]` (eq 17).
    pub fn differential_drive(mass: f64, inertia: f64, wheel_radius: f64, half_track: f64) -> Self {
        let (m, i, r, b) = (mass, inertia, wheel_radius, half_track);
        let k = r / (2.0 * b);
        Self {
            e: Mat2::new(1.0 / (r * m), 1.0 / (r * m), b / (r * i), -b / (r * i)),
            e_inv: Mat2::new(k * b * m, k * i, k * b * m, -k * i),
            wheel_radius,
            half_track,
        }
    }

    /// Wheel angular speeds `(omega_r, omega_l) = ((v + b w) / r, (v - b w) / r)` (rad/s) at
    /// body velocity `nu`.
    #[inline]
    pub fn wheel_speeds(&self, nu: &Vec2) -> Vec2 {
        let (r, b) = (self.wheel_radius, self.half_track);
        Vec2::new((nu[0] + b * nu[1]) / r, (nu[0] - b * nu[1]) / r)
    }
}

/// What a law's controller is built for, once, before it runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Control period `h` (s): the step of the controller's own forward-Euler state updates.
    pub control_period: f64,
    /// What the plant's input means.
    pub input: InputKind,
    /// The plant's nominal model `E0`, `E0^-1`, if it has one.
    pub nominal: Option<NominalModel>,
}

impl Setup {
    /// The nominal model of a torque plant, or the refusal a torque law `law` gives on any
    /// other plant.
    pub fn torque_model(&self, law: &'static str) -> Result<NominalModel, BuildError> {
        match (self.input, self.nominal) {
            (InputKind::Torque, Some(m)) => Ok(m),
            (input, _) => Err(BuildError::Plant {
                law,
                needs: InputKind::Torque,
                offers: match input {
                    InputKind::Velocity => PlantOffer::Velocity,
                    InputKind::Voltage => PlantOffer::Voltage,
                    InputKind::Torque => PlantOffer::TorqueWithoutModel,
                },
            }),
        }
    }

    /// Nothing, or the refusal a velocity-output law `law` gives on a torque plant.
    pub fn velocity_input(&self, law: &'static str) -> Result<(), BuildError> {
        match self.input {
            InputKind::Velocity => Ok(()),
            InputKind::Voltage => Err(BuildError::Plant {
                law,
                needs: InputKind::Velocity,
                offers: PlantOffer::Voltage,
            }),
            InputKind::Torque => Err(BuildError::Plant {
                law,
                needs: InputKind::Velocity,
                offers: if self.nominal.is_some() {
                    PlantOffer::TorqueWithModel
                } else {
                    PlantOffer::TorqueWithoutModel
                },
            }),
        }
    }
}
