//! Writing data sets: header, determinism, and bad input leaving no file (point 5).

use kanguera_data::{DataError, DatasetParams, Mode, column_names, layout, layout_path_for};
use kanguera_model::Hand;
use std::path::Path;

fn write(mode: Mode, samples: u64, seed: u64, csv: &Path) {
    DatasetParams::new(mode, samples)
        .with_seed(seed)
        .check(&Hand::kanguera())
        .unwrap()
        .write_csv(csv, &layout_path_for(csv), |_| {})
        .unwrap();
}

#[test]
fn csv_has_header_and_reads_back_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sim.csv");
    write(Mode::Independent, 9000, 5, &csv);
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(header, column_names());
    assert_eq!(header[0], "A.x");
    assert_eq!(header[15], "A.theta1");
    assert_eq!(header[54], "E.tau4");
    let expected: Vec<_> = DatasetParams::new(Mode::Independent, 9000)
        .with_seed(5)
        .check(&Hand::kanguera())
        .unwrap()
        .rows()
        .collect();
    let mut n = 0;
    for (record, row) in reader.records().zip(&expected) {
        let values: Vec<f64> = record.unwrap().iter().map(|f| f.parse().unwrap()).collect();
        assert_eq!(values, row.to_vec());
        n += 1;
    }
    assert_eq!(n, 9000);
    let json = std::fs::read_to_string(layout_path_for(&csv)).unwrap();
    // The hand's columns, recording the hand (palm, grip) the torques were made under.
    let written = stragen_groups::Layout::from_json(&json).unwrap();
    assert!(written.same_columns(&layout()));
    let record = written.robot().expect("the layout records the hand");
    assert_eq!(
        kanguera_data::HandRobot::from_record(record).unwrap(),
        kanguera_data::HandRobot {
            palm_rpy: [0.0; 3],
            grip_force: 0.0
        }
    );
}

#[test]
fn same_seed_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        dir.path().join("a.csv"),
        dir.path().join("b.csv"),
        dir.path().join("c.csv"),
    );
    write(Mode::Workspace, 500, 42, &a);
    write(Mode::Workspace, 500, 42, &b);
    write(Mode::Workspace, 500, 43, &c);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_ne!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());
}

#[test]
fn progress_reaches_the_row_count() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let mut last = 0;
    DatasetParams::new(Mode::Workspace, 20_000)
        .check(&Hand::kanguera())
        .unwrap()
        .write_csv(&csv, &layout_path_for(&csv), |n| {
            assert!(n >= last);
            last = n;
        })
        .unwrap();
    assert_eq!(last, 20_000);
}

#[test]
fn zero_samples() {
    let err = DatasetParams::new(Mode::Workspace, 0)
        .check(&Hand::kanguera())
        .unwrap_err();
    assert!(matches!(err, DataError::ZeroSamples));
    let err = DatasetParams::new("sequential".parse().unwrap(), 5)
        .check(&Hand::kanguera())
        .unwrap_err();
    assert!(matches!(
        err,
        DataError::TooFewSamples {
            mode: "sequential",
            min: 6,
            got: 5
        }
    ));
}

#[test]
fn unknown_mode() {
    let err = "spiral".parse::<Mode>().unwrap_err();
    assert!(matches!(&err, DataError::UnknownMode { given } if given == "spiral"));
    assert!(
        err.to_string()
            .contains("sequential, parallel, independent, workspace")
    );
    assert!(kanguera_data::parse_order("ABCDD").is_err());
    assert!(kanguera_data::parse_order("ABCD").is_err());
}

#[test]
fn nan_grip_force_and_orientation() {
    let hand = Hand::kanguera();
    let err = DatasetParams::new(Mode::Workspace, 10)
        .with_grip_force(f64::NAN)
        .check(&hand)
        .unwrap_err();
    assert!(matches!(
        err,
        DataError::NotFinite {
            what: "grip force",
            ..
        }
    ));
    let err = DatasetParams::new(Mode::Workspace, 10)
        .with_palm_rpy([0.0, f64::NAN, 0.0])
        .check(&hand)
        .unwrap_err();
    assert!(matches!(
        err,
        DataError::NotFinite {
            what: "palm orientation",
            ..
        }
    ));
    let err = DatasetParams::new(Mode::Workspace, 10)
        .with_grip_force(-1.0)
        .check(&hand)
        .unwrap_err();
    assert!(matches!(
        err,
        DataError::InvalidParameter {
            what: "grip force",
            ..
        }
    ));
}

#[test]
fn unwritable_path_leaves_nothing_and_keeps_old_files() {
    let dir = tempfile::tempdir().unwrap();
    let data = DatasetParams::new(Mode::Workspace, 10)
        .check(&Hand::kanguera())
        .unwrap();
    let missing = dir.path().join("no-such-dir/sim.csv");
    let err = data
        .write_csv(&missing, &layout_path_for(&missing), |_| {})
        .unwrap_err();
    assert!(matches!(err, DataError::Write(_)));
    assert!(err.to_string().contains("no-such-dir"), "{err}");
    assert!(!missing.exists());
    // A folder where the file should go: the rename fails, the folder stays, no temp file.
    let target = dir.path().join("taken.csv");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("keep"), b"old").unwrap();
    assert!(
        data.write_csv(&target, &dir.path().join("x.layout.json"), |_| {})
            .is_err()
    );
    assert_eq!(std::fs::read(target.join("keep")).unwrap(), b"old");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".stragen-tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}
