//! Map exports other tools read: JSON in networkx's node-link shape, and GraphML.
//!
//! Both carry everything needed to reproduce the planners' costs outside this library:
//! each node's vector in physical units (one attribute per column) and normalized
//! (`norm.<column>`), the normalization (`min`, `range`, `constant` per column: a
//! normalized value is `(x − min) / range`, or 0.5 where `constant`), and on every
//! edge its cost per group (`cost.<group>`: the Euclidean distance of the two
//! normalized vectors over the group's columns, exactly as
//! [`stragen_groups::distance`] computes it). An optimal plan's cost is the sum of its
//! edges' `cost.<criterion>` in path order, so
//! `networkx.dijkstra_path_length(g, s, t, weight="cost.angles")` equals it to the bit.

use crate::{Map, NodeId, PruneReport};
use serde_json::{Value, json};
use std::fmt::Write as _;
use stragen_groups::distance;

/// The name of the edge attribute holding the cost on group `group`.
pub fn edge_cost_key(group: &str) -> String {
    format!("cost.{group}")
}

/// Cost of edge `a`–`b` on every group, in the layout's group order, normalized units.
pub fn edge_costs(map: &Map, a: NodeId, b: NodeId) -> Vec<f64> {
    let (wa, wb) = (map.weight(a), map.weight(b));
    map.layout()
        .groups()
        .iter()
        .map(|g| distance(&wa[g.range()], &wb[g.range()]))
        .collect()
}

