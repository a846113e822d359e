//! Project automation. Run `cargo xtask help`.

mod browser;
mod ci;
mod collisions;
mod fuzz;
mod generate;
mod mujoco;
mod ompl;
mod oracles;
mod output;
mod pipeline;
mod python;
mod release;
mod roadmap;
mod scale;
mod shared;
mod states;
mod venv;

use anyhow::{Result, bail};

const HELP: &str = "\
cargo xtask <command>

`cargo xtask` runs this crate from a release build: the first build compiles every
dependency optimized (cargo shows its progress; see the README for how long it takes).

Commands:
  pipeline   the paper's experiments end to end, into target/pipeline (--out DIR)
  generate   `stragen generate` in release, printing rows/s and peak memory (--help)
  fuzz       each fuzz target for --seconds N (cargo-fuzz, nightly)
  roadmap    roadmap planning and shortcutting measured on a babbled Panda (--help)
  ompl       the roadmap planner against OMPL's PRM* and RRTConnect on the same problem,
             two babbled arms (--help; OMPL's wheel in the oracle venv)
  scale      the thousand-fold run: 10^6 samples, train, prune, plan (--help)
  states     plans a robot can execute: every row against the robot's model, the limits,
             the ends, the known training rows, on the Panda, the UR5 and the hand
  collisions collision checking measured on a babbled Panda: the matrix, a 10^4-node map
             and its roadmap prepared with collisions, plan times with against without
  oracles    urdf-model against Pinocchio and MuJoCo, the hand's URDF in pybullet, yourdfpy
             and urdfdom, map exports against networkx (a venv of pinned wheels in target/)
  python     the Python package: pip install ./crates/stragen-py in a venv, pytest (--bench:
             figures against the Rust calls)
  browser    the viewer in headless Chromium (installed with apt-get when missing): the
             pipeline's report.html and `stragen view` pages against Pinocchio's tips
  ci         fmt check, unused dependencies (cargo machete), clippy (warnings denied, the
             benches compiled), every test in release (property tests with 2048 cases),
             the oracles, python, browser, docs
  help       this text
";

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("ci") => ci::run(&args[1..]),
        Some("pipeline") => pipeline::run(&args[1..]),
        Some("generate") => generate::run(&args[1..]),
        Some("fuzz") => fuzz::run(&args[1..]),
        Some("scale") => scale::run(&args[1..]),
        Some("roadmap") => roadmap::run(&args[1..]),
        Some("ompl") => ompl::run(&args[1..]),
        Some("states") => states::run(&args[1..]),
        Some("collisions") => collisions::run(&args[1..]),
        Some("oracles") => oracles::run(&args[1..]),
        Some("python") => python::run_python(&args[1..]),
        Some("browser") => browser::run(&args[1..]),
        Some("help" | "--help" | "-h") | None => {
            print!("{HELP}");
            Ok(())
        }
        Some(other) => bail!("unknown command `{other}`\n\n{HELP}"),
    }
}
