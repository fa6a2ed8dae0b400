//! What serde's readers expect and find, in a scenario author's words.

use serde::de::Expected;
use toml::de::DeValue;

/// What `expected` asks for, in a scenario author's words.
pub(super) fn plain(expected: &dyn Expected) -> String {
    let e = expected.to_string();
    match e.as_str() {
        "f64" | "f32" => "a number".to_string(),
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number >= 0".to_string(),
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number".to_string(),
        _ => e,
    }
}

/// A value as serde's messages name it (`string "x"`, `integer `3``).
pub(super) fn unexpected(value: &DeValue<'_>) -> String {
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
pub(super) fn values(n: usize) -> String {
    match n {
        1 => "1 value".to_string(),
        n => format!("{n} values"),
    }
}

/// Names in backquotes, separated by commas.
pub(super) fn quoted<S: AsRef<str>>(names: &[S]) -> String {
    names
        .iter()
        .map(|n| format!("`{}`", n.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}
