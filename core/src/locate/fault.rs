//! The error of the spanned reading: a refusal that names its field and, once known, its place.

use super::located::Located;
use super::words::{plain, quoted, values};
use crate::catalog;
use crate::error::ConfigError;
use serde::de::{self, Expected, Unexpected};
use std::fmt;
use std::ops::Range;
use toml::de::DeValue;
use toml::Spanned;

/// A value that does not load: the error naming its field from the value the reading
/// started at, and its place once known.
#[derive(Debug)]
pub(super) struct Fault {
    pub(super) error: ConfigError,
    pub(super) span: Option<Range<usize>>,
}

impl Fault {
    pub(super) fn new(error: ConfigError) -> Self {
        Self { error, span: None }
    }

    pub(super) fn located(self, otherwise: Range<usize>) -> Located {
        Located {
            span: self.span.unwrap_or(otherwise),
            error: self.error,
        }
    }

    /// Places a fault that arose while reading `node` at it, unless a deeper value already
    /// placed it. A fault without a place came from a buffered table: a tagged table is
    /// then read again as the plug-in its tag names, which finds the field.
    pub(super) fn at(self, node: &Spanned<DeValue<'_>>) -> Self {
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

    pub(super) fn within(self, segment: &str) -> Self {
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
