//! What happens to a law's command on its way to the actuators, sample by sample: a pure
//! transport delay of whole control periods (a bus, a PLC loop) and a rate limit (a motor
//! driver's slew). [`CommandPath`] is the plain configuration a plant gives
//! ([`crate::Plant::command_path`]); [`CommandPathState`] the run-time ring, allocated once.
//!
//! At sample `k` the actuators receive `c_k = u_{k - delay}` (the first command until then),
//! and with a rate limit `rho` the delivered value moves towards it by at most `rho h` per
//! period: `a_k = a_{k-1} + clamp(c_k - a_{k-1}, -rho h, rho h)`, `a_0 = c_0`.

use crate::error::{positive, ConfigError, Field};
use wmr_controllers::Vec2;

/// The longest transport delay, in control periods (at the paper's 1 ms, about a second).
pub const MAX_COMMAND_DELAY: u32 = 1024;

/// A transport delay and a rate limit on the commanded input (neither by default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CommandPath {
    /// Whole control periods between the law's command and the actuators' receiving it.
    pub delay: u32,
    /// The most the delivered command may change per second (input units / s), per wheel.
    pub rate_limit: Option<f64>,
    /// A transport delay given in seconds instead, added to `delay` once the control period
    /// is known ([`CommandPath::resolve`]); it must be a whole number of periods.
    pub delay_seconds: Option<f64>,
}

impl CommandPath {
    /// Whether the path passes every command through unchanged.
    pub fn is_identity(&self) -> bool {
        self.delay == 0 && self.rate_limit.is_none() && self.delay_seconds.is_none()
    }

    /// The path for control period `h`: `delay_seconds` turned into whole periods (refused,
    /// with the nearest whole delays, unless it is one to within a millionth of a period),
    /// then checked by [`CommandPath::validate`].
    pub fn resolve(&self, h: f64) -> Result<CommandPath, ConfigError> {
        let mut path = *self;
        if let Some(s) = self.delay_seconds {
            let field = Field::key("delay_seconds");
            crate::error::non_negative(field, s, "the transport delay (s)")?;
            let n = s / h;
            if (n - n.round()).abs() > 1e-6 || n.round() > MAX_COMMAND_DELAY as f64 {
                return Err(ConfigError::at(
                    "delay_seconds",
                    format!(
                        "{s:?} s is not a whole number of control periods ({h:?} s) up to \
                         {MAX_COMMAND_DELAY}; make it {:?} or {:?} s, or give the delay in \
                         periods",
                        n.floor().min(MAX_COMMAND_DELAY as f64) * h,
                        (n.floor() + 1.0).min(MAX_COMMAND_DELAY as f64) * h
                    ),
                ));
            }
            path.delay += n.round() as u32;
            path.delay_seconds = None;
        }
        path.validate()?;
        Ok(path)
    }

    /// Checks the delay bound and a positive rate limit; the error names `delay` or
    /// `rate_limit`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.delay > MAX_COMMAND_DELAY {
            return Err(ConfigError::at(
                "delay",
                format!(
                    "at most {MAX_COMMAND_DELAY} control periods, got {}",
                    self.delay
                ),
            ));
        }
        if let Some(r) = self.rate_limit {
            positive(
                Field::key("rate_limit"),
                r,
                "the rate limit (input units per second)",
            )?;
        }
        Ok(())
    }
}

/// The run-time path: the ring of the last `delay + 1` commands and the last delivered value.
#[derive(Clone, Debug)]
pub struct CommandPathState {
    path: CommandPath,
    /// `rate_limit * h`, the largest change per period.
    step: f64,
    ring: Box<[Vec2]>,
    taken: u64,
    last: Vec2,
}

impl CommandPathState {
    /// A path for control period `h`; the ring is allocated here, once.
    pub fn new(path: &CommandPath, h: f64) -> Self {
        Self {
            path: *path,
            step: path.rate_limit.map_or(f64::INFINITY, |r| r * h),
            ring: vec![Vec2::zeros(); path.delay as usize + 1].into_boxed_slice(),
            taken: 0,
            last: Vec2::zeros(),
        }
    }

    /// What the actuators receive at this sample when the law commands `u`.
    #[inline]
    pub fn pass(&mut self, u: &Vec2) -> Vec2 {
        if self.path.is_identity() {
            return *u;
        }
        let len = self.ring.len() as u64;
        if self.taken == 0 {
            self.ring.fill(*u);
        }
        self.ring[(self.taken % len) as usize] = *u;
        let seen = self.taken.saturating_sub(self.path.delay as u64);
        let c = self.ring[(seen % len) as usize];
        let a = if self.taken == 0 {
            c
        } else {
            let s = self.step;
            self.last + (c - self.last).map(|d| d.clamp(-s, s))
        };
        self.taken += 1;
        self.last = a;
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(path: CommandPath, h: f64, inputs: &[f64]) -> Vec<f64> {
        let mut s = CommandPathState::new(&path, h);
        inputs
            .iter()
            .map(|&u| s.pass(&Vec2::new(u, -u))[0])
            .collect()
    }

    #[test]
    fn identity_passes_everything() {
        let u = [1.0, -2.0, 3.5];
        assert_eq!(run(CommandPath::default(), 0.01, &u), u);
    }

    #[test]
    fn delay_shifts_by_whole_periods_and_holds_the_first_command() {
        let u: Vec<f64> = (0..3000).map(|k| k as f64).collect();
        let path = CommandPath {
            delay: 20,
            ..CommandPath::default()
        };
        let out = run(path, 0.001, &u);
        assert!(out[..=20].iter().all(|&v| v == 0.0));
        assert!(
            (20..3000).all(|k| out[k] == (k - 20) as f64),
            "wraps the ring"
        );
    }

    #[test]
    fn rate_limit_ramps_at_its_slope() {
        // A unit step with a limit of 10 /s at h = 0.01: 0.1 per period, 10 periods to reach 1.
        let path = CommandPath {
            rate_limit: Some(10.0),
            ..CommandPath::default()
        };
        let mut u = vec![0.0];
        u.extend([1.0; 15]);
        let out = run(path, 0.01, &u);
        for (k, v) in out.iter().enumerate() {
            let want = (k as f64 * 0.1).min(1.0);
            assert!((v - want).abs() < 1e-12, "{k}: {v} vs {want}");
        }
    }

    #[test]
    fn refusals_name_the_field() {
        let long = CommandPath {
            delay: MAX_COMMAND_DELAY + 1,
            ..CommandPath::default()
        };
        assert_eq!(long.validate().unwrap_err().field(), "delay");
        let zero = CommandPath {
            rate_limit: Some(0.0),
            ..CommandPath::default()
        };
        assert_eq!(zero.validate().unwrap_err().field(), "rate_limit");
    }

    #[test]
    fn a_delay_in_seconds_is_whole_periods_or_refused() {
        let path = |s| CommandPath {
            delay_seconds: Some(s),
            ..CommandPath::default()
        };
        assert_eq!(path(0.02).resolve(1e-3).unwrap().delay, 20);
        let e = path(0.0205).resolve(1e-3).unwrap_err();
        assert_eq!(e.field(), "delay_seconds");
        assert!(e.message().contains("0.02 or 0.021"), "{e}");
        assert_eq!(
            path(-0.1).resolve(1e-3).unwrap_err().field(),
            "delay_seconds"
        );
    }
}
