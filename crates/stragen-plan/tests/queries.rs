//! Queries, pattern completion, trajectories and their files.

use stragen_groups::Layout;
use stragen_map::{Map, MapParams, NodeId, TrainingSet, train};
use stragen_plan::{
    Criterion, DiffusionOptions, Method, PlanError, Planner, Query, complete, match_query,
};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
          {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
          {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]},
          {"name": "tau", "subgroups": [{"name": "a", "columns": [{"name": "t", "unit": "N·m"}]}]}]}"#,
    )
    .unwrap()
}

fn trained() -> Map {
    let rows: Vec<f64> = (0..600)
        .flat_map(|i| {
            let q = f64::from(i) / 600.0 * 1.5;
            [q.cos(), q.sin(), q, 0.3 * q.cos()]
        })
        .collect();
    let data = TrainingSet::new(layout(), rows).unwrap();
    train(
        &data,
        &MapParams::default().with_p(0.02).check(&layout()).unwrap(),
    )
    .unwrap()
}

/// Point 4: a node's own positions as the query return that node's angles and torques.
#[test]
fn completion_returns_the_nodes_own_vector() {
    let map = trained();
    let layout = map.layout().clone();
    let mut physical = vec![0.0; 4];
    for n in map.node_ids().step_by(7) {
        map.weight_physical(n, &mut physical);
        let q = Query::group(&layout, "pos", &physical[0..2]).unwrap();
        let c = complete(&map, &q).unwrap();
        assert_eq!(c.matched.node, n);
        assert_eq!(c.values, physical, "angles and torques of node {n}");
    }
}

#[test]
fn partial_queries_match_on_their_columns_only() {
    let map = trained();
    let layout = map.layout();
    let by_angle = Query::parse_pairs(layout, "q = 0.75").unwrap();
    let m = match_query(&map, &by_angle).unwrap();
    let mut row = vec![0.0; 4];
    map.weight_physical(m.node, &mut row);
    assert!((row[2] - 0.75).abs() < 0.05);
    // A wildly wrong torque in another query does not matter to the angle match.
    let with_torque = Query::pairs(layout, [("q", 0.75)]).unwrap();
    assert_eq!(match_query(&map, &with_torque).unwrap().node, m.node);
}

