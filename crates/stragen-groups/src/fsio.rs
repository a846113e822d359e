//! Writing files so that an interrupted write never leaves a half-written file:
//! the content goes to a temporary file in the target's folder, is flushed to disk,
//! then renamed over the target.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file could not be written; the previous file at `path`, if any, is untouched.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The file that was to be written.
    pub path: PathBuf,
    /// The underlying error.
    #[source]
    pub source: std::io::Error,
}

/// Writes `path` atomically: `write` fills a buffered temporary file in the same
/// folder, which is synced and renamed over `path` only if `write` succeeds. On any
/// error the temporary file is removed and `path` keeps its old content.
///
/// # Example
/// ```
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("out.txt");
/// stragen_groups::fsio::write_atomic(&path, |w| w.write_all(b"new")).unwrap();
/// // A write that fails midway leaves the previous content.
/// let failed = stragen_groups::fsio::write_atomic(&path, |w| {
///     w.write_all(b"half")?;
///     Err(std::io::Error::other("interrupted"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read(&path).unwrap(), b"new");
/// ```
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&mut File>) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let err = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    // Something that is not a regular file is never replaced by one: a character device
    // (`/dev/null`, a terminal) is written into directly; a FIFO (which could block), a
    // socket, a directory or a block device is refused.
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        let kind = special_kind(&meta);
        if kind == "character device" {
            let mut file = std::fs::OpenOptions::new().write(true).open(path).map_err(err)?;
            let mut w = BufWriter::with_capacity(1 << 16, &mut file);
            write(&mut w).map_err(err)?;
            return w.flush().map_err(err);
        }
        return Err(err(std::io::Error::other(format!(
            "it is a {kind}, not a regular file: refusing to replace it"
        ))));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".stragen-tmp-")
        .tempfile_in(dir)
        .map_err(err)?;
    {
        let mut w = BufWriter::with_capacity(1 << 16, tmp.as_file_mut());
        write(&mut w).map_err(err)?;
        w.flush().map_err(err)?;
    }
    // A temporary file is private (0600); the result gets the permissions of the file
    // it replaces, or the usual 0644 for a new one.
    let permissions = match std::fs::metadata(path) {
        Ok(m) if m.is_file() => m.permissions(),
        _ => default_permissions(tmp.as_file()).map_err(err)?,
    };
    tmp.as_file().set_permissions(permissions).map_err(err)?;
    tmp.as_file().sync_all().map_err(err)?;
    tmp.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

/// What a non-regular file is.
fn special_kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "character device";
        }
        if t.is_fifo() {
            return "FIFO";
        }
        if t.is_socket() {
            return "socket";
        }
        if t.is_block_device() {
            return "block device";
        }
    }
    if t.is_dir() { "directory" } else { "special file" }
}

#[cfg(unix)]
fn default_permissions(_file: &File) -> std::io::Result<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Ok(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn default_permissions(file: &File) -> std::io::Result<std::fs::Permissions> {
    Ok(file.metadata()?.permissions())
}
