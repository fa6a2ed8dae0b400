//! Why a law's parameters or its setup are refused: typed, allocation-free, and printable
//! with the field's path and the fix (`law.rho[1]`: the adaptation gain rho of eq 24 must be
//! > 0, got -50; give a positive value).

use crate::input_kind::InputKind;
use core::fmt;

/// The path of a parameter within a law's parameters: up to three keys and an optional index
/// on the last one (`rho[1]`, `law.rho[1]`, `motor.free_speed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    keys: [&'static str; 3],
    len: u8,
    index: Option<u8>,
}

impl Field {
    /// A top-level parameter.
    pub const fn key(name: &'static str) -> Self {
        Self {
            keys: [name, "", ""],
            len: 1,
            index: None,
        }
    }

    /// Element `i` of an array parameter.
    pub const fn element(name: &'static str, i: usize) -> Self {
        Self {
            keys: [name, "", ""],
            len: 1,
            index: Some(i as u8),
        }
    }

    /// The same field inside the table `section` (`rho[1]` within `law` is `law.rho[1]`).
    /// Paths deeper than three keys keep their innermost three.
    pub fn within(self, section: &'static str) -> Self {
        let mut keys = [section, self.keys[0], self.keys[1]];
        let len = (self.len + 1).min(3);
        if self.len == 3 {
            keys[2] = self.keys[1];
        }
        Self {
            keys,
            len,
            index: self.index,
        }
    }

    /// The keys, outermost first.
    pub fn keys(&self) -> &[&'static str] {
        &self.keys[..self.len as usize]
    }

    /// The element index on the last key, for array parameters.
    pub fn index(&self) -> Option<usize> {
        self.index.map(usize::from)
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, k) in self.keys().iter().enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(k)?;
        }
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        Ok(())
    }
}

/// The condition a parameter breaks, with the value given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Must be a finite number.
    Finite {
        /// The value given.
        value: f64,
    },
    /// Must be > 0; `what` says what the value is.
    Positive {
        /// What the value is ("the adaptation gain rho of eq 24").
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// Must be >= 0.
    NonNegative {
        /// What the value is.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// Must lie in the closed range `[min, max]`.
    Range {
        /// What the value is.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The smallest value accepted.
        min: f64,
        /// The largest value accepted.
        max: f64,
    },
    /// A stability or well-posedness condition `value > bound`: `condition` states it
    /// (`k1 > sqrt(k2)`), `fix` says what to change.
    Exceeds {
        /// The condition, as a formula (`k1 > sqrt(k2)`).
        condition: &'static str,
        /// The left-hand side given.
        value: f64,
        /// The bound it must exceed.
        bound: f64,
        /// What to change.
        fix: &'static str,
    },
    /// An interval `[low, high]` that needs `low < high`.
    Interval {
        /// What the interval is.
        what: &'static str,
        /// Its lower end, as given.
        low: f64,
        /// Its upper end, as given.
        high: f64,
    },
    /// A whole number outside `min..=max`.
    Count {
        /// What the number counts or selects.
        what: &'static str,
        /// The value given.
        value: u64,
        /// The smallest value accepted.
        min: u64,
        /// The largest value accepted.
        max: u64,
    },
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Rule::Finite { value } => write!(f, "must be a finite number, got {value:?}"),
            Rule::Positive { what, value } => {
                write!(
                    f,
                    "{what} must be > 0, got {value:?}; give a positive value"
                )
            }
            Rule::NonNegative { what, value } => write!(
                f,
                "{what} must be >= 0, got {value:?}; give zero or a positive value"
            ),
            Rule::Range {
                what,
                value,
                min,
                max,
            } => write!(
                f,
                "{what} must be in [{min:?}, {max:?}], got {value:?}; give a value in that range"
            ),
            Rule::Exceeds {
                condition,
                value,
                bound,
                fix,
            } => write!(
                f,
                "the condition {condition} fails: {value:?} <= {bound:.6}; {fix}"
            ),
            Rule::Interval { what, low, high } => write!(
                f,
                "{what} needs [low, high] with low < high, got [{low:?}, {high:?}]"
            ),
            Rule::Count {
                what,
                value,
                min,
                max,
            } => write!(f, "{what} must be {min}..={max}, got {value}"),
        }
    }
}

/// What a plant offers a law (see [`BuildError::Plant`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantOffer {
    /// Wheel torques with a nominal model `E0`.
    TorqueWithModel,
    /// Wheel torques, but no nominal model.
    TorqueWithoutModel,
    /// Body velocity.
    Velocity,
    /// Motor voltages (a DC motor driven without an inner current loop).
    Voltage,
}

