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
mod importcmd;
mod learncmd;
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
    /// No progress bars and no `wrote FILE` lines (results, warnings and errors are
    /// still printed).
    #[arg(long, short = 'q', global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate a data set (CSV + layout JSON): the Kanguera hand, or any robot with --urdf.
    Generate(generate::Args),
    /// Import a ROS recording's joint states (rosbag2: MCAP or SQLite3; ROS 1 .bag) as a data set
    /// (CSV + layout JSON), with --urdf its tips and torques computed by the model.
    Import(importcmd::ImportArgs),
    /// Train a map on a CSV of any layout (or continue a map's training with --map).
    Train(mapcmd::TrainArgs),
    /// Let a map learn from rows as they arrive (CSV or JSON lines on standard input),
    /// checkpointing it.
    Learn(learncmd::LearnArgs),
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

impl Command {
    /// The files the command reads and writes, by option ([`common::Files`]).
    fn files(&self) -> common::Files {
        match self {
            Command::Generate(a) => a.files(),
            Command::Import(a) => a.files(),
            Command::Train(a) => a.files(),
            Command::Learn(a) => a.files(),
            Command::Prune(a) => a.files(),
            Command::Validate(a) => a.files(),
            Command::Inspect(a) => a.files(),
            Command::Plan(a) => a.files(),
            Command::Roadmap(a) => a.files(),
            Command::Complete(a) => a.files(),
            Command::Export(a) => a.files(),
            Command::View(a) => a.files(),
            Command::Check(a) => a.files(),
            Command::Srdf(a) => a.files(),
        }
    }
}

