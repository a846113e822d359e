//! Shortcutting (spec section 13): a planned path's sub-paths replaced by the straight
//! segment between their ends wherever that segment is known to the map.

use crate::Path;
use stragen_map::{Map, NodeId};

/// Shortens `path` on `map`: from its start, the hop goes to the farthest later node of
/// the path whose straight segment is known ([`stragen_map::Known`]), and so on from
/// there, so no shortcut between two of the result's nodes applies any more. A hop to
/// the next node whose segment is not known stays the map's edge (unsampled), as the
/// planner gave it.
///
/// # Arguments
/// * `map` — the map the path was planned on.
/// * `path` — any planner's path.
///
/// # Returns
/// The shortened path: its nodes a subsequence of the given ones (start and target
/// kept), `straight[h]` true for each known segment, costs recomputed, `shortcut` set.
/// Deterministic: the same path and map give the same result.
///
/// # Complexity
/// O(K²) segment tests for K nodes in the worst case (each up to a few best-matching
/// searches, middle first); O(K) when long shortcuts apply, as on a roadmap's path.
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train};
/// use stragen_plan::{Method, Planner, Query, shortcut};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout.clone(), (0..300).map(f64::from).collect()).unwrap();
/// let map = train(&data, &MapParams::default().with_p(0.02).check(&layout).unwrap()).unwrap();
/// let planner = Planner::new(&map).unwrap();
/// let (from, to) = (Query::group(&layout, "p", &[0.0]).unwrap(), Query::group(&layout, "p", &[299.0]).unwrap());
/// let path = planner.plan(&from, &to, &Method::diffusion()).unwrap().path;
/// let short = shortcut(&map, &path);
/// // A segment of a line is known end to end: one straight hop.
/// assert_eq!(short.nodes, [path.nodes[0], *path.nodes.last().unwrap()]);
/// assert_eq!(short.straight, [true]);
/// ```
pub fn shortcut(map: &Map, path: &Path) -> Path {
    let nodes = &path.nodes;
    if nodes.len() < 2 {
        let mut same = path.clone();
        same.shortcut = true;
        return same;
    }
    let mut known = map.known();
    let last = nodes.len() - 1;
    let mut kept = vec![nodes[0]];
    let mut straight = Vec::new();
    let mut i = 0;
    while i < last {
        let from = map.weight(nodes[i]);
        // The farthest node whose segment is known; else the next node, by its edge.
        let reached = (i + 1..=last)
            .rev()
            .find(|&j| known.segment_normalized(from, map.weight(nodes[j])));
        let (j, is_straight) = match reached {
            Some(j) => (j, true),
            None => (i + 1, path.straight.get(i).copied().unwrap_or(false)),
        };
        kept.push(nodes[j]);
        straight.push(is_straight);
        i = j;
    }
    let mut short = Path::with_segments(map, kept, straight, path.details.clone());
    short.planner = format!("{} + shortcut", path.planner);
    short.shortcut = true;
    short
}

/// Whether every hop of `path` is a map edge or a straight segment the map knows, and
/// every straight hop's samples are known: what [`shortcut`] and roadmap paths promise.
pub fn is_known_path(map: &Map, path: &Path) -> bool {
    let mut known = map.known();
    path.nodes.windows(2).zip(&path.straight).all(|(w, &s)| {
        let (a, b): (NodeId, NodeId) = (w[0], w[1]);
        if s {
            known.segment_normalized(map.weight(a), map.weight(b))
        } else {
            map.has_edge(a, b)
        }
    })
}
