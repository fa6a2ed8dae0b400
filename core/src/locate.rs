//! Where in a scenario file a plug-in section fails to load.
//!
//! typetag reads a plug-in's table (`[plant]`, `[dynamic]`, `[[disturbances]]`...) into a
//! buffer before the plug-in's type sees it, and serde does the same for a nested tagged
//! table (`[dynamic.law]`), so the parser's error names only the section's header. After
//! such a parse has failed (never on the way of a file that loads), each plug-in section is
//! read again as its registered type (the catalog's [`PluginInfo::locate`](catalog::PluginInfo::locate), which
//! [`register_plugin!`](crate::register_plugin) provides) through a deserializer over the
//! spanned document that keeps the path of the field and the position of every value:
//! `plant.actual.mass` at line 12, `dynamic.switching.eps[1]` at line 20.

use crate::catalog::{self, Kind};
use crate::error::ConfigError;
use serde::de::{
    self, DeserializeOwned, DeserializeSeed, Error as _, Expected, IntoDeserializer, Unexpected,
};
use std::fmt;
use std::ops::Range;
use toml::de::{DeString, DeTable, DeValue};
use toml::Spanned;

/// A refused value: its place in the file (a byte range) and the error naming its field.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    pub span: Range<usize>,
    pub error: ConfigError,
}

impl Located {
    /// The same refusal one level out (see [`ConfigError::within`]).
    fn within(mut self, segment: &str) -> Self {
        self.error = self.error.within(segment);
        self
    }
}

/// The refused field of the plug-in section of `text` that the parser's error at `near`
/// points into (or of the first refused section when the error has no position); `None`
/// when `text` is not TOML, no plug-in section is refused, or the error lies elsewhere.
pub fn plugin_section(text: &str, near: Option<Range<usize>>) -> Option<Located> {
    let root = DeTable::parse(text).ok()?;
    let root = root.get_ref();
    let mut found: Vec<(&Spanned<DeValue<'_>>, Located)> = Vec::new();
    for kind in [
        Kind::Plant,
        Kind::Reference,
        Kind::KinematicLaw,
        Kind::DynamicLaw,
    ] {
        if let Some(v) = root.get(kind.section()) {
            if let Some(l) = section(v, kind) {
                found.push((v, l.within(kind.section())));
            }
        }
    }
    if let Some(DeValue::Array(list)) = root.get("disturbances").map(|v| v.get_ref()) {
        for (i, v) in list.iter().enumerate() {
            if let Some(l) = section(v, Kind::Disturbance) {
                found.push((v, l.within(&format!("[{i}]")).within("disturbances")));
            }
        }
    }
    match near {
        None => found.into_iter().next().map(|(_, l)| l),
        Some(near) => found
            .into_iter()
            .find(|(section, _)| covers(section, &near))
            .map(|(_, l)| l),
    }
}

/// Whether `near` is the place of `value` or of a key or value within it.
fn covers(value: &Spanned<DeValue<'_>>, near: &Range<usize>) -> bool {
    let inside = |span: Range<usize>| span == *near || span.contains(&near.start);
    inside(value.span())
        || match value.get_ref() {
            DeValue::Table(t) => t.iter().any(|(k, v)| inside(k.span()) || covers(v, near)),
            DeValue::Array(a) => a.iter().any(|v| covers(v, near)),
            _ => false,
        }
}

/// A plug-in table of `kind` checked as the type its `type` tag names.
fn section(value: &Spanned<DeValue<'_>>, kind: Kind) -> Option<Located> {
    let DeValue::Table(table) = value.get_ref() else {
        return None;
    };
    let plugins = catalog::of_kind(kind);
    let known = quoted(&plugins.iter().map(|p| p.tag()).collect::<Vec<_>>());
    let refuse = |span: Range<usize>, message: String| Located {
        span,
        error: ConfigError::at("type", message),
    };
    let Some(tag) = table.get("type") else {
        return Some(refuse(
            value.span(),
            format!(
                "missing: name the {} plug-in, `type = \"...\"` with one of {known}",
                kind.section()
            ),
        ));
    };
    let Some(name) = tag.get_ref().as_str() else {
        return Some(refuse(
            tag.span(),
            format!("must be a string, one of {known}"),
        ));
    };
    match plugins.iter().find(|p| p.tag() == name) {
        Some(p) => (p.locate)(value),
        None => Some(refuse(
            tag.span(),
            format!(
                "`{name}` is not a known `{}` plug-in: use one of {known} (`wmr list` describes each)",
                kind.section()
            ),
        )),
    }
}

/// Reads `table` (a plug-in's table, its `type` tag aside) as `T`, the type of `_like`'s
/// value: `None` if it loads, else where and why not. [`register_plugin!`] calls it with a
/// closure that builds the plug-in's first example, which only names the type.
///
/// [`register_plugin!`]: crate::register_plugin
pub fn as_type<T: DeserializeOwned>(
    _like: fn() -> T,
    table: &Spanned<DeValue<'_>>,
) -> Option<Located> {
    T::deserialize(Node {
        value: table,
        plugin: true,
    })
    .err()
    .map(|f| f.located(table.span()))
}

/// A value that does not load: the error naming its field from the value the reading
/// started at, and its place once known.
#[derive(Debug)]
struct Fault {
    error: ConfigError,
    span: Option<Range<usize>>,
}

impl Fault {
    fn new(error: ConfigError) -> Self {
        Self { error, span: None }
    }

    fn located(self, otherwise: Range<usize>) -> Located {
        Located {
            span: self.span.unwrap_or(otherwise),
            error: self.error,
        }
    }

    /// Places a fault that arose while reading `node` at it, unless a deeper value already
    /// placed it. A fault without a place came from a buffered table: a tagged table is
    /// then read again as the plug-in its tag names, which finds the field.
    fn at(self, node: &Spanned<DeValue<'_>>) -> Self {
        if self.span.is_some() {
            return self;
        }
        match nested_plugin(node) {
            Some(l) => Self {
                error: l.error,
                span: Some(l.span),
            },
            None => Self {
                span: Some(node.span()),
                ..self
            },
        }
    }

    fn within(self, segment: &str) -> Self {
        Self {
            error: self.error.within(segment),
            ..self
        }
    }
}

/// A table whose `type` names a registered plug-in, read as that plug-in (of any kind; a
/// table that no plug-in refuses gives `None`).
fn nested_plugin(node: &Spanned<DeValue<'_>>) -> Option<Located> {
    let name = node.get_ref().get("type")?.get_ref().as_str()?;
    catalog::plugins()
        .into_iter()
        .filter(|p| p.tag() == name)
        .find_map(|p| (p.locate)(node))
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.error.message())
    }
}

