//! Time schedules of a plant's actual parameters: constant, a step at a time, or a ramp.

use crate::error::{finite, ConfigError, Field};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;

/// How one actual plant parameter evolves over time. In a scenario file a plain number is a
/// constant; a table names the schedule:
///
/// ```toml
/// mass = 6.0                                                     # constant
/// mass = { schedule = "step", before = 4.0, after = 6.0, at = 5.0 }
/// mass = { schedule = "ramp", from = 4.0, to = 6.0, start = 5.0, end = 10.0 }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Schedule {
    /// The same value at every time.
    Constant(f64),
    /// `before` for `t < at`, `after` from `t >= at` on.
    Step {
        /// The value for `t < at`.
        before: f64,
        /// The value from `t >= at` on.
        after: f64,
        /// The time of the step (s).
        at: f64,
    },
    /// `from` until `start`, then linear to `to` at `end`, then `to`.
    Ramp {
        /// The value until `start`.
        from: f64,
        /// The value from `end` on.
        to: f64,
        /// When the ramp starts (s).
        start: f64,
        /// When it reaches `to` (s).
        end: f64,
    },
}

impl Schedule {
    /// The value at time `t` (s).
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            Schedule::Constant(v) => v,
            Schedule::Step { before, after, at } => {
                if t < at {
                    before
                } else {
                    after
                }
            }
            Schedule::Ramp {
                from,
                to,
                start,
                end,
            } => {
                if t <= start {
                    from
                } else if t >= end {
                    to
                } else {
                    from + (to - from) * (t - start) / (end - start)
                }
            }
        }
    }

    /// The smallest value the schedule ever takes.
    pub fn min(&self) -> f64 {
        match *self {
            Schedule::Constant(v) => v,
            Schedule::Step { before, after, .. } => before.min(after),
            Schedule::Ramp { from, to, .. } => from.min(to),
        }
    }

    /// The same schedule with every value multiplied by `factor` (times unchanged): how a
    /// Monte Carlo draw varies an actual parameter.
    pub fn scaled(&self, factor: f64) -> Self {
        match *self {
            Schedule::Constant(v) => Schedule::Constant(factor * v),
            Schedule::Step { before, after, at } => Schedule::Step {
                before: factor * before,
                after: factor * after,
                at,
            },
            Schedule::Ramp {
                from,
                to,
                start,
                end,
            } => Schedule::Ramp {
                from: factor * from,
                to: factor * to,
                start,
                end,
            },
        }
    }

    /// Checks that every number is finite, the times are ordered, and (through the caller's
    /// check on [`Schedule::min`]) the values are physical. Errors name the schedule's own
    /// keys (`end`), or none for a constant: the caller places them `within` its field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let f = |name: &'static str, v: f64| finite(Field::key(name), v).map(|_| ());
        match *self {
            Schedule::Constant(v) if !v.is_finite() => Err(ConfigError::whole(format!(
                "must be a finite number, got {v}"
            ))),
            Schedule::Constant(_) => Ok(()),
            Schedule::Step { before, after, at } => {
                f("before", before)?;
                f("after", after)?;
                f("at", at)?;
                Ok(())
            }
            Schedule::Ramp {
                from,
                to,
                start,
                end,
            } => {
                f("from", from)?;
                f("to", to)?;
                f("start", start)?;
                f("end", end)?;
                if end > start {
                    Ok(())
                } else {
                    Err(ConfigError::at(
                        "end",
                        format!(
                            "a ramp must end after it starts, got start = {start}, end = {end}"
                        ),
                    ))
                }
            }
        }
    }
}

impl From<f64> for Schedule {
    fn from(v: f64) -> Self {
        Schedule::Constant(v)
    }
}

/// The table form of a non-constant schedule.
#[derive(Serialize, Deserialize)]
#[serde(tag = "schedule", rename_all = "snake_case", deny_unknown_fields)]
enum Table {
    Step {
        before: f64,
        after: f64,
        at: f64,
    },
    Ramp {
        from: f64,
        to: f64,
        start: f64,
        end: f64,
    },
}

impl Serialize for Schedule {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Schedule::Constant(v) => s.serialize_f64(v),
            Schedule::Step { before, after, at } => Table::Step { before, after, at }.serialize(s),
            Schedule::Ramp {
                from,
                to,
                start,
                end,
            } => Table::Ramp {
                from,
                to,
                start,
                end,
            }
            .serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Schedule {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Schedule;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a number, or a table with `schedule = \"step\"` (before, after, at) or \
                     `schedule = \"ramp\"` (from, to, start, end)",
                )
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Schedule, E> {
                Ok(Schedule::Constant(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Schedule, E> {
                Ok(Schedule::Constant(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Schedule, E> {
                Ok(Schedule::Constant(v as f64))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Schedule, A::Error> {
                Ok(
                    match Table::deserialize(de::value::MapAccessDeserializer::new(map))? {
                        Table::Step { before, after, at } => Schedule::Step { before, after, at },
                        Table::Ramp {
                            from,
                            to,
                            start,
                            end,
                        } => Schedule::Ramp {
                            from,
                            to,
                            start,
                            end,
                        },
                    },
                )
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Holder {
        m: Schedule,
    }

    #[test]
    fn values_over_time() {
        let s = Schedule::Step {
            before: 4.0,
            after: 6.0,
            at: 5.0,
        };
        assert_eq!((s.at(4.999), s.at(5.0), s.min()), (4.0, 6.0, 4.0));
        let r = Schedule::Ramp {
            from: 4.0,
            to: 6.0,
            start: 2.0,
            end: 4.0,
        };
        assert_eq!((r.at(1.0), r.at(3.0), r.at(9.0)), (4.0, 5.0, 6.0));
    }

    #[test]
    fn toml_forms_round_trip() {
        for text in [
            "m = 6.0\n",
            "m = 6\n",
            "[m]\nschedule = \"step\"\nbefore = 4.0\nafter = 6.0\nat = 5.0\n",
            "[m]\nschedule = \"ramp\"\nfrom = 4.0\nto = 6.0\nstart = 1.0\nend = 2.0\n",
        ] {
            let h: Holder = toml::from_str(text).unwrap();
            let back: Holder = toml::from_str(&toml::to_string(&h).unwrap()).unwrap();
            assert_eq!(h, back);
        }
    }

    #[test]
    fn bad_schedule_names_the_problem() {
        let e = toml::from_str::<Holder>("m = { schedule = \"jump\", at = 1 }").unwrap_err();
        assert!(e.to_string().contains("unknown variant `jump`"), "{e}");
        let e = toml::from_str::<Holder>("m = \"six\"").unwrap_err();
        assert!(e.to_string().contains("a number, or a table"), "{e}");
        let r = Schedule::Ramp {
            from: 1.0,
            to: 2.0,
            start: 3.0,
            end: 3.0,
        };
        assert_eq!(r.validate().unwrap_err().within("mass").field(), "mass.end");
    }
}
