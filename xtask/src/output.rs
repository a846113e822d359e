//! Writing output files: through `stragen_groups::fsio`, so an interrupted run leaves
//! the old file or the new one, never half of one.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically, creating its folder if needed. Every file xtask
/// writes goes through here.
pub(crate) fn write_atomic(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<()> {
    let (path, bytes) = (path.as_ref(), bytes.as_ref());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    stragen_groups::fsio::write_atomic(path, |w| w.write_all(bytes))?;
    Ok(())
}
