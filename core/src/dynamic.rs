//! Dynamic laws as plug-ins: the configuration in a scenario file's `[dynamic]` section,
//! which builds the running [`DynamicController`] for a setup.

use crate::error::ConfigError;
use dyn_clone::DynClone;
use std::any::Any;
use std::fmt::Debug;
pub use wmr_controllers::{DynamicController, DynamicInput, DynamicOutput, Setup};

/// A dynamic (inner-loop) law's configuration: plain, serializable, validated data, named in
/// scenario files by its `type` tag. Its one method builds the controller that runs it: the
/// controller owns every runtime state, so the configuration never changes and runs repeat.
///
/// A complete plug-in, everything an author writes (the README shows the same code; in your
/// crate the paths start with `wmr::`, the facade, as here):
///
/// ```
/// # extern crate wmr_core as wmr;
/// use serde::{Deserialize, Serialize};
/// use wmr::error::{positive, ConfigError, Field};
/// use wmr::{Channels, DynamicController, DynamicInput, DynamicLaw, DynamicOutput, Mat2, Setup};
///
/// /// tau = E0^-1 (nu_c' + kp e_c): computed torque without integral action.
/// #[derive(Clone, Debug, Serialize, Deserialize)]
/// pub struct Proportional { pub kp: f64 }
///
/// struct Running { kp: f64, e0_inv: Mat2 }
///
/// impl DynamicController for Running {
///     fn control(&mut self, x: &DynamicInput) -> DynamicOutput {
///         let e_c = x.command.nu_c - x.nu;
///         let u = self.e0_inv * (x.command.nu_c_dot + e_c * self.kp);
///         DynamicOutput { u, channels: Channels::new(&["ec1", "ec2"], [e_c[0], e_c[1]]) }
///     }
/// }
///
/// #[typetag::serde(name = "proportional")]
/// impl DynamicLaw for Proportional {
///     fn build(&self, setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
///         let kp = positive(Field::key("kp"), self.kp, "the gain kp")?;
///         let e0_inv = setup.torque_model("proportional")?.e_inv;
///         Ok(Box::new(Running { kp, e0_inv }))
///     }
/// }
/// wmr::register_plugin!(DynamicLaw, "tau = E0^-1 (nu_c' + kp e_c)", "proportional" => Proportional { kp: 20.0 }; tune ["kp": log(1.0, 100.0)]);
///
/// // A refused value names its field; a torque law refuses a velocity plant.
/// let torque = wmr::Setup {
///     control_period: 1e-3,
///     input: wmr::InputKind::Torque,
///     nominal: Some(wmr::NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15)),
/// };
/// let e = Proportional { kp: -1.0 }.build(&torque).err().unwrap();
/// assert_eq!(e.field(), "kp");
/// let velocity = wmr::Setup { input: wmr::InputKind::Velocity, nominal: None, ..torque };
/// assert!(Proportional { kp: 20.0 }.build(&velocity).is_err());
/// assert!(Proportional { kp: 20.0 }.build(&torque).is_ok());
/// ```
#[typetag::serde(tag = "type")]
pub trait DynamicLaw: Any + DynClone + Debug + Send + Sync {
    /// Checks every parameter (the error names the field) and that the law can drive the
    /// setup's plant, precomputes, and returns the controller in its initial state.
    fn build(&self, setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError>;
}

dyn_clone::clone_trait_object!(DynamicLaw);
