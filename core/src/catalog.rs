//! The catalog of plug-ins, for `wmr list`, the compare study and checks: every registered
//! type with its kind, a summary and named examples (the first is its default).
//!
//! typetag makes a type loadable from a file; [`register_plugin!`](crate::register_plugin),
//! at the foot of the plug-in's own file, also lists it here. A program sees both only if it
//! links the crate (reference it, e.g. `use my_laws as _;`).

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

/// One named example of a plug-in: its configuration with its `type` tag.
#[derive(Clone, Debug, PartialEq)]
pub struct Example {
    /// A short name (`smdc`, `smdc_atan`): the compare study's row label.
    pub name: &'static str,
    /// The configuration as a TOML table, `type` included.
    pub table: toml::Table,
    /// The fields a search may tune, with their bounds (empty: not tunable; `compare --tuned`
    /// skips it with a note).
    pub tunable: Vec<crate::tunable::Range>,
}

/// One registered plug-in.
pub struct PluginInfo {
    pub kind: Kind,
    /// One line: what it is, with the paper's equation numbers where it has them.
    pub summary: &'static str,
    /// Its examples, the default first.
    pub examples: fn() -> Vec<Example>,
    /// Reads a table of a scenario file (its `type` tag aside) as this type: `None` if it
    /// loads, else the refused field with its place (see [`crate::locate`]). Used only after
    /// a parse has failed, to name the line and the field.
    pub locate: fn(&toml::Spanned<toml::de::DeValue<'_>>) -> Option<crate::locate::Located>,
}

impl PluginInfo {
    /// The `type` tag that names it in scenario files.
    pub fn tag(&self) -> String {
        (self.examples)()
            .first()
            .and_then(|e| {
                e.table
                    .get("type")
                    .and_then(|v| v.as_str())
                    .map(str::to_string)
            })
            .unwrap_or_default()
    }
}

use crate::error::ConfigError;

inventory::collect!(PluginInfo);

/// Every registered plug-in, sorted by kind and tag.
pub fn plugins() -> Vec<&'static PluginInfo> {
    let mut v: Vec<_> = inventory::iter::<PluginInfo>.into_iter().collect();
    v.sort_by_key(|p| (p.kind, p.tag()));
    v
}

/// Every registered plug-in of one kind, sorted by tag.
pub fn of_kind(kind: Kind) -> Vec<&'static PluginInfo> {
    plugins().into_iter().filter(|p| p.kind == kind).collect()
}

/// Every example of every plug-in of `kind`, by example name, loaded as `T` (a
/// `Box<dyn DynamicLaw>`, say): the laws a study or a bench iterates over. The error names an
/// example that does not load back (a broken registration).
pub fn examples<T: serde::de::DeserializeOwned>(
    kind: Kind,
) -> Result<Vec<(&'static str, T)>, ConfigError> {
    let mut out = Vec::new();
    for p in of_kind(kind) {
        for e in (p.examples)() {
            let value = toml::Value::Table(e.table).try_into().map_err(|err| {
                ConfigError::whole(format!(
                    "the catalog's example `{}` does not load: {err}",
                    e.name
                ))
            })?;
            out.push((e.name, value));
        }
    }
    Ok(out)
}

/// Serializes an example (behind its trait object, so with its `type` tag) to a TOML table.
pub fn example_table<T: serde::Serialize + ?Sized>(value: &T) -> toml::Table {
    toml::Table::try_from(value).expect("a plug-in's example serializes to a TOML table")
}

/// Lists a plug-in type in the catalog, at the foot of the file that implements it:
///
/// ```
/// # use serde::{Deserialize, Serialize};
/// # use wmr_core::{ConfigError, DynamicController, DynamicLaw, Setup};
/// # #[derive(Clone, Debug, Serialize, Deserialize)]
/// # struct Proportional { kp: f64 }
/// # #[typetag::serde(name = "proportional")]
/// # impl DynamicLaw for Proportional {
/// #     fn build(&self, _: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
/// #         unimplemented!()
/// #     }
/// # }
/// wmr_core::register_plugin!(DynamicLaw, "tau = E0^-1 (nu_c' + kp e_c)",
///     "proportional" => Proportional { kp: 20.0 }; tune ["kp": log(1.0, 100.0)],
///     "proportional_soft" => Proportional { kp: 5.0 });
/// let p = wmr_core::catalog::of_kind(wmr_core::catalog::Kind::DynamicLaw)
///     .into_iter()
///     .find(|p| p.tag() == "proportional")
///     .unwrap();
/// let examples = (p.examples)();
/// assert_eq!(examples[0].tunable, [wmr_core::tunable::Range::log("kp", 1.0, 100.0)]);
/// assert!(examples[1].tunable.is_empty());
/// ```
///
/// The kind is the trait the type implements (`Plant`, `Reference`, `KinematicLaw`,
/// `DynamicLaw`, `Disturbance`); then a one-line summary; then one or more named examples,
/// the first of which is what `wmr list` shows (and whose type the scenario-file reader
/// names fields with, [`PluginInfo::locate`]). An example may end with
/// `; tune ["field": log(low, high), "other.field": linear(low, high)]`: the fields a search
/// may vary and their bounds ([`crate::tunable::Range`]), paths inside the plug-in's table.
#[macro_export]
macro_rules! register_plugin {
    ($kind:ident, $summary:expr, $first_name:literal => $first:expr
     $(; tune [$($first_path:literal : $first_scale:ident ($first_low:expr, $first_high:expr)),* $(,)?])?
     $(, $name:literal => $example:expr
        $(; tune [$($path:literal : $scale:ident ($low:expr, $high:expr)),* $(,)?])?)* $(,)?) => {
        const _: () = {
            fn examples() -> ::std::vec::Vec<$crate::catalog::Example> {
                ::std::vec![$crate::catalog::Example {
                    name: $first_name,
                    table: $crate::catalog::example_table(
                        &(::std::boxed::Box::new($first) as ::std::boxed::Box<dyn $crate::$kind>),
                    ),
                    tunable: ::std::vec![$($($crate::tunable::Range::$first_scale(
                        $first_path, $first_low, $first_high)),*)?],
                }$(, $crate::catalog::Example {
                    name: $name,
                    table: $crate::catalog::example_table(
                        &(::std::boxed::Box::new($example) as ::std::boxed::Box<dyn $crate::$kind>),
                    ),
                    tunable: ::std::vec![$($($crate::tunable::Range::$scale($path, $low, $high)),*)?],
                })*]
            }
            fn locate(
                table: &$crate::toml::Spanned<$crate::toml::de::DeValue<'_>>,
            ) -> ::std::option::Option<$crate::locate::Located> {
                $crate::locate::as_type(|| $first, table)
            }
            $crate::inventory::submit! {
                $crate::catalog::PluginInfo {
                    kind: $crate::catalog::Kind::$kind,
                    summary: $summary,
                    examples,
                    locate,
                }
            }
        };
    };
}
