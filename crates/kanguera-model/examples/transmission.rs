//! Prints, for every actuated joint, how far the joint angle strays from linear in the
//! motor angle with the designed cam and with a constant-radius pulley.
//!
//! `cargo run -p kanguera-model --example transmission`

use kanguera_model::{Cable, CamParams, Drives, Hand, JointId, ModelError};

fn main() -> Result<(), ModelError> {
    let hand = Hand::kanguera();
    let params = CamParams::default();
    println!(
        "motor range {:.0}°, cam made of {} profile points; deviation of θ(φ) from θ_min + k·φ, % of the joint range",
        params.motor_range.to_degrees(),
        params.samples + 1
    );
    println!(
        "{:<10} {:>9} {:>9} {:>12} {:>12}",
        "joint", "cable", "range°", "pulley %", "cam %"
    );
    let (mut worst_cam, mut worst_pulley): (f64, f64) = (0.0, 0.0);
    for joint in JointId::actuated() {
        for cable in [Cable::Flexor, Cable::Extensor] {
            let limits = hand.limits(joint);
            let Drives { cam, pulley } = hand.drives(joint, cable, &params)?;
            let (c, p) = (cam.linearity(2000), pulley.linearity(2000));
            worst_cam = worst_cam.max(c.percent_of_range);
            if joint.joint.is_flexion() {
                worst_pulley = worst_pulley.max(p.percent_of_range);
            }
            println!(
                "{:<10} {:>9} {:>9.1} {:>12.4} {:>12.2e}",
                joint.to_string(),
                format!("{cable:?}"),
                limits.range().to_degrees(),
                p.percent_of_range,
                c.percent_of_range
            );
        }
    }
    println!(
        "largest deviation: pulley {worst_pulley:.4} % (flexion joints), cam {worst_cam:.2e} %"
    );
    Ok(())
}
