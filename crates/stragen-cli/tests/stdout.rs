//! Standard output that cannot be written (issue 13, class 5): every subcommand that
//! prints ends quietly with exit 0 when its reader is gone (a closed pipe, as in
//! `stragen inspect … | head -1`), and with exit 1 and one message when the output is full
//! (`/dev/full`) — never a panic.

mod common;

use common::trained;
use std::path::Path;
use std::process::{Command, Stdio};

fn stragen(dir: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_stragen"));
    cmd.current_dir(dir).arg("--quiet");
    cmd
}

/// Each command line that prints to standard output.
fn printing_commands() -> Vec<Vec<&'static str>> {
    vec![
        vec![
            "generate",
            "--mode",
            "sequential",
            "-n",
            "200",
            "-o",
            "g.csv",
            "--stats",
        ],
        vec![
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "t.stragen",
            "--p",
            "0.02",
        ],
        vec![
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "-o",
            "p.stragen",
        ],
        vec!["validate", "--map", "m.stragen", "--data", "d.csv"],
        vec!["inspect", "--map", "m.stragen"],
        vec!["inspect", "--map", "m.stragen", "--json"],
        vec![
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "B.theta2=1.4",
            "--to",
            "B.theta2=0",
        ],
        vec!["complete", "--map", "m.stragen", "--query", "B.theta2=0.5"],
    ]
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let tmp = trained();
    for args in printing_commands() {
        // The reader is gone before the command starts: every write fails with EPIPE.
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = stragen(tmp.path())
            .args(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        // Notes (constant columns) may go to stderr; no error, no panic.
        assert!(
            !stderr.contains("error") && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_full_output_is_an_error_with_a_message() {
    let tmp = trained();
    for args in printing_commands() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = stragen(tmp.path())
            .args(&args)
            .stdout(full)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        let errors: Vec<&str> = stderr
            .lines()
            .filter(|l| l.starts_with("stragen: error"))
            .collect();
        assert!(
            errors.len() == 1
                && errors[0].starts_with("stragen: error: cannot write to standard output")
                && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}
