//! `cargo xtask browser`: the viewer in a real browser. Runs the pipeline into
//! `target/browser/pipeline` (its `report.html` shows the hand's and the Panda's
//! viewer pages in frames), writes two `stragen view` pages (one sim 2 trajectory on its map; the Panda
//! from its URDF), and for each page and several frames the URDF joint positions that
//! `xtask/browser/test_viewer.py` hands to Pinocchio for the tips' positions. The test
//! opens every page from `file://` in the distribution's headless Chromium, driven by
//! Playwright's Python client (in the oracle venv, with Pinocchio; it drives the system
//! browser, `executable_path`, and downloads none).
//!
//! Chromium is installed with `apt-get` when it is missing and this runs as root, as on
//! CI; otherwise the command says what to install.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The browser the test drives.
pub(crate) const CHROMIUM: &str = "/usr/bin/chromium";

/// Frames checked per trajectory, spread over it (first and last included).
const FRAMES_CHECKED: usize = 7;

/// Installs the distribution's Chromium if it is missing.
fn ensure_chromium() -> Result<()> {
    if Path::new(CHROMIUM).exists() {
        return Ok(());
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| o.stdout.starts_with(b"0\n"));
    if !root {
        bail!(
            "{CHROMIUM} is missing: install the distribution's package (`sudo apt-get install \
             chromium`) and run again"
        );
    }
    println!("==> installing chromium with apt-get (the browser tests need it)");
    crate::venv::run(
        Command::new("apt-get").args(["update", "-qq"]),
        "apt-get update",
    )?;
    crate::venv::run(
        Command::new("apt-get")
            .args([
                "install",
                "-y",
                "-qq",
                "--no-install-recommends",
                "chromium",
            ])
            .env("DEBIAN_FRONTEND", "noninteractive"),
        "apt-get install chromium",
    )
}

/// `(columns, rows)` of a trajectory JSON.
fn read_trajectory(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let v: Value = serde_json::from_str(&text)?;
    let columns = serde_json::from_value(v["columns"].clone())?;
    let rows = serde_json::from_value(v["rows"].clone())?;
    Ok((columns, rows))
}

/// One trajectory of a page: frames to check with the URDF joint positions there.
/// The trajectory is found in the page by its name, the file's stem.
fn case(page: &Path, viewer: usize, urdf: &Path, file: &Path, hand: bool) -> Result<Value> {
    let (columns, rows) = read_trajectory(file)?;
    let (joints, q) = if hand {
        let r = kanguera_data::urdf_rows(&kanguera_model::Hand::kanguera(), &columns, &rows)?;
        (r.joints, r.q)
    } else {
        let model = urdf_model::Model::from_urdf_file(urdf)?;
        let index = model.actuated_columns(&columns)?;
        let joints = model
            .actuated()
            .iter()
            .map(|&j| model.joint(j).name.clone())
            .collect();
        let q = rows
            .iter()
            .map(|r| index.iter().map(|&c| r[c]).collect())
            .collect();
        (joints, q)
    };
    let n = q.len();
    let mut frames: Vec<usize> = (0..FRAMES_CHECKED)
        .map(|k| k * (n - 1) / (FRAMES_CHECKED - 1))
        .collect();
    frames.dedup();
    Ok(json!({
        "page": page,
        "viewer": viewer,
        "name": file.file_stem().map(|s| s.to_string_lossy().into_owned()),
        "urdf": urdf,
        "frames": n,
        "joints": joints,
        "checks": frames.iter().map(|&f| json!({"frame": f, "q": q[f]})).collect::<Vec<_>>(),
    }))
}

