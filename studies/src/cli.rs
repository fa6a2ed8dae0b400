//! What the `wmr` program says: loading a scenario by name or file, the run summary, the
//! plug-in list.

use crate::builtin;
use crate::error::StudyError;
use crate::output::Outcome;
use std::fmt::Write;
use std::path::Path;
use wmr_core::catalog::{plugins, Kind};
use wmr_core::Scenario;

/// A built-in by name, or a scenario file by path; the error says which names exist.
pub fn load(arg: &str) -> Result<Scenario, StudyError> {
    if let Some(s) = builtin::builtin(arg) {
        return Ok(s);
    }
    let path = Path::new(arg);
    if path.exists() || arg.ends_with(".toml") {
        return Ok(Scenario::from_file(path)?);
    }
    Err(unknown_builtin(arg))
}

/// The error for a name that is neither a built-in nor a file.
pub fn unknown_builtin(name: &str) -> StudyError {
    StudyError::UnknownScenario {
        name: name.to_string(),
        known: builtin::NAMES.map(|n| format!("`{n}`")).join(", "),
    }
}

/// The short summary `wmr run` prints.
pub fn summary(s: &Scenario, o: &Outcome, dir: &Path) -> String {
    let mut out = String::new();
    let status = match &o.result {
        Ok(()) => "complete".to_string(),
        Err(e) => format!("DIVERGED: {e}"),
    };
    let _ = writeln!(out, "{}: {} samples, {status}", s.name, o.trace.len());
    let _ = writeln!(
        out,
        "{:<10} {:>12} {:>12} {:>12} {:>12} {:>12} {:>10}",
        "window", "RMS e_p (m)", "max e_p (m)", "max|e3| rad", "torque TV", "energy", "peak |u|"
    );
    for w in o.metrics.results() {
        let _ = writeln!(
            out,
            "{:<10} {:>12.3e} {:>12.3e} {:>12.3e} {:>12.2} {:>12.4} {:>10.3}",
            w.name,
            w.position.rms,
            w.position.max,
            w.heading.max,
            w.applied.tv,
            w.applied.energy,
            w.applied.peak
        );
    }
    let _ = writeln!(
        out,
        "wrote {} and {}",
        dir.join("trace.csv").display(),
        dir.join("metrics.json").display()
    );
    out
}

/// Every registered plug-in by section, with its tag, summary, parameters and defaults; then
/// the built-in scenarios.
pub fn list() -> String {
    let mut out = String::new();
    let mut last: Option<Kind> = None;
    for p in plugins() {
        if last != Some(p.kind) {
            let _ = writeln!(out, "\n[{}] ({:?})", p.kind.section(), p.kind);
            last = Some(p.kind);
        }
        let _ = writeln!(out, "  type = \"{}\": {}", p.tag(), p.summary);
        let mut table = (p.examples)()
            .into_iter()
            .next()
            .map(|e| e.table)
            .unwrap_or_default();
        table.remove("type");
        let params = toml::to_string(&table).unwrap_or_default();
        for line in params.lines().filter(|l| !l.trim().is_empty()) {
            let _ = writeln!(out, "      {line}");
        }
    }
    let _ = writeln!(out, "\nbuilt-in scenarios (wmr show NAME):");
    for n in builtin::NAMES {
        let d = builtin::builtin(n)
            .map(|s| s.description)
            .unwrap_or_default();
        let _ = writeln!(out, "  {n}: {d}");
    }
    out
}
