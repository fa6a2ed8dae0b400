//! # wmr-scenarios
//!
//! The built-in scenarios: the paper's experiments, exactly as docs/model.md pins them, and
//! [`load`], which finds a scenario by built-in name or by file.
//!
//! Linking this crate links `wmr-laws` and `wmr-plants`, so that typetag and the catalog see
//! every built-in plug-in a scenario file may name.
//!
//! ```
//! let s = wmr_scenarios::builtin("paper-asmdc").expect("a built-in");
//! assert_eq!((s.sim.t_end, s.sim.dt), (30.0, 1e-3));
//! let e = wmr_scenarios::load("paper-asdmc").unwrap_err().to_string();
//! assert!(e.contains("`paper-asmdc`") && e.contains(".toml"), "{e}");
//! ```

#![warn(missing_docs)]

mod builtin;
mod load;
pub mod realistic;

pub use builtin::{builtin, paper, paper_windows, with_exact_plant, NAMES};
pub use load::{load, scenario_file, LoadError, UnknownScenario};
// Link every plug-in crate, so that typetag and the catalog see their registrations.
pub use wmr_laws;
pub use wmr_plants;
pub use wmr_sensing;
