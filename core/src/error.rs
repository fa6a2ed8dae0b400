//! Errors: a bad configuration names its field and the fix; a failed run names the time and
//! the quantity.

use std::fmt;
use thiserror::Error;
pub use wmr_controllers::error::{
    finite, finite_each, non_negative, non_negative_each, positive, positive_each, BuildError,
    Field, Rule,
};

/// A value that a plug-in, a scenario or a setting refuses: the path of the field in the
/// scenario file (`dynamic.rho[1]`, or the section `dynamic` when the section as a whole is
/// refused) and what is wrong, with the fix. One pointer wide, so that `Result`s carrying it
/// stay small on the paths that succeed.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError(Box<Refusal>);

/// The contents of a [`ConfigError`].
#[derive(Clone, Debug, PartialEq)]
struct Refusal {
    /// Keys and `[i]` indices, outermost first; empty until the error is placed in a section.
    path: Vec<String>,
    problem: Problem,
}

/// What a [`ConfigError`] says is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// A law's parameters or its setup, refused by the law itself (typed, from
    /// `wmr-controllers`).
    Build(BuildError),
    /// Anything else, in words.
    Message(String),
}

/// Whether `c` is a control character (U+0000 to U+001F, U+007F to U+009F) or a
/// bidirectional override or isolate (U+202A to U+202E, U+2066 to U+2069), which reorders
/// the text printed after it.
pub fn is_control(c: char) -> bool {
    matches!(
        c,
        '\u{0}'..='\u{1f}' | '\u{7f}'..='\u{9f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
    )
}

/// `text` with every control character but the line feed and the tab written as its escape
/// (`\u{1b}`), so that text a user wrote cannot drive the terminal it is printed on.
pub fn printable(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        if is_control(c) && !matches!(c, '\n' | '\t') {
            s.extend(c.escape_unicode());
        } else {
            s.push(c);
        }
    }
    s
}

/// Refuses a name (a free-text field of a file, such as a window's) holding a control
/// character, naming the field and the character.
pub fn plain_name(field: &str, name: &str) -> Result<(), ConfigError> {
    match name.chars().find(|c| is_control(*c)) {
        None => Ok(()),
        Some(c) => Err(ConfigError::at(
            field,
            format!(
                "{} holds the control character {}; a name is printed, so use visible \
                 characters only",
                printable(&format!("{name:?}")),
                c.escape_unicode()
            ),
        )),
    }
}

/// An `f64` in a message: as `Display` writes it between 1e-5 and 1e16 in magnitude (and 0),
/// else in the shortest scientific form that reads back to it (`1e150`, not 151 digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if !a.is_finite() || a == 0.0 || (1e-5..1e16).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// The largest magnitude of an angle a file gives, and of the heading during a run (rad):
/// beyond it an `f64` angle keeps too few digits below one turn for wrapping to
/// `(-pi, pi]` to mean anything (at 1e6 rad the spacing of doubles is 1.2e-10 rad, at 1e17
/// rad it is 16 rad).
pub const MAX_ANGLE: f64 = 1e6;

/// Refuses an angle (rad) that is not finite or whose magnitude exceeds [`MAX_ANGLE`].
pub fn angle(field: &str, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() && value.abs() <= MAX_ANGLE {
        Ok(())
    } else {
        Err(ConfigError::at(
            field,
            format!(
                "{} rad is not an angle within +-{MAX_ANGLE:e} rad, beyond which wrapping \
                 it loses every digit that matters; give the same angle modulo 2 pi",
                Shown(value)
            ),
        ))
    }
}

impl ConfigError {
    /// `message` about the field `field` (a key, or a dotted path such as `nominal.mass`).
    pub fn at(field: &str, message: impl Into<String>) -> Self {
        Self::new(
            field.split('.').map(str::to_string).collect(),
            Problem::Message(message.into()),
        )
    }

    /// `message` about element `i` of the array field `field`.
    pub fn at_element(field: &str, i: usize, message: impl Into<String>) -> Self {
        let mut e = Self::at(field, message);
        e.0.path.push(format!("[{i}]"));
        e
    }

    /// `message` about a whole section, which [`ConfigError::within`] then names.
    pub fn whole(message: impl Into<String>) -> Self {
        Self::new(Vec::new(), Problem::Message(message.into()))
    }

    fn new(path: Vec<String>, problem: Problem) -> Self {
        Self(Box::new(Refusal { path, problem }))
    }

    /// The same error one level out: `k1` within `kinematic` becomes `kinematic.k1`.
    pub fn within(mut self, section: &str) -> Self {
        self.0.path.insert(0, section.to_string());
        self
    }

    /// The dotted path of the field (`dynamic.rho[1]`), or of the refused section.
    pub fn field(&self) -> String {
        let mut s = String::new();
        for p in &self.0.path {
            if !s.is_empty() && !p.starts_with('[') {
                s.push('.');
            }
            s.push_str(p);
        }
        s
    }

    /// What is wrong, without the field.
    pub fn problem(&self) -> &Problem {
        &self.0.problem
    }

    /// What is wrong and the fix, in words, without the field.
    pub fn message(&self) -> String {
        match &self.0.problem {
            Problem::Message(m) => m.clone(),
            Problem::Build(e) => {
                let mut s = String::new();
                let _ = e.describe(&mut s);
                s
            }
        }
    }
}

