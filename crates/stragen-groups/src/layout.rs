//! The column layout: named columns with units, in groups and subgroups.

use crate::RobotRecord;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};
use std::fmt;
use std::ops::Range;

/// Index of a group in a [`Layout`], 0-based: the paper's group V1 (ζ = 1) is `GroupId(0)`.
///
/// Ids are positions in the layout's group list and never change for a given layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct GroupId(pub u16);

impl GroupId {
    /// The position of the group in the layout.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for GroupId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "group {}", self.0)
    }
}

/// One column of the data: its name and physical unit.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Column {
    /// Name, unique in the layout (a CSV header cell).
    pub name: String,
    /// Physical unit, free text (`m`, `rad`, `N·m`, …).
    pub unit: String,
}

/// A homogeneous part of a group (one finger, one joint…): its columns, contiguous.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Subgroup {
    name: String,
    range: Range<usize>,
}

impl Subgroup {
    /// The subgroup's name, unique in its group.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its columns, as a range of column indices.
    pub fn range(&self) -> Range<usize> {
        self.range.clone()
    }

    /// Its dimension `D_ik`.
    pub fn dim(&self) -> usize {
        self.range.len()
    }
}

/// A group of columns of one kind (positions, angles, torques…).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Group {
    name: String,
    range: Range<usize>,
    subgroups: Vec<Subgroup>,
}

impl Group {
    /// The group's name, unique in the layout.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its columns, as a range of column indices.
    pub fn range(&self) -> Range<usize> {
        self.range.clone()
    }

    /// Its dimension `D_i`.
    pub fn dim(&self) -> usize {
        self.range.len()
    }

    /// Its subgroups, in order.
    pub fn subgroups(&self) -> &[Subgroup] {
        &self.subgroups
    }
}

/// The serialized form of a layout's columns: groups of subgroups of columns, in the
/// order the columns take inside the library. A layout's JSON is this and, when the
/// layout records one, its robot (member `robot`, a [`RobotRecord`]).
///
/// ```json
/// { "groups": [
///     { "name": "positions", "subgroups": [
///         { "name": "A", "columns": [ { "name": "A.x", "unit": "m" } ] } ] } ] }
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutSpec {
    /// The groups, in order.
    pub groups: Vec<GroupSpec>,
}

/// A group in a [`LayoutSpec`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupSpec {
    /// Group name.
    pub name: String,
    /// Its subgroups, in order.
    pub subgroups: Vec<SubgroupSpec>,
}

/// A subgroup in a [`GroupSpec`].
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubgroupSpec {
    /// Subgroup name.
    pub name: String,
    /// Its columns, in order.
    pub columns: Vec<Column>,
}

