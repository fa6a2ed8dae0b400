//! The paper study: `cargo run --release --bin paper [-- --out DIR]`.
//!
//! Runs `paper-smdc`, `paper-smdc-atan` and `paper-asmdc` (and each on the exact plant, for
//! claim 1), writes their traces and metrics, the panels of Figs 3 and 4 as SVG, prints the
//! window table and checks the paper's four claims. Exit status 1 if a claim fails.

use clap::Parser;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_report::{output, ResultDir};
use wmr_studies::cli::{self, complain, say};
use wmr_studies::paper::{self, claims, figure, table, LawRun};
use wmr_studies::StudyError;

#[derive(Parser)]
#[command(about = "Reproduce Koubaa et al. (2015): Figs 3 and 4, window metrics, the four claims")]
struct Args {
    /// Output folder.
    #[arg(long, default_value = "out/paper")]
    out: PathBuf,
    /// Replace the --out folder even if it holds files wmr did not write (never the current or
    /// home folder).
    #[arg(long)]
    force: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            complain(&e.to_string());
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

fn run(args: &Args) -> Result<bool, StudyError> {
    let started = std::time::Instant::now();
    let dir = ResultDir::options("paper")
        .force(args.force)
        .begin(&args.out)?;
    let smdc = LawRun::new("paper-smdc")?;
    let atan = LawRun::new("paper-smdc-atan")?;
    let asmdc = LawRun::new("paper-asmdc")?;
    let mut files = vec![];
    for r in [&smdc, &atan, &asmdc] {
        output::write(&dir, &r.scenario.name, &r.scenario, &r.varied)?;
        files.push(format!("{}/{{trace.csv, metrics.json}}", r.scenario.name));
    }
    files.extend(figure(smdc.trace(), "fig3", "SMDC (sgn)", &dir)?);
    files.extend(figure(asmdc.trace(), "fig4", "ASMDC", &dir)?);

    let mut text = String::from("Koubaa et al. 2015, section 4: backstepping + SMDC / ASMDC, m 4 -> 6 kg, I 3.75 -> 5 kg m^2, delta = (2 sin 3t, 2 cos 3t) for t > 10 s\n\n");
    let _ = writeln!(text, "{}", table(&[&smdc, &atan, &asmdc]));
    let checked = claims(&smdc, &asmdc);
    for c in &checked {
        let _ = writeln!(
            text,
            "claim {} [{}] {}: {}",
            c.number,
            if c.pass { "pass" } else { "FAIL" },
            c.statement,
            c.detail
        );
    }
    paper::page::page(&dir, &[&smdc, &atan, &asmdc], &checked, started)?;
    files.push("index.html".into());
    let out = dir.commit()?;
    let _ = writeln!(text, "\nwrote to {}: {}", out.display(), files.join(", "));
    say(&text).map_err(|_| StudyError::io("standard output")(std::io::Error::other("closed")))?;
    Ok(checked.iter().all(|c| c.pass))
}
