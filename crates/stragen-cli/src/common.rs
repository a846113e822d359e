//! Loading what the commands share: layouts, data tables, maps, groups.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use stragen_groups::{ExtraColumns, GroupId, Layout, OutOfRange, ReadOptions, read_csv_with};
use stragen_map::{Map, TrainingSet};

/// Reads and validates a layout JSON file.
pub(crate) fn load_layout(path: &Path) -> Result<Layout> {
    let text =
        stragen_groups::fsio::read_to_string_bounded(path, stragen_groups::MAX_LAYOUT_BYTES)?;
    Layout::from_json(&text).with_context(|| format!("invalid layout {}", path.display()))
}

/// `--ignore-extra`, for every command that reads a data table.
#[derive(clap::Args, Debug, Clone, Copy)]
pub(crate) struct ExtraArgs {
    /// Leave out the data's columns that the layout does not name (a recording's
    /// timestamps, trial numbers, text columns…), listing them in a note; without it
    /// such a file is refused.
    #[arg(long)]
    ignore_extra: bool,
}

impl ExtraArgs {
    /// What the readers do with such columns.
    pub(crate) fn columns(self) -> ExtraColumns {
        if self.ignore_extra {
            ExtraColumns::Ignore
        } else {
            ExtraColumns::Refuse
        }
    }
}

/// Reads the table at `path` of `layout` (at least `min_rows` rows), with the note on the
/// columns left out, or the refusal with its hint.
fn read_table(
    path: &Path,
    layout: &Layout,
    min_rows: usize,
    extra: ExtraArgs,
) -> Result<stragen_groups::Table> {
    let options = ReadOptions::new(min_rows).extra(extra.columns());
    let table = match read_csv_with(path, layout, options) {
        Ok(table) => table,
        Err(e @ stragen_groups::TableError::Header { .. })
            if e.to_string().contains("not in the layout") =>
        {
            bail!("{e}\nhint: `--ignore-extra` leaves out the columns the layout does not name")
        }
        Err(e) => return Err(e.into()),
    };
    let ignored = table.ignored_columns();
    if !ignored.is_empty() {
        let shown: Vec<&str> = ignored.iter().take(20).map(String::as_str).collect();
        let more = ignored.len() - shown.len();
        errln!(
            "note: {}: {} column(s) not in the layout left out: {}{}",
            path.display(),
            ignored.len(),
            shown.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        );
    }
    Ok(table)
}

/// Reads a CSV of `layout` with its own normalization.
pub(crate) fn load_training_set(
    path: &Path,
    layout: &Layout,
    extra: ExtraArgs,
) -> Result<TrainingSet> {
    let table = read_table(path, layout, 2, extra)?;
    TrainingSet::new(layout.clone(), table.into_values()).map_err(|e| in_file(e, path, layout))
}

/// A data set's error, naming the file and, for a column's own problem, the column by
/// its name (the error itself knows only the index).
fn in_file(e: stragen_map::MapError, path: &Path, layout: &Layout) -> anyhow::Error {
    use stragen_groups::NormalizationError as N;
    let name = |c: usize| {
        layout.columns().get(c).map_or_else(
            || format!("column {c}"),
            |col| format!("column `{}`", col.name),
        )
    };
    let detail = match &e {
        stragen_map::MapError::Normalization(N::RangeOverflow { column, min, max }) => format!(
            "{}: the range of its values, {min:e} to {max:e}, overflows",
            name(*column)
        ),
        stragen_map::MapError::Normalization(N::NotFinite { row, column, value }) => format!(
            "data row {} (after the header), {}: value {value} is not finite",
            row + 1,
            name(*column)
        ),
        other => other.to_string(),
    };
    anyhow::anyhow!("{}: {detail}", path.display())
}

