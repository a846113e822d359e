//! The Kanguera layout (D = 55): positions, joint angles, joint torques.

use kanguera_model::{Digit, Joint};
use stragen_groups::{Column, GroupSpec, Layout, LayoutSpec, SubgroupSpec};

/// Number of columns of a Kanguera sample.
pub const DIM: usize = 55;
/// The group names (V1 fingertip positions, V2 joint angles, V3 joint torques), as
/// every data set names them.
pub use stragen_groups::names::{ANGLES, POSITIONS, TORQUES};

/// Column names in row order: `A.x A.y A.z … E.z`, `A.theta1 … E.theta4`,
/// `A.tau1 … E.tau4`.
pub fn column_names() -> Vec<String> {
    layout().columns().iter().map(|c| c.name.clone()).collect()
}

/// The paper's layout: V1 positions (5 subgroups of 3, m), V2 angles (5 × 4, rad),
/// V3 torques (5 × 4, N·m); subgroups are the digits A..E.
pub fn layout() -> Layout {
    let group = |name: &str, unit: &str, cols: &dyn Fn(Digit) -> Vec<String>| GroupSpec {
        name: name.to_owned(),
        subgroups: Digit::ALL
            .iter()
            .map(|&d| SubgroupSpec {
                name: d.letter().to_owned(),
                columns: cols(d)
                    .into_iter()
                    .map(|name| Column {
                        name,
                        unit: unit.to_owned(),
                    })
                    .collect(),
            })
            .collect(),
    };
    let spec = LayoutSpec {
        groups: vec![
            group(POSITIONS, "m", &|d| {
                ["x", "y", "z"].iter().map(|a| format!("{d}.{a}")).collect()
            }),
            group(ANGLES, "rad", &|d| {
                Joint::ALL
                    .iter()
                    .map(|j| format!("{d}.{}", j.name()))
                    .collect()
            }),
            group(TORQUES, "N·m", &|d| {
                (1..=4).map(|k| format!("{d}.tau{k}")).collect()
            }),
        ],
    };
    Layout::new(spec).expect("the Kanguera layout is valid (tested)")
}
