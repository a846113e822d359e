//! `stragen`: learn a topological map of a robot's states and plan on it, from the
//! command line. Run `stragen --help`.
//!
//! Exit codes: 0 on success, 2 on bad usage, 1 on any other error (one line on stderr).

mod generate;
mod progress;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// STRAGEN: State Trajectory Generator.
#[derive(Parser, Debug)]
#[command(name = "stragen", version, about, long_about = None)]
struct Cli {
    /// No progress bars.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate a Kanguera hand data set (CSV + layout JSON).
    Generate(generate::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args, cli.quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("stragen: error: {}", one_line(&err));
            ExitCode::from(1)
        }
    }
}

/// The error and its causes on one line.
fn one_line(err: &anyhow::Error) -> String {
    err.chain()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join(": ")
}
