//! Tidy tests (rust-analyzer's idea): the documents stay true to the tree.
//! * every source file is named in its crate's section of `ARCHITECTURE.md`;
//! * every crate root starts with a `//!` doc;
//! * every `cargo xtask` and `stragen` command the README shows exists, with its flags;
//! * dependencies point one way (map crates, robot crates, the joins);
//! * one build serves the tests and the binaries (`crates/workspace-hack`).

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// The crates: every folder of `crates/`, and `xtask`.
fn crate_dirs() -> Vec<String> {
    let mut dirs: Vec<String> = std::fs::read_dir(root().join("crates"))
        .unwrap()
        .map(|e| format!("crates/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    dirs.push("xtask".to_owned());
    dirs.push("xtask/launch".to_owned());
    dirs.sort();
    dirs
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The text of `### \`<dir>\`` up to the next `### ` heading.
fn section<'a>(doc: &'a str, dir: &str) -> Option<&'a str> {
    let start = doc.find(&format!("### `{dir}`"))?;
    let body = &doc[start + 4..];
    Some(&body[..body.find("\n### ").unwrap_or(body.len())])
}

#[test]
fn every_source_file_is_in_architecture_md() {
    let doc = read(&root().join("ARCHITECTURE.md"));
    let mut missing = Vec::new();
    for dir in crate_dirs() {
        let Some(text) = section(&doc, &dir) else {
            missing.push(format!("{dir} (no section `### `{dir}``)"));
            continue;
        };
        let src = root().join(&dir).join("src");
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        for file in files {
            let rel = file
                .strip_prefix(&src)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if rel == "lib.rs" || rel == "main.rs" {
                continue;
            }
            if !text.contains(&format!("`{rel}`")) {
                missing.push(format!("{dir}/src/{rel}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "not named in their crate's section of ARCHITECTURE.md:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_crate_root_has_a_doc() {
    for dir in crate_dirs() {
        let src = root().join(&dir).join("src");
        let lib = if src.join("lib.rs").exists() {
            src.join("lib.rs")
        } else {
            src.join("main.rs")
        };
        assert!(
            read(&lib).starts_with("//!"),
            "{} does not start with a `//!` crate doc",
            lib.display()
        );
    }
}

#[test]
fn the_readme_commands_exist() {
    let readme = read(&root().join("README.md"));
    let xtask_main = read(&root().join("xtask/src/main.rs"));
    let cli = {
        let mut files = Vec::new();
        rust_files(&root().join("crates/stragen-cli/src"), &mut files);
        files.iter().map(|f| read(f)).collect::<String>()
    };
    let cli_main = read(&root().join("crates/stragen-cli/src/main.rs"));
    let mut checked = 0;
    for line in readme.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        for (k, pair) in words.windows(2).enumerate() {
            let [first, command] = pair else { continue };
            let command = command.trim_matches(|c: char| !c.is_ascii_alphanumeric() && c != '-');
            if *first == "xtask"
                && words
                    .get(k.wrapping_sub(1))
                    .is_some_and(|w| w.ends_with("cargo"))
            {
                assert!(
                    xtask_main.contains(&format!("Some(\"{command}\")")),
                    "README: `cargo xtask {command}` is not an xtask command"
                );
                checked += 1;
            }
            if first.trim_start_matches('`') == "stragen"
                && command.chars().all(|c| c.is_ascii_lowercase())
                && !command.is_empty()
            {
                // A subcommand is a variant of the CLI's Command enum.
                let variant = format!("    {}{}(", command[..1].to_uppercase(), &command[1..]);
                assert!(
                    cli_main.contains(&variant),
                    "README: `stragen {command}` is not a subcommand"
                );
                // Its flags are fields (or `long = "…"` names) of the CLI's arguments.
                for flag in words[k + 2..].iter().take_while(|w| !w.starts_with('#')) {
                    if let Some(name) = flag.strip_prefix("--") {
                        let name = name.split('=').next().unwrap().trim_matches('`');
                        let field = name.replace('-', "_");
                        assert!(
                            cli.contains(&format!("long = \"{name}\""))
                                || cli.contains(&format!(" {field}: ")),
                            "README: `stragen {command}` has no flag --{name}"
                        );
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 10,
        "only {checked} README commands found: the test reads the README wrongly"
    );
}

/// The README's Rust examples run: its ```rust blocks are doctests of `stragen-plan`
/// (`ReadmeDoctests`); a ```rust,ignore block (one needing a robot crate) must stand,
/// line for line, in some crate's `//!` documentation, where it is a doctest.
#[test]
fn the_readme_examples_are_doctests() {
    let readme = read(&root().join("README.md"));
    let plan = read(&root().join("crates/stragen-plan/src/lib.rs"));
    assert!(
        plan.contains("#[doc = include_str!(\"../../../README.md\")]"),
        "stragen-plan no longer doctests the README"
    );
    let mut docs = Vec::new();
    for dir in crate_dirs() {
        let mut files = Vec::new();
        rust_files(&root().join(&dir).join("src"), &mut files);
        for f in files {
            let lines: Vec<String> = read(&f)
                .lines()
                .filter_map(|l| {
                    l.trim_start()
                        .strip_prefix("//!")
                        .map(|d| d.trim().to_owned())
                })
                .collect();
            docs.push(lines);
        }
    }
    let mut ignored = 0;
    let mut lines = readme.lines();
    while let Some(line) = lines.next() {
        if line.trim() != "```rust,ignore" {
            continue;
        }
        let block: Vec<String> = lines
            .by_ref()
            .take_while(|l| l.trim() != "```")
            .map(|l| l.trim().to_owned())
            .filter(|l| !l.is_empty())
            .collect();
        let found = docs.iter().any(|doc| {
            let doc: Vec<&String> = doc.iter().filter(|l| !l.is_empty()).collect();
            doc.windows(block.len())
                .any(|w| w.iter().zip(&block).all(|(a, b)| *a == b))
        });
        assert!(
            found,
            "README block not found in any crate doc:\n{}",
            block.join("\n")
        );
        ignored += 1;
    }
    assert!(ignored >= 1);
}

/// The workspace crates a crate's `[dependencies]` (not dev-dependencies) name.
fn internal_dependencies(dir: &str) -> Vec<String> {
    let text = read(&root().join(dir).join("Cargo.toml"));
    let Some(start) = text.find("\n[dependencies]\n") else {
        return Vec::new();
    };
    let body = &text[start + 16..];
    let body = &body[..body.find("\n[").unwrap_or(body.len())];
    let workspace: Vec<String> = crate_dirs()
        .iter()
        .map(|d| d.rsplit('/').next().unwrap().to_owned())
        .collect();
    body.lines()
        .filter_map(|l| l.split(['.', ' ', '=']).next())
        .filter(|name| workspace.iter().any(|w| w == name))
        .map(str::to_owned)
        .collect()
}

/// ARCHITECTURE.md's first invariant, checked on the manifests: the map crates know no
/// robot, the robot crates no map (but `stragen-groups`' layouts, tables and files), and
/// only the joins depend on both sides.
#[test]
fn dependencies_point_one_way() {
    let map_side = ["stragen-groups", "stragen-map", "stragen-plan"];
    let robot_side = [
        "kanguera-model",
        "kanguera-data",
        "urdf-model",
        "urdf-data",
        "robot-collision",
        "robot-logs",
        "robot-view",
    ];
    let joins = ["stragen-robot", "stragen-cli", "stragen-py", "xtask"];
    // Build plumbing, no code: it depends on no workspace crate.
    let plumbing = ["workspace-hack", "launch"];
    let mut seen = Vec::new();
    for dir in crate_dirs() {
        let name = dir.rsplit('/').next().unwrap().to_owned();
        let deps = internal_dependencies(&dir);
        if map_side.contains(&name.as_str()) {
            let wrong: Vec<_> = deps
                .iter()
                .filter(|d| !map_side.contains(&d.as_str()))
                .collect();
            assert!(
                wrong.is_empty(),
                "{name} (a map crate) depends on {wrong:?}"
            );
        } else if robot_side.contains(&name.as_str()) {
            let wrong: Vec<_> = deps
                .iter()
                .filter(|d| !robot_side.contains(&d.as_str()) && *d != "stragen-groups")
                .collect();
            assert!(
                wrong.is_empty(),
                "{name} (a robot crate) depends on {wrong:?}"
            );
        } else if plumbing.contains(&name.as_str()) {
            assert!(deps.is_empty(), "{name} depends on {deps:?}");
        } else {
            assert!(
                joins.contains(&name.as_str()),
                "{name}: which side is it on?"
            );
        }
        seen.push(name);
    }
    assert!(seen.len() >= 12, "{seen:?}");
    // urdf-model is kinematics and statics only: no layout crate.
    assert!(internal_dependencies("crates/urdf-model").is_empty());
    // The join is what joins: stragen-robot depends on both sides.
    let robot = internal_dependencies("crates/stragen-robot");
    assert!(
        robot.iter().any(|d| d == "stragen-plan") && robot.iter().any(|d| d == "kanguera-data")
    );
}

/// Every package of a `cargo tree` with its resolved features (a set: a crate built both
/// for the host and the target may show two).
fn resolved_features(args: &[&str]) -> std::collections::BTreeMap<String, Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let out = std::process::Command::new(cargo)
        .current_dir(root())
        .args(["tree", "--offline", "--prefix", "none", "-f", "{p}|{f}"])
        .args(args)
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut packages = std::collections::BTreeMap::<String, Vec<String>>::new();
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let line = line.trim_end_matches(" (*)").trim();
        let Some((package, features)) = line.split_once('|') else {
            continue;
        };
        let sets = packages.entry(package.trim().to_owned()).or_default();
        if !sets.iter().any(|f| f == features.trim()) {
            sets.push(features.trim().to_owned());
            sets.sort();
        }
    }
    packages
}

/// `cargo xtask ci` builds once, in release: `cargo test --release --workspace` (which
/// adds every dev-dependency's features), then `cargo build -p stragen-cli`, maturin's
/// build of `stragen-py` and xtask's own (`cargo run -p xtask`) must find every shared
/// crate already built, so with the same features. A crate on which they differ is built
/// twice, with everything above it (this happened: libc, num-complex, matrixmultiply…
/// minutes of CI on 2 cores). The fix is a line in `crates/workspace-hack/Cargo.toml`.
#[test]
fn one_build_serves_tests_and_binaries() {
    let tests = resolved_features(&["--workspace", "-e", "normal,build,dev"]);
    let mut differ = Vec::new();
    for binary in ["xtask", "stragen-cli", "stragen-py"] {
        let own = resolved_features(&["-p", binary, "-e", "normal,build"]);
        assert!(own.len() > 20, "{binary}: {own:?}");
        for (package, features) in &own {
            let in_tests = tests.get(package);
            if in_tests != Some(features) {
                differ.push(format!(
                    "{binary} builds {package} with features {features:?}, the tests with {in_tests:?}"
                ));
            }
        }
    }
    assert!(
        differ.is_empty(),
        "add these crates to crates/workspace-hack/Cargo.toml with the tests' features:\n{}",
        differ.join("\n")
    );
}
