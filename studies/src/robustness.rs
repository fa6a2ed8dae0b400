//! The robustness study: the paper's two torque laws (SMDC with sgn, ASMDC) over the same
//! Monte Carlo uncertainty set, the same draws run for run, and which is more robust. The
//! program is `src/bin/robustness.rs`; its page is [`page`].

mod page;

pub use page::page;
