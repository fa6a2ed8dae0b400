//! The catalog of plug-ins, for `wmr list`: every registered type with a summary and its
//! parameters with their defaults.
//!
//! typetag makes a type loadable from a file; [`register_plugin!`](crate::register_plugin)
//! also lists it here. Both registrations live in the plug-in's crate; a program sees them
//! only if it links that crate (reference it, e.g. `use my_laws as _;`).

use serde::Serialize;

/// Which trait a plug-in implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    Plant,
    Reference,
    KinematicLaw,
    DynamicLaw,
    Disturbance,
}

impl Kind {
    /// The scenario-file section where plug-ins of this kind go.
    pub fn section(self) -> &'static str {
        match self {
            Kind::Plant => "plant",
            Kind::Reference => "reference",
            Kind::KinematicLaw => "kinematic",
            Kind::DynamicLaw => "dynamic",
            Kind::Disturbance => "disturbances",
        }
    }
}

/// One registered plug-in.
pub struct PluginInfo {
    pub kind: Kind,
    /// One line: what it is, with the paper's equation numbers where it has them.
    pub summary: &'static str,
    /// Its default instance, serialized with its `type` tag.
    pub example: fn() -> toml::Table,
}

impl PluginInfo {
    /// The `type` tag that names it in scenario files.
    pub fn tag(&self) -> String {
        (self.example)()
            .get("type")
            .and_then(|v| v.as_str())
            .unwrap_or("?")
            .to_string()
    }
}

inventory::collect!(PluginInfo);

/// Every registered plug-in, sorted by kind and tag.
pub fn plugins() -> Vec<&'static PluginInfo> {
    let mut v: Vec<_> = inventory::iter::<PluginInfo>.into_iter().collect();
    v.sort_by_key(|p| (p.kind, p.tag()));
    v
}

/// Serializes a default plug-in instance (behind its trait object) to a TOML table.
pub fn example_table<T: Serialize + ?Sized>(value: &T) -> toml::Table {
    toml::Table::try_from(value).expect("a plug-in's default instance serializes to a TOML table")
}

/// Lists a plug-in type in the catalog: `register_plugin!(DynamicLaw, Asmdc, "summary")`.
/// The type must implement `Default` (its defaults are what `wmr list` shows) and be
/// registered with typetag under the trait named.
#[macro_export]
macro_rules! register_plugin {
    ($kind:ident, $ty:ty, $summary:expr) => {
        const _: () = {
            fn example() -> $crate::toml::Table {
                let boxed: Box<dyn $crate::$kind> = Box::new(<$ty as ::core::default::Default>::default());
                $crate::catalog::example_table(&boxed)
            }
            $crate::inventory::submit! {
                $crate::catalog::PluginInfo { kind: $crate::catalog::Kind::$kind, summary: $summary, example }
            }
        };
    };
}
