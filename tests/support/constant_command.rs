//! A user's kinematic law, defined outside the workspace's crates: a constant velocity
//! command (zero derivative). Shared by the test binaries that need an open-loop command.

use serde::{Deserialize, Serialize};
use wmr::{KinematicInput, KinematicLaw, KinematicOutput, Vec2, VelocityCommand};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConstantCommand {
    pub v: f64,
    pub w: f64,
}

#[typetag::serde(name = "constant_command")]
impl KinematicLaw for ConstantCommand {
    fn command(&mut self, _input: &KinematicInput) -> KinematicOutput {
        KinematicOutput {
            command: VelocityCommand {
                nu_c: Vec2::new(self.v, self.w),
                nu_c_dot: Vec2::zeros(),
            },
            ..Default::default()
        }
    }
}
