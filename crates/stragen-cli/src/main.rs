//! `stragen`: learn a topological map of a robot's states and plan on it, from the
//! command line. Run `stragen --help`.
//!
//! Exit codes: 0 on success, 2 on bad usage, 1 on any other error (one line on stderr),
//! 130 on an interrupt (SIGINT or SIGTERM: the file being written keeps its old content).

/// `println!` that returns an error instead of panicking when standard output is closed
/// or full; `main` ends quietly on a closed pipe (like other Unix tools) and with exit 1
/// and a message on any other failure.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| anyhow::Error::from(e).context("cannot write to standard output"))
    }};
}

/// `print!`, the same way as [`outln`].
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| anyhow::Error::from(e).context("cannot write to standard output"))
    }};
}

/// `eprintln!` that never panics (a closed standard error loses the message).
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

mod collidecmd;
mod common;
mod generate;
mod mapcmd;
mod plancmd;
mod progress;
mod viewcmd;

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
    Plan(Box<plancmd::PlanArgs>),
    /// Build a map's roadmap of known segments once, for `plan --roadmap` to reuse.
    Roadmap(plancmd::RoadmapArgs),
    /// Pattern completion: the whole vector of the node best matching a partial state.
    Complete(plancmd::CompleteArgs),
    /// Export a map's nodes and edges as JSON or GraphML.
    Export(plancmd::ExportArgs),
    /// Write a self-contained HTML page of the robot playing trajectories.
    View(viewcmd::ViewArgs),
    /// Collisions of every row and segment of a trajectory or data set (exit 1 if any).
    Check(collidecmd::CheckArgs),
    /// Compute a URDF robot's allowed-collision matrix (as MoveIt's setup assistant) and
    /// write it as SRDF.
    Srdf(collidecmd::SrdfArgs),
}

fn main() -> ExitCode {
    // SIGINT or SIGTERM during a write: remove the temporary file (the target keeps its
    // old content) and end as a shell expects, with 130.
    let _ = ctrlc::set_handler(|| {
        stragen_groups::fsio::remove_active_temporaries();
        std::process::exit(130);
    });
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args, cli.quiet),
        Command::Train(args) => mapcmd::train(args, cli.quiet),
        Command::Prune(args) => mapcmd::prune(args, cli.quiet),
        Command::Validate(args) => mapcmd::validate_cmd(args),
        Command::Inspect(args) => mapcmd::inspect(args),
        Command::Plan(args) => plancmd::plan(*args),
        Command::Roadmap(args) => plancmd::roadmap_cmd(args),
        Command::Complete(args) => plancmd::complete_cmd(args),
        Command::Export(args) => plancmd::export(args),
        Command::View(args) => viewcmd::view(args),
        Command::Check(args) => collidecmd::check(args),
        Command::Srdf(args) => collidecmd::srdf(args),
    };
    // What is still buffered must reach standard output too (a full disk shows here).
    let result = result.and_then(|()| {
        use std::io::Write as _;
        std::io::stdout()
            .flush()
            .map_err(|e| anyhow::Error::from(e).context("cannot write to standard output"))
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if closed_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            errln!("stragen: error: {}", one_line(&err));
            ExitCode::from(1)
        }
    }
}

/// `true` if the error is standard output's reader having gone (`stragen … | head`).
fn closed_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// The error and its causes on one line.
fn one_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain().map(ToString::to_string) {
        // Many errors already say their cause ("cannot read x: No such file…"): say it once.
        if line.ends_with(&cause) || line.contains(&format!("{cause}:")) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&cause);
    }
    line
}
