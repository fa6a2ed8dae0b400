//! The fusion table of the built-in laws, generated from the list of `wmr-controllers`
//! ([`wmr_controllers::builtin_laws!`]): any pair of a built-in kinematic law and a built-in
//! dynamic law runs as one monomorphized [`Cascade`](wmr_controllers::Cascade) (one indirect
//! call per step instead of two, the command handed over in registers). Pairs it does not know
//! (plug-ins, `ltv_mpc`, the clarabel solver of `torque_qp`) run as two trait objects, with the
//! same results.

use crate::{Inner, Law, QpSolver, TorqueQp};
use std::any::Any;
use wmr_controllers::{Build, Exact, KinematicController};
use wmr_core::cascade::{fused, Fused, Fusion};
use wmr_core::{DynamicLaw, KinematicLaw, Setup};

/// The `if let` of one list entry: with `built`, `$law` downcast to `Law<$params>` makes
/// `$then` of the parameters return; an `own` entry has its own arm.
macro_rules! arm {
    (built $law:ident, $params:ty, $p:ident => $then:expr) => {
        if let Some(Law($p)) = $law.downcast_ref::<Law<$params>>() {
            return $then;
        }
    };
    (own $($rest:tt)*) => {};
}

/// [`fuse`] and [`with_kinematic`] over the list's entries.
macro_rules! fusion_table {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident, c $_kc:tt, $ks:literal, $_ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident, c $_dc:tt, $ds:literal, $_de:tt;)* }) => {
        /// The cascade of `kinematic` and `dynamic` if both are built-in laws whose plug-in
        /// builds the parameters' own controller: exactly what building them apart gives, as
        /// one value.
        pub fn fuse(
            kinematic: &dyn KinematicLaw,
            dynamic: &dyn DynamicLaw,
            setup: &Setup,
        ) -> Option<Fused> {
            let k: &dyn Any = kinematic;
            $(arm!($kplugin k, $kp, p => with_kinematic(p, dynamic, setup));)*
            None
        }

        /// The cascade of the kinematic law `k` (its parameters) and `dynamic`, if the latter
        /// is known.
        fn with_kinematic<K>(k: &K, dynamic: &dyn DynamicLaw, setup: &Setup) -> Option<Fused>
        where
            K: Build,
            K::Controller: KinematicController + 'static,
        {
            let d: &dyn Any = dynamic;
            $(arm!($dplugin d, $dp, p => Some(fused(k, p, setup)));)*
            // The torque QP's own configuration: fused with its exact solver only.
            match d.downcast_ref::<Law<TorqueQp>>() {
                Some(Law(p)) if p.solver == QpSolver::Exact => Some(match p.law {
                    Inner::Smdc(l) => fused(k, &p.with(l, Exact::Exact), setup),
                    Inner::Asmdc(l) => fused(k, &p.with(l, Exact::Exact), setup),
                }),
                _ => None,
            }
        }
    };
}

wmr_controllers::builtin_laws!(fusion_table);

wmr_core::inventory::submit! { Fusion { fuse } }