fn main() -> ExitCode {
    // SIGINT or SIGTERM during a write: remove the temporary file (the target keeps its
    // old content) and end as a shell expects, with 130.
    // `learn` streaming is asked to stop instead, after a complete checkpoint; a second
    // signal ends it at once (the last checkpoint complete).
    let _ = ctrlc::set_handler(|| {
        use std::sync::atomic::Ordering;
        if learncmd::STREAMING.load(Ordering::SeqCst)
            && !learncmd::STOP.swap(true, Ordering::SeqCst)
        {
            return;
        }
        stragen_groups::fsio::remove_active_temporaries();
        std::process::exit(130);
    });
    let cli = Cli::parse();
    // One check for every command, before any work: no output is one of its inputs.
    if let Err(err) = cli.command.files().refuse_overwrite() {
        errln!("stragen: error: {}", one_line(&err));
        return ExitCode::from(1);
    }
    let result = match cli.command {
        Command::Generate(args) => generate::run(args, cli.quiet),
        Command::Import(args) => importcmd::import(args, cli.quiet),
        Command::Train(args) => mapcmd::train(args, cli.quiet),
        Command::Learn(args) => learncmd::learn(args, cli.quiet),
        Command::Prune(args) => mapcmd::prune(args, cli.quiet),
        Command::Validate(args) => mapcmd::validate_cmd(args),
        Command::Inspect(args) => mapcmd::inspect(args),
        Command::Plan(args) => plancmd::plan(*args, cli.quiet),
        Command::Roadmap(args) => plancmd::roadmap_cmd(args, cli.quiet),
        Command::Complete(args) => plancmd::complete_cmd(args, cli.quiet),
        Command::Export(args) => plancmd::export(args, cli.quiet),
        Command::View(args) => viewcmd::view(args, cli.quiet),
        Command::Check(args) => collidecmd::check(args, cli.quiet),
        Command::Srdf(args) => collidecmd::srdf(args, cli.quiet),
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// A command line of each command that parses (its files need not exist).
    const BASES: &[&[&str]] = &[
        &["generate", "-o", "d.csv"],
        &["import", "--bag", "b.mcap", "-o", "d.csv"],
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "m.stragen",
        ],
        &["prune", "--map", "m.stragen", "--data", "d.csv"],
        &["validate", "--map", "m.stragen", "--data", "d.csv"],
        &["inspect", "--map", "m.stragen"],
        &["plan", "--map", "m.stragen", "--from", "a=1", "--to", "a=2"],
        &["roadmap", "--map", "m.stragen", "-o", "r.roadmap"],
        &["complete", "--map", "m.stragen", "--query", "a=1"],
        &["export", "--map", "m.stragen", "-o", "m.json"],
        &["view", "--trajectory", "t.json", "-o", "v.html"],
        &["check", "t.json"],
        &["learn", "--map", "m.stragen", "--stream", "-"],
        &["srdf", "--urdf", "r.urdf", "-o", "r.srdf"],
    ];

    /// Options given as text that may name a file (a query: a file or `name=value,…`).
    const QUERY_OPTIONS: &[(&str, &str)] = &[
        ("plan", "--from"),
        ("plan", "--to"),
        ("complete", "--query"),
    ];

    /// Options that take another's place: (command, option, the option it replaces).
    const REPLACES: &[(&str, &str, &str)] = &[("train", "--map", "--layout")];

    /// `base` with `flag` given `value` (its value replaced if it is there, and an option
    /// it takes the place of removed); a positional (`flag` None) replaces the first word
    /// after the command.
    fn with(base: &[&str], flag: Option<&str>, value: &str) -> Vec<String> {
        let mut argv: Vec<String> = std::iter::once("stragen")
            .chain(base.iter().copied())
            .map(str::to_owned)
            .collect();
        match flag {
            None => argv[2] = value.to_owned(),
            Some(flag) => {
                match argv.iter().position(|a| a == flag) {
                    Some(k) => argv[k + 1] = value.to_owned(),
                    None => argv.extend([flag.to_owned(), value.to_owned()]),
                }
                let command = argv[1].clone();
                for (_, _, replaced) in REPLACES
                    .iter()
                    .filter(|(c, f, _)| *c == command && *f == flag)
                {
                    if let Some(k) = argv.iter().position(|a| a == replaced) {
                        argv.drain(k..k + 2);
                    }
                }
            }
        }
        argv
    }

    /// Where a path option lands in its command's files: `Some(true)` an output,
    /// `Some(false)` an input or a file rewritten in place, `None` nowhere.
    fn role(files: &common::Files, path: &std::path::Path) -> Option<bool> {
        if files.outputs.iter().any(|(_, p)| p == path) {
            Some(true)
        } else if files
            .inputs
            .iter()
            .chain(&files.in_place)
            .any(|(_, p)| p == path)
        {
            Some(false)
        } else {
            None
        }
    }

    /// Every path option of every command: (command, its base, the option's flag, and
    /// whether it is an output), checking that each is listed by `files()`.
    fn path_options() -> Vec<(String, &'static [&'static str], Option<String>, bool)> {
        let path_type = clap::builder::ValueParser::path_buf().type_id();
        let mut found = Vec::new();
        for command in Cli::command().get_subcommands() {
            let name = command.get_name();
            let base = *BASES
                .iter()
                .find(|b| b[0] == name)
                .unwrap_or_else(|| panic!("add a command line of `{name}` to BASES"));
            for arg in command.get_arguments() {
                if arg.get_value_parser().type_id() != path_type {
                    continue;
                }
                // The short form when there is one, as the command lines give it.
                let flag = arg
                    .get_short()
                    .map(|s| format!("-{s}"))
                    .or_else(|| arg.get_long().map(|l| format!("--{l}")));
                let value = format!("/nonexistent/{name}-{}", arg.get_id());
                let argv = with(base, flag.as_deref(), &value);
                let cli = Cli::try_parse_from(&argv)
                    .unwrap_or_else(|e| panic!("{argv:?} does not parse: {e}"));
                let role = role(&cli.command.files(), std::path::Path::new(&value));
                let output = role.unwrap_or_else(|| {
                    panic!(
                        "`stragen {name}`: its option {} is neither an input nor an output of files()",
                        flag.as_deref().unwrap_or("(positional)")
                    )
                });
                found.push((name.to_owned(), base, flag, output));
            }
        }
        found
    }

    /// Every path option of every command is one of its inputs or outputs, so `main`'s
    /// overwrite check sees it: a new command or option cannot be left out.
    #[test]
    fn every_path_option_is_an_input_or_an_output() {
        let found = path_options();
        assert!(found.len() >= 30, "only {} path options found", found.len());
        assert!(found.iter().filter(|o| o.3).count() >= 14);
        // Queries that are files are inputs.
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("q.csv");
        std::fs::write(&file, "a\n1\n").unwrap();
        for (name, flag) in QUERY_OPTIONS {
            let base = BASES.iter().find(|b| b[0] == *name).unwrap();
            let argv = with(base, Some(flag), file.to_str().unwrap());
            let cli = Cli::try_parse_from(&argv).unwrap();
            assert!(
                cli.command.files().inputs.iter().any(|(_, p)| p == &file),
                "`stragen {name} {flag} FILE`: the file is not an input"
            );
        }
    }

    /// Every output of every command is refused over each of its inputs and other
    /// outputs (one existing file given to both options), but for `prune -o` over its
    /// own `--map`.
    #[test]
    fn every_output_over_every_input_is_refused() {
        let options = path_options();
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("precious");
        std::fs::write(&file, "x").unwrap();
        let file = file.to_str().unwrap();
        let mut refused = 0;
        for (name, base, out_flag, _) in options.iter().filter(|o| o.3) {
            for (_, _, other, _) in options.iter().filter(|o| &o.0 == name && o.2 != *out_flag) {
                let argv = with(base, other.as_deref(), file);
                let argv: Vec<&str> = argv.iter().map(String::as_str).skip(1).collect();
                let argv = with(&argv, out_flag.as_deref(), file);
                let cli = Cli::try_parse_from(&argv).unwrap();
                let result = cli.command.files().refuse_overwrite();
                if matches!(name.as_str(), "prune" | "learn") && other.as_deref() == Some("--map") {
                    assert!(result.is_ok(), "{argv:?}");
                    continue;
                }
                let err = result.expect_err(&format!("{argv:?} is not refused"));
                assert!(
                    err.to_string().contains("refusing to overwrite"),
                    "{argv:?}: {err}"
                );
                refused += 1;
            }
        }
        assert!(refused >= 40, "only {refused} pairs refused");
    }
}
