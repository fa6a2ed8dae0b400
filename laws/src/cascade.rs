//! The fusion table of the built-in laws: any pair of a built-in kinematic law of
//! `wmr-controllers` and a built-in dynamic law runs as one monomorphized
//! [`Cascade`] (one indirect call per step instead of two, the command handed over in
//! registers). Pairs it does not know (plug-ins, `ltv_mpc`, the clarabel solver of
//! `torque_qp`) run as two trait objects, with the same results.

use crate::{Inner, Law, QpSolver, TorqueQp};
use std::any::Any;
use wmr_controllers::{
    Asmdc, Backstepping, Build, ComputedTorque, Exact, KinematicController, Passthrough,
    PurePursuit, Smdc, SuperTwisting,
};
use wmr_core::cascade::{fused, Fused, Fusion};
use wmr_core::{DynamicLaw, KinematicLaw, Setup};

/// The cascade of `kinematic` and `dynamic` if both are built-in laws whose plug-in builds the
/// parameters' own controller: exactly what building them apart gives, as one value.
pub fn fuse(
    kinematic: &dyn KinematicLaw,
    dynamic: &dyn DynamicLaw,
    setup: &Setup,
) -> Option<Fused> {
    let k: &dyn Any = kinematic;
    if let Some(Law(p)) = k.downcast_ref::<Law<Backstepping>>() {
        return with_kinematic(p, dynamic, setup);
    }
    if let Some(Law(p)) = k.downcast_ref::<Law<PurePursuit>>() {
        return with_kinematic(p, dynamic, setup);
    }
    None
}

/// The cascade of the kinematic law `k` (its parameters) and `dynamic`, if the latter is known.
fn with_kinematic<K>(k: &K, dynamic: &dyn DynamicLaw, setup: &Setup) -> Option<Fused>
where
    K: Build,
    K::Controller: KinematicController + 'static,
{
    let d: &dyn Any = dynamic;
    macro_rules! each {
        ($($p:ty),+) => {$(
            if let Some(Law(p)) = d.downcast_ref::<Law<$p>>() {
                return Some(fused(k, p, setup));
            }
        )+};
    }
    each!(Asmdc, Smdc, SuperTwisting, ComputedTorque, Passthrough);
    match d.downcast_ref::<Law<TorqueQp>>() {
        Some(Law(p)) if p.solver == QpSolver::Exact => Some(match p.law {
            Inner::Smdc(l) => fused(k, &p.with(l, Exact::Exact), setup),
            Inner::Asmdc(l) => fused(k, &p.with(l, Exact::Exact), setup),
        }),
        _ => None,
    }
}

wmr_core::inventory::submit! { Fusion { fuse } }
