//! The catalog of plug-ins, for `wmr list`, the compare study and checks: every registered
//! type with its kind, a summary and named examples (the first is its default).
//!
//! typetag makes a type loadable from a file; [`register_plugin!`](crate::register_plugin),
//! at the foot of the plug-in's own file, also lists it here. A program sees both only if it
//! links the crate (reference it, e.g. `use my_laws as _;`).

/// Which trait a plug-in implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    /// A [`crate::Plant`]: the robot's model (`[plant]`).
    Plant,
    /// A [`crate::Reference`]: the trajectory to track (`[reference]`).
    Reference,
    /// A [`crate::KinematicLaw`]: the outer, velocity law (`[kinematic]`, eq 7).
    KinematicLaw,
    /// A [`crate::DynamicLaw`]: the inner law, torques or wheel speeds (`[dynamic]`).
    DynamicLaw,
    /// A [`crate::Disturbance`]: an input disturbance (`[[disturbances]]`).
    Disturbance,
    /// A [`crate::Sensor`]: what the robot measures (`[[sensors]]`).
    Sensor,
    /// A [`crate::EstimatorSpec`]: what the laws see of the measurements (`[estimator]`).
    EstimatorSpec,
    /// A [`crate::Actuator`]: the drive between the law and each wheel, inside an
    /// `actuated` plant (`[plant.actuator]`).
    Actuator,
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
            Kind::Sensor => "sensors",
            Kind::EstimatorSpec => "estimator",
            Kind::Actuator => "plant.actuator",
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
    /// The trait it implements.
    pub kind: Kind,
    /// One line: what it is, with the paper's equation numbers where it has them.
    pub summary: &'static str,
    /// Its examples, the default first.
    pub examples: fn() -> Vec<Example>,
    /// Reads a table of a scenario file (its `type` tag aside) as this type: `None` if it
    /// loads, else the refused field with its place (see [`crate::locate`]). Used only after
    /// a parse has failed, to name the line and the field.
    pub locate:
        fn(&toml::Spanned<toml::de::DeValue<'_>>) -> Option<crate::locate::located::Located>,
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
