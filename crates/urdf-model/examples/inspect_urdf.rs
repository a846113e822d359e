//! Prints a URDF's tree as the model reads it: `cargo run -p urdf-model --example
//! inspect_urdf -- FILE`.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: inspect_urdf FILE")?;
    let model = urdf_model::Model::from_urdf_file(&path)?;
    println!(
        "{}: {} links, {} joints, {} actuated, mass {:.4} kg",
        model.name(),
        model.links().len(),
        model.joints().len(),
        model.dof(),
        model.mass()
    );
    for joint in model.joints() {
        let role = match (joint.is_actuated(), joint.coordinate) {
            (true, Some(c)) => format!("q[{}]", c.actuated),
            (false, Some(c)) => format!("{}·q[{}] + {}", c.multiplier, c.actuated, c.offset),
            _ => String::new(),
        };
        println!(
            "  {:<28} {:<10} {} → {} {role}",
            joint.name,
            joint.kind.name(),
            model.link(joint.parent).name,
            model.link(joint.child).name
        );
    }
    let leaves: Vec<_> = model
        .leaves()
        .iter()
        .map(|&l| model.link(l).name.clone())
        .collect();
    println!("leaves: {}", leaves.join(", "));
    Ok(())
}
