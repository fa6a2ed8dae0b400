//! Where a report comes from: program, version, commit, command line, scenarios, seeds,
//! machine, date and wall time.

use super::text::escape;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use wmr_core::Scenario;

/// The provenance block of a report.
#[derive(Clone, Debug)]
pub struct Provenance {
    /// The program (`paper`, `wmr montecarlo`, ...).
    pub program: String,
    /// Its version.
    pub version: String,
    /// `git rev-parse HEAD` of the source tree (or of the working folder), or `unknown`.
    pub commit: String,
    /// The command line, quoted for a POSIX shell.
    pub command_line: String,
    /// (name, TOML) of every scenario run.
    pub scenarios: Vec<(String, String)>,
    /// What the seeds were, one line each.
    pub seeds: Vec<String>,
    /// The machine's name.
    pub hostname: String,
    /// Its CPUs.
    pub cpus: usize,
    /// Its operating system.
    pub os: String,
    /// UTC, ISO 8601.
    pub date: String,
    /// The program's wall time up to the page.
    pub wall_time: Duration,
}

impl Provenance {
    /// What can be found out now about `program`, which started at `started`.
    pub fn collect(program: &str, started: Instant) -> Self {
        Self {
            program: program.to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: git_commit(),
            command_line: command_line(),
            scenarios: vec![],
            seeds: vec![],
            hostname: hostname(),
            cpus: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            os: os(),
            date: utc_date(SystemTime::now()),
            wall_time: started.elapsed(),
        }
    }

    /// Adds a scenario (as the TOML that `wmr run` accepts back).
    pub fn scenario(mut self, s: &Scenario) -> Self {
        self.scenarios.push((s.name.clone(), s.to_toml()));
        self
    }

    /// Adds a line about the seeds.
    pub fn seed(mut self, what: impl Into<String>) -> Self {
        self.seeds.push(what.into());
        self
    }

    pub(super) fn html(&self) -> String {
        let mut h = String::from("<h2>Provenance</h2>\n<dl class=\"provenance\">\n");
        let mut row = |k: &str, v: &str| {
            let _ = writeln!(h, "<dt>{}</dt><dd>{}</dd>", escape(k), escape(v));
        };
        row("program", &format!("{} {}", self.program, self.version));
        row("git commit", &self.commit);
        row("command line", &self.command_line);
        row(
            "seeds",
            &if self.seeds.is_empty() {
                "none".to_string()
            } else {
                self.seeds.join("; ")
            },
        );
        row(
            "machine",
            &format!("{} ({} CPUs, {})", self.hostname, self.cpus, self.os),
        );
        row("date", &self.date);
        row(
            "wall time",
            &format!("{:.2} s", self.wall_time.as_secs_f64()),
        );
        h.push_str("</dl>\n");
        for (name, toml) in &self.scenarios {
            let _ = writeln!(
                h,
                "<details class=\"scenario\"><summary>scenario <code>{}</code> (TOML)</summary><pre>{}</pre></details>",
                escape(name),
                escape(toml)
            );
        }
        h
    }
}

/// The provenance line about the seeds of `s`: its sensor noise seed, or that it has none.
pub fn sensor_seed(s: &Scenario) -> String {
    if s.sim.sensor.is_ideal() {
        format!("{}: none (no sensor noise: deterministic)", s.name)
    } else {
        format!("{}: sensor noise seed {}", s.name, s.sim.sensor.seed)
    }
}

/// The commit of the source tree this program was built from, when it is still there and
/// a git repository, else of the working folder; `unknown` without git or a repository.
/// ` (uncommitted changes)` is appended when the tree differs from it.
fn git_commit() -> String {
    let source = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [Some(source).filter(|p| p.exists()), Some(Path::new("."))];
    for dir in dirs.into_iter().flatten() {
        let git = |args: &[&str]| {
            Command::new("git")
                .args(args)
                .current_dir(dir)
                .output()
                .ok()
                .filter(|o| o.status.success())
                .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        };
        if let Some(head) = git(&["rev-parse", "HEAD"]).filter(|h| !h.is_empty()) {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            return if dirty {
                format!("{head} (uncommitted changes)")
            } else {
                head
            };
        }
    }
    "unknown".to_string()
}

/// The command line, each argument quoted for a POSIX shell when it needs it.
fn command_line() -> String {
    std::env::args()
        .map(|a| {
            let plain = !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
            if plain {
                a
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn hostname() -> String {
    let read = |p: &str| {
        std::fs::read_to_string(p)
            .ok()
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
    };
    read("/proc/sys/kernel/hostname")
        .or_else(|| read("/etc/hostname"))
        .or_else(|| std::env::var("HOSTNAME").ok())
        .or_else(|| std::env::var("COMPUTERNAME").ok())
        .unwrap_or_else(|| "unknown".to_string())
}

fn os() -> String {
    let pretty = std::fs::read_to_string("/etc/os-release")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("PRETTY_NAME="))
                .map(|v| v.trim_matches('"').to_string())
        });
    let base = format!("{} {}", std::env::consts::OS, std::env::consts::ARCH);
    match pretty {
        Some(p) => format!("{base}, {p}"),
        None => base,
    }
}

/// `t` as `YYYY-MM-DDTHH:MM:SSZ` (UTC; the civil calendar from days since 1970, after
/// Howard Hinnant's `civil_from_days`).
pub fn utc_date(t: SystemTime) -> String {
    let secs = t
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + (m <= 2) as i64;
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_are_civil_utc() {
        let at = |s: u64| utc_date(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        assert_eq!(at(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(at(1_700_000_000), "2023-11-14T22:13:20Z");
        assert_eq!(at(4_102_444_799), "2099-12-31T23:59:59Z");
    }
}
