//! `stragen`: learn a topological map of a robot's states and plan on it, from the
//! command line. Run `stragen --help`.
//!
//! Exit codes: 0 on success, 2 on bad usage, 1 on any other error (one line on stderr).

mod common;
mod generate;
mod mapcmd;
mod plancmd;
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
    /// Generate a data set (CSV + layout JSON): the Kanguera hand, or any robot with --urdf.
    Generate(generate::Args),
    /// Train a map on a CSV of any layout.
    Train(mapcmd::TrainArgs),
    /// Prune a trained map (used nodes and edges from Motor Babbling draws).
    Prune(mapcmd::PruneArgs),
    /// Validation error of a map on data.
    Validate(mapcmd::ValidateArgs),
    /// Counts, parameters, components and degree histogram of a map.
    Inspect(mapcmd::InspectArgs),
    /// Plan a trajectory between two (possibly partial) states.
    Plan(plancmd::PlanArgs),
    /// Pattern completion: the whole vector of the node best matching a partial state.
    Complete(plancmd::CompleteArgs),
    /// Export a map's nodes and edges as JSON or GraphML.
    Export(plancmd::ExportArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args, cli.quiet),
        Command::Train(args) => mapcmd::train(args, cli.quiet),
        Command::Prune(args) => mapcmd::prune(args, cli.quiet),
        Command::Validate(args) => mapcmd::validate_cmd(args),
        Command::Inspect(args) => mapcmd::inspect(args),
        Command::Plan(args) => plancmd::plan(args),
        Command::Complete(args) => plancmd::complete_cmd(args),
        Command::Export(args) => plancmd::export(args),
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
