//! What the programs say and how: exit statuses, standard output and error, the run summary,
//! the plug-in list, the progress bar.

use crate::error::StudyError;
use crate::progress::Progress;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::Path;
use wmr_core::catalog::{plugins, Kind};
use wmr_core::Scenario;
use wmr_report::output::{RunOutput, Status};

/// Exit status: the run completed and its results are written.
pub const DONE: u8 = 0;
/// Exit status: results are written, but the run diverged or was degraded.
pub const NOT_COMPLETE: u8 = 1;
/// Exit status: the input (a file, a flag, an `--out` that may not be written or replaced)
/// was refused; nothing was written.
pub const REFUSED: u8 = 2;
/// Exit status: the results could not be written (full disk, say); the output folder is
/// untouched.
pub const UNWRITTEN: u8 = 3;

/// The exit status for a study error: refused input, or results that could not be written.
pub fn exit_code(e: &StudyError) -> u8 {
    match e {
        StudyError::Output(e) if e.is_unwritten() => UNWRITTEN,
        StudyError::Threads(_) => UNWRITTEN,
        _ => REFUSED,
    }
}

/// Prints `text` on standard output. A closed pipe (`wmr ... | head`) is not an error: the
/// reader has what it wanted. Any other failure (a full device) is reported on standard
/// error and gives [`UNWRITTEN`].
pub fn say(text: &str) -> Result<(), u8> {
    use std::io::Write;
    // A path or a name the user typed (`--out $'x\e[2J'`) is printed escaped.
    let text = wmr_core::error::printable(text);
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => {
            complain(&format!("cannot write to standard output: {e}"));
            Err(UNWRITTEN)
        }
    }
}

/// Prints `error: message` on standard error, control characters escaped (a name the user
/// typed, `wmr run $'\e[2J'`, cannot drive the terminal); never panics, even if standard error
/// is closed.
pub fn complain(message: &str) {
    use std::io::Write;
    let message = wmr_core::error::printable(message);
    let _ = writeln!(std::io::stderr().lock(), "error: {message}");
}

/// A program's exit after its work: the text printed ([`DONE`], or [`UNWRITTEN`] when it
/// cannot be), or the error on standard error with its [`exit_code`].
pub fn finish(result: Result<String, StudyError>) -> std::process::ExitCode {
    std::process::ExitCode::from(match result {
        Ok(text) => say(&text).err().unwrap_or(DONE),
        Err(e) => {
            complain(&e.to_string());
            exit_code(&e)
        }
    })
}

/// The short summary `wmr run` prints.
pub fn summary(s: &Scenario, o: &RunOutput, dir: &Path) -> String {
    let mut out = String::new();
    let status = match o.status() {
        Ok(Status::Complete) => "complete".to_string(),
        Ok(Status::Diverged(e)) => format!("DIVERGED: {e}"),
        Ok(Status::Degraded { fallbacks, samples }) => {
            format!("DEGRADED: controllers fell back at {fallbacks} of {samples} samples")
        }
        Err(e) => format!("REFUSED: {e}"),
    };
    let _ = writeln!(out, "{}: {} samples, {status}", s.name, o.samples());
    if o.fallbacks() > 0 {
        let _ = writeln!(
            out,
            "warning: controllers fell back to a degraded output at {} samples",
            o.fallbacks()
        );
    }
    let _ = writeln!(
        out,
        "{:<10} {:>12} {:>12} {:>12} {:>12} {:>12} {:>10}",
        "window", "RMS e_p (m)", "max e_p (m)", "max|e3| rad", "torque TV", "energy", "peak |u|"
    );
    for w in o.metrics.results() {
        if !w.has_samples() {
            let _ = writeln!(out, "{:<10} no samples", w.name);
            continue;
        }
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
    let files = if o.trace.is_some() {
        "trace.csv and metrics.json"
    } else {
        "metrics.json"
    };
    let _ = writeln!(out, "wrote {files} to {}", dir.display());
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
    for n in wmr_scenarios::NAMES {
        let d = wmr_scenarios::builtin(n)
            .map(|s| s.description)
            .unwrap_or_default();
        let _ = writeln!(out, "  {n}: {d}");
    }
    out
}

/// A progress bar on standard error, shown only if `show` and standard error is a terminal:
/// `{bar} done/len what, elapsed, ETA`.
pub fn bar(show: bool) -> Bar {
    Bar {
        bar: ProgressBar::hidden(),
        show: show && std::io::stderr().is_terminal(),
    }
}

/// The programs' [`Progress`]: an indicatif bar (see [`bar`]).
pub struct Bar {
    bar: ProgressBar,
    show: bool,
}

impl Progress for Bar {
    fn start(&self, len: u64, what: &str) {
        if !self.show {
            return;
        }
        self.bar.set_draw_target(ProgressDrawTarget::stderr());
        self.bar.set_length(len);
        self.bar.set_position(0);
        let template =
            format!("{{bar:40}} {{pos}}/{{len}} {what}, {{elapsed}} elapsed, {{eta}} left");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            self.bar.set_style(style);
        }
        self.bar.reset();
    }

    fn advance(&self, n: u64) {
        self.bar.inc(n);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