impl From<BuildError> for ConfigError {
    fn from(e: BuildError) -> Self {
        let mut path = Vec::new();
        if let Some(f) = e.field() {
            path.extend(f.keys().iter().map(|k| k.to_string()));
            if let Some(i) = f.index() {
                path.push(format!("[{i}]"));
            }
        }
        Self::new(path, Problem::Build(e))
    }
}

impl fmt::Display for ConfigError {
    /// The field and the message, control characters escaped ([`printable`]): both may
    /// quote what the user wrote.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.path.is_empty() {
            write!(f, "{}", printable(&self.message()))
        } else {
            write!(
                f,
                "`{}`: {}",
                printable(&self.field()),
                printable(&self.message())
            )
        }
    }
}

impl std::error::Error for ConfigError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.0.problem {
            Problem::Build(e) => Some(e),
            Problem::Message(_) => None,
        }
    }
}

/// Why a simulation stopped before `t_end`. The observers keep what they saw up to `t`.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SimError {
    /// A state, command or output became NaN or infinite.
    #[error("diverged at t = {} s: {quantity} is not finite ({value})", Shown(*.t))]
    NonFinite {
        /// Time of the sample (s).
        t: f64,
        /// What became non-finite: a state component or an output (`x`, `vc`, `u[0]`...).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// The position error left the divergence bound (`sim.max_position_error`, or its
    /// default that follows the reference's extent).
    #[error(
        "diverged at t = {} s: position error {} m exceeds the divergence bound {} m (sim.max_position_error)",
        Shown(*.t), Shown(*.value), Shown(*.bound)
    )]
    ErrorBound {
        /// Time of the sample (s).
        t: f64,
        /// The position error `sqrt(e1^2 + e2^2)` (m).
        value: f64,
        /// The divergence bound (m).
        bound: f64,
    },
    /// The heading left `+-`[`MAX_ANGLE`], beyond which its wrapped error means nothing.
    #[error(
        "diverged at t = {} s: heading phi = {} rad exceeds +-{MAX_ANGLE:e} rad, beyond which its wrapped error means nothing",
        Shown(*.t), Shown(*.value)
    )]
    Angle {
        /// Time of the sample (s).
        t: f64,
        /// The heading phi (rad).
        value: f64,
    },
    /// A controller reported a different number of diagnostic channels than at the first
    /// sample (a plug-in bug: a controller's channels are fixed for a run).
    #[error("at t = {} s the {side} controller reported {got} diagnostic channels, {expected} at t = 0; a controller's channels must not change during a run", Shown(*.t))]
    Channels {
        /// Time of the sample (s).
        t: f64,
        /// Which controller: `kinematic` or `dynamic`.
        side: &'static str,
        /// Its channel count at `t = 0`.
        expected: usize,
        /// Its channel count now.
        got: usize,
    },
}

impl SimError {
    /// Time of the sample at which the run stopped (s).
    pub fn time(&self) -> f64 {
        match self {
            SimError::NonFinite { t, .. }
            | SimError::ErrorBound { t, .. }
            | SimError::Angle { t, .. }
            | SimError::Channels { t, .. } => *t,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_number_in_a_message_is_short_at_any_magnitude() {
        let shown = |x: f64| Shown(x).to_string();
        // As Display writes it in the usual range (messages there are unchanged).
        assert_eq!(shown(12.5), "12.5");
        assert_eq!(shown(2.0), "2");
        assert_eq!(shown(-0.001), "-0.001");
        assert_eq!(shown(0.0), "0");
        assert_eq!(shown(f64::NAN), "NaN");
        assert_eq!(shown(f64::NEG_INFINITY), "-inf");
        // Beyond it, the shortest scientific form that reads back (not 151 digits).
        assert_eq!(shown(1e150), "1e150");
        assert_eq!(shown(-1.5e-300), "-1.5e-300");
        assert_eq!(shown(f64::MAX).parse::<f64>(), Ok(f64::MAX));
        let e = SimError::ErrorBound {
            t: 3.0,
            value: 1.25e150,
            bound: 1e150,
        };
        assert_eq!(
            e.to_string(),
            "diverged at t = 3 s: position error 1.25e150 m exceeds the divergence bound \
             1e150 m (sim.max_position_error)"
        );
    }

    #[test]
    fn text_a_user_wrote_cannot_drive_the_terminal() {
        assert_eq!(
            printable("a\u{1b}]0;x\u{7}\u{9b}b\u{7f}\n\tc"),
            "a\\u{1b}]0;x\\u{7}\\u{9b}b\\u{7f}\n\tc"
        );
        let e = ConfigError::at("windows.name", "no window `\u{1b}[2J`");
        assert_eq!(e.to_string(), "`windows.name`: no window `\\u{1b}[2J`");
        assert!(plain_name("name", "15-30s").is_ok());
        let refused = plain_name("name", "a\u{85}").unwrap_err().to_string();
        assert!(
            refused.contains("holds the control character \\u{85}"),
            "{refused}"
        );
        assert_eq!(angle("phi", 1e6), Ok(()));
        assert!(angle("phi", -1.000001e6).is_err());
        assert!(angle("phi", f64::NAN).is_err());
    }
}
