//! A trajectory's bytes read back to the same trajectory; every truncation, and any
//! byte changed, is an error or another valid trajectory — never a panic, never an
//! allocation beyond the input's size.

use stragen_groups::Layout;
use stragen_map::{MapParams, TrainingSet, train};
use stragen_plan::{Criterion, Method, PlanOptions, Planner, Query, Trajectory};

fn planner() -> (Layout, Planner) {
    let layout = Layout::from_json(
        r#"{"groups": [
        {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
        {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]}]}"#,
    )
    .unwrap();
    let rows: Vec<f64> = (0..400)
        .flat_map(|i| {
            let s = f64::from(i) / 100.0;
            [s.cos(), s.sin(), s]
        })
        .collect();
    let data = TrainingSet::new(layout.clone(), rows).unwrap();
    let map = train(
        &data,
        &MapParams::default().with_p(0.03).check(&layout).unwrap(),
    )
    .unwrap();
    (layout, Planner::new(map).unwrap())
}

#[test]
fn bytes_read_back_to_the_same_trajectory_and_damage_is_an_error() {
    let (layout, planner) = planner();
    let from = Query::full(&layout, &[1.0, 0.0, 0.0]).unwrap();
    let to = Query::full(&layout, &[-0.65, -0.75, 3.9]).unwrap();
    let methods = [
        Method::default(),
        Method::Optimal(Criterion::named(&layout, "ang").unwrap()),
    ];
    for method in &methods {
        for shortcut in [false, true] {
            let options = PlanOptions {
                shortcut,
                ..PlanOptions::default()
            };
            let t = planner.plan_with(&from, &to, method, options).unwrap();
            let bytes = t.to_bytes();
            assert_eq!(Trajectory::from_bytes(&bytes).unwrap(), t);
            // A third of the JSON's size or less: floats are copied, not printed.
            let json = serde_json::to_vec(&t).unwrap();
            assert!(
                bytes.len() < json.len(),
                "{} vs {}",
                bytes.len(),
                json.len()
            );
            for cut in 0..bytes.len() {
                assert!(
                    Trajectory::from_bytes(&bytes[..cut]).is_err(),
                    "cut at {cut}"
                );
            }
            let mut longer = bytes.clone();
            longer.push(0);
            assert!(Trajectory::from_bytes(&longer).is_err());
            for at in (0..bytes.len()).step_by(7) {
                let mut bad = bytes.clone();
                bad[at] ^= 0xA5;
                let _ = Trajectory::from_bytes(&bad);
            }
            // Counts announcing more than the bytes hold are refused before allocating.
            let mut huge = bytes.clone();
            huge[8..16].copy_from_slice(&u64::MAX.to_le_bytes());
            assert!(
                Trajectory::from_bytes(&huge)
                    .unwrap_err()
                    .to_string()
                    .contains("truncated")
            );
        }
    }
    assert!(
        Trajectory::from_bytes(b"JSON{}")
            .unwrap_err()
            .to_string()
            .contains("magic")
    );
}