/// Reads a CSV of a map's layout, normalized as the map was, and how far its rows leave
/// the map's normalization range.
pub(crate) fn load_data_for(
    path: &Path,
    map: &Map,
    extra: ExtraArgs,
) -> Result<(TrainingSet, OutOfRange)> {
    let table = read_table(path, map.layout(), 1, extra)?;
    let outside = map.normalization().out_of_range(table.values());
    let data = TrainingSet::with_normalization(
        map.layout().clone(),
        map.normalization().clone(),
        table.into_values(),
    )
    .map_err(|e| in_file(e, path, map.layout()))?;
    Ok((data, outside))
}

/// New data for `train --map`: read as the map's layout and normalized as the map was,
/// values outside the map's range clamped to it with a note (refused when `strict`).
/// The map's normalization is kept so that its nodes keep their meaning: the map learns
/// nothing beyond its range.
pub(crate) fn load_more_data(
    path: &Path,
    map: &Map,
    extra: ExtraArgs,
    strict: bool,
) -> Result<TrainingSet> {
    let table = read_table(path, map.layout(), 2, extra)?;
    let outside = map.normalization().out_of_range(table.values());
    let mut values = table.into_values();
    if !outside.is_empty() {
        let line = outside_line(path, map, &outside);
        if strict {
            bail!(
                "{line}\n--strict: nothing written (without it such values are clamped to the map's range)"
            );
        }
        errln!(
            "note: {line}; clamped to it (the map learns nothing beyond its range: --strict refuses such data; to cover both, train a new map on both recordings)"
        );
        map.normalization().clamp_rows(&mut values);
    }
    TrainingSet::with_normalization(map.layout().clone(), map.normalization().clone(), values)
        .map_err(|e| in_file(e, path, map.layout()))
}

/// `FILE: 812 of 1500 rows lie outside the range the map was trained on: …`.
pub(crate) fn outside_line(path: &Path, map: &Map, outside: &OutOfRange) -> String {
    format!(
        "{}: {}",
        path.display(),
        outside
            .describe(map.layout(), map.normalization(), 3)
            .replacen("the range", "the range the map was trained on", 1)
    )
}

/// A group given by name or by its 1-based number (the paper's ζ = 1).
pub(crate) fn parse_group(layout: &Layout, given: &str) -> Result<GroupId> {
    Ok(layout.find_group(given)?)
}

/// `true` if `a` and `b` name one file: the same device and inode when both exist
/// (symbolic and hard links included), else the same canonical path.
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    if let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) {
        use std::os::unix::fs::MetadataExt;
        return ma.dev() == mb.dev() && ma.ino() == mb.ino();
    }
    // A file not there yet: compare where it would be.
    let canonical = |p: &Path| {
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        parent
            .canonicalize()
            .ok()
            .map(|d| d.join(p.file_name().unwrap_or_default()))
    };
    match (canonical(a), canonical(b)) {
        (Some(x), Some(y)) => x == y,
        _ => false,
    }
}

