//! Loading what the commands share: layouts, data tables, maps, groups.

use anyhow::{Context, Result, bail};
use std::path::Path;
use stragen_groups::{GroupId, Layout, read_csv};
use stragen_map::{Map, TrainingSet};

/// Reads and validates a layout JSON file.
pub(crate) fn load_layout(path: &Path) -> Result<Layout> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    Layout::from_json(&text).with_context(|| format!("invalid layout {}", path.display()))
}

/// Reads a CSV of `layout` with its own normalization.
pub(crate) fn load_training_set(path: &Path, layout: &Layout) -> Result<TrainingSet> {
    let table = read_csv(path, layout, 2)?;
    Ok(TrainingSet::new(layout.clone(), table.into_values())?)
}

/// Reads a CSV of a map's layout, normalized as the map was.
pub(crate) fn load_data_for(path: &Path, map: &Map) -> Result<TrainingSet> {
    let table = read_csv(path, map.layout(), 1)?;
    Ok(TrainingSet::with_normalization(
        map.layout().clone(),
        map.normalization().clone(),
        table.into_values(),
    )?)
}

/// A group given by name or by its 1-based number (the paper's ζ = 1).
pub(crate) fn parse_group(layout: &Layout, given: &str) -> Result<GroupId> {
    if let Some(id) = layout.group_id(given) {
        return Ok(id);
    }
    if let Ok(k) = given.parse::<u16>()
        && k >= 1
        && usize::from(k) <= layout.groups().len()
    {
        return Ok(GroupId(k - 1));
    }
    let names: Vec<&str> = layout.groups().iter().map(|g| g.name()).collect();
    bail!(
        "unknown group `{given}`; the layout has {} (or 1..{})",
        names.join(", "),
        names.len()
    )
}
