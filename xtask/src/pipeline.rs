//! `cargo xtask pipeline`: reproduces the paper's experiments end to end into one
//! output folder and writes `report.md`.
//!
//! Stages: the hand (URDF, cam profiles, cam-versus-pulley linearity) → the two
//! training sets → maps (train, prune, validate) → trajectories → the hand in MuJoCo
//! (trajectories replayed, self-collisions) → plots → a second
//! robot from its URDF (the Panda: babble, train, prune, plan, plots) → the viewer
//! (every trajectory in self-contained HTML pages) → `report.md` and `report.html`.

mod collisions;
mod data;
mod hand;
mod maps;
mod plans;
mod plots;
pub(crate) mod robot;
mod simulator;
pub(crate) mod viewer;

use crate::output::write_atomic;
use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use std::time::Instant;

const HELP: &str = "\
cargo xtask pipeline [--out DIR] [--small] [--no-release]

Runs every stage in release mode and writes all outputs to DIR
(default: target/pipeline). Prints the path of report.md at the end.

  --small        small data sets (L = 200 and 300, I = 500): a quick check
  --no-release   run in this build instead of re-running a release build
";

/// Options of one run.
pub(crate) struct Options {
    pub(crate) out: PathBuf,
    /// Small data sets, for a quick end-to-end check.
    pub(crate) small: bool,
    /// Stay in this build (do not re-run from a release build).
    pub(crate) no_release: bool,
}

fn parse(args: &[String]) -> Result<Option<Options>> {
    let mut out = workspace_root().join("target/pipeline");
    let (mut small, mut no_release) = (false, false);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--out" => out = PathBuf::from(it.next().context("--out needs a folder")?),
            "--small" => small = true,
            "--no-release" => no_release = true,
            "--help" | "-h" => {
                print!("{HELP}");
                return Ok(None);
            }
            other => bail!("unknown option `{other}`\n\n{HELP}"),
        }
    }
    Ok(Some(Options {
        out,
        small,
        no_release,
    }))
}

/// A section of the report, with the time its stage took.
pub(crate) struct Section {
    pub(crate) title: String,
    pub(crate) body: String,
    pub(crate) seconds: f64,
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    let Some(options) = parse(args)? else {
        return Ok(());
    };
    if !options.no_release
        && let Some(done) = crate::release::rerun_in_release("pipeline", args)
    {
        return done;
    }
    // The venv MuJoCo runs in (made once, about a minute), before the stages are timed.
    crate::venv::python()?;
    let started = Instant::now();
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("cannot create {}", options.out.display()))?;
    let mut built = Vec::new();
    let mut planned = Vec::new();
    let mut viewed = Vec::new();
    let mut fragments = Vec::new();
    let mut result = String::new();
    let sections = vec![
        timed("The hand: model details", || hand::run(&options))?,
        timed("Training sets", || data::run(&options))?,
        timed("Maps", || maps::run(&options, &mut built))?,
        timed("Trajectories", || {
            plans::run(&options, &built, &mut planned, &mut viewed, &mut result)
        })?,
        timed("The hand in MuJoCo", || simulator::run(&options, &planned))?,
        timed("Collisions: the fist and the open hand", || {
            collisions::run(&options, &built)
        })?,
        timed("Plots", || plots::run(&options, &planned, &built))?,
        timed(
            "A second robot: the Franka Emika Panda, from its URDF",
            || robot::run(&options, &mut viewed),
        )?,
        timed("The viewer", || {
            viewer::run(&options, &viewed, &mut fragments)
        })?,
    ];
    let report = render(&result, &sections, started.elapsed().as_secs_f64());
    let path = options.out.join("report.md");
    write_atomic(&path, report.as_bytes())?;
    let html = options.out.join("report.html");
    write_atomic(&html, viewer::report_html(&report, &fragments).as_bytes())?;
    println!("report: {} and {}", path.display(), html.display());
    Ok(())
}

fn timed(title: &str, stage: impl FnOnce() -> Result<String>) -> Result<Section> {
    println!("==> {title}");
    let started = Instant::now();
    let body = stage().with_context(|| format!("stage `{title}` failed"))?;
    Ok(Section {
        title: title.to_owned(),
        body,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The order a reader wants, whatever order the stages run in: the result first, then
/// the maps and plans, the model's details after them, the second robot and the viewers
/// last.
const READING_ORDER: [&str; 9] = [
    "Maps",
    "Trajectories",
    "Plots",
    "The hand in MuJoCo",
    "Collisions: the fist and the open hand",
    "The hand: model details",
    "Training sets",
    "A second robot: the Franka Emika Panda, from its URDF",
    "The viewer",
];

fn render(result: &str, sections: &[Section], total: f64) -> String {
    let mut out = String::from(
        "# STRAGEN pipeline report\n\n\
         The paper's two simulations of the Kanguera hand reproduced end to end (spec and paper \
         parameters, seed 0): the hand's model, its training sets, maps trained and pruned, the \
         closed fist ↔ open hand plans, and a second robot from its URDF.\n\n\
         ## The result: the paper's table beside ours\n\n",
    );
    out.push_str(result);
    out.push('\n');
    let rank = |title: &str| {
        READING_ORDER
            .iter()
            .position(|t| *t == title)
            .unwrap_or(READING_ORDER.len())
    };
    let mut ordered: Vec<&Section> = sections.iter().collect();
    ordered.sort_by_key(|s| rank(&s.title));
    for s in ordered {
        out.push_str(&format!("## {}\n\n{}\n", s.title, s.body));
    }
    out.push_str("## Run times\n\n| stage | seconds |\n|---|---:|\n");
    for s in sections {
        out.push_str(&format!("| {} | {:.3} |\n", s.title, s.seconds));
    }
    out.push_str(&format!("| **total** | {total:.3} |\n"));
    out
}
