//! Non-uniform samples onto one time base (see [`crate::log::Log::from_samples`]).
