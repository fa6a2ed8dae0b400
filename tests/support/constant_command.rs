//! A user's kinematic law, defined outside the workspace's crates: a constant velocity
//! command (zero derivative). Shared by the test binaries that need an open-loop command.

use serde::{Deserialize, Serialize};
use wmr::{
    Channels, ConfigError, KinematicController, KinematicInput, KinematicLaw, KinematicOutput,
    Setup, Vec2, VelocityCommand,
};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConstantCommand {
    pub v: f64,
    pub w: f64,
}

/// The running law: the command it repeats.
struct Repeat(VelocityCommand);

impl KinematicController for Repeat {
    fn command(&mut self, _input: &KinematicInput) -> KinematicOutput {
        KinematicOutput {
            command: self.0,
            channels: Channels::NONE,
        }
    }
}

#[typetag::serde(name = "constant_command")]
impl KinematicLaw for ConstantCommand {
    fn build(&self, _setup: &Setup) -> Result<Box<dyn KinematicController>, ConfigError> {
        Ok(Box::new(Repeat(VelocityCommand {
            nu_c: Vec2::new(self.v, self.w),
            nu_c_dot: Vec2::zeros(),
        })))
    }
}
