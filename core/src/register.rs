//! The registration of a plug-in: [`register_plugin!`](crate::register_plugin), written at
//! the foot of the file that implements the plug-in, lists it in the [`crate::catalog`].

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
/// names fields with, [`PluginInfo::locate`](crate::catalog::PluginInfo::locate)). An
/// example may end with `; tune ["field": log(low, high), "other.field": linear(low, high)]`:
/// the fields a search may vary and their bounds ([`crate::tunable::Range`]), paths inside the
/// plug-in's table.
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