impl std::error::Error for Fault {}

/// What `expected` asks for, in a scenario author's words.
fn plain(expected: &dyn Expected) -> String {
    let e = expected.to_string();
    match e.as_str() {
        "f64" | "f32" => "a number".to_string(),
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number >= 0".to_string(),
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".to_string(),
        _ => e,
    }
}

/// A value as serde's messages name it (`string "x"`, `integer `3``).
fn unexpected(value: &DeValue<'_>) -> String {
    match value {
        DeValue::String(s) => format!("string {s:?}"),
        DeValue::Integer(i) => format!("integer `{i}`"),
        DeValue::Float(x) => format!("floating point `{}`", x.as_str()),
        DeValue::Boolean(b) => format!("boolean `{b}`"),
        DeValue::Datetime(d) => format!("date-time `{d}`"),
        DeValue::Array(_) => "array".to_string(),
        DeValue::Table(_) => "table".to_string(),
    }
}

/// `1 value`, `3 values`.
fn values(n: usize) -> String {
    match n {
        1 => "1 value".to_string(),
        n => format!("{n} values"),
    }
}

/// Names in backquotes, separated by commas.
fn quoted<S: AsRef<str>>(names: &[S]) -> String {
    names
        .iter()
        .map(|n| format!("`{}`", n.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}

impl de::Error for Fault {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self::new(ConfigError::whole(msg.to_string()))
    }

    fn invalid_type(unexpected: Unexpected<'_>, expected: &dyn Expected) -> Self {
        Self::custom(format_args!(
            "{unexpected} where {} is expected",
            plain(expected)
        ))
    }

    fn invalid_value(unexpected: Unexpected<'_>, expected: &dyn Expected) -> Self {
        Self::invalid_type(unexpected, expected)
    }

    fn invalid_length(len: usize, expected: &dyn Expected) -> Self {
        Self::custom(format_args!(
            "{} where {} is expected",
            values(len),
            plain(expected)
        ))
    }

    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Self {
        Self::custom(format_args!(
            "`{variant}` is not a choice here: use one of {}",
            quoted(expected)
        ))
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        let fix = if expected.is_empty() {
            "this table has no fields".to_string()
        } else {
            format!("the fields here are {}", quoted(expected))
        };
        Self::new(
            ConfigError::whole(format!(
                "unknown field: remove it or correct its spelling ({fix})"
            ))
            .within(field),
        )
    }

    fn missing_field(field: &'static str) -> Self {
        Self::new(
            ConfigError::whole(format!(
                "missing: add `{field} = ...` to this table (`wmr show` prints complete examples)"
            ))
            .within(field),
        )
    }

    fn duplicate_field(field: &'static str) -> Self {
        Self::new(ConfigError::whole("given twice: keep one").within(field))
    }
}

/// A value of the spanned document, read with a [`Fault`] that names the field. `plugin`
/// marks a plug-in's table, whose `type` key is its tag and not a field.
#[derive(Clone, Copy)]
struct Node<'a, 'i> {
    value: &'a Spanned<DeValue<'i>>,
    plugin: bool,
}

impl<'a, 'i> Node<'a, 'i> {
    fn child(value: &'a Spanned<DeValue<'i>>) -> Self {
        Self {
            value,
            plugin: false,
        }
    }
}

impl<'de> de::Deserializer<'de> for Node<'_, '_> {
    type Error = Fault;

    fn deserialize_any<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        let r = match self.value.get_ref() {
            DeValue::String(s) => visitor.visit_str(s),
            DeValue::Integer(i) => {
                let digits = i.as_str();
                if let Ok(v) = i64::from_str_radix(digits, i.radix()) {
                    visitor.visit_i64(v)
                } else if let Ok(v) = u64::from_str_radix(digits, i.radix()) {
                    visitor.visit_u64(v)
                } else {
                    Err(Fault::custom(format_args!(
                        "the integer {i} does not fit in 64 bits"
                    )))
                }
            }
            DeValue::Float(x) => match x.as_str().parse::<f64>() {
                Ok(v) if v.is_finite() || x.as_str().contains("inf") || v.is_nan() => {
                    visitor.visit_f64(v)
                }
                _ => Err(Fault::custom(format_args!(
                    "the number {} does not fit in a 64-bit float",
                    x.as_str()
                ))),
            },
            DeValue::Boolean(b) => visitor.visit_bool(*b),
            DeValue::Datetime(d) => visitor.visit_string(d.to_string()),
            DeValue::Array(items) => {
                let mut seq = Elements {
                    items: items.iter().enumerate(),
                    taken: 0,
                };
                let v = visitor.visit_seq(&mut seq)?;
                let extra = seq.items.len();
                if extra > 0 {
                    Err(Fault::custom(format_args!(
                        "{} where {} expected: remove the extra ones",
                        values(seq.taken + extra),
                        match seq.taken {
                            1 => "1 is".to_string(),
                            n => format!("{n} are"),
                        }
                    )))
                } else {
                    Ok(v)
                }
            }
            DeValue::Table(table) => visitor.visit_map(Entries::new(table, self.plugin)),
        };
        r.map_err(|f| {
            if f.span.is_none() {
                Fault {
                    span: Some(self.value.span()),
                    ..f
                }
            } else {
                f
            }
        })
    }

    fn deserialize_option<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        visitor.visit_some(self)
    }

    fn deserialize_newtype_struct<V: de::Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, Fault> {
        visitor.visit_newtype_struct(self)
    }

    fn deserialize_enum<V: de::Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Fault> {
        let r = match self.value.get_ref() {
            DeValue::String(s) => visitor.visit_enum(s.as_ref().into_deserializer()),
            DeValue::Table(t) if t.len() == 1 => visitor.visit_enum(Variant {
                entry: t.iter().next().expect("one entry"),
            }),
            other => Err(Fault::custom(format_args!(
                "{} where one of {} is expected",
                unexpected(other),
                quoted(variants)
            ))),
        };
        r.map_err(|f| f.at(self.value))
    }

    fn deserialize_ignored_any<V: de::Visitor<'de>>(self, visitor: V) -> Result<V::Value, Fault> {
        visitor.visit_unit()
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct seq tuple tuple_struct map struct identifier
    }
}

