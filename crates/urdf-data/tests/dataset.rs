//! Data sets from a URDF: the columns, the modes, and the bytes.

use std::path::PathBuf;
use urdf_data::{DatasetParams, Mode};
use urdf_model::Model;

fn panda() -> Model {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/panda/panda.urdf");
    Model::from_urdf_file(path).unwrap()
}

#[test]
fn columns_follow_section_12() {
    let model = panda();
    let data = DatasetParams::new(Mode::Workspace, 4)
        .with_tips(["panda_hand_tcp", "panda_rightfinger"])
        .check(&model)
        .unwrap();
    let layout = data.layout();
    let names: Vec<&str> = layout.columns().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        &names[..6],
        [
            "panda_hand_tcp.x",
            "panda_hand_tcp.y",
            "panda_hand_tcp.z",
            "panda_rightfinger.x",
            "panda_rightfinger.y",
            "panda_rightfinger.z"
        ]
    );
    // Seven arm joints on the way to the hand; the right finger's joint is a mimic of
    // the left one, which is on neither tip's way.
    let angles = layout.group(layout.group_id("angles").unwrap());
    let subgroups: Vec<&str> = angles.subgroups().iter().map(|s| s.name()).collect();
    assert_eq!(subgroups, ["panda_hand_tcp", "other"]);
    assert_eq!(names[6], "panda_joint1");
    assert_eq!(names[13], "panda_finger_joint1");
    assert_eq!(names[14], "panda_joint1.tau");
    assert_eq!(layout.columns()[13].unit, "m");
    assert_eq!(layout.columns()[21].unit, "N");
    assert_eq!(layout.dim(), 6 + 8 + 8);
}

#[test]
fn rows_are_forward_kinematics_inside_the_limits() {
    let model = panda();
    for mode in [Mode::Workspace, Mode::Babble { period: 50.0 }, Mode::Sweep] {
        let data = DatasetParams::new(mode, 300)
            .with_seed(3)
            .check(&model)
            .unwrap();
        let rows: Vec<Vec<f64>> = data.rows().collect();
        let mut fk = model.data();
        let tips = data.tips().len();
        for row in &rows {
            let angles = &row[3 * tips..3 * tips + model.dof()];
            let mut q = vec![0.0; model.dof()];
            for (c, &a) in data.joint_order().iter().enumerate() {
                q[a] = angles[c];
                let r = model.sampling_range(a);
                assert!(r.lower <= q[a] && q[a] <= r.upper, "{mode:?}");
            }
            model.forward(&mut fk, &q).unwrap();
            for (k, &tip) in data.tips().iter().enumerate() {
                let p = model.link_pose(&fk, tip).translation.vector;
                assert_eq!(&row[3 * k..3 * k + 3], p.as_slice());
            }
        }
    }
}

#[test]
fn sweep_moves_one_joint_per_row_from_lower_to_upper() {
    let model = panda();
    let data = DatasetParams::new(Mode::Sweep, 81).check(&model).unwrap();
    let rows: Vec<Vec<f64>> = data.rows().collect();
    let start = 3 * data.tips().len();
    let n = model.dof();
    for pair in rows.windows(2) {
        let moved = (start..start + n)
            .filter(|&c| pair[0][c] != pair[1][c])
            .count();
        assert_eq!(moved, 1);
    }
    for (c, &a) in data.joint_order().iter().enumerate() {
        let r = model.sampling_range(a);
        assert_eq!(rows[0][start + c], r.lower);
        assert_eq!(rows[80][start + c], r.upper);
    }
}

#[test]
fn babbling_is_smooth_and_covers_the_range() {
    let model = panda();
    let period = 200.0;
    let data = DatasetParams::new(Mode::Babble { period }, 20_000)
        .with_seed(1)
        .check(&model)
        .unwrap();
    let rows: Vec<Vec<f64>> = data.rows().collect();
    let start = 3 * data.tips().len();
    for (c, &a) in data.joint_order().iter().enumerate() {
        let r = model.sampling_range(a);
        let range = r.upper - r.lower;
        let column: Vec<f64> = rows.iter().map(|row| row[start + c]).collect();
        // The largest step is bounded by the fastest phase rate: 1.75 · 2π / (0.6 · period)
        // of half the range.
        let largest = column
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(
            largest <= 0.5 * range * 1.75 * std::f64::consts::TAU / (0.6 * period) + 1e-12,
            "joint {c}"
        );
        let lo = column.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = column.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            lo < r.lower + 0.01 * range && hi > r.upper - 0.01 * range,
            "joint {c} covers its range"
        );
    }
}

#[test]
fn same_seed_same_bytes_other_seed_other_bytes() {
    let model = panda();
    let dir = tempfile::tempdir().unwrap();
    let write = |seed: u64, name: &str| {
        let csv = dir.path().join(name);
        DatasetParams::new(Mode::Workspace, 10_000)
            .with_seed(seed)
            .check(&model)
            .unwrap()
            .write_csv(&csv, &csv.with_extension("layout.json"), |_| {})
            .unwrap();
        std::fs::read(&csv).unwrap()
    };
    let a = write(5, "a.csv");
    assert_eq!(a, write(5, "b.csv"));
    assert_ne!(a, write(6, "c.csv"));
    // The file reads back through the layout it came with.
    let layout = stragen_groups::Layout::from_json(
        &std::fs::read_to_string(dir.path().join("a.layout.json")).unwrap(),
    )
    .unwrap();
    let table = stragen_groups::read_csv(dir.path().join("a.csv"), &layout, 1).unwrap();
    assert_eq!(table.len(), 10_000);
}
