//! The robustness study: the paper's two torque laws (SMDC with sgn, ASMDC) over the same
//! Monte Carlo uncertainty set (the same draws run for run), and which is more robust.
//!
//! `cargo run --release --bin robustness [-- --runs N --seed S --threshold M --out DIR]`
//! writes `DIR/<law>/{runs.csv, summary.json, histogram.svg}` (default `out/robustness`).

use clap::Parser;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_report::ResultDir;
use wmr_scenarios::UnknownScenario;
use wmr_studies::cli::{self, complain, say};
use wmr_studies::montecarlo::{self, Flags};
use wmr_studies::{robustness, StudyError};

#[derive(Parser)]
#[command(about = "Monte Carlo robustness of the paper's SMDC and ASMDC")]
struct Args {
    #[arg(long, default_value_t = 200)]
    runs: u64,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Success threshold on the max position error after 15 s (m).
    #[arg(long, default_value_t = 0.01)]
    threshold: f64,
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, default_value = "out/robustness")]
    out: PathBuf,
    /// Replace the --out folder even if it holds files wmr did not write (never the current or
    /// home folder).
    #[arg(long)]
    force: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let a = Args::parse();
    match run(&a) {
        Ok(text) => ExitCode::from(say(&text).err().unwrap_or(cli::DONE)),
        Err(e) => {
            complain(&e.to_string());
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

fn run(a: &Args) -> Result<String, StudyError> {
    let started = std::time::Instant::now();
    montecarlo::check_threads(a.threads)?;
    let dir = ResultDir::options("robustness")
        .force(a.force)
        .begin(&a.out)?;
    let mut text = String::new();
    let (mut studies, mut scenarios) = (Vec::new(), Vec::new());
    for name in ["paper-smdc", "paper-asmdc"] {
        let s = wmr_scenarios::builtin(name).ok_or_else(|| UnknownScenario::new(name))?;
        let flags = Flags {
            runs: Some(a.runs),
            seed: Some(a.seed),
            threshold: Some(a.threshold),
            transient: None,
        };
        let spec = montecarlo::spec_with(&s, &flags)?;
        let study = montecarlo::run(&s, &spec, a.threads, &cli::bar(!a.quiet))?;
        montecarlo::write(&dir, name, &study)?;
        text += &study.summary().text();
        studies.push(study);
        scenarios.push(s);
    }
    let (smdc, asmdc) = (&studies[0], &studies[1]);
    let (s, t) = (smdc.summary(), asmdc.summary());
    let better = smdc
        .runs
        .iter()
        .zip(&asmdc.runs)
        .filter(|(a, b)| b.diverged.is_none() && b.post.position.max < a.post.position.max)
        .count();
    let _ = writeln!(
        text,
        "paired: ASMDC has the smaller post-transient max error in {better} of {} identical draws",
        a.runs
    );
    let verdict = if t.ci95.0 > s.ci95.1 {
        "ASMDC is more robust: its success interval lies entirely above SMDC's"
    } else if s.ci95.0 > t.ci95.1 {
        "SMDC is more robust: its success interval lies entirely above ASMDC's"
    } else {
        "the success intervals overlap: neither law is more robust at 95% on this threshold"
    };
    let _ = writeln!(
        text,
        "verdict: {verdict} (SMDC {:.3} [{:.3}, {:.3}], ASMDC {:.3} [{:.3}, {:.3}])",
        s.success_probability, s.ci95.0, s.ci95.1, t.success_probability, t.ci95.0, t.ci95.1
    );
    robustness::page(&dir, &scenarios, &studies, verdict, started)?;
    let out = dir.commit()?;
    let _ = writeln!(text, "wrote to {}", out.display());
    Ok(text)
}
