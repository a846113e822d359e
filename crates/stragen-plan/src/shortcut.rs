//! Shortcutting (spec section 13): a planned path's sub-paths replaced by the straight
//! segment between their ends wherever that segment is known to the map.

use crate::Path;
use stragen_map::{Map, NodeId};

/// Shortens `path` on `map`, in two deterministic phases:
/// 1. From the start, the hop goes as far along the path as a known straight segment
///    reaches ([`stragen_map::Known`]), found by doubling (1, 2, 4, … nodes ahead) until a
///    segment is not known, then bisection between the last known and the first unknown;
///    and so on from the node reached. A hop to the next node whose segment is not known
///    stays the map's edge (unsampled), as the planner gave it.
/// 2. Then, until none applies, two consecutive hops are merged into one wherever the
///    segment between their outer ends is known (scanning from the start).
///
/// So no two consecutive hops of the result can be replaced by one known segment. (The
/// exhaustive search for the farthest known node from every node costs O(K²) segment
/// tests; doubling finds the same node whenever the known segments from a node form a
/// run, as they do inside the tube of known states around a babbled motion.)
///
/// # Arguments
/// * `map` — the map the path was planned on.
/// * `path` — any planner's path.
///
/// # Returns
/// The shortened path: its nodes a subsequence of the given ones (start and target
/// kept), `straight[h]` true for each known segment, costs recomputed, `shortcut` set.
/// The same path and map give the same result.
///
/// # Complexity
/// O(K log K) segment tests for K nodes, each up to a few best-matching searches
/// (middle first, so a segment that leaves the map costs about one).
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
/// let planner = Planner::new(map).unwrap();
/// let (from, to) = (Query::group(&layout, "p", &[0.0]).unwrap(), Query::group(&layout, "p", &[299.0]).unwrap());
/// let path = planner.plan(&from, &to, &Method::diffusion()).unwrap().path().clone();
/// let short = shortcut(planner.map(), &path);
/// // A segment of a line is known end to end: one straight hop.
/// assert_eq!(short.nodes, [path.nodes[0], *path.nodes.last().unwrap()]);
/// assert_eq!(short.straight, [true]);
/// ```
pub fn shortcut(map: &Map, path: &Path) -> Path {
    shortcut_with_tolerance(map, path, 1.0)
}

/// [`shortcut`] against the known set widened to `tolerance` times the map's threshold
/// ([`stragen_map::Known::with_tolerance`]; a roadmap planned with that tolerance).
///
/// # Panics
/// If `tolerance` is not finite and positive.
pub fn shortcut_with_tolerance(map: &Map, path: &Path, tolerance: f64) -> Path {
    let nodes = &path.nodes;
    if nodes.len() < 2 {
        let mut same = path.clone();
        same.shortcut = true;
        return same;
    }
    let mut known = map.known().with_tolerance(tolerance);
    let mut segment = |a: NodeId, b: NodeId| known.segment_normalized(map.weight(a), map.weight(b));
    let last = nodes.len() - 1;
    // Phase 1: doubling, then bisection, from each node reached.
    let mut kept = vec![nodes[0]];
    let mut straight = Vec::new();
    let mut i = 0;
    while i < last {
        let (mut good, mut bad) = (i, None);
        let mut ahead = 1;
        while i + ahead <= last {
            if segment(nodes[i], nodes[i + ahead]) {
                good = i + ahead;
                if good == last {
                    break;
                }
                ahead = (2 * ahead).min(last - i);
            } else {
                bad = Some(i + ahead);
                break;
            }
        }
        if let Some(mut bad) = bad {
            // Known at `good`, not at `bad`: bisect between them.
            while bad - good > 1 && good > i {
                let mid = good + (bad - good) / 2;
                if segment(nodes[i], nodes[mid]) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
        }
        if good > i {
            kept.push(nodes[good]);
            straight.push(true);
            i = good;
        } else {
            kept.push(nodes[i + 1]);
            straight.push(path.straight.get(i).copied().unwrap_or(false));
            i += 1;
        }
    }
    // Phase 2: merge two consecutive hops wherever one known segment replaces them.
    let mut h = 0;
    while h + 2 < kept.len() {
        if segment(kept[h], kept[h + 2]) {
            kept.remove(h + 1);
            straight.remove(h + 1);
            straight[h] = true;
            h = h.saturating_sub(1);
        } else {
            h += 1;
        }
    }
    let mut short = Path::with_segments(map, kept, straight, path.details.clone());
    short.planner = format!("{} + shortcut", path.planner);
    short.shortcut = true;
    short.measure_unknown_with(map, tolerance);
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
