//! Python venvs, each from a file of pinned requirements and made again when that file
//! changes: the outside oracles' (Pinocchio, MuJoCo, …) in `target/oracle-venv` from
//! `xtask/oracles/requirements.txt` ([`ORACLE`]), the Python package's tests' in
//! `target/py-venv`. Needs only `python3` with `venv` and the package index.
//!
//! Here rather than in xtask so that the launcher can make the oracle venv while cargo
//! builds xtask (pip is mostly network and unpacking; the build is the two cores'):
//! xtask then finds it ready.

use std::io;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The oracle venv: its folder and its requirements, relative to the workspace root.
pub const ORACLE: (&str, &str) = ("target/oracle-venv", "xtask/oracles/requirements.txt");

/// Whether the venv in `dir` was made from exactly the `requirements` file as it is now.
pub fn is_ready(root: &Path, (dir, requirements): (&str, &str)) -> bool {
    let venv = root.join(dir);
    let stamp = std::fs::read_to_string(venv.join("requirements.installed"));
    let wanted = std::fs::read_to_string(root.join(requirements));
    venv.join("bin/python").exists() && matches!((stamp, wanted), (Ok(s), Ok(w)) if s == w)
}

/// The Python of the venv in `dir` (relative to `root`) made from the pinned
/// `requirements` file, made or brought up to date first (pip's lines passed through by
/// [`crate::run`]). The errors name the file or the command.
pub fn python_for(root: &Path, (dir, requirements): (&str, &str)) -> io::Result<PathBuf> {
    let venv = root.join(dir);
    let python = venv.join("bin/python");
    let requirements = root.join(requirements);
    let wanted = std::fs::read_to_string(&requirements).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!("cannot read {}: {e}", requirements.display()),
        )
    })?;
    let stamp = venv.join("requirements.installed");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == wanted) {
        return Ok(python);
    }
    println!(
        "==> making the venv {} from {} (pinned wheels from the package index: 1–2 minutes)",
        venv.display(),
        requirements.display()
    );
    if venv.exists() {
        std::fs::remove_dir_all(&venv)?;
    }
    let host = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_owned());
    succeed(
        Command::new(&host).args(["-m", "venv"]).arg(&venv),
        "python3 -m venv",
    )?;
    succeed(
        Command::new(&python)
            .args([
                "-m",
                "pip",
                "install",
                "--disable-pip-version-check",
                "--progress-bar",
                "off",
                "-r",
            ])
            .arg(&requirements),
        "pip install -r <requirements>",
    )?;
    // The stamp last, whole or not at all: a venv cut off half-made is made again.
    let temporary = venv.join("requirements.installed.partial");
    std::fs::write(&temporary, &wanted)?;
    std::fs::rename(&temporary, &stamp)?;
    Ok(python)
}

/// Runs `cmd` through [`crate::run`]; an error unless it succeeds.
fn succeed(cmd: &mut Command, what: &str) -> io::Result<()> {
    let status = crate::run(cmd, what)
        .map_err(|e| io::Error::new(e.kind(), format!("could not start `{what}`: {e}")))?;
    if status.success() {
        Ok(())
    } else {
        Err(io::Error::other(format!("`{what}` failed ({status})")))
    }
}
