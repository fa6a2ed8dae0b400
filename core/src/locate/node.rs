//! A deserializer over the spanned document: every value read with its path and place.

use super::fault::Fault;
use super::words::{quoted, unexpected, values};
use serde::de::{self, DeserializeSeed, Error as _, IntoDeserializer};
use toml::de::{DeString, DeTable, DeValue};
use toml::Spanned;

/// marks a plug-in's table, whose `type` key is its tag and not a field.
#[derive(Clone, Copy)]
pub(super) struct Node<'a, 'i> {
    value: &'a Spanned<DeValue<'i>>,
    plugin: bool,
}

impl<'a, 'i> Node<'a, 'i> {
    /// A plug-in's own table: its `type` tag is left out of the fields.
    pub(super) fn plugin(value: &'a Spanned<DeValue<'i>>) -> Self {
        Self {
            value,
            plugin: true,
        }
    }

    /// A value inside a table or an array.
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