/// Why a layout is rejected. Every variant names the group, subgroup or column.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum LayoutError {
    /// A layout too large for the files it describes: its JSON beyond
    /// [`MAX_LAYOUT_BYTES`], or a data table's header or rows beyond the readers' line
    /// limit ([`crate::table::MAX_LINE_BYTES`]).
    #[error(
        "{what} would take up to {size} bytes, beyond the limit of {limit} bytes that `train`, `validate` and `read_csv` read: use fewer columns"
    )]
    TooLargeForFiles {
        /// What would be too large.
        what: String,
        /// Its size (for rows: the longest a row of finite values can be).
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The layout has no group.
    #[error("the layout has no group")]
    NoGroups,
    /// A [`LayoutBuilder`] was given a subgroup before any group.
    #[error("subgroup `{subgroup}` comes before any group")]
    SubgroupOutsideGroup {
        /// The subgroup's name.
        subgroup: String,
    },
    /// A group has no subgroup.
    #[error("group `{group}` has no subgroup")]
    EmptyGroup {
        /// The group.
        group: String,
    },
    /// A subgroup has no column.
    #[error("subgroup `{subgroup}` of group `{group}` has no column")]
    EmptySubgroup {
        /// The group.
        group: String,
        /// The subgroup.
        subgroup: String,
    },
    /// A group, subgroup or column has an empty name.
    #[error("{what} has an empty name")]
    EmptyName {
        /// Which item, e.g. `column 3 of subgroup A of group positions`.
        what: String,
    },
    /// A column name that a CSV header or a `name=value` query could not carry back
    /// unchanged.
    #[error("column name {column:?} {reason}")]
    BadColumnName {
        /// The name.
        column: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// Two groups have one name.
    #[error("two groups are named `{group}`")]
    DuplicateGroup {
        /// The name.
        group: String,
    },
    /// Two subgroups of a group have one name.
    #[error("group `{group}` has two subgroups named `{subgroup}`")]
    DuplicateSubgroup {
        /// The group.
        group: String,
        /// The name.
        subgroup: String,
    },
    /// A column appears twice (in one subgroup or in two): groups would overlap.
    #[error(
        "column `{column}` appears twice (second time in subgroup `{subgroup}` of group `{group}`)"
    )]
    DuplicateColumn {
        /// The column.
        column: String,
        /// Group of the second appearance.
        group: String,
        /// Subgroup of the second appearance.
        subgroup: String,
    },
    /// More groups than a [`GroupId`] can number.
    #[error("too many groups ({count}, at most {max})")]
    TooManyGroups {
        /// Groups given.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// The JSON text is malformed or has the wrong shape.
    #[error("layout JSON, line {line}, column {column}: {message}")]
    Json {
        /// Line of the error (1-based).
        line: usize,
        /// Column of the error (1-based).
        column: usize,
        /// What serde_json said.
        message: String,
    },
}

/// A validated layout: D columns in m groups, each split into subgroups, every
/// column in exactly one subgroup, groups and subgroups contiguous.
///
/// # Example
/// ```
/// use stragen_groups::{Layout, LayoutSpec};
/// let json = r#"{"groups": [
///   {"name": "positions", "subgroups": [
///     {"name": "A", "columns": [{"name": "A.x", "unit": "m"}, {"name": "A.y", "unit": "m"}]}]},
///   {"name": "angles", "subgroups": [
///     {"name": "A", "columns": [{"name": "A.theta1", "unit": "rad"}]}]}]}"#;
/// let layout = Layout::from_json(json).unwrap();
/// assert_eq!(layout.dim(), 3);
/// let angles = layout.group_id("angles").unwrap();
/// assert_eq!(layout.group(angles).range(), 2..3);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    columns: Vec<Column>,
    groups: Vec<Group>,
    /// Column name → index: name look-ups (matching a CSV header) are O(1), so checking
    /// a header is linear in its length.
    by_name: HashMap<String, usize>,
    /// The robot the rows describe, when a robot crate recorded it.
    robot: Option<RobotRecord>,
}

/// A layout's JSON: its spec's groups and, when recorded, its robot.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayoutJson {
    groups: Vec<GroupSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    robot: Option<RobotRecord>,
}

/// Why a column name cannot be written and read back (CSV headers are trimmed when
/// read; queries are `name=value,…`), if it cannot.
fn unwritable(name: &str) -> Option<&'static str> {
    if name.trim() != name {
        Some("has leading or trailing white space, which a CSV header loses")
    } else if name.chars().any(char::is_control) {
        Some("contains a control character (line break, tab, …)")
    } else if name.contains([',', '=']) {
        Some("contains `,` or `=`, which a `name=value,…` query cannot carry")
    } else {
        None
    }
}

/// Largest layout file read, bytes (16 MiB: a hundred thousand columns take about 5 MiB).
pub const MAX_LAYOUT_BYTES: u64 = 16 << 20;

/// Builds a [`Layout`] in code, group by group; [`LayoutBuilder::build`] validates it
/// as [`Layout::new`] does.
///
/// # Example
/// ```
/// use stragen_groups::Layout;
/// let layout = Layout::builder()
///     .group("positions")
///     .subgroup("tip", ["x", "y", "z"], "m")
///     .group("angles")
///     .subgroup("arm", ["q1", "q2"], "rad")
///     .build()?;
/// assert_eq!(layout.dim(), 5);
/// assert_eq!(layout.columns()[3].name, "q1");
/// # Ok::<(), stragen_groups::LayoutError>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct LayoutBuilder {
    spec: LayoutSpec,
    error: Option<LayoutError>,
}

