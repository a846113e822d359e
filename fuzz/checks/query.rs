//! Queries never panic: any text as `name=value,…` or as a query CSV file (each row
//! choice) is a typed error or a query whose values are finite; an accepted query is
//! matched, completed and planned to on a small trained map without a panic, and every
//! number it reports is finite.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/query.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use std::path::Path;
use std::sync::OnceLock;
use stragen_groups::{GroupId, Layout};
use stragen_map::{Map, MapParams, TrainingSet, train};
use stragen_plan::{
    Criterion, Method, PlanError, Planner, Query, QueryRow, RowKind, complete, match_query,
};

/// The map's planner, made once (as a user keeps one per map).
fn planner() -> &'static Planner {
    static PLANNER: OnceLock<Planner> = OnceLock::new();
    PLANNER.get_or_init(|| Planner::new(trained()).expect("a trained map plans"))
}

fn map() -> &'static Map {
    planner().map()
}

fn trained() -> Map {
    {
        let layout = Layout::from_json(super::LAYOUT).expect("valid layout");
        let rows: Vec<f64> = (0..300)
            .flat_map(|i| {
                let s = f64::from(i) / 50.0;
                [s.cos(), s.sin(), s]
            })
            .collect();
        let data = TrainingSet::new(layout.clone(), rows).expect("valid data");
        let params = MapParams::default()
            .with_p(0.05)
            .check(&layout)
            .expect("valid parameters");
        train(&data, &params).expect("trains")
    }
}

fn exercise(map: &Map, query: &Query) {
    assert!(query.values().iter().all(|v| v.is_finite()));
    match match_query(map, query) {
        Ok(m) => {
            assert!(m.distance.is_finite() && m.node.index() < map.node_count());
            let c = complete(map, query).expect("a matched query completes");
            assert_eq!(c.matched, m);
            assert!(c.values.iter().all(|v| v.is_finite()));
        }
        Err(PlanError::QueryOutOfRange) => return,
        Err(e) => panic!("a parsed query fails to match: {e}"),
    }
    let planner = planner();
    let target = Query::parse_pairs(map.layout(), "x=1,y=0").expect("valid query");
    let optimal = Method::Optimal(Criterion::group(map.layout(), GroupId(0)).expect("criterion"));
    for method in [Method::default(), optimal] {
        match planner.plan(query, &target, &method) {
            Ok(t) => {
                let nodes = t
                    .row_kinds()
                    .iter()
                    .filter(|k| **k == RowKind::Node)
                    .count();
                assert_eq!(nodes, t.path().nodes.len());
                assert_eq!(t.row_kinds().len(), t.rows().len());
                assert!(t.start_distance().is_finite());
                assert!(t.rows().iter().flatten().all(|v| v.is_finite()));
            }
            // An exact end outside the data's range is no state to plan from.
            Err(PlanError::NoRoute { .. } | PlanError::OutsideLimits { .. }) => {}
            Err(e) => panic!("a matched query fails to plan: {e}"),
        }
    }
}

pub(crate) fn check(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let map = map();
    let mut accepted = false;
    if let Ok(q) = Query::parse_pairs(map.layout(), text) {
        exercise(map, &q);
        accepted = true;
    }
    for row in [QueryRow::Only, QueryRow::First, QueryRow::Last] {
        match Query::from_csv(map.layout(), text, Path::new("fuzz.csv"), row) {
            Ok(q) => {
                exercise(map, &q);
                accepted = true;
            }
            Err(e) => assert!(e.to_string().starts_with("fuzz.csv, line "), "{e}"),
        }
    }
    accepted
}
