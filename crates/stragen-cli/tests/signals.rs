//! Interrupted writes (issue 13, class 8): SIGINT or SIGTERM while a large file is being
//! written leaves no temporary file and the old file intact; a temporary left by a killed
//! process (SIGKILL cannot be handled) is removed by the next write into the folder.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with(".stragen-tmp-"))
        .collect()
}

/// Starts a long `generate` and waits until its temporary file exists.
fn start_long_write(dir: &Path) -> std::process::Child {
    let child = Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args([
            "--quiet",
            "generate",
            "--mode",
            "workspace",
            "-n",
            "50000000",
            "-o",
            "big.csv",
        ])
        .spawn()
        .unwrap();
    let started = Instant::now();
    while temporaries(dir).is_empty() {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    child
}

#[test]
fn sigint_and_sigterm_remove_the_temporary_and_keep_the_old_file() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("big.csv"), "old").unwrap();
    for signal in ["-INT", "-TERM"] {
        let mut child = start_long_write(dir);
        let status = Command::new("kill")
            .args([signal, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let code = child.wait().unwrap().code();
        assert_eq!(code, Some(130), "{signal}");
        assert!(
            temporaries(dir).is_empty(),
            "{signal} left {:?}",
            temporaries(dir)
        );
        assert_eq!(
            std::fs::read_to_string(dir.join("big.csv")).unwrap(),
            "old",
            "{signal}"
        );
    }
}

#[test]
fn a_killed_process_s_temporary_is_removed_by_the_next_write() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut child = start_long_write(dir);
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(temporaries(dir).len(), 1, "SIGKILL leaves its temporary");
    // A foreign file with the prefix but no pid is never touched.
    std::fs::write(dir.join(".stragen-tmp-notmine"), "x").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args(["--quiet", "generate", "-n", "10", "-o", "small.csv"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(temporaries(dir), vec![".stragen-tmp-notmine".to_owned()]);
}
