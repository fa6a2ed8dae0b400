//! The plug-in sections of a scenario file, each read again as the type its `type` tag names.

use super::fault::Fault;
use super::located::Located;
use super::node::Node;
use super::words::quoted;
use crate::catalog::{self, Kind};
use crate::error::ConfigError;
use serde::de::DeserializeOwned;
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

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
        Kind::EstimatorSpec,
    ] {
        if let Some(v) = root.get(kind.section()) {
            if let Some(l) = section(v, kind) {
                found.push((v, l.within(kind.section())));
            }
        }
    }
    for kind in [Kind::Disturbance, Kind::Sensor] {
        if let Some(DeValue::Array(list)) = root.get(kind.section()).map(|v| v.get_ref()) {
            for (i, v) in list.iter().enumerate() {
                if let Some(l) = section(v, kind) {
                    found.push((v, l.within(&format!("[{i}]")).within(kind.section())));
                }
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
    T::deserialize(Node::plugin(table))
        .err()
        .map(|f: Fault| f.located(table.span()))
}
