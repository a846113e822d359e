//! Plans with a robot model (issue 28), property-tested on a two-link planar arm whose
//! data babble inside its joint limits (some rows exactly at them): whatever the ends and
//! the planner, what `Planner::with_model` documents holds —
//! * no row has a joint outside its limits;
//! * every computed column of every row is the model's value at the row's joints;
//! * an end that gives every joint is the first (last) row itself;
//! * one kind per row, one `node` row per node of the path.

use proptest::prelude::*;
use std::sync::{Arc, OnceLock};
use stragen_groups::Layout;
use stragen_map::{MapParams, TrainingSet, train};
use stragen_plan::{
    Criterion, Method, ModelError, PlanError, PlanOptions, Planner, Query, RowKind, StateModel,
};

/// Joint limits (rad).
const LIMITS: [(f64, f64); 2] = [(-1.0, 1.2), (-0.5, 2.0)];
/// Link lengths (m).
const LINKS: [f64; 2] = [0.5, 0.3];

/// Columns: tip x, y (computed), q1, q2 (joints), τ1, τ2 (computed: gravity on point
/// masses of 1 kg at the link ends, g = 9.81 along −y).
#[derive(Debug)]
struct PlanarArm {
    joints: Vec<usize>,
    limits: Vec<(f64, f64)>,
    computed: Vec<usize>,
}

impl PlanarArm {
    fn new() -> PlanarArm {
        PlanarArm {
            joints: vec![2, 3],
            limits: LIMITS.to_vec(),
            computed: vec![0, 1, 4, 5],
        }
    }

    fn state(q1: f64, q2: f64) -> [f64; 6] {
        let (a, b) = (q1, q1 + q2);
        let elbow = [LINKS[0] * a.cos(), LINKS[0] * a.sin()];
        let tip = [elbow[0] + LINKS[1] * b.cos(), elbow[1] + LINKS[1] * b.sin()];
        let g = 9.81;
        [
            tip[0],
            tip[1],
            q1,
            q2,
            g * (elbow[0] + tip[0]),
            g * (tip[0] - elbow[0]),
        ]
    }
}

impl StateModel for PlanarArm {
    fn name(&self) -> &str {
        "planar arm"
    }
    fn joint_columns(&self) -> &[usize] {
        &self.joints
    }
    fn joint_limits(&self) -> &[(f64, f64)] {
        &self.limits
    }
    fn computed_columns(&self) -> &[usize] {
        &self.computed
    }
    fn compute(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError> {
        for row in rows {
            let s = PlanarArm::state(row[2], row[3]);
            for &c in &self.computed {
                row[c] = s[c];
            }
        }
        Ok(())
    }
}

fn layout() -> Layout {
    Layout::builder()
        .group("positions")
        .subgroup("tip", ["x", "y"], "m")
        .group("angles")
        .subgroup("arm", ["q1", "q2"], "rad")
        .group("torques")
        .subgroup("arm", ["tau1", "tau2"], "N·m")
        .build()
        .unwrap()
}

/// The arm's planner: 3000 babbled rows (a slow sweep of each joint between its limits,
/// the limits themselves included), ζ = η = angles, P = 5 %; made once.
fn planner() -> &'static Planner {
    static PLANNER: OnceLock<Planner> = OnceLock::new();
    PLANNER.get_or_init(|| {
        let rows: Vec<f64> = (0..3000)
            .flat_map(|i| {
                let t = f64::from(i);
                let s = |period: f64| (0.5 - 0.5 * (t / period).cos()).clamp(0.0, 1.0);
                let q1 = LIMITS[0].0 + (LIMITS[0].1 - LIMITS[0].0) * s(37.0);
                let q2 = LIMITS[1].0 + (LIMITS[1].1 - LIMITS[1].0) * s(211.0);
                PlanarArm::state(q1, q2)
            })
            .collect();
        let layout = layout();
        let angles = layout.group_id("angles").unwrap();
        let params = MapParams::default()
            .with_p(0.05)
            .with_zeta(angles)
            .with_eta(angles)
            .check(&layout)
            .unwrap();
        let map = train(&TrainingSet::new(layout, rows).unwrap(), &params).unwrap();
        Planner::new(map)
            .unwrap()
            .with_model(Arc::new(PlanarArm::new()))
            .unwrap()
    })
}

/// A query: both joints (exact), q1 alone, or the tip's position.
fn query(layout: &Layout, kind: u8, q1: f64, q2: f64) -> Query {
    match kind {
        0 => Query::pairs(layout, [("q1", q1), ("q2", q2)]).unwrap(),
        1 => Query::pairs(layout, [("q1", q1)]).unwrap(),
        _ => {
            let s = PlanarArm::state(q1, q2);
            Query::pairs(layout, [("x", s[0]), ("y", s[1])]).unwrap()
        }
    }
}

proptest! {
    #[test]
    fn every_row_is_a_state_inside_the_limits(
        a in (0u8..3, 0.0..=1.0f64, 0.0..=1.0f64),
        b in (0u8..3, 0.0..=1.0f64, 0.0..=1.0f64),
        method in 0usize..3,
        shortcut: bool,
        keep_rest: bool,
    ) {
        let planner = planner();
        let layout = planner.map().layout();
        let lerp = |k: usize, s: f64| (LIMITS[k].0 + (LIMITS[k].1 - LIMITS[k].0) * s).min(LIMITS[k].1);
        let from = query(layout, a.0, lerp(0, a.1), lerp(1, a.2));
        let to = query(layout, b.0, lerp(0, b.1), lerp(1, b.2));
        let angles = layout.group_id("angles").unwrap();
        let criterion = Criterion::group(layout, angles).unwrap();
        let method = match method {
            0 => Method::diffusion(),
            1 => Method::optimal(criterion),
            _ => Method::roadmap(criterion, 12),
        };
        let options = PlanOptions { shortcut, keep_rest, ..PlanOptions::default() };
        let t = match planner.plan_with(&from, &to, &method, options) {
            Ok(t) => t,
            // The map's graph may have more than one component.
            Err(PlanError::NoRoute { .. }) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        prop_assert_eq!(t.row_kinds().len(), t.rows().len());
        let nodes = t.row_kinds().iter().filter(|k| **k == RowKind::Node).count();
        prop_assert_eq!(nodes, t.path().nodes.len());
        for row in t.rows() {
            for (k, &c) in [2usize, 3].iter().enumerate() {
                prop_assert!(
                    row[c] >= LIMITS[k].0 && row[c] <= LIMITS[k].1,
                    "{} = {} outside {:?}", t.columns()[c], row[c], LIMITS[k]
                );
            }
            let s = PlanarArm::state(row[2], row[3]);
            for c in [0, 1, 4, 5] {
                prop_assert_eq!(row[c], s[c], "column {}", t.columns()[c]);
            }
        }
        if a.0 == 0 {
            prop_assert_eq!(t.row_kinds()[0], RowKind::Start);
            prop_assert_eq!(&t.rows()[0][2..4], from.values());
        }
        let last = &t.rows()[t.rows().len() - 1];
        if b.0 == 0 {
            prop_assert_eq!(*t.row_kinds().last().unwrap(), RowKind::Target);
            prop_assert_eq!(&last[2..4], to.values());
        }
        // q1 named alone, the start's q2 kept: the target is exact too.
        if b.0 == 1 && keep_rest {
            prop_assert_eq!(*t.row_kinds().last().unwrap(), RowKind::Target);
            prop_assert_eq!(last[2], to.values()[0]);
            prop_assert_eq!(last[3], t.rows()[0][3]);
        }
    }
}