/// The files a command reads and writes, by the flag that names each: `main` refuses,
/// before any command runs, an output that is one of the inputs or another output
/// ([`Files::refuse_overwrite`]). Every command's options list theirs
/// (`files()`); a unit test checks that every path option of every command is listed.
#[derive(Debug, Default)]
pub(crate) struct Files {
    /// What the command reads.
    pub(crate) inputs: Vec<(&'static str, PathBuf)>,
    /// What it writes.
    pub(crate) outputs: Vec<(&'static str, PathBuf)>,
    /// What it rewrites by design when no output is given (`prune` over its own
    /// `--map`): an output may name it too.
    pub(crate) in_place: Vec<(&'static str, PathBuf)>,
}

impl Files {
    /// An input, if given.
    pub(crate) fn input<'p>(
        mut self,
        flag: &'static str,
        path: impl Into<Option<&'p Path>>,
    ) -> Self {
        self.inputs
            .extend(path.into().map(|p| (flag, p.to_path_buf())));
        self
    }

    /// Every input given to a repeatable option.
    pub(crate) fn inputs(mut self, flag: &'static str, paths: &[PathBuf]) -> Self {
        self.inputs.extend(paths.iter().map(|p| (flag, p.clone())));
        self
    }

    /// A query option (`--from`, `--query`): an input when it names an existing file.
    pub(crate) fn query(self, flag: &'static str, given: &str) -> Self {
        let path = Path::new(given);
        if path.is_file() {
            self.input(flag, path)
        } else {
            self
        }
    }

    /// An output, if given.
    pub(crate) fn output<'p>(
        mut self,
        flag: &'static str,
        path: impl Into<Option<&'p Path>>,
    ) -> Self {
        self.outputs
            .extend(path.into().map(|p| (flag, p.to_path_buf())));
        self
    }

    /// A file rewritten in place.
    pub(crate) fn in_place(mut self, flag: &'static str, path: &Path) -> Self {
        self.in_place.push((flag, path.to_path_buf()));
        self
    }

    /// Refuses an output that is the same file as an input or as another output
    /// (`train -o` over its data, `view -o` over its map, `generate --layout` = `-o`).
    pub(crate) fn refuse_overwrite(&self) -> Result<()> {
        let ins: Vec<(&str, &Path)> = self.inputs.iter().map(|(n, p)| (*n, p.as_path())).collect();
        refuse_overwrite(&self.outputs_borrowed(), &ins)
    }

    /// Refuses an output that is the URDF a map's (or data set's) layout records: a
    /// command that finds its robot there reads it, though no option names it.
    pub(crate) fn refuse_recorded_urdf(&self, layout: &Layout) -> Result<()> {
        let Some(recorded) = layout.robot().and_then(|r| r.file.as_deref()) else {
            return Ok(());
        };
        refuse_overwrite(
            &self.outputs_borrowed(),
            &[("the URDF the layout records", Path::new(recorded))],
        )
    }

    fn outputs_borrowed(&self) -> Vec<(&str, &Path)> {
        self.outputs
            .iter()
            .map(|(n, p)| (*n, p.as_path()))
            .collect()
    }
}

/// Refuses, before any work, an output that is the same file as an input or as another
/// output.
fn refuse_overwrite(outputs: &[(&str, &Path)], inputs: &[(&str, &Path)]) -> Result<()> {
    for (k, &(out_name, out)) in outputs.iter().enumerate() {
        let others = inputs
            .iter()
            .map(|&(n, p)| (n, p, "input"))
            .chain(outputs[..k].iter().map(|&(n, p)| (n, p, "output")));
        for (name, path, role) in others {
            if same_file(out, path) {
                bail!(
                    "{out_name} {} is the same file as the {role} {name} {}: refusing to overwrite it",
                    out.display(),
                    path.display()
                );
            }
        }
    }
    Ok(())
}

/// Prints what a command wrote, one line per file — `wrote PATH: WHAT, SIZE` — unless
/// `--quiet` (the command's result, errors and warnings are printed either way).
pub(crate) fn wrote(quiet: bool, path: &Path, what: impl std::fmt::Display) -> Result<()> {
    if quiet {
        return Ok(());
    }
    // A regular file's size; a device (`-o /dev/stdout`) has none.
    let size = std::fs::metadata(path)
        .ok()
        .filter(std::fs::Metadata::is_file)
        .map_or(String::new(), |m| format!(", {}", human_size(m.len())));
    outln!("wrote {}: {what}{size}", path.display())
}

/// A byte count as people read it: `812 B`, `41.3 KiB`, `7.13 MiB`.
pub(crate) fn human_size(bytes: u64) -> String {
    const UNITS: [&str; 4] = ["KiB", "MiB", "GiB", "TiB"];
    if bytes < 1024 {
        return format!("{bytes} B");
    }
    let mut value = bytes as f64 / 1024.0;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    format!("{value:.1} {}", UNITS[unit])
}

#[cfg(test)]
mod tests {
    use super::human_size;

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(human_size(0), "0 B");
        assert_eq!(human_size(1023), "1023 B");
        assert_eq!(human_size(1024), "1.0 KiB");
        assert_eq!(human_size(7_480_000), "7.1 MiB");
        assert_eq!(human_size(3 << 30), "3.0 GiB");
    }
}