/// The map as a JSON document in networkx's node-link shape
/// (`networkx.node_link_graph(doc, edges="edges")`).
///
/// `graph` holds the layout, its columns with units, and the normalization; each node
/// `{id, firings, values, normalized}` (`values` physical, in column order); each edge
/// `{source, target, cost.<group>…}`.
pub fn to_json(map: &Map) -> Value {
    let layout = map.layout();
    let norm = map.normalization();
    let mut row = vec![0.0; layout.dim()];
    let nodes: Vec<Value> = map
        .node_ids()
        .map(|n| {
            map.weight_physical(n, &mut row);
            json!({
                "id": n.0,
                "firings": map.firings(n),
                "values": row,
                "normalized": map.weight(n),
            })
        })
        .collect();
    let keys: Vec<String> = layout
        .groups()
        .iter()
        .map(|g| edge_cost_key(g.name()))
        .collect();
    let edges: Vec<Value> = map
        .edges()
        .map(|(a, b)| {
            let mut edge = serde_json::Map::new();
            edge.insert("source".into(), json!(a.0));
            edge.insert("target".into(), json!(b.0));
            for (key, cost) in keys.iter().zip(edge_costs(map, a, b)) {
                edge.insert(key.clone(), json!(cost));
            }
            Value::Object(edge)
        })
        .collect();
    let columns: Vec<Value> = layout
        .columns()
        .iter()
        .map(|c| json!({"name": c.name, "unit": c.unit}))
        .collect();
    json!({
        "directed": false,
        "multigraph": false,
        "graph": {
            "columns": columns,
            "layout": layout.spec(),
            "normalization": {
                "min": norm.min(),
                "range": (0..norm.dim()).map(|j| norm.range(j)).collect::<Vec<_>>(),
                "constant": (0..norm.dim()).map(|j| norm.is_constant(j)).collect::<Vec<_>>(),
            },
        },
        "nodes": nodes,
        "edges": edges,
    })
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The map as GraphML (networkx's `read_graphml`, Gephi, yEd).
///
/// Graph data: `min.<column>`, `range.<column>`, `constant.<column>`; node data:
/// `firings`, `<column>` (physical) and `norm.<column>` (normalized); edge data:
/// `cost.<group>`. Numbers are written in Rust's shortest round-trip form, so they
/// read back to the same bits.
pub fn to_graphml(map: &Map) -> String {
    let layout = map.layout();
    let norm = map.normalization();
    let mut s = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\">\n",
    );
    let mut key = |id: String, domain: &str, name: &str, ty: &str| {
        let _ = writeln!(
            s,
            "  <key id=\"{id}\" for=\"{domain}\" attr.name=\"{}\" attr.type=\"{ty}\"/>",
            xml_escape(name)
        );
    };
    for (j, c) in layout.columns().iter().enumerate() {
        key(
            format!("min{j}"),
            "graph",
            &format!("min.{}", c.name),
            "double",
        );
        key(
            format!("range{j}"),
            "graph",
            &format!("range.{}", c.name),
            "double",
        );
        key(
            format!("constant{j}"),
            "graph",
            &format!("constant.{}", c.name),
            "boolean",
        );
    }
    key("firings".into(), "node", "firings", "long");
    for (j, c) in layout.columns().iter().enumerate() {
        key(format!("d{j}"), "node", &c.name, "double");
        key(
            format!("n{j}"),
            "node",
            &format!("norm.{}", c.name),
            "double",
        );
    }
    for (g, group) in layout.groups().iter().enumerate() {
        key(
            format!("c{g}"),
            "edge",
            &edge_cost_key(group.name()),
            "double",
        );
    }
    let _ = writeln!(s, "  <graph id=\"stragen\" edgedefault=\"undirected\">");
    for j in 0..norm.dim() {
        let _ = writeln!(s, "    <data key=\"min{j}\">{}</data>", norm.min()[j]);
        let _ = writeln!(s, "    <data key=\"range{j}\">{}</data>", norm.range(j));
        let _ = writeln!(
            s,
            "    <data key=\"constant{j}\">{}</data>",
            norm.is_constant(j)
        );
    }
    let mut row = vec![0.0; layout.dim()];
    for n in map.node_ids() {
        map.weight_physical(n, &mut row);
        let _ = writeln!(s, "    <node id=\"n{}\">", n.0);
        let _ = writeln!(s, "      <data key=\"firings\">{}</data>", map.firings(n));
        for (j, v) in row.iter().enumerate() {
            let _ = writeln!(s, "      <data key=\"d{j}\">{v}</data>");
        }
        for (j, v) in map.weight(n).iter().enumerate() {
            let _ = writeln!(s, "      <data key=\"n{j}\">{v}</data>");
        }
        let _ = writeln!(s, "    </node>");
    }
    for (k, (a, b)) in map.edges().enumerate() {
        let _ = writeln!(
            s,
            "    <edge id=\"e{k}\" source=\"n{}\" target=\"n{}\">",
            a.0, b.0
        );
        for (g, cost) in edge_costs(map, a, b).iter().enumerate() {
            let _ = writeln!(s, "      <data key=\"c{g}\">{cost}</data>");
        }
        let _ = writeln!(s, "    </edge>");
    }
    s.push_str("  </graph>\n</graphml>\n");
    s
}

/// What `stragen inspect --json` prints: sizes, components, the degree histogram, the
/// parameters, the training statistics and the pruning report (`null` if unpruned).
pub fn summary(map: &Map) -> Value {
    let (labels, count) = map.components();
    let mut sizes = vec![0usize; count];
    for l in labels {
        sizes[l as usize] += 1;
    }
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    json!({
        "nodes": map.node_count(),
        "edges": map.edge_count(),
        "components": count,
        "component_sizes": sizes,
        "degree_histogram": map.degree_histogram(),
        "params": map.params().given(),
        "t_max": map.schedule().t_max(),
        "sigma_f": map.schedule().sigma_f(),
        "layout": map.layout().spec(),
        "stats": {
            "iterations": map.stats().iterations,
            "insertions": map.stats().insertions,
            "epochs": map.stats().epochs,
        },
        "pruned": map.prune_report().map(prune_json),
    })
}

/// The pruning report as `stragen inspect --json` prints it.
fn prune_json(report: &PruneReport) -> Value {
    let c = |g: &crate::GraphCounts| json!({"nodes": g.nodes, "edges": g.edges, "components": g.components});
    let (before, after) = (&report.before, &report.after_isolated);
    json!({
        "mode": if report.options.preserve_connectivity { "preserve_connectivity" } else { "paper" },
        "iterations": report.options.iterations,
        "used_nodes": report.used_nodes,
        "used_edges": report.used_edges,
        "preserved_nodes": report.preserved_nodes,
        "nodes_removed": before.nodes - after.nodes,
        "edges_removed": before.edges - after.edges,
        "before": c(before),
        "after_unused_edges": c(&report.after_edges),
        "after_unused_nodes": c(&report.after_unused_nodes),
        "after": c(after),
    })
}

/// Every node's position in each three-column subgroup of `group` (a tip's `x y z`, in
/// physical units), as `(subgroup name, one point per node in id order)`; subgroups of
/// another width are left out. What a viewer draws a map's nodes at.
///
/// # Complexity
/// O(nodes × D).
///
/// # Example
/// ```
/// use stragen_groups::Layout;
/// use stragen_map::{MapParams, TrainingSet, train};
/// let layout = Layout::from_json(r#"{"groups": [{"name": "positions", "subgroups": [
///   {"name": "tip", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"},
///                               {"name": "z", "unit": "m"}]}]}]}"#).unwrap();
/// let rows: Vec<f64> = (0..300).flat_map(|k| [k as f64, 0.0, 1.0]).collect();
/// let params = MapParams::default().check(&layout).unwrap();
/// let map = train(&TrainingSet::new(layout, rows).unwrap(), &params).unwrap();
/// let points = stragen_map::export::subgroup_points(&map, stragen_groups::GroupId(0));
/// assert_eq!(points[0].0, "tip");
/// assert_eq!(points[0].1.len(), map.node_count());
/// ```
pub fn subgroup_points(map: &Map, group: stragen_groups::GroupId) -> Vec<(String, Vec<[f64; 3]>)> {
    let layout = map.layout();
    let subgroups: Vec<_> = layout
        .group(group)
        .subgroups()
        .iter()
        .filter(|s| s.range().len() == 3)
        .collect();
    let mut out: Vec<(String, Vec<[f64; 3]>)> = subgroups
        .iter()
        .map(|s| (s.name().to_owned(), Vec::with_capacity(map.node_count())))
        .collect();
    let mut node = vec![0.0; layout.dim()];
    for n in map.node_ids() {
        map.weight_physical(n, &mut node);
        for (s, (_, points)) in subgroups.iter().zip(&mut out) {
            let v = &node[s.range()];
            points.push([v[0], v[1], v[2]]);
        }
    }
    out
}
