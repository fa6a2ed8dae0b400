//! The tuning study (`wmr tune`): a scenario's `[tune]` problem solved by `wmr-tuner`
//! ([`run`] gives its [`Results`]), its files staged into a result folder ([`write()`]:
//! `tuned.toml`, `history.csv`, `report.json`, `convergence.svg`) and its page ([`page`]:
//! `index.html`). The program (`src/bin/wmr.rs`) loads the scenario, owns the terminal and
//! Ctrl-C, and passes the stop flag in.

mod page;
mod run;
mod write;

pub use page::page;
pub use run::{problem, run, Results};
pub use write::write;
