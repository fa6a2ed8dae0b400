use serde::{Deserialize, Serialize};
use wmr_core::{InputKind, Level, Perturbation, Plant, PlantState, Pose, Vec2};

/// The kinematic unicycle of eq 1: the input is the body velocity `(v, w)`, applied exactly
/// and held over each control period. With it, a kinematic law is studied alone (perfect
/// velocity tracking, `nu = nu_c`). It takes no acceleration or torque disturbances.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unicycle {}

#[typetag::serde(name = "unicycle")]
impl Plant for Unicycle {
    #[inline]
    fn derivative(
        &self,
        _t: f64,
        x: &PlantState,
        _z: &[f64],
        _u: &Vec2,
        _d: &Perturbation,
        _dz: &mut [f64],
    ) -> PlantState {
        let (s, c) = x.pose.phi.sin_cos();
        PlantState {
            pose: Pose::new(x.nu[0] * c, x.nu[0] * s, x.nu[1]),
            nu: Vec2::zeros(),
        }
    }

    fn input_kind(&self) -> InputKind {
        InputKind::Velocity
    }

    fn hold(&self, x: &mut PlantState, u: &Vec2) {
        x.nu = *u;
    }

    fn disturbance_levels(&self) -> &'static [Level] {
        &[]
    }
}

wmr_core::register_plugin!(Plant,
    "kinematic unicycle q' = S(q) u (eq 1): the velocity input is applied exactly",
    "unicycle" => Unicycle {});
