//! The tests' harness.
pub mod motion;
