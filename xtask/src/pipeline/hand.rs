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
    let mut table = String::from(
        "| joint | cable | range (°) | k | pulley: max deviation (% of range) | cam: max deviation (% of range) |\n|---|---|---:|---:|---:|---:|\n",
    );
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
            writeln!(
                table,
                "| {joint} | {cable:?} | {:.1} | {k:.4} | {:.4} | {:.2e} |",
                limits.range().to_degrees(),
                p.percent_of_range,
                c.percent_of_range
            )?;
        }
    }
    write_atomic(dir.join("cam_profiles.csv"), profiles.as_bytes())?;
    write_atomic(dir.join("cam_vs_pulley.csv"), curves.as_bytes())?;
    let p = hand.params();
    Ok(format!(
        "Default Kanguera hand: hand length {:.0} mm, coupling c = {:.4}, \
         [URDF](hand/kanguera.urdf), [cam profiles](hand/cam_profiles.csv), \
         [θ(φ) curves](hand/cam_vs_pulley.csv).\n\n\
         Cams: motor range {:.0}°, {} profile points. Largest deviation of θ(φ) from linear: \
         **pulley {worst_pulley:.3} %**, **cam {worst_cam:.2e} %** of the joint range.\n\n{table}",
        p.hand_length * 1e3,
        p.coupling,
        params.motor_range.to_degrees(),
        params.samples + 1,
    ))
}
