//! Queries: full or partial vectors in physical units, matched to a node.

use crate::PlanError;
use stragen_groups::{GroupId, Layout, Normalization};
use stragen_map::{Map, NodeId};

/// A start or target state: values for some columns, in physical units.
///
/// A query may give every column (a full vector), whole groups (for example only the
/// fingertip positions) or any set of columns; its best-matching node is found on the
/// columns given, and the node supplies the rest (pattern completion).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl Query {
    /// A full vector of `layout.dim()` values.
    pub fn full(layout: &Layout, values: &[f64]) -> Result<Query, PlanError> {
        if values.len() != layout.dim() {
            return Err(PlanError::WrongWidth {
                what: "a full query".to_owned(),
                expected: layout.dim(),
                got: values.len(),
            });
        }
        Query::from_indexed(layout, (0..layout.dim()).zip(values.iter().copied()))
    }

    /// The values of one group, in the group's column order.
    pub fn group(layout: &Layout, group: &str, values: &[f64]) -> Result<Query, PlanError> {
        let id = layout
            .group_id(group)
            .ok_or_else(|| PlanError::UnknownGroup {
                name: group.to_owned(),
            })?;
        Query::groups(layout, &[id], values)
    }

    /// The values of several groups, concatenated in the order given.
    pub fn groups(layout: &Layout, groups: &[GroupId], values: &[f64]) -> Result<Query, PlanError> {
        let mut columns = Vec::new();
        for &g in groups {
            if layout.check_group(g).is_none() {
                return Err(PlanError::UnknownGroup {
                    name: g.to_string(),
                });
            }
            columns.extend(layout.group(g).range());
        }
        if values.len() != columns.len() {
            let names: Vec<&str> = groups.iter().map(|&g| layout.group(g).name()).collect();
            return Err(PlanError::WrongWidth {
                what: format!("a query of group(s) {}", names.join(", ")),
                expected: columns.len(),
                got: values.len(),
            });
        }
        Query::from_indexed(layout, columns.into_iter().zip(values.iter().copied()))
    }

    /// `name = value` pairs, any subset of the columns.
    pub fn pairs<'a>(
        layout: &Layout,
        pairs: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Query, PlanError> {
        let mut indexed = Vec::new();
        for (name, value) in pairs {
            let j = layout
                .column_index(name)
                .ok_or_else(|| PlanError::UnknownColumn {
                    name: name.to_owned(),
                })?;
            indexed.push((j, value));
        }
        Query::from_indexed(layout, indexed)
    }

    /// Parses `name=value,name=value,…`.
    pub fn parse_pairs(layout: &Layout, text: &str) -> Result<Query, PlanError> {
        let mut pairs = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item.split_once('=').ok_or_else(|| PlanError::NotAPair {
                item: item.chars().take(80).collect(),
            })?;
            let value: f64 = value.trim().parse().map_err(|_| PlanError::NotANumber {
                column: name.trim().to_owned(),
                value: value.trim().chars().take(40).collect(),
            })?;
            pairs.push((name.trim(), value));
        }
        Query::pairs(layout, pairs)
    }

    fn from_indexed(
        layout: &Layout,
        items: impl IntoIterator<Item = (usize, f64)>,
    ) -> Result<Query, PlanError> {
        let mut items: Vec<(usize, f64)> = items.into_iter().collect();
        if items.is_empty() {
            return Err(PlanError::EmptyQuery);
        }
        items.sort_by_key(|&(j, _)| j);
        for w in items.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(PlanError::DuplicateColumn {
                    name: layout.columns()[w[0].0].name.clone(),
                });
            }
        }
        for &(j, v) in &items {
            if !v.is_finite() {
                return Err(PlanError::NotFinite {
                    column: layout.columns()[j].name.clone(),
                    value: v,
                });
            }
        }
        Ok(Query {
            columns: items.iter().map(|&(j, _)| j).collect(),
            values: items.iter().map(|&(_, v)| v).collect(),
        })
    }

    /// The columns given, increasing.
    pub fn columns(&self) -> &[usize] {
        &self.columns
    }

    /// The values given (physical units), in column order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values normalized by `normalization`.
    pub fn normalized(&self, normalization: &Normalization) -> Vec<f64> {
        self.columns
            .iter()
            .zip(&self.values)
            .map(|(&j, &v)| normalization.normalize(j, v))
            .collect()
    }
}

/// The node a query matched and how far it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Match {
    /// The best-matching node (ties: the lower id).
    pub node: NodeId,
    /// Euclidean distance on the query's columns, normalized units.
    pub distance: f64,
}

/// The best-matching node of a query, on the columns it gives.
///
/// # Complexity
/// O(N·k) for k columns given.
pub fn match_query(map: &Map, query: &Query) -> Result<Match, PlanError> {
    crate::usable(map)?;
    let target = query.normalized(map.normalization());
    // The map's one rule for "nearest": squared distance, then the lower id.
    let mut best = stragen_map::BestTwo::NONE;
    for n in map.node_ids() {
        let w = map.weight(n);
        let d: f64 = query
            .columns
            .iter()
            .zip(&target)
            .map(|(&j, &t)| (w[j] - t) * (w[j] - t))
            .sum();
        best.offer(n.0, d);
    }
    if !best.first_sq.is_finite() {
        return Err(PlanError::QueryOutOfRange);
    }
    Ok(Match {
        node: NodeId(best.first),
        distance: best.first_sq.sqrt(),
    })
}

/// Pattern completion: the matched node and its whole vector in physical units.
#[derive(Clone, Debug, PartialEq)]
pub struct Completion {
    /// The match.
    pub matched: Match,
    /// The node's whole vector, physical units.
    pub values: Vec<f64>,
}

/// Completes a partial query with the whole vector of its best-matching node (for
/// example the angles and torques for given fingertip positions).
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train};
/// # use stragen_plan::{Query, complete};
/// # let layout = Layout::from_json(r#"{"groups": [
/// #   {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
/// #   {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "y", "unit": "m"}]}]}]}"#).unwrap();
/// let rows: Vec<f64> = (0..100).flat_map(|i| [f64::from(i), 2.0 * f64::from(i)]).collect();
/// let data = TrainingSet::new(layout.clone(), rows).unwrap();
/// let map = train(&data, &MapParams::default().with_p(0.01).check(&layout).unwrap()).unwrap();
/// let c = complete(&map, &Query::group(&layout, "p", &[40.0]).unwrap()).unwrap();
/// assert!((c.values[1] - 80.0).abs() < 3.0); // y ≈ 2·x
/// ```
pub fn complete(map: &Map, query: &Query) -> Result<Completion, PlanError> {
    let matched = match_query(map, query)?;
    let mut values = vec![0.0; map.layout().dim()];
    map.weight_physical(matched.node, &mut values);
    Ok(Completion { matched, values })
}
