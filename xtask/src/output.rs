//! Writing output files: through `stragen_groups::fsio`, so an interrupted run leaves
//! the old file or the new one, never half of one.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically, creating its folder if needed.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    stragen_groups::fsio::write_atomic(path, |w| w.write_all(bytes))?;
    Ok(())
}
