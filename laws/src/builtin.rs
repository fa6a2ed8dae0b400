//! The plug-ins of the built-in laws of `wmr-controllers`, generated from its one list
//! ([`wmr_controllers::builtin_laws!`]): for each law, the typetag implementation of its
//! [`Law`] (unless it has its own configuration here, as the torque QP) and its catalog entry,
//! with the list's summary, examples and tunable ranges.

// The list's examples name the parameter types of wmr-controllers in this scope, and
// `TorqueQp`, the configuration of wmr-laws (which shadows the generic one).
use crate::{Law, TorqueQp};
use wmr_controllers::*;

/// One entry of the list: with `built`, the typetag implementation of `$kind` for
/// `Law<$params>` (building `$params`' own controller through [`wmr_controllers::Build`]);
/// then, for every entry, the catalog entry with its examples, each wrapped in [`Law`].
macro_rules! plugin {
    (built $kind:ident -> $controller:ident, $params:ty, $tag:literal, $summary:literal,
     $($examples:tt)*) => {
        #[typetag::serde(name = $tag)]
        impl wmr_core::$kind for Law<$params> {
            fn build(
                &self,
                setup: &wmr_core::Setup,
            ) -> Result<Box<dyn wmr_core::$controller>, wmr_core::ConfigError> {
                Ok(Box::new(wmr_controllers::Build::build(&self.0, setup)?))
            }
        }
        plugin!(own $kind -> $controller, $params, $tag, $summary, $($examples)*);
    };
    (own $kind:ident -> $controller:ident, $params:ty, $tag:literal, $summary:literal,
     $($name:literal => $example:expr $(; tune [$($tune:tt)*])?),+) => {
        wmr_core::register_plugin!($kind, $summary,
            $($name => Law($example) $(; tune [$($tune)*])?),+);
    };
}

/// Every entry of the list, through [`plugin!`].
macro_rules! plugins {
    (kinematic { $($k:tt)* } dynamic { $($d:tt)* }) => {
        plugins!(@kind KinematicLaw -> KinematicController; $($k)*);
        plugins!(@kind DynamicLaw -> DynamicController; $($d)*);
    };
    (@kind $kind:ident -> $controller:ident;
     $($tag:literal : $params:ty, $plugin:ident, c { $($c:tt)* }, $summary:literal,
       { $($examples:tt)* };)*) => {
        $(plugin!($plugin $kind -> $controller, $params, $tag, $summary, $($examples)*);)*
    };
}

wmr_controllers::builtin_laws!(plugins);