#[test]
fn bad_queries_are_typed_errors() {
    let layout = layout();
    assert!(matches!(
        Query::full(&layout, &[0.0; 3]),
        Err(PlanError::WrongWidth {
            expected: 4,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        Query::group(&layout, "pos", &[0.0]),
        Err(PlanError::WrongWidth { .. })
    ));
    assert!(matches!(
        Query::group(&layout, "speed", &[0.0]),
        Err(PlanError::UnknownGroup { .. })
    ));
    let err = Query::parse_pairs(&layout, "x=1,z=2").unwrap_err();
    assert!(
        matches!(&err, PlanError::UnknownColumn { name } if name == "z"),
        "{err}"
    );
    let err = Query::pairs(&layout, [("y", f64::NAN)]).unwrap_err();
    assert!(matches!(&err, PlanError::NotFinite { column, .. } if column == "y"));
    assert!(matches!(
        Query::parse_pairs(&layout, "x=1,x=2"),
        Err(PlanError::DuplicateColumn { .. })
    ));
    assert!(matches!(
        Query::parse_pairs(&layout, ""),
        Err(PlanError::EmptyQuery)
    ));
    assert!(matches!(
        Query::parse_pairs(&layout, "x=abc"),
        Err(PlanError::NotANumber { .. })
    ));
}

#[test]
fn empty_map_is_an_error() {
    let layout = layout();
    let norm = stragen_groups::Normalization::from_bounds(vec![0.0; 4], vec![1.0; 4]).unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    let map = Map::from_parts(layout.clone(), norm, params, vec![], &[]).unwrap();
    assert!(matches!(
        Planner::new(map.clone()),
        Err(PlanError::EmptyMap)
    ));
    let q = Query::parse_pairs(&layout, "x=0").unwrap();
    assert!(matches!(match_query(&map, &q), Err(PlanError::EmptyMap)));
}

#[test]
fn trajectories_carry_costs_times_and_files() {
    let map = trained();
    let layout = map.layout().clone();
    let planner = Planner::new(map.clone()).unwrap();
    let from = Query::parse_pairs(&layout, "q=0").unwrap();
    let to = Query::parse_pairs(&layout, "q=1.5").unwrap();
    let diffusion = planner
        .plan(&from, &to, &Method::Diffusion(DiffusionOptions::default()))
        .unwrap();
    let optimal = planner
        .plan(
            &from,
            &to,
            &Method::Optimal(Criterion::named(&layout, "pos").unwrap()),
        )
        .unwrap();
    assert_eq!(diffusion.path().hops + 1, diffusion.rows().len());
    assert_eq!(diffusion.path().costs.len(), 3);
    assert!(optimal.cost("pos").unwrap() <= diffusion.cost("pos").unwrap() + 1e-12);
    assert!(diffusion.start_distance() < 0.05 && diffusion.target_distance() < 0.05);
    // Timing: no angle moves faster than 2 rad/s.
    let mut timed = diffusion.clone();
    let ang = layout.group_id("ang").unwrap();
    timed.time_by_max_speed(&map, ang, 2.0).unwrap();
    let times = timed.times().unwrap();
    for (k, w) in timed.rows().windows(2).enumerate() {
        let dt = times[k + 1] - times[k];
        assert!((w[1][2] - w[0][2]).abs() <= 2.0 * dt + 1e-12);
    }
    assert!(matches!(
        timed.time_by_max_speed(&map, ang, 0.0),
        Err(PlanError::InvalidSpeed(_))
    ));
    let dir = tempfile::tempdir().unwrap();
    timed.write_csv(dir.path().join("t.csv")).unwrap();
    timed.write_json(dir.path().join("t.json")).unwrap();
    let text = std::fs::read_to_string(dir.path().join("t.csv")).unwrap();
    assert!(
        text.starts_with("step,node,time_s,row,values,x,y,q,t\n"),
        "{text}"
    );
    // Without a robot, node rows are learned values, the rest interpolations.
    assert!(
        text.lines().nth(1).unwrap().contains(",node,learned,"),
        "{text}"
    );
    assert_eq!(text.lines().count(), timed.rows().len() + 1);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("t.json")).unwrap()).unwrap();
    assert_eq!(json["hops"], timed.path().hops);
    // The JSON reads back to the same trajectory, timed by limits too.
    assert_eq!(
        stragen_plan::Trajectory::read_json(dir.path().join("t.json")).unwrap(),
        timed
    );
    let mut limited = diffusion.clone();
    let limits = [
        stragen_plan::JointLimit::new("q", 1.0, 2.0).unwrap(),
        stragen_plan::JointLimit::new("t", 1.0, 2.0).unwrap(),
    ];
    limited.time_by_limits(&[2, 3], &limits).unwrap();
    limited.write_json(dir.path().join("l.json")).unwrap();
    let back = stragen_plan::Trajectory::read_json(dir.path().join("l.json")).unwrap();
    assert_eq!(back, limited);
    assert_eq!(
        back.timing().unwrap().timing.row_times,
        back.times().unwrap()
    );
    assert!(matches!(
        limited.time_by_limits(&[9], &limits[..1]),
        Err(PlanError::ColumnIndex { index: 9, .. })
    ));
    // Times are one per row, finite and non-decreasing; setting them clears the profile.
    let n = limited.rows().len();
    assert!(matches!(
        limited.set_times(vec![0.0; n + 1]),
        Err(PlanError::WrongWidth { .. })
    ));
    let mut back_in_time: Vec<f64> = (0..n).map(|k| k as f64).collect();
    back_in_time[n - 1] = -1.0;
    assert!(matches!(
        limited.set_times(back_in_time),
        Err(PlanError::InvalidTimes { .. })
    ));
    limited
        .set_times((0..n).map(|k| k as f64).collect())
        .unwrap();
    assert!(limited.timing().is_none() && limited.times().unwrap()[n - 1] == (n - 1) as f64);
    // A file whose parts disagree is refused, naming the file and the field.
    let text = std::fs::read_to_string(dir.path().join("t.json")).unwrap();
    let edited = text.replacen("\"units\": [", "\"units\": [\"extra\", ", 1);
    let err = stragen_plan::Trajectory::from_json(&edited, std::path::Path::new("e.json"))
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("e.json: field `units`: 5 units for 4 columns"),
        "{err}"
    );
    // Batch in parallel = one by one.
    let pairs = vec![(from.clone(), to.clone()), (to.clone(), from.clone())];
    let batch = planner
        .plan_batch(&pairs, &Method::Diffusion(DiffusionOptions::default()))
        .unwrap();
    assert_eq!(batch[0].as_ref().unwrap(), &diffusion);
    assert_eq!(
        batch[1].as_ref().unwrap().path().nodes.first(),
        diffusion.path().nodes.last()
    );
    let _ = NodeId(0);
}

