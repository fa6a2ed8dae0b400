//! The `wmr` program: run a scenario, show a built-in, list the plug-ins.
//!
//! Exit status: 0 on success; 1 when a run diverged (its trace up to there and a `diverged`
//! status are written); 2 when the input is refused (nothing is written).

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_studies::{builtin, cli, montecarlo, output};

#[derive(Parser)]
#[command(
    name = "wmr",
    version,
    about = "Simulate and compare trajectory-tracking controllers of differential-drive robots"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a built-in scenario or a scenario file; write DIR/trace.csv and DIR/metrics.json.
    Run {
        /// A built-in name (see `wmr list`) or a path to a TOML scenario file.
        scenario: String,
        /// Output folder [default: out/NAME, NAME the scenario's name].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print a built-in scenario as TOML (that `wmr run` accepts back unchanged).
    Show {
        /// A built-in name.
        name: String,
    },
    /// Run a scenario many times over its `[montecarlo]` uncertainty set (or the default one);
    /// write DIR/runs.csv, DIR/summary.json and DIR/histogram.svg.
    Montecarlo {
        /// A built-in name or a path to a TOML scenario file.
        scenario: String,
        /// Number of runs [default: the file's, else 100].
        #[arg(long)]
        runs: Option<u64>,
        /// Seed of every draw [default: the file's, else 0].
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Success threshold on the post-transient max position error, m [default: 0.01].
        #[arg(long)]
        threshold: Option<f64>,
        /// Start of the post-transient window, s [default: 15].
        #[arg(long)]
        transient: Option<f64>,
        /// Output folder [default: out/NAME-montecarlo].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Tune the scenario's `[tune]` parameters by CMA-ES over Monte Carlo draws; write
    /// DIR/tuned.toml, DIR/history.csv, DIR/report.json and DIR/convergence.svg.
    Tune {
        /// A built-in name or a path to a TOML scenario file with a `[tune]` table.
        scenario: String,
        /// Objective evaluations [default: the table's].
        #[arg(long)]
        budget: Option<u64>,
        /// Seed of the training draws and the optimizer [default: the table's].
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder [default: out/NAME-tune].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// List every registered plug-in with its parameters and defaults, and the built-ins.
    List,
}

fn main() -> ExitCode {
    match Args::parse().command {
        Command::Run { scenario, out } => {
            let s = match cli::load(&scenario) {
                Ok(s) => s,
                Err(e) => return refuse(&e),
            };
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
            let outcome = output::run(&s);
            if let Err(e) = output::write(&dir, &s, &outcome) {
                return refuse(&e);
            }
            print!("{}", cli::summary(&s, &outcome, &dir));
            match &outcome.result {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!(
                        "error: {}: {e}; the trace up to there is in {}",
                        s.name,
                        dir.join("trace.csv").display()
                    );
                    ExitCode::from(1)
                }
            }
        }
        Command::Show { name } => match builtin::builtin(&name) {
            Some(s) => {
                print!("{}", s.to_toml());
                ExitCode::SUCCESS
            }
            None => refuse(&cli::unknown_builtin(&name)),
        },
        Command::Montecarlo {
            scenario,
            runs,
            seed,
            threads,
            threshold,
            transient,
            out,
        } => {
            let s = match cli::load(&scenario) {
                Ok(s) => s,
                Err(e) => return refuse(&e),
            };
            let spec = montecarlo::spec_with(&s, runs, seed, threshold, transient);
            if threads == Some(0) {
                return refuse(&"--threads must be >= 1");
            }
            let study = match montecarlo::run(&s, &spec, threads, std::io::stderr().is_terminal()) {
                Ok(study) => study,
                Err(e) => return refuse(&e),
            };
            let dir =
                out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-montecarlo", s.name)));
            if let Err(e) = montecarlo::write(&dir, &study) {
                return refuse(&e);
            }
            print!("{}", study.summary().text());
            println!(
                "wrote {}, {} and {}",
                dir.join("runs.csv").display(),
                dir.join("summary.json").display(),
                dir.join("histogram.svg").display()
            );
            ExitCode::SUCCESS
        }
        Command::Tune {
            scenario,
            budget,
            seed,
            threads,
            out,
        } => match wmr_studies::tune::command(
            &scenario,
            budget,
            seed,
            threads,
            out,
            std::io::stderr().is_terminal(),
        ) {
            Ok(text) => {
                print!("{text}");
                ExitCode::SUCCESS
            }
            Err(e) => refuse(&e),
        },
        Command::List => {
            print!("{}", cli::list());
            ExitCode::SUCCESS
        }
    }
}

fn refuse(message: &dyn std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(2)
}
