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

/// A file could not be read within its limit.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The file holds more than the limit (it was not read further).
    #[error("{} is larger than the limit of {limit} bytes for this kind of file", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit.
        limit: u64,
    },
    /// The file is not UTF-8 text.
    #[error("{} is not UTF-8 text", path.display())]
    NotText {
        /// The file.
        path: PathBuf,
    },
}

/// Reads at most `limit` bytes of text from `path` (a device such as `/dev/zero` or a
/// large sparse file fails at the limit instead of filling memory).
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("small.txt");
/// std::fs::write(&path, "0123456789").unwrap();
/// assert_eq!(stragen_groups::fsio::read_to_string_bounded(&path, 10).unwrap(), "0123456789");
/// assert!(stragen_groups::fsio::read_to_string_bounded(&path, 9).is_err());
/// ```
pub fn read_to_string_bounded(path: &Path, limit: u64) -> Result<String, ReadError> {
    use std::io::Read;
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            limit,
        });
    }
    String::from_utf8(bytes).map_err(|_| ReadError::NotText {
        path: path.to_path_buf(),
    })
}

/// Writes `path` atomically: `write` fills a buffered temporary file in the same
/// folder, which is synced and renamed over `path` only if `write` succeeds. On any
/// error the temporary file is removed and `path` keeps its old content. (Several
/// files that must all change or none: [`Outputs`].)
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
    let mut outputs = Outputs::new();
    outputs.write(path, write)?;
    outputs.commit()
}

/// Files written all or none: each [`Outputs::write`] fills and syncs a temporary file
/// beside its target, and [`Outputs::commit`] renames them over their targets only when
/// every one was written. Dropped without a commit (an error, a panic), the temporaries
/// are removed and every target keeps its old content.
///
/// The renames in `commit` are the only step after which some targets may be new and
/// others old: a rename within one folder fails only if the folder itself changes
/// meanwhile (it is removed, or made read-only).
///
/// # Example
/// ```
/// use std::io::Write;
/// let dir = tempfile::tempdir().unwrap();
/// let (a, b) = (dir.path().join("a.csv"), dir.path().join("missing/b.json"));
/// std::fs::write(&a, "old").unwrap();
/// let mut outputs = stragen_groups::fsio::Outputs::new();
/// outputs.write(&a, |w| w.write_all(b"new")).unwrap();
/// // The second file cannot be written (its folder is missing): neither changes.
/// assert!(outputs.write(&b, |w| w.write_all(b"{}")).is_err());
/// drop(outputs);
/// assert_eq!(std::fs::read(&a).unwrap(), b"old");
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
/// ```
#[derive(Default)]
pub struct Outputs {
    staged: Vec<Staged>,
}

/// One written file waiting for [`Outputs::commit`].
enum Staged {
    /// A temporary file beside the target, renamed over it.
    File {
        target: PathBuf,
        tmp: tempfile::NamedTempFile,
        _active: Active,
    },
    /// The content for a character device (`/dev/null`, a terminal), which is written
    /// into, never replaced: kept in an anonymous temporary file until the commit.
    Device { target: PathBuf, content: File },
}

