//! The page embeds every carried link's pose as computed by `urdf-model`, bit for bit;
//! everything a view refuses, one test each.

use base64::Engine as _;
use robot_view::{Graph, GraphId, Layer, MAX_EMBEDDED_BYTES, Playback, View, ViewError};
use serde_json::Value;
use urdf_model::Model;

const ARM: &str = r#"<robot name="arm &amp; co">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.05"/></geometry></visual></link>
  <link name="upper"><visual><origin xyz="0.25 0 0" rpy="0 1.5707963 0"/>
    <geometry><cylinder radius="0.02" length="0.5"/></geometry></visual></link>
  <link name="hidden"/>
  <link name="fore"><visual><geometry><mesh filename="package://arm/fore.dae"/></geometry></visual></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="offset" type="fixed"><parent link="upper"/><child link="hidden"/><origin xyz="0.5 0 0"/></joint>
  <joint name="elbow" type="continuous"><parent link="hidden"/><child link="fore"/><axis xyz="0 1 0"/></joint>
  <joint name="end" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
</robot>"#;

fn model() -> Model {
    Model::from_urdf_str(ARM).unwrap()
}

/// The `sv-data` JSON of a page.
fn data(html: &str) -> Value {
    let start = html.find(r#"class="sv-data">"#).unwrap() + r#"class="sv-data">"#.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

fn f64s(text: &str) -> Vec<f64> {
    base64::engine::general_purpose::STANDARD
        .decode(text)
        .unwrap()
        .chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn swing(frames: usize) -> Vec<Vec<f64>> {
    (0..frames)
        .map(|k| vec![0.05 * k as f64, -0.03 * k as f64])
        .collect()
}

#[test]
fn poses_are_the_models_forward_kinematics_bit_for_bit() {
    let model = model();
    let mut view = View::new(&model);
    view.add_playback(Playback::new("swing", swing(20)))
        .unwrap();
    let page = data(&view.to_html());
    let names: Vec<&str> = page["links"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["name"].as_str().unwrap())
        .collect();
    // Carried: the root, the links with a shape, the leaf; not the bare `hidden`.
    assert_eq!(names, ["base", "upper", "fore", "tip"]);
    assert_eq!(page["tips"], serde_json::json!([3]));
    let poses = f64s(page["trajectories"][0]["poses"].as_str().unwrap());
    assert_eq!(poses.len(), 20 * 4 * 7);
    let mut ws = model.data();
    for (f, q) in swing(20).iter().enumerate() {
        model.forward(&mut ws, q).unwrap();
        for (k, name) in names.iter().enumerate() {
            let pose = model.link_pose(&ws, model.link_id(name).unwrap());
            let at = (f * 4 + k) * 7;
            let t = pose.translation.vector;
            let r = pose.rotation.coords;
            assert_eq!(&poses[at..at + 7], &[t.x, t.y, t.z, r.x, r.y, r.z, r.w]);
        }
    }
    // `fore`'s parent among the carried links is `upper` (through `hidden`); `upper`
    // has a drawn shape, so no bone; `tip`'s parent `fore` is a mesh: a bone.
    assert_eq!(page["links"][2]["parent"], 1);
    assert_eq!(page["links"][2]["bone"], false);
    assert_eq!(page["links"][3]["bone"], true);
}

#[test]
fn the_page_is_self_contained_and_escapes_names() {
    let model = model();
    let mut view = View::new(&model).titled("a </script> <b>title</b>");
    view.add_playback(Playback::new("</script>", swing(3)))
        .unwrap();
    let html = view.to_html();
    // No request of any kind: no source, link or import but the empty data: icon.
    for needle in ["src=", "http:", "https:", "import ", "@import", "url("] {
        assert!(!html.contains(needle), "{needle}");
    }
    assert_eq!(
        html.matches("</script>").count(),
        2,
        "the data cannot end early"
    );
    assert!(html.contains("<title>a &lt;/script&gt; &lt;b&gt;title&lt;/b&gt;</title>"));
    assert_eq!(data(&html)["trajectories"][0]["name"], "</script>");
    assert_eq!(
        view.notes(),
        [
            "one mesh shape is drawn as its frame's axes (their files were not read: `stragen view --package-path` finds them; the collision geometry box shows the links' collision shapes): fore (fore.dae)"
        ]
    );
}

#[test]
fn tips_can_be_chosen_and_are_carried() {
    let model = model();
    let mut view = View::new(&model).with_tips(&["hidden", "tip"]).unwrap();
    view.add_playback(Playback::new("s", swing(2))).unwrap();
    let page = data(&view.to_html());
    assert_eq!(page["links"].as_array().unwrap().len(), 5);
    assert_eq!(page["tips"], serde_json::json!([2, 4]));
    assert!(matches!(
        View::new(&model).with_tips(&["nope"]),
        Err(ViewError::Urdf(_))
    ));
}

#[test]
fn a_timed_playback_on_a_graph_carries_its_times_and_nodes() {
    let model = model();
    let mut view = View::new(&model);
    let g = view
        .add_graph(Graph {
            name: "m".into(),
            layers: vec![Layer {
                name: "tip".into(),
                points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            }],
            edges: vec![[0, 1]],
        })
        .unwrap();
    view.add_playback(
        Playback::new("s", swing(3))
            .timed(vec![0.0, 0.5, 0.5])
            .on_graph(g, vec![Some(0), None, Some(1)]),
    )
    .unwrap();
    let page = data(&view.to_html());
    let t = &page["trajectories"][0];
    assert_eq!(t["times"], serde_json::json!([0.0, 0.5, 0.5]));
    assert_eq!(t["nodes"], serde_json::json!([0, null, 1]));
    assert_eq!(t["graph"], 0);
    assert_eq!(
        f64s(page["graphs"][0]["layers"][0]["points"].as_str().unwrap()),
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    );
}

fn refused(playback: Playback) -> ViewError {
    let model = model();
    let mut view = View::new(&model);
    view.add_graph(Graph {
        name: "m".into(),
        layers: vec![Layer {
            name: "tip".into(),
            points: vec![[0.0; 3]; 2],
        }],
        edges: vec![],
    })
    .unwrap();
    let err = view.add_playback(playback).unwrap_err();
    assert!(view.is_empty(), "nothing added on error");
    err
}

#[test]
fn an_empty_trajectory_is_refused() {
    assert!(matches!(
        refused(Playback::new("e", vec![])),
        ViewError::Empty { .. }
    ));
}

#[test]
fn a_frame_of_the_wrong_width_is_refused() {
    let err = refused(Playback::new("w", vec![vec![0.0, 0.0], vec![0.0]]));
    assert_eq!(
        err.to_string(),
        "trajectory `w`, frame 1: 1 coordinates, the robot has 2"
    );
}

#[test]
fn a_non_finite_coordinate_is_refused_naming_its_joint() {
    let err = refused(Playback::new("n", vec![vec![0.0, f64::NAN]]));
    assert_eq!(
        err.to_string(),
        "trajectory `n`, frame 0: joint `elbow` is NaN"
    );
}

#[test]
fn times_of_another_length_are_refused() {
    assert!(matches!(
        refused(Playback::new("t", swing(2)).timed(vec![0.0])),
        ViewError::Times { .. }
    ));
}

#[test]
fn decreasing_times_are_refused() {
    let err = refused(Playback::new("t", swing(2)).timed(vec![1.0, 0.5]));
    assert_eq!(
        err.to_string(),
        "trajectory `t`: times: frame 1: 0.5 is before the previous frame's 1"
    );
}

#[test]
fn a_non_finite_time_is_refused() {
    assert!(matches!(
        refused(Playback::new("t", swing(2)).timed(vec![0.0, f64::INFINITY])),
        ViewError::Times { .. }
    ));
}

#[test]
fn a_node_beyond_the_graph_is_refused() {
    let err = refused(Playback::new("g", swing(2)).on_graph(GraphId(0), vec![Some(0), Some(2)]));
    assert_eq!(
        err.to_string(),
        "trajectory `g`: nodes: frame 1: node 2 is beyond the graph's 2 nodes"
    );
}

#[test]
fn nodes_of_another_length_or_an_unknown_graph_are_refused() {
    assert!(matches!(
        refused(Playback::new("g", swing(2)).on_graph(GraphId(0), vec![None])),
        ViewError::Nodes { .. }
    ));
    assert!(matches!(
        refused(Playback::new("g", swing(2)).on_graph(GraphId(7), vec![None, None])),
        ViewError::Nodes { .. }
    ));
}

#[test]
fn graphs_that_cannot_be_drawn_are_refused() {
    let model = model();
    let mut view = View::new(&model);
    let layer = |n: usize, v: f64| Layer {
        name: "l".into(),
        points: vec![[v; 3]; n],
    };
    for (graph, message) in [
        (
            Graph {
                name: "a".into(),
                layers: vec![layer(2, 0.0), layer(3, 0.0)],
                edges: vec![],
            },
            "graph `a`: layer `l` has 3 points, the first has 2",
        ),
        (
            Graph {
                name: "b".into(),
                layers: vec![layer(2, f64::NAN)],
                edges: vec![],
            },
            "graph `b`: layer `l`: node 0 is not finite",
        ),
        (
            Graph {
                name: "c".into(),
                layers: vec![layer(2, 0.0)],
                edges: vec![[1, 2]],
            },
            "graph `c`: edge 1–2 names a node beyond the 2 nodes",
        ),
    ] {
        assert_eq!(view.add_graph(graph).unwrap_err().to_string(), message);
    }
}

#[test]
fn a_view_beyond_the_size_limit_is_refused_before_any_pose_is_computed() {
    let model = model();
    let mut view = View::new(&model);
    // 4 carried links × 56 bytes per frame: one frame more than the limit allows.
    let frames = MAX_EMBEDDED_BYTES / (4 * 56) + 1;
    let err = view
        .add_playback(Playback::new("big", vec![vec![0.0, 0.0]; frames]))
        .unwrap_err();
    assert!(matches!(err, ViewError::TooLarge { .. }), "{err}");
}

/// The arm with `fore`'s mesh a real file (the Panda's link4 collision STL, scaled).
fn arm_with_mesh(dir: &std::path::Path) -> std::path::PathBuf {
    let stl = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../fixtures/robots/packages/example-robot-data/robots/panda_description/meshes/collision/link4.stl",
    );
    std::fs::create_dir_all(dir.join("arm")).unwrap();
    std::fs::copy(stl, dir.join("arm/fore.stl")).unwrap();
    let urdf = dir.join("arm.urdf");
    std::fs::write(
        &urdf,
        ARM.replace(
            r#"<mesh filename="package://arm/fore.dae"/>"#,
            r#"<mesh filename="package://arm/fore.stl" scale="0.5 0.5 0.5"/>"#,
        )
        .replace(
            r#"<link name="upper">"#,
            r#"<link name="upper"><collision><origin xyz="0.25 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></collision>"#,
        ),
    )
    .unwrap();
    urdf
}

#[test]
fn visual_meshes_are_read_simplified_and_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = arm_with_mesh(dir.path());
    let model = Model::from_urdf_file(&urdf).unwrap();
    let mut view = View::new(&model);
    let packages = robot_collision::PackagePaths::new([dir.path()]);
    assert!(view.with_visual_meshes(&urdf, &packages).is_empty());
    assert!(view.notes().is_empty(), "{:?}", view.notes());
    view.add_playback(Playback::new("s", swing(2))).unwrap();
    let page = data(&view.to_html());
    let fore = &page["links"][2]["shapes"][0];
    assert_eq!(fore["type"], "trimesh");
    let triangles = fore["triangles"].as_array().unwrap().len() / 3;
    assert!(
        triangles > 100 && triangles <= robot_view::MAX_MESH_TRIANGLES,
        "{triangles}"
    );
    // Scaled by the URDF's 0.5: every vertex within half the STL's extent (< 0.2 m).
    let largest = fore["vertices"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(largest > 0.01 && largest < 0.2, "{largest}");
    // A missing file is a warning, and the shape stays drawn as its axes.
    let mut other = View::new(&model);
    let warnings = other.with_visual_meshes(&urdf, &robot_collision::PackagePaths::default());
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("fore.stl") && warnings[0].contains("not found"));
}

#[test]
fn collision_geometry_and_contacts_are_embedded_and_checked() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = arm_with_mesh(dir.path());
    let model = Model::from_urdf_file(&urdf).unwrap();
    let geometry = robot_collision::RobotGeometry::from_urdf(
        &model,
        &urdf,
        &robot_collision::PackagePaths::default(),
        robot_collision::MissingMeshes::Error,
    )
    .unwrap();
    let mut view = View::new(&model)
        .with_collision_geometry(&geometry)
        .unwrap();
    // One contact list per frame, or refused.
    let wrong = Playback::new("s", swing(3)).with_contacts(vec![vec![]]);
    assert!(matches!(
        view.add_playback(wrong),
        Err(ViewError::Collisions { .. })
    ));
    let contacts = vec![
        vec![],
        vec![["upper".to_owned(), "fore".to_owned()]],
        vec![],
    ];
    view.add_playback(Playback::new("s", swing(3)).with_contacts(contacts))
        .unwrap();
    let page = data(&view.to_html());
    let upper = &page["links"][1]["collision"][0];
    assert_eq!(upper["type"], "trimesh");
    assert_eq!(upper["convex"], true);
    assert!(upper["triangles"].as_array().unwrap().len() >= 3 * 20);
    // The arm's `fore` mesh is not read for the page: the collision geometry is shown.
    assert_eq!(page["collisionShown"], true);
    assert_eq!(page["trajectories"][0]["contacts"][1][0][1], "fore");
    // Another robot's geometry is refused.
    let other = Model::from_urdf_str(
        r#"<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#,
    )
    .unwrap();
    assert!(matches!(
        View::new(&other).with_collision_geometry(&geometry),
        Err(ViewError::Collisions { .. })
    ));
}
