//! Child processes that talk: a long build or install whose output is not a terminal
//! still says what it is doing at least every [`HEARTBEAT`].
//!
//! On a terminal cargo draws its progress bar and pip its own; piped into a log (CI, `tee`,
//! an editor's task panel) cargo prints a line only when a crate *starts*, so one large
//! crate (parry3d, stragen-plan, xtask itself) leaves a minute of silence, and `pip install` says
//! nothing while it unpacks. [`run`] passes the child's lines through as they come and,
//! whenever nothing was said for [`HEARTBEAT`], prints one line: how long it has run, how
//! many crates cargo has started, and which `rustc` (or other program) runs now — read
//! from `/proc` on Linux, left out elsewhere.
//!
//! ```no_run
//! use std::process::Command;
//! let status = xtask_launch::run(
//!     Command::new("cargo").args(["build", "--release"]),
//!     "cargo build --release",
//! )?;
//! assert!(status.success());
//! # Ok::<(), std::io::Error>(())
//! ```

pub mod venv;

use std::collections::HashMap;
use std::io::{BufRead, BufReader, IsTerminal, Read, Write};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The longest a piped child stays silent before [`run`] says what runs.
pub const HEARTBEAT: Duration = Duration::from_secs(10);

/// Which of the child's streams a line came from.
enum Line {
    Out(String),
    Err(String),
}

/// Runs `cmd` to its end and returns its status; `what` names it in the heartbeat.
///
/// When this process's standard error is a terminal the child inherits every stream (it
/// draws its own progress there); otherwise its standard output and error are passed
/// through line by line to ours, with a heartbeat line on standard error after each
/// [`HEARTBEAT`] of silence.
pub fn run(cmd: &mut Command, what: &str) -> std::io::Result<ExitStatus> {
    if std::io::stderr().is_terminal() {
        return cmd.status();
    }
    relay(
        cmd,
        what,
        HEARTBEAT,
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    )
}

/// Runs `cmd` with its standard output and error piped, writing each line to `out` or
/// `err` as it comes (flushed) and a heartbeat line to `err` after each `every` of silence.
pub fn relay(
    cmd: &mut Command,
    what: &str,
    every: Duration,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> std::io::Result<ExitStatus> {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let (send, lines) = mpsc::channel();
    let threads = [
        child
            .stdout
            .take()
            .map(|s| forward(s, send.clone(), Line::Out)),
        child.stderr.take().map(|s| forward(s, send, Line::Err)),
    ];
    let started = Instant::now();
    let mut heard = Instant::now();
    let mut crates_started = 0usize;
    loop {
        let wait = every.saturating_sub(heard.elapsed());
        // A closed terminal or pipe on our side does not stop the child: writes are
        // best effort.
        match lines.recv_timeout(wait) {
            Ok(Line::Out(line)) => {
                let _ = writeln!(out, "{line}").and_then(|()| out.flush());
                heard = Instant::now();
            }
            Ok(Line::Err(line)) => {
                if line.trim_start().starts_with("Compiling ") {
                    crates_started += 1;
                }
                let _ = writeln!(err, "{line}").and_then(|()| err.flush());
                heard = Instant::now();
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let beat = heartbeat(what, started.elapsed(), crates_started, child.id());
                let _ = writeln!(err, "{beat}").and_then(|()| err.flush());
                heard = Instant::now();
            }
            // Both streams closed: the child has ended or is ending.
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    for thread in threads.into_iter().flatten() {
        let _ = thread.join();
    }
    child.wait()
}

/// A thread sending each line of `stream` (lossily decoded) down `send`.
fn forward(
    stream: impl Read + Send + 'static,
    send: mpsc::Sender<Line>,
    tag: fn(String) -> Line,
) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        let mut reader = BufReader::new(stream);
        let mut buf = Vec::new();
        loop {
            buf.clear();
            match reader.read_until(b'\n', &mut buf) {
                Ok(0) | Err(_) => return,
                Ok(_) => {
                    // Progress redrawn in place (`\r`) shows as its last state.
                    let text = String::from_utf8_lossy(&buf);
                    let text = text.trim_end_matches(['\n', '\r']);
                    let text = text.rsplit('\r').next().unwrap_or_default();
                    if send.send(tag(text.to_owned())).is_err() {
                        return;
                    }
                }
            }
        }
    })
}

/// The heartbeat line: `    … what: 40 s; 97 crates started; now rustc parry3d_f64, stragen_plan`.
fn heartbeat(what: &str, elapsed: Duration, crates_started: usize, pid: u32) -> String {
    let mut line = format!("    … {what}: {} s", elapsed.as_secs());
    if crates_started > 0 {
        let crates = if crates_started == 1 {
            "crate"
        } else {
            "crates"
        };
        line.push_str(&format!("; {crates_started} {crates} started"));
    }
    let running = running_under(pid);
    if !running.is_empty() {
        line.push_str("; now ");
        line.push_str(&running.join(", "));
    }
    line
}

