//! Writing to something that is not a regular file (issue 13, class 4): never replaced
//! by a regular file.

use std::io::Write;
use stragen_groups::fsio::write_atomic;

#[test]
fn a_character_device_is_written_into_not_replaced() {
    // Through a link in a temporary folder: a regression that replaced the target with a
    // regular file would replace the link, never the machine's own /dev/null.
    let dir = tempfile::tempdir().unwrap();
    let null = dir.path().join("null");
    std::os::unix::fs::symlink("/dev/null", &null).unwrap();
    write_atomic(&null, |w| w.write_all(b"discarded")).unwrap();
    let link = std::fs::symlink_metadata(&null).unwrap();
    assert!(link.file_type().is_symlink(), "the link was replaced");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::metadata(&null)
            .unwrap()
            .file_type()
            .is_char_device()
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary left"
    );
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
