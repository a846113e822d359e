//! Plans with collisions on, on a map of the Panda: every row and every segment between
//! rows is free (to the margin), where the same plan without collisions is not.

use robot_collision::PackagePaths;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use stragen_map::{MapParams, TrainingSet, train};
use stragen_plan::{Criterion, Method, PlanError, PlanOptions, Planner, Query, SmoothMode};
use stragen_robot::collision::{CollisionCheck, CollisionOptions};
use urdf_data::{ANGLES, DatasetParams, Mode, UrdfSource};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots")
}

struct Setup {
    planner: Planner,
    free: Planner,
    check: CollisionCheck,
    rows: Vec<f64>,
    dim: usize,
    layout: stragen_groups::Layout,
}

fn setup() -> Setup {
    let urdf = fixtures().join("panda/panda.urdf");
    let (source, model) = UrdfSource::read(&urdf).unwrap();
    let data = DatasetParams::new(Mode::Babble { period: 300.0 }, 2000)
        .with_tips(["panda_hand_tcp"])
        .check(&model)
        .unwrap()
        .with_source(&source);
    let layout = data.layout().clone();
    let rows = data.values();
    let set = TrainingSet::new(layout.clone(), rows.clone()).unwrap();
    let angles = layout.group_id(ANGLES).unwrap();
    let params = MapParams::default()
        .with_p(0.05)
        .with_zeta(angles)
        .with_eta(angles)
        .check(&layout)
        .unwrap();
    let map = Arc::new(train(&set, &params).unwrap());
    let options = CollisionOptions {
        packages: PackagePaths::new([fixtures().join("packages")]),
        ..CollisionOptions::default()
    };
    let check = CollisionCheck::for_layout(&layout, None, &options).unwrap();
    let free = stragen_robot::planner_for(Arc::clone(&map), None).unwrap();
    let planner = stragen_robot::planner_for(map, None)
        .unwrap()
        .with_validity(Arc::new(check.clone()))
        .unwrap();
    Setup {
        dim: layout.dim(),
        planner,
        free,
        check,
        rows,
        layout,
    }
}

/// Whether every row is free and every segment between consecutive rows too, by the
/// checker's own guarantee.
fn collision_free(check: &CollisionCheck, rows: &[Vec<f64>]) -> bool {
    rows.iter().all(|r| check.contacts(r).unwrap().is_empty())
        && rows
            .windows(2)
            .all(|w| check.segment(&w[0], &w[1]).unwrap().is_free())
}

#[test]
fn plans_with_collisions_on_are_collision_free_and_say_what_blocked() {
    let s = setup();
    let blocked = s.planner.blocked().unwrap();
    assert!(
        blocked.nodes > 0,
        "babbled Panda data has colliding rows: {blocked}"
    );
    let row = |i: usize| &s.rows[i * s.dim..(i + 1) * s.dim];
    let free_rows: Vec<usize> = (0..2000)
        .step_by(23)
        .filter(|&i| s.check.contacts(row(i)).unwrap().is_empty())
        .collect();
    let criterion = Criterion::group(&s.layout, s.layout.group_id(ANGLES).unwrap()).unwrap();
    let methods = [
        Method::diffusion(),
        Method::optimal(criterion.clone()),
        Method::roadmap(criterion, stragen_plan::DEFAULT_K),
    ];
    let (mut planned, mut colliding_without, mut smoothed) = (0, 0, 0);
    for pair in free_rows.windows(2) {
        let from = Query::full(&s.layout, row(pair[0])).unwrap();
        let to = Query::full(&s.layout, row(pair[1])).unwrap();
        for method in &methods {
            for (shortcut, smooth) in [
                (false, None),
                (true, None),
                (true, Some(SmoothMode::Length)),
            ] {
                let options = PlanOptions {
                    shortcut,
                    smooth,
                    ..PlanOptions::default()
                };
                match s.planner.plan_with(&from, &to, method, options) {
                    Ok(t) => {
                        planned += 1;
                        if let Some(report) = t.smoothing() {
                            smoothed += usize::from(report.after < report.before);
                        }
                        assert!(collision_free(&s.check, t.rows()));
                        assert_eq!(t.rows().first().unwrap().as_slice(), row(pair[0]));
                        assert_eq!(t.rows().last().unwrap().as_slice(), row(pair[1]));
                    }
                    Err(e @ (PlanError::NoValidRoute { .. } | PlanError::Blocked { .. })) => {
                        let text = e.to_string();
                        assert!(text.contains("panda_") || text.contains("node"), "{text}");
                    }
                    Err(e) => panic!("{e}"),
                }
                let plain = s.free.plan_with(&from, &to, method, options).unwrap();
                colliding_without += usize::from(!collision_free(&s.check, plain.rows()));
            }
        }
    }
    eprintln!(
        "{blocked}; {planned} planned ({smoothed} shortened by smoothing), {colliding_without} colliding without"
    );
    assert!(planned >= 3 * free_rows.len(), "{planned} planned");
    assert!(
        smoothed > 0,
        "smoothing, collision-free, shortens some plans"
    );
    assert!(
        colliding_without > 0,
        "without collisions, some plans collide"
    );
}

#[test]
fn an_end_in_collision_is_refused_naming_the_pair() {
    let s = setup();
    let row = |i: usize| &s.rows[i * s.dim..(i + 1) * s.dim];
    let colliding = (0..2000)
        .find(|&i| !s.check.contacts(row(i)).unwrap().is_empty())
        .expect("babbled Panda data has colliding rows");
    let free = (0..2000)
        .find(|&i| s.check.contacts(row(i)).unwrap().is_empty())
        .unwrap();
    let e = s
        .planner
        .plan(
            &Query::full(&s.layout, row(colliding)).unwrap(),
            &Query::full(&s.layout, row(free)).unwrap(),
            &Method::diffusion(),
        )
        .unwrap_err();
    assert!(
        matches!(&e, PlanError::Blocked { which, .. } if which == "start"),
        "{e}"
    );
    assert!(e.to_string().contains(" overlap by "), "{e}");
}