impl LayoutBuilder {
    /// Starts a new group; the subgroups that follow belong to it.
    pub fn group(mut self, name: impl Into<String>) -> LayoutBuilder {
        self.spec.groups.push(GroupSpec {
            name: name.into(),
            subgroups: Vec::new(),
        });
        self
    }

    /// Adds a subgroup of `columns`, all in `unit`, to the current group.
    pub fn subgroup<S: Into<String>>(
        self,
        name: impl Into<String>,
        columns: impl IntoIterator<Item = S>,
        unit: &str,
    ) -> LayoutBuilder {
        self.subgroup_of(
            name,
            columns.into_iter().map(|c| Column {
                name: c.into(),
                unit: unit.to_owned(),
            }),
        )
    }

    /// Adds a subgroup of `columns`, each with its own unit, to the current group.
    pub fn subgroup_of(
        mut self,
        name: impl Into<String>,
        columns: impl IntoIterator<Item = Column>,
    ) -> LayoutBuilder {
        let sub = SubgroupSpec {
            name: name.into(),
            columns: columns.into_iter().collect(),
        };
        match self.spec.groups.last_mut() {
            Some(group) => group.subgroups.push(sub),
            None => {
                self.error
                    .get_or_insert(LayoutError::SubgroupOutsideGroup { subgroup: sub.name });
            }
        }
        self
    }

    /// The layout.
    ///
    /// # Errors
    /// As [`Layout::new`], and [`LayoutError::SubgroupOutsideGroup`].
    pub fn build(self) -> Result<Layout, LayoutError> {
        match self.error {
            Some(e) => Err(e),
            None => Layout::new(self.spec),
        }
    }
}

impl Layout {
    /// A [`LayoutBuilder`].
    pub fn builder() -> LayoutBuilder {
        LayoutBuilder::default()
    }

    /// Validates a spec.
    pub fn new(spec: LayoutSpec) -> Result<Layout, LayoutError> {
        if spec.groups.is_empty() {
            return Err(LayoutError::NoGroups);
        }
        if spec.groups.len() > usize::from(u16::MAX) {
            return Err(LayoutError::TooManyGroups {
                count: spec.groups.len(),
                max: usize::from(u16::MAX),
            });
        }
        let mut columns = Vec::new();
        let mut groups = Vec::with_capacity(spec.groups.len());
        let mut column_names = HashSet::new();
        let mut group_names = HashSet::new();
        for (gi, g) in spec.groups.into_iter().enumerate() {
            if g.name.trim().is_empty() {
                return Err(LayoutError::EmptyName {
                    what: format!("group {}", gi + 1),
                });
            }
            if !group_names.insert(g.name.clone()) {
                return Err(LayoutError::DuplicateGroup { group: g.name });
            }
            if g.subgroups.is_empty() {
                return Err(LayoutError::EmptyGroup { group: g.name });
            }
            let group_start = columns.len();
            let mut subgroups = Vec::with_capacity(g.subgroups.len());
            let mut subgroup_names = HashSet::new();
            for (si, s) in g.subgroups.into_iter().enumerate() {
                if s.name.trim().is_empty() {
                    return Err(LayoutError::EmptyName {
                        what: format!("subgroup {} of group `{}`", si + 1, g.name),
                    });
                }
                if !subgroup_names.insert(s.name.clone()) {
                    return Err(LayoutError::DuplicateSubgroup {
                        group: g.name,
                        subgroup: s.name,
                    });
                }
                if s.columns.is_empty() {
                    return Err(LayoutError::EmptySubgroup {
                        group: g.name,
                        subgroup: s.name,
                    });
                }
                let start = columns.len();
                for (ci, c) in s.columns.into_iter().enumerate() {
                    if c.name.trim().is_empty() {
                        return Err(LayoutError::EmptyName {
                            what: format!(
                                "column {} of subgroup `{}` of group `{}`",
                                ci + 1,
                                s.name,
                                g.name
                            ),
                        });
                    }
                    if let Some(reason) = unwritable(&c.name) {
                        return Err(LayoutError::BadColumnName {
                            column: c.name,
                            reason,
                        });
                    }
                    if !column_names.insert(c.name.clone()) {
                        return Err(LayoutError::DuplicateColumn {
                            column: c.name,
                            group: g.name,
                            subgroup: s.name,
                        });
                    }
                    columns.push(c);
                }
                subgroups.push(Subgroup {
                    name: s.name,
                    range: start..columns.len(),
                });
            }
            groups.push(Group {
                name: g.name,
                range: group_start..columns.len(),
                subgroups,
            });
        }
        let by_name = columns
            .iter()
            .enumerate()
            .map(|(j, c)| (c.name.clone(), j))
            .collect();
        Ok(Layout {
            columns,
            groups,
            by_name,
            robot: None,
        })
    }

