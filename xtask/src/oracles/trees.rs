//! Seeded random kinematic trees as URDF text: 1–40 joints, branching, every
//! supported joint type, random axes (normalized or not), origins and rpy, mimics
//! (chains of them included) with multipliers and offsets, prismatic joints,
//! inertials with rotated frames, and the elements in shuffled document order.

use rand::RngExt;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;
use std::fmt::Write;

fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn triple(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> String {
    let v: Vec<String> = (0..3).map(|_| uniform(rng, lo, hi).to_string()).collect();
    v.join(" ")
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
}

/// The URDF of random tree number `index`.
pub(crate) fn random_tree(rng: &mut ChaCha8Rng, index: usize) -> String {
    let n = rng.random_range(1..=40usize);
    let mut kinds: Vec<Kind> = (0..n)
        .map(|_| match rng.random_range(0..20) {
            0..=2 => Kind::Fixed,
            3..=11 => Kind::Revolute,
            12..=14 => Kind::Continuous,
            _ => Kind::Prismatic,
        })
        .collect();
    // Mimics of an earlier movable joint (so no cycle), chains allowed.
    let mut mimic: Vec<Option<usize>> = vec![None; n];
    for k in 0..n {
        let earlier: Vec<usize> = (0..k).filter(|&j| kinds[j] != Kind::Fixed).collect();
        if kinds[k] != Kind::Fixed && !earlier.is_empty() && rng.random::<f64>() < 0.25 {
            mimic[k] = Some(earlier[rng.random_range(0..earlier.len())]);
        }
    }
    if !(0..n).any(|k| kinds[k] != Kind::Fixed && mimic[k].is_none()) {
        kinds[0] = Kind::Revolute;
        mimic[0] = None;
    }
    let mut elements: Vec<String> = Vec::new();
    for l in 0..=n {
        let mut link = format!("  <link name=\"l{l}\">\n");
        if rng.random::<f64>() < 0.85 {
            let mass = if rng.random::<f64>() < 0.1 {
                0.0
            } else {
                uniform(rng, 0.01, 3.0)
            };
            let d: Vec<f64> = (0..3).map(|_| uniform(rng, 0.001, 0.1)).collect();
            let off = 0.3 * d.iter().cloned().fold(f64::INFINITY, f64::min);
            let o: Vec<f64> = (0..3).map(|_| uniform(rng, -off, off)).collect();
            let _ = write!(
                link,
                "    <inertial>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      <mass value=\"{mass}\"/>\n      \
                 <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n",
                triple(rng, -0.2, 0.2),
                triple(rng, -PI, PI),
                d[0],
                o[0],
                o[1],
                d[1],
                o[2],
                d[2]
            );
        }
        link.push_str("  </link>\n");
        elements.push(link);
    }
    for k in 0..n {
        let child = k + 1;
        let parent = if rng.random::<f64>() < 0.6 {
            k
        } else {
            rng.random_range(0..=k)
        };
        let kind = match kinds[k] {
            Kind::Fixed => "fixed",
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
        };
        let mut joint = format!(
            "  <joint name=\"j{k}\" type=\"{kind}\">\n    <parent link=\"l{parent}\"/>\n    <child link=\"l{child}\"/>\n"
        );
        if rng.random::<f64>() < 0.9 {
            let _ = writeln!(
                joint,
                "    <origin xyz=\"{}\" rpy=\"{}\"/>",
                triple(rng, -0.4, 0.4),
                triple(rng, -PI, PI)
            );
        }
        let axis = if rng.random::<f64>() < 0.3 {
            let mut a = [0.0; 3];
            a[rng.random_range(0..3usize)] = if rng.random::<bool>() { 1.0 } else { -1.0 };
            format!("{} {} {}", a[0], a[1], a[2])
        } else {
            loop {
                let a: Vec<f64> = (0..3).map(|_| uniform(rng, -1.0, 1.0)).collect();
                if a.iter().map(|v| v * v).sum::<f64>() > 0.01 {
                    break format!("{} {} {}", a[0], a[1], a[2]);
                }
            }
        };
        let _ = writeln!(joint, "    <axis xyz=\"{axis}\"/>");
        match kinds[k] {
            Kind::Revolute => {
                let _ = writeln!(
                    joint,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"10\" velocity=\"2\"/>",
                    uniform(rng, -2.5, 0.0),
                    uniform(rng, 0.0, 2.5)
                );
            }
            Kind::Prismatic => {
                let _ = writeln!(
                    joint,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"100\" velocity=\"0.5\"/>",
                    uniform(rng, -0.3, 0.0),
                    uniform(rng, 0.0, 0.3)
                );
            }
            _ => {}
        }
        if let Some(source) = mimic[k] {
            let mut m = format!("    <mimic joint=\"j{source}\"");
            if rng.random::<f64>() < 0.8 {
                let _ = write!(m, " multiplier=\"{}\"", uniform(rng, -2.0, 2.0));
            }
            if rng.random::<f64>() < 0.6 {
                let _ = write!(m, " offset=\"{}\"", uniform(rng, -0.5, 0.5));
            }
            joint.push_str(&m);
            joint.push_str("/>\n");
        }
        joint.push_str("  </joint>\n");
        elements.push(joint);
    }
    elements.shuffle(rng);
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"random-{index}\">\n{}</robot>\n",
        elements.concat()
    )
}