fn stragen(bin: &Path, args: &[&dyn AsRef<std::ffi::OsStr>]) -> Result<()> {
    let mut cmd = Command::new(bin);
    for a in args {
        cmd.arg(a);
    }
    crate::venv::run(&mut cmd, "stragen view")
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask browser` takes no arguments, got `{extra}`");
    }
    ensure_chromium()?;
    let python = crate::venv::python()?;
    let root = workspace_root();
    let dir = root.join("target/browser");
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(&dir)?;
    let out = dir.join("pipeline");
    let out_arg = out.display().to_string();
    crate::pipeline::run(&["--out".into(), out_arg, "--no-release".into()])?;
    crate::venv::run(
        Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()))
            .current_dir(&root)
            .args(["build", "--release", "-p", "stragen-cli"]),
        "cargo build --release -p stragen-cli",
    )?;
    let bin = root.join("target/release/stragen");
    let traj = out.join("trajectories");
    let hand_urdf = out.join("hand/kanguera.urdf");
    let panda_urdf = root.join(crate::shared::PANDA_URDF);

    // A `stragen view` page of one sim 2 trajectory (623 frames) on its map.
    let sim2 = traj.join("sim2-preserve-open-to-fist-diffusion.json");
    let sim2_page = dir.join("sim2-view.html");
    stragen(
        &bin,
        &[
            &"view",
            &"--trajectory",
            &sim2,
            &"--map",
            &out.join("maps/sim2-preserve.stragen"),
            &"-o",
            &sim2_page,
        ],
    )?;
    // The Panda from its URDF: two trajectories.
    let panda_dir = out.join("panda");
    let panda_files: Vec<PathBuf> = ["panda-roadmap-shortcut.json", "panda-optimal.json"]
        .iter()
        .map(|f| panda_dir.join(f))
        .collect();
    let panda_page = dir.join("panda-view.html");
    stragen(
        &bin,
        &[
            &"view",
            &"--urdf",
            &panda_urdf,
            &"--trajectory",
            &panda_files[0],
            &"--trajectory",
            &panda_files[1],
            &"--map",
            &panda_dir.join("panda.stragen"),
            &"--package-path",
            &root.join("fixtures/robots/packages"),
            &"-o",
            &panda_page,
        ],
    )?;

    // The report's viewers are the pipeline's pages beside it, in frames: the first and
    // last of the hand's trajectories, one of the Panda's.
    let report = out.join("report.html");
    let hand_page = out.join("view/hand.html");
    let panda_report_page = out.join("view/panda.html");
    let cases = vec![
        case(&sim2_page, 0, &hand_urdf, &sim2, true)?,
        case(&panda_page, 0, &panda_urdf, &panda_files[0], false)?,
        case(&panda_page, 0, &panda_urdf, &panda_files[1], false)?,
        case(
            &hand_page,
            0,
            &hand_urdf,
            &traj.join("sim1-fist-to-open-diffusion.json"),
            true,
        )?,
        case(
            &hand_page,
            0,
            &hand_urdf,
            &traj.join("sim2-preserve-open-to-fist-optimal.json"),
            true,
        )?,
        case(
            &panda_report_page,
            0,
            &panda_urdf,
            &panda_dir.join("panda-roadmap.json"),
            false,
        )?,
    ];
    let manifest = dir.join("manifest.json");
    crate::output::write_atomic(
        &manifest,
        serde_json::to_string_pretty(&json!({
            "chromium": CHROMIUM,
            "pages": [
                {"file": sim2_page, "viewers": 1},
                {"file": panda_page, "viewers": 1},
                {"file": hand_page, "viewers": 1},
                {"file": panda_report_page, "viewers": 1},
            ],
            "report": {"file": report, "frames": ["view/hand.html", "view/panda.html"]},
            "cases": cases,
            "screenshots": dir,
        }))?,
    )?;
    crate::venv::run(
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "-s"])
            .arg(root.join("xtask/browser"))
            .env("STRAGEN_BROWSER_CASES", &manifest),
        "pytest xtask/browser (headless Chromium)",
    )?;
    let figures = dir.join("figures.json");
    if let Ok(text) = std::fs::read_to_string(&figures) {
        println!("    browser figures ({}): {text}", figures.display());
    }
    Ok(())
}