    /// Parses and validates a layout from JSON text: its groups, and the member `robot`
    /// ([`RobotRecord`]) when there is one.
    pub fn from_json(text: &str) -> Result<Layout, LayoutError> {
        let json: LayoutJson = serde_json::from_str(text).map_err(|e| LayoutError::Json {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        Ok(Layout::new(LayoutSpec {
            groups: json.groups,
        })?
        .with_robot(json.robot))
    }

    /// The robot the rows describe, when a robot crate recorded it.
    pub fn robot(&self) -> Option<&RobotRecord> {
        self.robot.as_ref()
    }

    /// This layout recording `robot` (or none).
    pub fn with_robot(mut self, robot: Option<RobotRecord>) -> Layout {
        self.robot = robot;
        self
    }

    /// Whether two layouts have the same groups, subgroups, columns and units, whatever
    /// robot each records: the test for rows of one to be read under the other.
    pub fn same_columns(&self, other: &Layout) -> bool {
        self.columns == other.columns && self.groups == other.groups
    }

    /// The serializable form.
    pub fn spec(&self) -> LayoutSpec {
        LayoutSpec {
            groups: self
                .groups
                .iter()
                .map(|g| GroupSpec {
                    name: g.name.clone(),
                    subgroups: g
                        .subgroups
                        .iter()
                        .map(|s| SubgroupSpec {
                            name: s.name.clone(),
                            columns: self.columns[s.range.clone()].to_vec(),
                        })
                        .collect(),
                })
                .collect(),
        }
    }

    /// The layout as pretty-printed JSON, with its robot when it records one.
    pub fn to_json(&self) -> String {
        let json = LayoutJson {
            groups: self.spec().groups,
            robot: self.robot.clone(),
        };
        serde_json::to_string_pretty(&json).expect("a layout always serializes")
    }

    /// Checks that what a writer makes of this layout, its readers read: the layout's
    /// JSON within [`MAX_LAYOUT_BYTES`], and a data table's header line and its longest
    /// possible row (25 bytes a value: the longest an `f64` prints, and a comma) within
    /// [`crate::table::MAX_LINE_BYTES`]. A generator calls it before writing anything.
    ///
    /// # Errors
    /// [`LayoutError::TooLargeForFiles`].
    pub fn check_file_limits(&self) -> Result<(), LayoutError> {
        let line = crate::table::MAX_LINE_BYTES as u64;
        let too_large = |what: String, size: u64, limit: u64| {
            if size > limit {
                Err(LayoutError::TooLargeForFiles { what, size, limit })
            } else {
                Ok(())
            }
        };
        let d = self.dim() as u64;
        too_large(format!("a data row of {d} columns"), 25 * d, line)?;
        let header: u64 = self.columns.iter().map(|c| c.name.len() as u64 + 3).sum();
        too_large(format!("the header of {d} column names"), header, line)?;
        too_large(
            format!("the layout file of {d} columns"),
            self.to_json().len() as u64,
            MAX_LAYOUT_BYTES,
        )
    }

    /// Number of columns D.
    pub fn dim(&self) -> usize {
        self.columns.len()
    }

    /// All columns, in order.
    pub fn columns(&self) -> &[Column] {
        &self.columns
    }

    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// All groups, in order.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }

    /// Group ids in order.
    pub fn group_ids(&self) -> impl Iterator<Item = GroupId> + '_ {
        (0..self.groups.len()).map(|i| GroupId(i as u16))
    }

    /// The group with this id.
    ///
    /// # Panics
    /// If the id is not of this layout; use [`Layout::check_group`] on untrusted ids.
    pub fn group(&self, id: GroupId) -> &Group {
        &self.groups[id.index()]
    }

    /// `Some(id)` if `id` is a group of this layout.
    pub fn check_group(&self, id: GroupId) -> Option<GroupId> {
        (id.index() < self.groups.len()).then_some(id)
    }

    /// The id of the group named `name`.
    pub fn group_id(&self, name: &str) -> Option<GroupId> {
        self.groups
            .iter()
            .position(|g| g.name == name)
            .map(|i| GroupId(i as u16))
    }

    /// The group a user names: by its name, else by its 1-based number (the paper's
    /// ζ = 1 is the first group). A name wins: in a layout whose second group is called
    /// `3`, `"3"` is that group. The CLI's group options and Python's group arguments all
    /// resolve through this.
    ///
    /// # Errors
    /// [`UnknownGroup`], listing the layout's groups.
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::{GroupId, Layout};
    /// let layout = Layout::builder()
    ///     .group("positions").subgroup("tip", ["x"], "m")
    ///     .group("angles").subgroup("j", ["q"], "rad")
    ///     .build()?;
    /// assert_eq!(layout.find_group("angles")?, GroupId(1));
    /// assert_eq!(layout.find_group("1")?, GroupId(0));
    /// assert!(layout.find_group("3").is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn find_group(&self, given: &str) -> Result<GroupId, UnknownGroup> {
        if let Some(id) = self.group_id(given) {
            return Ok(id);
        }
        given
            .parse::<usize>()
            .ok()
            .and_then(|k| self.group_number(k))
            .ok_or_else(|| UnknownGroup::new(self, given))
    }