/// Why a law could not build its controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BuildError {
    /// A parameter breaks its rule.
    Parameter {
        /// The parameter's path (`rho[1]`, `law.beta`).
        field: Field,
        /// The rule it breaks, with its value.
        rule: Rule,
    },
    /// The law cannot drive this plant: it `needs` one input kind, the plant offers another.
    Plant {
        /// The law's name (`asmdc`).
        law: &'static str,
        /// The input kind the law drives.
        needs: InputKind,
        /// What the plant offers instead.
        offers: PlantOffer,
    },
    /// An option this build does not provide (`reason` says why and what to do).
    Unsupported {
        /// The option's path (`solver`).
        field: Field,
        /// Why, and what to do instead.
        reason: &'static str,
    },
}

impl BuildError {
    /// The parameter at fault, if the error is about one.
    pub fn field(&self) -> Option<Field> {
        match self {
            BuildError::Parameter { field, .. } | BuildError::Unsupported { field, .. } => {
                Some(*field)
            }
            BuildError::Plant { .. } => None,
        }
    }

    /// The same error for a law nested in the table `section` (its field gains the prefix).
    pub fn within(self, section: &'static str) -> Self {
        match self {
            BuildError::Parameter { field, rule } => BuildError::Parameter {
                field: field.within(section),
                rule,
            },
            BuildError::Unsupported { field, reason } => BuildError::Unsupported {
                field: field.within(section),
                reason,
            },
            other => other,
        }
    }

    /// What is wrong and the fix, without the field's path (which [`fmt::Display`] adds).
    pub fn describe(&self, f: &mut dyn fmt::Write) -> fmt::Result {
        match self {
            BuildError::Parameter { rule, .. } => write!(f, "{rule}"),
            BuildError::Unsupported { reason, .. } => f.write_str(reason),
            BuildError::Plant {
                law,
                needs: InputKind::Torque,
                offers,
            } => match offers {
                PlantOffer::Voltage => write!(
                    f,
                    "law `{law}` computes wheel torques, but the plant's motors take voltages; \
                     give the actuator a current loop (`control = \"pi\"` or `\"ideal\"`) so \
                     the plant takes torques"
                ),
                _ => write!(
                    f,
                    "law `{law}` computes wheel torques from the plant's nominal model E0, but \
                     the plant has {}; use a torque plant such as `differential_drive`",
                    match offers {
                        PlantOffer::Velocity => "velocity input",
                        _ => "no nominal model",
                    }
                ),
            },
            BuildError::Plant {
                law,
                needs: InputKind::Velocity | InputKind::Voltage,
                offers,
            } => write!(
                f,
                "law `{law}` outputs a velocity, but the plant takes {}; use a torque law \
                 (`smdc`, `asmdc`) or a velocity-input plant (`unicycle`)",
                if *offers == PlantOffer::Voltage {
                    "motor voltages"
                } else {
                    "wheel torques"
                }
            ),
        }
    }
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(field) = self.field() {
            write!(f, "`{field}`: ")?;
        }
        self.describe(f)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for BuildError {}

/// Refuses a non-finite value.
pub fn finite(field: Field, value: f64) -> Result<f64, BuildError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BuildError::Parameter {
            field,
            rule: Rule::Finite { value },
        })
    }
}

/// Refuses a value that is not finite and strictly positive; `what` says what it is.
pub fn positive(field: Field, value: f64, what: &'static str) -> Result<f64, BuildError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(BuildError::Parameter {
            field,
            rule: Rule::Positive { what, value },
        })
    }
}

/// Refuses a value that is not finite and at least zero.
pub fn non_negative(field: Field, value: f64, what: &'static str) -> Result<f64, BuildError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(BuildError::Parameter {
            field,
            rule: Rule::NonNegative { what, value },
        })
    }
}

/// Refuses a value that is not finite or lies outside `[min, max]`.
pub fn in_range(
    field: Field,
    value: f64,
    what: &'static str,
    min: f64,
    max: f64,
) -> Result<f64, BuildError> {
    finite(field, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(BuildError::Parameter {
            field,
            rule: Rule::Range {
                what,
                value,
                min,
                max,
            },
        })
    }
}

/// [`positive`] for each element of a per-channel parameter, naming `name[i]`.
pub fn positive_each(
    name: &'static str,
    values: &[f64],
    what: &'static str,
) -> Result<(), BuildError> {
    for (i, v) in values.iter().enumerate() {
        positive(Field::element(name, i), *v, what)?;
    }
    Ok(())
}

/// [`non_negative`] for each element, naming `name[i]`.
pub fn non_negative_each(
    name: &'static str,
    values: &[f64],
    what: &'static str,
) -> Result<(), BuildError> {
    for (i, v) in values.iter().enumerate() {
        non_negative(Field::element(name, i), *v, what)?;
    }
    Ok(())
}

/// [`finite`] for each element, naming `name[i]`.
pub fn finite_each(name: &'static str, values: &[f64]) -> Result<(), BuildError> {
    for (i, v) in values.iter().enumerate() {
        finite(Field::element(name, i), *v)?;
    }
    Ok(())
}