impl Outputs {
    /// No files yet.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Writes what will become `path` at [`Outputs::commit`]: `write` fills a buffered
    /// temporary file in the same folder, which is synced. `path` is not touched yet.
    ///
    /// # Errors
    /// [`WriteError`] for `path`: its folder is missing or not writable, it is a FIFO,
    /// socket, directory or block device (never replaced by a file), or `write` failed.
    pub fn write(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut BufWriter<&mut File>) -> std::io::Result<()>,
    ) -> Result<(), WriteError> {
        let err = |source| WriteError {
            path: path.to_path_buf(),
            source,
        };
        // Something that is not a regular file is never replaced by one: a character
        // device (`/dev/null`, a terminal) is written into directly; a FIFO (which could
        // block), a socket, a directory or a block device is refused.
        if let Ok(meta) = std::fs::metadata(path)
            && !meta.is_file()
        {
            let kind = special_kind(&meta);
            if kind == "character device" {
                let mut content = tempfile::tempfile().map_err(err)?;
                {
                    let mut w = BufWriter::with_capacity(1 << 16, &mut content);
                    write(&mut w).map_err(err)?;
                    w.flush().map_err(err)?;
                }
                self.staged.push(Staged::Device {
                    target: path.to_path_buf(),
                    content,
                });
                return Ok(());
            }
            return Err(err(std::io::Error::other(format!(
                "it is a {kind}, not a regular file: refusing to replace it"
            ))));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        remove_stale_temporaries(dir);
        let mut tmp = tempfile::Builder::new()
            .prefix(&format!("{TEMP_PREFIX}{}-", std::process::id()))
            .tempfile_in(dir)
            .map_err(err)?;
        let active = Active::register(tmp.path());
        {
            let mut w = BufWriter::with_capacity(1 << 16, tmp.as_file_mut());
            write(&mut w).map_err(err)?;
            w.flush().map_err(err)?;
        }
        // A temporary file is private (0600); the result gets the permissions of the
        // file it replaces, or the usual 0644 for a new one.
        let permissions = match std::fs::metadata(path) {
            Ok(m) if m.is_file() => m.permissions(),
            _ => default_permissions(tmp.as_file()).map_err(err)?,
        };
        tmp.as_file().set_permissions(permissions).map_err(err)?;
        tmp.as_file().sync_all().map_err(err)?;
        self.staged.push(Staged::File {
            target: path.to_path_buf(),
            tmp,
            _active: active,
        });
        Ok(())
    }

    /// The targets written so far, in order.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.staged.iter().map(|s| match s {
            Staged::File { target, .. } | Staged::Device { target, .. } => target.as_path(),
        })
    }

    /// Puts every written file in place: temporaries renamed over their targets, in the
    /// order written; a device's content copied into it.
    ///
    /// # Errors
    /// [`WriteError`] for the first target that could not be put in place (see the
    /// type's note on renames).
    pub fn commit(self) -> Result<(), WriteError> {
        for staged in self.staged {
            match staged {
                Staged::File { target, tmp, .. } => {
                    tmp.persist(&target).map_err(|e| WriteError {
                        path: target.clone(),
                        source: e.error,
                    })?;
                }
                Staged::Device {
                    target,
                    mut content,
                } => {
                    let err = |source| WriteError {
                        path: target.clone(),
                        source,
                    };
                    use std::io::{Seek, SeekFrom};
                    content.seek(SeekFrom::Start(0)).map_err(err)?;
                    let mut device = std::fs::OpenOptions::new()
                        .write(true)
                        .open(&target)
                        .map_err(err)?;
                    std::io::copy(&mut content, &mut device).map_err(err)?;
                    device.flush().map_err(err)?;
                }
            }
        }
        Ok(())
    }
}

/// Temporary files are `.stragen-tmp-<pid>-<random>` in the target's folder.
pub const TEMP_PREFIX: &str = ".stragen-tmp-";

/// The temporary files being written now, for [`remove_active_temporaries`].
static ACTIVE: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// A temporary file registered while it is written.
struct Active(PathBuf);

impl Active {
    fn register(path: &Path) -> Active {
        if let Ok(mut active) = ACTIVE.lock() {
            active.push(path.to_path_buf());
        }
        Active(path.to_path_buf())
    }
}

impl Drop for Active {
    fn drop(&mut self) {
        if let Ok(mut active) = ACTIVE.lock() {
            active.retain(|p| p != &self.0);
        }
    }
}

/// Removes the temporary files this process is writing now — for a SIGINT or SIGTERM
/// handler that then exits (the targets keep their old content). A SIGKILL cannot be
/// handled: what it leaves is removed by the next write into the same folder
/// (`write_atomic` removes temporaries of processes that no longer run).
pub fn remove_active_temporaries() {
    if let Ok(active) = ACTIVE.lock() {
        for path in active.iter() {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// Removes `.stragen-tmp-<pid>-…` files in `dir` whose process is gone (Linux: no
/// `/proc/<pid>`). Best effort; other files are never touched.
fn remove_stale_temporaries(dir: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(TEMP_PREFIX)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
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
    if t.is_dir() {
        "directory"
    } else {
        "special file"
    }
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
