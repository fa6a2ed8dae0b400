//! A scenario's two laws built as one running [`CascadeController`]: fused into one
//! monomorphized [`Cascade`] when a registered [`Fusion`] knows both laws' types (one indirect
//! call per step, nothing between the two laws through memory), paired as two trait objects
//! otherwise (any two plug-ins). Both run the same controllers, so the results are the same
//! bit for bit; only the speed differs.

use crate::dynamic::DynamicLaw;
use crate::error::ConfigError;
use crate::kinematic::KinematicLaw;
use wmr_controllers::{Build, DynamicController, KinematicController, Setup};
pub use wmr_controllers::{Cascade, CascadeController, CascadeOutput};

/// Two laws' controllers, each behind its own trait object: what any pair of plug-ins builds.
pub type BoxedPair = Cascade<Box<dyn KinematicController>, Box<dyn DynamicController>>;

/// What a [`Fusion`] builds when it knows both laws: the cascade, or the error of a refused
/// parameter (within `kinematic` or `dynamic`).
pub type Fused = Result<Box<dyn CascadeController>, ConfigError>;

/// A crate's table of law pairs it can build as one monomorphized [`Cascade`]: `fuse` returns
/// `None` for a pair it does not know (it downcasts the laws through [`std::any::Any`]), and
/// otherwise exactly what building the two laws apart would give, in one value. Registered
/// with `inventory::submit!`; `wmr-laws` registers the pairs of its built-in laws.
pub struct Fusion {
    /// The fused cascade of the pair, or `None` when this crate does not know it.
    pub fuse: fn(&dyn KinematicLaw, &dyn DynamicLaw, &Setup) -> Option<Fused>,
}

inventory::collect!(Fusion);

/// Builds both laws' controllers as one cascade in its initial state: fused if a registered
/// [`Fusion`] knows the pair, a [`BoxedPair`] otherwise. The error names the field within
/// `kinematic` or `dynamic`.
pub fn build(kinematic: &dyn KinematicLaw, dynamic: &dyn DynamicLaw, setup: &Setup) -> Fused {
    for f in inventory::iter::<Fusion> {
        if let Some(fused) = (f.fuse)(kinematic, dynamic, setup) {
            return fused;
        }
    }
    Ok(Box::new(pair(kinematic, dynamic, setup)?))
}

/// Builds both laws' controllers apart, each behind its own trait object.
pub fn pair(
    kinematic: &dyn KinematicLaw,
    dynamic: &dyn DynamicLaw,
    setup: &Setup,
) -> Result<BoxedPair, ConfigError> {
    Ok(Cascade {
        kinematic: kinematic.build(setup).map_err(|e| e.within(KINEMATIC))?,
        dynamic: dynamic.build(setup).map_err(|e| e.within(DYNAMIC))?,
    })
}

/// Builds two laws' parameters of known types as one monomorphized cascade behind one trait
/// object, each error within its section as [`pair`] names it: what a [`Fusion`] returns for a
/// pair it knows.
pub fn fused<K, D>(kinematic: &K, dynamic: &D, setup: &Setup) -> Fused
where
    K: Build,
    D: Build,
    K::Controller: KinematicController + 'static,
    D::Controller: DynamicController + 'static,
{
    Ok(Box::new(Cascade {
        kinematic: kinematic
            .build(setup)
            .map_err(|e| ConfigError::from(e).within(KINEMATIC))?,
        dynamic: dynamic
            .build(setup)
            .map_err(|e| ConfigError::from(e).within(DYNAMIC))?,
    }))
}

/// The sections a cascade's errors are named within.
const KINEMATIC: &str = "kinematic";
const DYNAMIC: &str = "dynamic";
