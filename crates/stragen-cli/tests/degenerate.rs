//! Maps with no node or one node, loaded from valid files (issue 13, class 2): typed
//! errors from every command that needs nodes, never a panic.

mod common;

use common::run;
use stragen_groups::{Layout, Normalization};
use stragen_map::{Map, MapParams};

#[test]
fn maps_of_zero_and_one_node_give_errors_not_panics() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let layout = Layout::builder()
        .group("p")
        .subgroup("a", ["x", "y"], "m")
        .build()
        .unwrap();
    std::fs::write(dir.join("l.json"), layout.to_json()).unwrap();
    std::fs::write(dir.join("d.csv"), "x,y\n0,0\n1,1\n0.5,0.2\n").unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    let norm = Normalization::from_bounds(vec![0.0; 2], vec![1.0; 2]).unwrap();
    for (name, weights) in [("zero.stragen", vec![]), ("one.stragen", vec![0.5, 0.5])] {
        let map =
            Map::from_parts(layout.clone(), norm.clone(), params.clone(), weights, &[]).unwrap();
        map.save(dir.join(name)).unwrap();
        for args in [
            vec![
                "prune",
                "--map",
                name,
                "--data",
                "d.csv",
                "-o",
                "out.stragen",
            ],
            vec!["validate", "--map", name, "--data", "d.csv"],
            vec!["plan", "--map", name, "--from", "x=0", "--to", "x=1"],
            vec!["complete", "--map", name, "--query", "x=0"],
            vec!["export", "--map", name, "-o", "out.json"],
        ] {
            let (code, stderr) = run(dir, &args);
            assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
            assert_eq!(code, Some(1), "{args:?}: {stderr}");
            assert!(
                stderr.contains("node") && stderr.starts_with("stragen: error:"),
                "{args:?}: {stderr}"
            );
            assert!(!dir.join("out.stragen").exists() && !dir.join("out.json").exists());
        }
        // Inspecting such a map is allowed: it says what is there.
        let (code, stderr) = run(dir, &["inspect", "--map", name]);
        assert_eq!(code, Some(0), "{stderr}");
    }
}