/// What runs beneath `pid` (not itself): each `rustc` as `rustc <crate>`, and the other
/// programs by name, in order of process id; empty where `/proc` cannot be read.
fn running_under(pid: u32) -> Vec<String> {
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    let mut parent = HashMap::new();
    let mut name = HashMap::new();
    for entry in entries.flatten() {
        let Some(id) = entry
            .file_name()
            .to_str()
            .and_then(|s| s.parse::<u32>().ok())
        else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        if let Some((comm, ppid)) = parse_stat(&stat) {
            parent.insert(id, ppid);
            name.insert(id, comm);
        }
    }
    let under = |mut id: u32| {
        while let Some(&up) = parent.get(&id) {
            if up == pid {
                return true;
            }
            if up == 0 || up == id {
                return false;
            }
            id = up;
        }
        false
    };
    let mut ids: Vec<u32> = parent.keys().copied().filter(|&id| under(id)).collect();
    ids.sort_unstable();
    let mut running = Vec::new();
    for id in ids {
        let comm = &name[&id];
        let label = if comm == "rustc" {
            match crate_name(id) {
                Some(krate) => format!("rustc {krate}"),
                None => continue,
            }
        } else if matches!(comm.as_str(), "sh" | "bash" | "cargo") || running.contains(comm) {
            continue;
        } else {
            comm.clone()
        };
        if !running.contains(&label) {
            running.push(label);
        }
    }
    running
}

/// A `/proc/<pid>/stat` line's command name and parent id.
fn parse_stat(stat: &str) -> Option<(String, u32)> {
    let open = stat.find('(')?;
    let close = stat.rfind(')')?;
    let comm = stat.get(open + 1..close)?.to_owned();
    let mut rest = stat.get(close + 1..)?.split_whitespace();
    let _state = rest.next()?;
    let ppid = rest.next()?.parse().ok()?;
    Some((comm, ppid))
}

/// The crate a `rustc` process compiles (`--crate-name X`), if it says.
fn crate_name(pid: u32) -> Option<String> {
    let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).ok()?;
    let mut args = cmdline.split(|&b| b == 0);
    while let Some(arg) = args.next() {
        if arg == b"--crate-name" {
            return args.next().map(|s| String::from_utf8_lossy(s).into_owned());
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_lines_are_read_with_spaces_and_parens_in_the_name() {
        assert_eq!(
            parse_stat("123 (rustc) R 99 123 0"),
            Some(("rustc".to_owned(), 99))
        );
        assert_eq!(
            parse_stat("7 (a (b) c) S 1 7 7"),
            Some(("a (b) c".to_owned(), 1))
        );
        assert_eq!(parse_stat("garbage"), None);
    }

    #[test]
    fn the_heartbeat_names_the_time_and_the_crates() {
        let line = heartbeat("cargo build", Duration::from_secs(42), 97, u32::MAX);
        assert_eq!(line, "    … cargo build: 42 s; 97 crates started");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_silent_child_is_heard_and_its_program_named() {
        let mut sleeper = Command::new("sh")
            .args(["-c", "sleep 5; true"])
            .spawn()
            .unwrap();
        // Give `sh` time to start `sleep`.
        let mut found = Vec::new();
        for _ in 0..50 {
            found = running_under(sleeper.id());
            if !found.is_empty() {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = sleeper.kill();
        let _ = sleeper.wait();
        assert_eq!(found, ["sleep"]);
    }

    #[test]
    fn a_piped_child_keeps_its_lines_streams_and_exit_status() {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let status = relay(
            Command::new("sh").args(["-c", r"echo out; echo err >&2; printf 'a\rb\n'; exit 3"]),
            "sh",
            Duration::from_secs(60),
            &mut out,
            &mut err,
        )
        .unwrap();
        assert_eq!(status.code(), Some(3));
        assert_eq!(String::from_utf8(out).unwrap(), "out\nb\n");
        assert_eq!(String::from_utf8(err).unwrap(), "err\n");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn silence_gets_a_heartbeat_naming_what_runs() {
        let (mut out, mut err) = (Vec::new(), Vec::new());
        let status = relay(
            Command::new("sh").args(["-c", "echo '   Compiling a v1' >&2; sleep 1.2; echo done"]),
            "the build",
            Duration::from_millis(400),
            &mut out,
            &mut err,
        )
        .unwrap();
        assert!(status.success());
        let err = String::from_utf8(err).unwrap();
        let beats: Vec<&str> = err.lines().filter(|l| l.contains('…')).collect();
        assert!(beats.len() >= 2, "{err}");
        assert!(
            beats[0].starts_with("    … the build: 0 s; 1 crate started; now sleep"),
            "{err}"
        );
        assert_eq!(String::from_utf8(out).unwrap(), "done\n");
    }
}
