//! The JSON and GraphML exports carry the nodes' normalized vectors, the normalization
//! and every edge's cost per group, each number reading back to the same bits.

use stragen_groups::{Layout, distance};
use stragen_map::export::{edge_cost_key, to_graphml, to_json};
use stragen_map::{Map, MapParams, TrainingSet, train};

fn map() -> Map {
    let layout = Layout::from_json(
        r#"{"groups": [
        {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "c", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
        {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#,
    )
    .unwrap();
    let rows: Vec<f64> = (0..300)
        .flat_map(|i| {
            let s = f64::from(i) / 299.0;
            [s, 2.5, (3.0 * s).sin(), 0.1 * s * s]
        })
        .collect();
    let data = TrainingSet::new(layout, rows).unwrap();
    train(
        &data,
        &MapParams::default()
            .with_p(0.05)
            .check(data.layout())
            .unwrap(),
    )
    .unwrap()
}

#[test]
fn json_carries_normalized_vectors_normalization_and_edge_costs() {
    let map = map();
    let doc = to_json(&map);
    let norm = &doc["graph"]["normalization"];
    assert_eq!(
        norm["constant"],
        serde_json::json!([false, true, false, false])
    );
    for j in 0..4 {
        assert_eq!(
            norm["min"][j].as_f64().unwrap(),
            map.normalization().min()[j]
        );
        assert_eq!(
            norm["range"][j].as_f64().unwrap(),
            map.normalization().range(j)
        );
    }
    let nodes = doc["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), map.node_count());
    for (node, n) in nodes.iter().zip(map.node_ids()) {
        assert_eq!(node["id"], n.0);
        let w: Vec<f64> = node["normalized"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(w, map.weight(n), "node {n}");
    }
    let edges = doc["edges"].as_array().unwrap();
    assert_eq!(edges.len(), map.edge_count());
    for (edge, (a, b)) in edges.iter().zip(map.edges()) {
        assert_eq!(
            (edge["source"].as_u64(), edge["target"].as_u64()),
            (Some(a.0.into()), Some(b.0.into()))
        );
        for g in map.layout().groups() {
            let want = distance(&map.weight(a)[g.range()], &map.weight(b)[g.range()]);
            assert_eq!(edge[edge_cost_key(g.name())].as_f64().unwrap(), want);
        }
    }
}

#[test]
fn graphml_numbers_read_back_to_the_same_bits() {
    let map = map();
    let text = to_graphml(&map);
    assert_eq!(text.matches("<node ").count(), map.node_count());
    assert_eq!(text.matches("<edge ").count(), map.edge_count());
    assert!(text.contains("attr.name=\"norm.x\""), "normalized columns");
    assert!(text.contains("attr.name=\"cost.q\""), "edge costs");
    assert!(
        text.contains("<data key=\"constant1\">true</data>"),
        "c is constant"
    );
    // Every normalized value of node 0, in column order.
    let node0 = &text[text.find("<node id=\"n0\">").unwrap()..];
    let node0 = &node0[..node0.find("</node>").unwrap()];
    let values: Vec<f64> = (0..4)
        .map(|j| {
            let key = format!("<data key=\"n{j}\">");
            let at = node0.find(&key).unwrap() + key.len();
            node0[at..at + node0[at..].find('<').unwrap()]
                .parse()
                .unwrap()
        })
        .collect();
    assert_eq!(values, map.weight(stragen_map::NodeId(0)));
}
