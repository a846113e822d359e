//! Stage 1: the default hand's URDF, its cam profiles and the cam-versus-pulley
//! linearity of every actuated joint.

use super::Options;
use crate::output::write_atomic;
use anyhow::Result;
use kanguera_model::{Cable, CamParams, Drives, Hand, JointId, Spool};
use std::fmt::Write;

pub(crate) fn run(options: &Options) -> Result<String> {
    let hand = Hand::kanguera();
    let dir = options.out.join("hand");
    write_atomic(dir.join("kanguera.urdf"), hand.urdf_string()?.as_bytes())?;

    let params = CamParams::default();
    let mut profiles = String::from(
        "joint,cable,sample,motor_angle_rad,effective_radius_m,wound_m,pitch_x_m,pitch_y_m\n",
    );
    let mut curves = String::from("joint,cable,motor_angle_rad,ideal_rad,cam_rad,pulley_rad\n");
    // One table row per set of identical rows: a joint's flexor and extensor cams are
    // the same, and so are digits B–E's joints of one number.
    let mut rows: Vec<(String, Vec<String>, Vec<&'static str>)> = Vec::new();
    let (mut worst_cam, mut worst_pulley) = (0.0_f64, 0.0_f64);
    for joint in JointId::actuated() {
        for cable in [Cable::Flexor, Cable::Extensor] {
            let limits = hand.limits(joint);
            let Drives { cam, pulley } = hand.drives(joint, cable, &params)?;
            let profile = cam.spool();
            for (i, (p, r)) in profile
                .pitch_curve()
                .iter()
                .zip(profile.radii())
                .enumerate()
            {
                let phi = profile.sample_angle(i);
                writeln!(
                    profiles,
                    "{joint},{cable:?},{i},{phi},{r},{},{},{}",
                    profile.displacement(phi),
                    p[0],
                    p[1]
                )?;
            }
            let k = cam.ideal_ratio();
            for i in 0..=100 {
                let phi = params.motor_range * f64::from(i) / 100.0;
                writeln!(
                    curves,
                    "{joint},{cable:?},{phi},{},{},{}",
                    limits.lower + k * phi,
                    cam.joint_angle(phi)?,
                    pulley.joint_angle(phi)?
                )?;
            }
            let (c, p) = (cam.linearity(2000), pulley.linearity(2000));
            worst_cam = worst_cam.max(c.percent_of_range);
            worst_pulley = worst_pulley.max(p.percent_of_range);
            let cells = format!(
                "{:.1} | {k:.4} | {:.4} | {:.2e}",
                limits.range().to_degrees(),
                p.percent_of_range,
                c.percent_of_range
            );
            let joint = joint.to_string();
            let cable = match cable {
                Cable::Flexor => "flexor",
                Cable::Extensor => "extensor",
            };
            match rows.iter_mut().find(|(c, _, _)| *c == cells) {
                Some((_, joints, cables)) => {
                    if !joints.contains(&joint) {
                        joints.push(joint);
                    }
                    if !cables.contains(&cable) {
                        cables.push(cable);
                    }
                }
                None => rows.push((cells, vec![joint], vec![cable])),
            }
        }
    }
    let mut table = String::from(
        "| joints | cables | range (°) | k (rad of joint per rad of motor) | pulley: largest deviation from linear (% of range) | cam: largest deviation (% of range) |\n|---|---|---:|---:|---:|---:|\n",
    );
    for (cells, joints, cables) in &rows {
        writeln!(
            table,
            "| {} | {} | {cells} |",
            joints.join(", "),
            cables.join(" = ")
        )?;
    }
    let folded = format!(
        "{} rows for the {} joints × 2 cables: identical rows folded (a joint's flexor and \
         extensor cams are the same profile; digits B–E share their joints' ranges).\n\n",
        rows.len(),
        JointId::actuated().count()
    );
    write_atomic(dir.join("cam_profiles.csv"), profiles.as_bytes())?;
    write_atomic(dir.join("cam_vs_pulley.csv"), curves.as_bytes())?;
    let p = hand.params();
    Ok(format!(
        "Default Kanguera hand: hand length {:.0} mm, coupling c = {:.4}, \
         [URDF](hand/kanguera.urdf), [cam profiles](hand/cam_profiles.csv), \
         [θ(φ) curves](hand/cam_vs_pulley.csv).\n\n\
         Cams: motor range {:.0}°, {} profile points. Largest deviation of θ(φ) from linear: \
         **pulley {worst_pulley:.3} %**, **cam {worst_cam:.2e} %** of the joint range.\n\n{folded}{table}",
        p.hand_length * 1e3,
        p.coupling,
        params.motor_range.to_degrees(),
        params.samples + 1,
    ))
}
