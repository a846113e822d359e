//! Writing to something that is not a regular file (issue 13, class 4): never replaced
//! by a regular file.

use std::io::Write;
use stragen_groups::fsio::write_atomic;

#[test]
fn a_character_device_is_written_into_not_replaced() {
    write_atomic(std::path::Path::new("/dev/null"), |w| {
        w.write_all(b"discarded")
    })
    .unwrap();
    let meta = std::fs::metadata("/dev/null").unwrap();
    assert!(!meta.is_file(), "/dev/null is still a device");
}

#[test]
fn a_fifo_and_a_directory_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let err = write_atomic(&fifo, |w| w.write_all(b"x")).unwrap_err();
    assert!(
        err.to_string().contains("FIFO, not a regular file"),
        "{err}"
    );
    assert!(
        !std::fs::metadata(&fifo).unwrap().is_file(),
        "the FIFO is still there"
    );
    let err = write_atomic(dir.path(), |w| w.write_all(b"x")).unwrap_err();
    assert!(err.to_string().contains("directory"), "{err}");
    // Nothing was left behind.
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1);
}