/// The elements of an array, each placed at its index.
struct Elements<'a, 'i> {
    items: std::iter::Enumerate<std::slice::Iter<'a, Spanned<DeValue<'i>>>>,
    taken: usize,
}

impl<'de> de::SeqAccess<'de> for Elements<'_, '_> {
    type Error = Fault;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, Fault> {
        let Some((i, v)) = self.items.next() else {
            return Ok(None);
        };
        self.taken += 1;
        seed.deserialize(Node::child(v))
            .map(Some)
            .map_err(|f| f.at(v).within(&format!("[{i}]")))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

type Entry<'a, 'i> = (&'a Spanned<DeString<'i>>, &'a Spanned<DeValue<'i>>);

/// The entries of a table, the `type` tag first (so a plug-in nested in a plug-in is read
/// directly rather than buffered), or left out for a plug-in's own table.
struct Entries<'a, 'i> {
    entries: std::vec::IntoIter<Entry<'a, 'i>>,
    value: Option<Entry<'a, 'i>>,
}

impl<'a, 'i> Entries<'a, 'i> {
    fn new(table: &'a DeTable<'i>, plugin: bool) -> Self {
        let is_tag = |k: &Spanned<DeString<'_>>| k.get_ref().as_ref() == "type";
        let mut entries: Vec<Entry<'a, 'i>> = table
            .iter()
            .filter(|(k, _)| !(plugin && is_tag(k)))
            .collect();
        entries.sort_by_key(|(k, _)| !is_tag(k));
        Self {
            entries: entries.into_iter(),
            value: None,
        }
    }
}

impl<'de> de::MapAccess<'de> for Entries<'_, '_> {
    type Error = Fault;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, Fault> {
        let Some((k, v)) = self.entries.next() else {
            return Ok(None);
        };
        self.value = Some((k, v));
        let key: &str = k.get_ref().as_ref();
        seed.deserialize(key.into_deserializer())
            .map(Some)
            .map_err(|f: Fault| {
                let f = if f.error.field().is_empty() {
                    f.within(key)
                } else {
                    f
                };
                Fault {
                    span: Some(f.span.clone().unwrap_or(k.span())),
                    ..f
                }
            })
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Fault> {
        let (k, v) = self
            .value
            .take()
            .expect("serde asks for a value after its key");
        seed.deserialize(Node::child(v))
            .map_err(|f| f.at(v).within(k.get_ref()))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.entries.len())
    }
}

/// An externally tagged enum value: a table of one key, the variant.
struct Variant<'a, 'i> {
    entry: Entry<'a, 'i>,
}

impl<'a, 'i, 'de> de::EnumAccess<'de> for Variant<'a, 'i> {
    type Error = Fault;
    type Variant = Node<'a, 'i>;

    fn variant_seed<S: DeserializeSeed<'de>>(
        self,
        seed: S,
    ) -> Result<(S::Value, Node<'a, 'i>), Fault> {
        let (k, v) = self.entry;
        let key: &str = k.get_ref().as_ref();
        let variant = seed
            .deserialize(key.into_deserializer())
            .map_err(|f: Fault| Fault {
                span: Some(k.span()),
                ..f
            })?;
        Ok((variant, Node::child(v)))
    }
}

impl<'de> de::VariantAccess<'de> for Node<'_, '_> {
    type Error = Fault;

    fn unit_variant(self) -> Result<(), Fault> {
        Err(Fault::custom("this choice takes no value: write it as a string").at(self.value))
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, Fault> {
        seed.deserialize(self)
    }

    fn tuple_variant<V: de::Visitor<'de>>(
        self,
        _len: usize,
        visitor: V,
    ) -> Result<V::Value, Fault> {
        de::Deserializer::deserialize_any(self, visitor)
    }

    fn struct_variant<V: de::Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Fault> {
        de::Deserializer::deserialize_any(self, visitor)
    }
}
