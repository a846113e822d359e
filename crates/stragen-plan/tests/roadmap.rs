//! Roadmap planning and shortcutting (spec section 13) on babbled walks over regions
//! whose geodesics are known in closed form: a disc, an annulus and an L.
//!
//! The data is what a user babbling a real robot records: one long smooth random walk
//! (a heading that drifts, steps that would leave the region turned back). The map is
//! trained and pruned as the paper does; the roadmap with shortcutting must then find a
//! path within 1.1× of the geodesic whose every row is known to the map, and on the L it
//! must not cut the corner.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use stragen_groups::{GroupId, Layout};
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet, prune, train};
use stragen_plan::{
    Criterion, DEFAULT_K, Method, PlanOptions, Planner, Query, SmoothMode, Trajectory,
    is_known_path, shortcut,
};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [{"name": "pos", "subgroups": [{"name": "xy", "columns": [
        {"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap()
}

/// A smooth random walk of `n` points inside `inside`, starting at `start`.
fn walk(n: usize, start: [f64; 2], seed: u64, inside: impl Fn(f64, f64) -> bool) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut x, mut y) = (start[0], start[1]);
    let mut heading: f64 = rng.random_range(0.0..2.0 * PI);
    let step = 0.01;
    let mut rows = Vec::with_capacity(2 * n);
    while rows.len() < 2 * n {
        heading += rng.random_range(-0.35..0.35);
        let (nx, ny) = (x + step * heading.cos(), y + step * heading.sin());
        if inside(nx, ny) {
            (x, y) = (nx, ny);
            rows.extend([x, y]);
        } else {
            heading += rng.random_range(PI / 2.0..3.0 * PI / 2.0);
        }
    }
    rows
}

/// The map of a walk: trained and pruned as in the paper (P = 2 %).
fn map_of(rows: Vec<f64>) -> Map {
    let layout = layout();
    let data = TrainingSet::new(layout.clone(), rows).unwrap();
    let params = MapParams::default()
        .with_p(0.02)
        .with_seed(3)
        .check(&layout)
        .unwrap();
    let mut map = train(&data, &params).unwrap();
    prune(&mut map, &data, PruneOptions::default()).unwrap();
    map
}

fn plan(map: &Map, from: [f64; 2], to: [f64; 2], method: &Method, short: bool) -> Trajectory {
    let options = PlanOptions {
        shortcut: short,
        strict: true,
        ..PlanOptions::default()
    };
    plan_with(map, from, to, method, options)
}

fn plan_with(
    map: &Map,
    from: [f64; 2],
    to: [f64; 2],
    method: &Method,
    options: PlanOptions,
) -> Trajectory {
    let layout = map.layout();
    let q = |p: [f64; 2]| Query::group(layout, "pos", &p).unwrap();
    Planner::new(map.clone())
        .unwrap()
        .plan_with(&q(from), &q(to), method, options)
        .unwrap()
}

fn roadmap(map: &Map) -> Method {
    Method::roadmap(
        Criterion::group(map.layout(), GroupId(0)).unwrap(),
        DEFAULT_K,
    )
}

fn length(t: &Trajectory) -> f64 {
    t.rows()
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

fn ends(t: &Trajectory) -> ([f64; 2], [f64; 2]) {
    let (a, b) = (&t.rows()[0], &t.rows()[t.rows().len() - 1]);
    ([a[0], a[1]], [b[0], b[1]])
}

/// Every row of the trajectory is known to the map, and the path keeps its promise.
fn assert_known(map: &Map, t: &Trajectory) {
    let mut known = map.known();
    for (k, row) in t.rows().iter().enumerate() {
        assert!(known.state(row).unwrap(), "row {k} {row:?} is not known");
    }
    assert!(is_known_path(map, t.path()));
}

/// The largest step between rows, physical units.
fn largest_step(t: &Trajectory) -> f64 {
    t.rows()
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .fold(0.0, f64::max)
}

#[test]
fn on_a_disc_the_path_is_nearly_straight_and_known() {
    let map = map_of(walk(30_000, [0.0, 0.0], 1, |x, y| x.hypot(y) <= 1.0));
    let t = plan(&map, [-0.7, -0.3], [0.6, 0.5], &roadmap(&map), true);
    let (a, b) = ends(&t);
    let geodesic = (b[0] - a[0]).hypot(b[1] - a[1]);
    let ratio = length(&t) / geodesic;
    assert!(ratio <= 1.1, "disc: {ratio:.4} × the geodesic");
    assert_known(&map, &t);
    // Rows are at most half the threshold distance apart (normalized: the disc's
    // bounding box is 2 m wide, so physical = 2 × normalized).
    let threshold = map.threshold_distances()[0];
    assert!(largest_step(&t) <= 2.0 * threshold / 2.0 + 1e-12);
    // The paper's diffusion on the same pruned map replays the walk's edges.
    let diffusion = plan(&map, [-0.7, -0.3], [0.6, 0.5], &Method::diffusion(), false);
    assert!(length(&diffusion) > length(&t));
}

/// The annulus geodesic between two points: straight when the segment misses the inner
/// circle, else tangent, arc, tangent.
fn annulus_geodesic(a: [f64; 2], b: [f64; 2], r: f64) -> f64 {
    let (ra, rb) = (a[0].hypot(a[1]), b[0].hypot(b[1]));
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = (-(a[0] * dx + a[1] * dy) / len2).clamp(0.0, 1.0);
    let closest = (a[0] + t * dx).hypot(a[1] + t * dy);
    if closest >= r {
        return len2.sqrt();
    }
    let theta = ((a[0] * b[0] + a[1] * b[1]) / (ra * rb))
        .clamp(-1.0, 1.0)
        .acos();
    (ra * ra - r * r).sqrt()
        + (rb * rb - r * r).sqrt()
        + r * (theta - (r / ra).acos() - (r / rb).acos())
}

#[test]
fn around_an_annulus_the_path_follows_the_geodesic_and_stays_known() {
    let inner = 0.4;
    let map = map_of(walk(40_000, [0.7, 0.0], 2, |x, y| {
        let r = x.hypot(y);
        (inner..=1.0).contains(&r)
    }));
    let t = plan(&map, [-0.7, 0.05], [0.7, -0.05], &roadmap(&map), true);
    let (a, b) = ends(&t);
    let geodesic = annulus_geodesic(a, b, inner);
    let ratio = length(&t) / geodesic;
    assert!(
        ratio <= 1.1,
        "annulus: {ratio:.4} × the geodesic {geodesic:.4}"
    );
    assert_known(&map, &t);
    // No row inside the hole.
    for row in t.rows() {
        assert!(row[0].hypot(row[1]) > inner - 0.03, "{row:?} in the hole");
    }
}

#[test]
fn on_an_l_the_path_does_not_cut_the_corner() {
    let arm = 0.4;
    let inside = |x: f64, y: f64| {
        (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y) && (x <= arm || y <= arm)
    };
    let map = map_of(walk(40_000, [0.2, 0.2], 3, inside));
    let (from, to) = ([0.9, 0.2], [0.2, 0.9]);
    let t = plan(&map, from, to, &roadmap(&map), true);
    assert_known(&map, &t);
    // No row in the missing square, beyond the map's reach from its edges.
    for row in t.rows() {
        assert!(
            row[0] <= arm + 0.05 || row[1] <= arm + 0.05,
            "{row:?} cuts the corner"
        );
    }
    // The straight line is not known; the geodesic goes by the corner (arm, arm).
    let mut known = map.known();
    assert!(!known.segment(&from, &to).unwrap());
    let (a, b) = ends(&t);
    let geodesic = (a[0] - arm).hypot(a[1] - arm) + (b[0] - arm).hypot(b[1] - arm);
    let ratio = length(&t) / geodesic;
    assert!(ratio <= 1.1, "L: {ratio:.4} × the geodesic");
}

/// Every segment between consecutive rows of `t` that is no map edge of its path is known
/// to the map: by the exact test and at 64 points of it (every row known too).
fn assert_segments_known(map: &Map, t: &Trajectory) {
    let mut known = map.known();
    let (rows, nodes) = (t.rows(), t.row_nodes());
    for k in 0..rows.len() - 1 {
        if let (Some(a), Some(b)) = (nodes[k], nodes[k + 1])
            && map.has_edge(a, b)
            && !known.segment(&rows[k], &rows[k + 1]).unwrap()
        {
            continue; // a data hop: its ends are its rows
        }
        assert!(
            known.segment(&rows[k], &rows[k + 1]).unwrap(),
            "segment {k} is not known"
        );
        for i in 0..=64 {
            let s = f64::from(i) / 64.0;
            let p: Vec<f64> = rows[k]
                .iter()
                .zip(&rows[k + 1])
                .map(|(a, b)| a + s * (b - a))
                .collect();
            assert!(known.state(&p).unwrap(), "segment {k} at {s}: {p:?}");
        }
    }
}

#[test]
fn smoothing_tightens_the_path_inside_the_known_set_only() {
    let inner = 0.4;
    let annulus = map_of(walk(40_000, [0.7, 0.0], 2, |x, y| {
        (inner..=1.0).contains(&x.hypot(y))
    }));
    let arm = 0.4;
    let l = map_of(walk(40_000, [0.2, 0.2], 3, |x, y| {
        (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y) && (x <= arm || y <= arm)
    }));
    for (name, map, from, to, mode) in [
        (
            "annulus",
            &annulus,
            [-0.7, 0.05],
            [0.7, -0.05],
            SmoothMode::Length,
        ),
        ("L", &l, [0.9, 0.2], [0.2, 0.9], SmoothMode::Length),
        (
            "annulus",
            &annulus,
            [-0.7, 0.05],
            [0.7, -0.05],
            SmoothMode::Corners,
        ),
        ("L", &l, [0.9, 0.2], [0.2, 0.9], SmoothMode::Corners),
    ] {
        let smooth = PlanOptions {
            shortcut: true,
            smooth: Some(mode),
            strict: true,
            ..PlanOptions::default()
        };
        let method = roadmap(map);
        let t = plan(map, from, to, &method, true);
        let s = plan_with(map, from, to, &method, smooth);
        assert_eq!(ends(&s), ends(&t), "{name}");
        assert_eq!(
            s.path(),
            t.path(),
            "{name}: the path on the map is the same"
        );
        assert!(length(&s) <= length(&t) + 1e-12, "{name}");
        assert_known(map, &s);
        assert_segments_known(map, &s);
        let report = s.smoothing().unwrap();
        assert!(report.after <= report.before, "{name}: {report:?}");
        assert_eq!(report.mode, mode);
        let kinds = s.row_kinds();
        let vias = kinds
            .iter()
            .filter(|k| **k == stragen_plan::RowKind::Via)
            .count();
        let nodes = kinds
            .iter()
            .filter(|k| **k == stragen_plan::RowKind::Node)
            .count();
        assert_eq!(vias, report.vias, "{name}");
        assert_eq!(nodes + report.nodes_cut, s.path().nodes.len(), "{name}");
        if mode == SmoothMode::Corners {
            // No corner added: at most as many nodes and vias as the path had nodes.
            assert!(vias + nodes <= s.path().nodes.len(), "{name}: {report:?}");
        }
        // Deterministic.
        assert_eq!(plan_with(map, from, to, &method, smooth), s, "{name}");
        for row in s.rows() {
            match name {
                "annulus" => assert!(row[0].hypot(row[1]) > inner - 0.03, "{row:?} in the hole"),
                _ => assert!(
                    row[0] <= arm + 0.05 || row[1] <= arm + 0.05,
                    "{row:?} cuts the corner"
                ),
            }
        }
        // Shorter, and closer to the geodesic (the annulus's in closed form; the L's by
        // its corner, which the known set lets a path cut by up to a threshold).
        let (a, b) = ends(&s);
        let geodesic = match name {
            "annulus" => annulus_geodesic(a, b, inner),
            _ => (a[0] - arm).hypot(a[1] - arm) + (b[0] - arm).hypot(b[1] - arm),
        };
        let (before, after) = (length(&t) / geodesic, length(&s) / geodesic);
        eprintln!("{name}, {mode:?}: {before:.4} → {after:.4} × the geodesic ({report:?})");
        assert!(after < before, "{name}: {before} → {after}");
    }
}

/// Two clusters on a line (nodes at 0, 0.02, 0.04 and 0.9, 0.92, 0.94), one map edge
/// across the gap (P = 2 %: threshold 0.028).
fn two_clusters() -> (Layout, Map) {
    use stragen_groups::Normalization;
    let layout = Layout::from_json(
        r#"{"groups": [{"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
    let params = MapParams::default().with_p(0.02).check(&layout).unwrap();
    let weights = [0.0, 0.02, 0.04, 0.9, 0.92, 0.94];
    let edges = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5)];
    let map = Map::from_parts(layout.clone(), norm, params, weights.to_vec(), &edges).unwrap();
    (layout, map)
}

#[test]
fn smoothing_keeps_a_data_hop_the_map_does_not_know() {
    let (layout, map) = two_clusters();
    let q = |x: f64| Query::group(&layout, "pos", &[x]).unwrap();
    let planner = Planner::new(map).unwrap();
    let method = Method::roadmap(Criterion::group(&layout, GroupId(0)).unwrap(), 2);
    let options = |smooth| PlanOptions {
        shortcut: true,
        smooth,
        ..PlanOptions::default()
    };
    let t = planner
        .plan_with(&q(0.0), &q(0.94), &method, options(None))
        .unwrap();
    let s = planner
        .plan_with(
            &q(0.0),
            &q(0.94),
            &method,
            options(Some(SmoothMode::Length)),
        )
        .unwrap();
    assert_eq!(s.path().unknown, t.path().unknown);
    // The gap is crossed by the map's edge 2–3 alone, its ends rows; nothing inside it.
    assert!(
        s.rows()
            .iter()
            .all(|r| r[0] <= 0.04 + 1e-12 || r[0] >= 0.9 - 1e-12)
    );
    let crossing = s
        .rows()
        .windows(2)
        .position(|w| w[0][0] <= 0.04 + 1e-12 && w[1][0] >= 0.9 - 1e-12)
        .unwrap();
    assert_eq!(
        (s.row_nodes()[crossing], s.row_nodes()[crossing + 1]),
        (Some(stragen_map::NodeId(2)), Some(stragen_map::NodeId(3)))
    );
    // On a line, nothing to cut: as long as before.
    let report = s.smoothing().unwrap();
    assert!((report.after - report.before).abs() < 1e-12, "{report:?}");
}

#[test]
fn shortcutting_any_planner_keeps_its_ends_and_only_shortens() {
    let map = map_of(walk(20_000, [0.0, 0.0], 4, |x, y| x.hypot(y) <= 1.0));
    let criterion = Criterion::group(map.layout(), GroupId(0)).unwrap();
    for method in [
        Method::diffusion(),
        Method::optimal(criterion.clone()),
        Method::roadmap(criterion, 6),
    ] {
        let t = plan(&map, [-0.5, 0.5], [0.5, -0.6], &method, false);
        let short = shortcut(&map, t.path());
        assert_eq!(short.nodes.first(), t.path().nodes.first());
        assert_eq!(short.nodes.last(), t.path().nodes.last());
        assert!(short.cost("pos").unwrap() <= t.path().cost("pos").unwrap() + 1e-12);
        assert!(is_known_path(&map, &short));
        // Deterministic, and a fixed point.
        assert_eq!(shortcut(&map, t.path()), short);
        let again = shortcut(&map, &short);
        assert_eq!(again.nodes, short.nodes);
    }
}

#[test]
fn a_far_query_is_a_warning_or_with_strict_an_error() {
    let map = map_of(walk(5_000, [0.0, 0.0], 5, |x, y| x.hypot(y) <= 1.0));
    let layout = map.layout();
    let planner = Planner::new(map.clone()).unwrap();
    // Beyond the disc, the unit square's corner holds no data.
    let (far, near) = (
        Query::group(layout, "pos", &[0.98, 0.98]).unwrap(),
        Query::group(layout, "pos", &[0.0, 0.0]).unwrap(),
    );
    let t = planner.plan(&far, &near, &Method::diffusion()).unwrap();
    // The start is no state the map knows, and the segment joining it to its node leaves
    // the known states (a bridge); the target is known.
    assert_eq!(t.warnings().len(), 2, "{:?}", t.warnings());
    assert!(
        t.warnings()[0].contains("the start is not a state the map knows")
            && t.warnings()[0].contains("threshold"),
        "{:?}",
        t.warnings()
    );
    assert!(t.warnings()[1].contains("bridge"), "{:?}", t.warnings());
    assert!(!t.start().unwrap().known.known && t.target().unwrap().known.known);
    assert_eq!(
        t.rows()[0],
        [0.98, 0.98],
        "the start is the trajectory's first row"
    );
    let strict = PlanOptions {
        shortcut: false,
        strict: true,
        ..PlanOptions::default()
    };
    let e = planner
        .plan_with(&near, &far, &Method::diffusion(), strict)
        .unwrap_err();
    assert!(
        matches!(
            e,
            stragen_plan::PlanError::UnknownQuery {
                which: "target",
                ..
            }
        ),
        "{e}"
    );
    assert!(
        planner
            .plan_with(&near, &near, &Method::diffusion(), strict)
            .is_ok()
    );
}

#[test]
fn where_known_segments_do_not_join_the_ends_the_map_edges_fill_in_with_a_warning() {
    use stragen_map::NodeId;
    use stragen_plan::{Roadmap, roadmap_path};
    let (layout, map) = two_clusters();
    let roadmap = Roadmap::build(&map, 2).unwrap();
    assert_eq!(roadmap.component_count(), 2);
    assert_eq!(roadmap.joined_component_count(), 1);
    assert!(!roadmap.has_edge(NodeId(2), NodeId(3)));
    let criterion = Criterion::group(&layout, GroupId(0)).unwrap();
    let path = roadmap_path(&map, &roadmap, NodeId(0), NodeId(5), &criterion).unwrap();
    // On a line every monotone path costs the same; whichever it is, it crosses the gap
    // by the map's edge 2–3 and nowhere else.
    assert_eq!(
        (path.nodes[0], *path.nodes.last().unwrap()),
        (NodeId(0), NodeId(5))
    );
    assert_eq!(path.map_edges(), 1);
    for (w, &s) in path.nodes.windows(2).zip(&path.straight) {
        assert_eq!(s, roadmap.has_edge(w[0], w[1]));
        assert_eq!(!s, (w[0], w[1]) == (NodeId(2), NodeId(3)));
    }
    // Within one cluster, known segments only.
    let inside = roadmap_path(&map, &roadmap, NodeId(3), NodeId(5), &criterion).unwrap();
    assert_eq!(inside.map_edges(), 0);
    // Through the planner: the same path, and a warning that says so.
    let q = |x: f64| Query::group(&layout, "pos", &[x]).unwrap();
    let planner = Planner::with_roadmap(map.clone(), roadmap).unwrap();
    let t = planner
        .plan(&q(0.0), &q(0.94), &Method::roadmap(criterion, 2))
        .unwrap();
    assert_eq!(t.path().map_edges(), 1);
    assert!(
        t.warnings()
            .iter()
            .any(|w| w.contains("on 1 of the map's edges (data hops)")),
        "{:?}",
        t.warnings()
    );
    // Outside the known set: the gap 0.04 – 0.9 less a threshold (0.02) at each end,
    // exactly; at worst in its middle, 0.43 from either node: 21.5 thresholds.
    let unknown = t.path().unknown.as_ref().unwrap();
    assert!((unknown.length - 0.82).abs() < 1e-6, "{unknown:?}");
    assert!((unknown.worst - 21.5).abs() < 1e-6, "{unknown:?}");
    assert_eq!(
        t.path()
            .hop_kinds()
            .iter()
            .filter(|k| **k == stragen_plan::HopKind::Data)
            .count(),
        1
    );
    // --strict: refused, naming the least unknown motion.
    let strict = PlanOptions {
        strict: true,
        ..PlanOptions::default()
    };
    let e = planner
        .plan_with(
            &q(0.0),
            &q(0.94),
            &Method::roadmap(Criterion::group(&layout, GroupId(0)).unwrap(), 2),
            strict,
        )
        .unwrap_err();
    assert!(
        matches!(e, stragen_plan::PlanError::UnknownMotion { hops: 1, .. }),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("the least motion outside the states the map knows is 0.82"),
        "{e}"
    );
    // The gap is not sampled; the known hops are.
    assert!(
        t.rows()
            .iter()
            .all(|r| r[0] <= 0.04 + 1e-12 || r[0] >= 0.9 - 1e-12)
    );
}

#[test]
fn a_planner_builds_each_roadmap_once_and_reuses_it() {
    let map = map_of(walk(3_000, [0.0, 0.0], 11, |x, y| x.hypot(y) <= 1.0));
    let planner = Planner::new(map).unwrap();
    assert!(planner.roadmap_ks().is_empty());
    let method = roadmap(planner.map());
    let q = |p: [f64; 2]| Query::group(planner.map().layout(), "pos", &p).unwrap();
    let first = planner
        .plan(&q([-0.5, 0.0]), &q([0.5, 0.1]), &method)
        .unwrap();
    let kept = planner.roadmap(DEFAULT_K).unwrap();
    let second = planner
        .plan(&q([-0.5, 0.0]), &q([0.5, 0.1]), &method)
        .unwrap();
    assert_eq!(first, second);
    assert_eq!(planner.roadmap_ks(), [DEFAULT_K]);
    assert!(std::sync::Arc::ptr_eq(
        &kept,
        &planner.roadmap(DEFAULT_K).unwrap()
    ));
    // Another k is another roadmap, kept beside the first.
    let other = planner.roadmap(4).unwrap();
    assert_eq!(other.k(), 4);
    assert_eq!(planner.roadmap_ks(), [DEFAULT_K, 4]);
    let batch = planner
        .plan_batch(&[(q([-0.5, 0.0]), q([0.5, 0.1]))], &method)
        .unwrap();
    assert_eq!(batch[0].as_ref().unwrap(), &first);
    assert_eq!(planner.roadmap_ks(), [DEFAULT_K, 4]);
}

#[test]
fn a_roadmap_file_reads_back_for_its_map_only() {
    let rows = walk(2_000, [0.0, 0.0], 12, |x, y| x.hypot(y) <= 1.0);
    let map = map_of(rows.clone());
    let built = stragen_plan::Roadmap::build(&map, 8).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("m.roadmap");
    built.write(&file, &map).unwrap();
    let read = stragen_plan::Roadmap::read(&file, &map).unwrap();
    assert_eq!(read, built);
    // The same planning through either.
    let q = |p: [f64; 2]| Query::group(map.layout(), "pos", &p).unwrap();
    let method = Method::roadmap(Criterion::group(map.layout(), GroupId(0)).unwrap(), 8);
    let a = Planner::with_roadmap(map.clone(), read)
        .unwrap()
        .plan(&q([-0.6, 0.0]), &q([0.6, 0.0]), &method)
        .unwrap();
    let b = Planner::new(map.clone())
        .unwrap()
        .plan(&q([-0.6, 0.0]), &q([0.6, 0.0]), &method)
        .unwrap();
    assert_eq!(a, b);
    // Another map (the same data, another seed): refused, naming both maps.
    let layout = layout();
    let data = TrainingSet::new(layout.clone(), rows).unwrap();
    let params = MapParams::default()
        .with_p(0.02)
        .with_seed(4)
        .check(&layout)
        .unwrap();
    let other = train(&data, &params).unwrap();
    let err = stragen_plan::Roadmap::read(&file, &other).unwrap_err();
    assert!(
        matches!(err, stragen_plan::PlanError::RoadmapMismatch { .. }),
        "{err}"
    );
    // Every damaged byte is refused with the file's name, never a panic.
    let bytes = std::fs::read(&file).unwrap();
    for at in [0, 9, 13, 21, 30, bytes.len() - 1] {
        let mut damaged = bytes.clone();
        damaged[at] ^= 0x40;
        std::fs::write(&file, &damaged).unwrap();
        let err = stragen_plan::Roadmap::read(&file, &map).unwrap_err();
        assert!(err.to_string().contains("m.roadmap"), "byte {at}: {err}");
    }
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    assert!(stragen_plan::Roadmap::read(&file, &map).is_err());
}