    /// The group numbered `k`, 1-based, if the layout has it.
    pub fn group_number(&self, k: usize) -> Option<GroupId> {
        let id = u16::try_from(k.checked_sub(1)?).ok()?;
        self.check_group(GroupId(id))
    }

    /// The group a column belongs to.
    pub fn group_of_column(&self, column: usize) -> Option<GroupId> {
        self.groups
            .iter()
            .position(|g| g.range.contains(&column))
            .map(|i| GroupId(i as u16))
    }
}

/// A group a user named that the layout does not have.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown group `{given}`: the layout has {} (or 1..={})",
    groups.join(", "),
    groups.len()
)]
pub struct UnknownGroup {
    /// The name or number given.
    pub given: String,
    /// The layout's groups, in order.
    pub groups: Vec<String>,
}

impl UnknownGroup {
    /// `given` is not a group of `layout`.
    pub fn new(layout: &Layout, given: impl Into<String>) -> UnknownGroup {
        UnknownGroup {
            given: given.into(),
            groups: layout.groups().iter().map(|g| g.name.clone()).collect(),
        }
    }
}

/// A group id, or a set of groups, that does not fit a layout.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GroupError {
    /// The id is not one of the layout's groups.
    #[error("group {} does not exist: the layout has {groups} groups", id.0)]
    UnknownGroup {
        /// The id given.
        id: GroupId,
        /// Groups in the layout.
        groups: usize,
    },
    /// A set of groups with none in it.
    #[error("a set of groups needs at least one group")]
    NoGroups,
}