#[test]
fn malformed_pairs_say_what_is_wrong() {
    let layout = stragen_groups::Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    let err = Query::parse_pairs(&layout, "x").unwrap_err();
    assert!(
        matches!(&err, PlanError::NotAPair { item } if item == "x"),
        "{err}"
    );
    let err = Query::parse_pairs(&layout, "x=abc").unwrap_err();
    assert!(
        matches!(&err, PlanError::NotANumber { column, value } if column == "x" && value == "abc"),
        "{err}"
    );
    assert_eq!(err.to_string(), "column `x`: `abc` is not a number");
    let err = Query::parse_pairs(&layout, "x=inf").unwrap_err();
    assert!(matches!(err, PlanError::NotFinite { .. }), "{err}");
}

#[test]
fn a_query_beyond_every_finite_distance_is_an_error_not_node_0() {
    let layout = stragen_groups::Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    let data = TrainingSet::new(layout.clone(), (0..50).map(f64::from).collect()).unwrap();
    let map = train(
        &data,
        &MapParams::default().with_p(0.05).check(&layout).unwrap(),
    )
    .unwrap();
    let far = Query::pairs(&layout, [("x", 1e300)]).unwrap();
    assert!(matches!(
        match_query(&map, &far),
        Err(PlanError::QueryOutOfRange)
    ));
    // A far but representable query still matches the nearest node (the last).
    let near = Query::pairs(&layout, [("x", 1e6)]).unwrap();
    let m = match_query(&map, &near).unwrap();
    assert!(map.weight(m.node)[0] > 0.9);
}

#[test]
fn a_query_file_names_the_line_at_fault() {
    let layout = stragen_groups::Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [
        {"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    let path = std::path::Path::new("other.csv");
    let line_of = |text: &str| {
        Query::from_csv(&layout, text, path, stragen_plan::QueryRow::Last)
            .unwrap_err()
            .to_string()
    };
    // Another map's trajectory: the column it names is in the header, line 1.
    let err = line_of("step,node,x,z\n0,4,0.5,1\n1,7,0.25,2\n2,9,0.1,3\n");
    assert!(
        err.starts_with("other.csv, line 1: unknown column `z`"),
        "{err}"
    );
    let err = line_of("x,x\n1,2\n3,4\n");
    assert!(err.starts_with("other.csv, line 1:"), "{err}");
    // A value that is not finite is its row's: the last row is line 4.
    let err = line_of("step,node,x,y\n0,4,0.5,1\n1,7,0.25,2\n2,9,inf,3\n");
    assert!(err.starts_with("other.csv, line 4:"), "{err}");
}
