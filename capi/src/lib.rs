//! Placeholder until the C ABI lands.
