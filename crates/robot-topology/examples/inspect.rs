//! Prints a robot's key points, chains and warnings: `cargo run --example inspect -- FILE`.

use finer_robot_topology::{TopologyOptions, robot_from_path};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: inspect FILE")?;
    let robot = robot_from_path(std::path::Path::new(&path), &TopologyOptions::default())?;
    let q = robot.reference_configuration().to_vec();
    let pos = robot.positions_vec(&q)?;
    println!(
        "dof {} dim {} joints {:?}",
        robot.dof(),
        robot.dim(),
        robot.joint_names()
    );
    for (i, k) in robot.key_points().iter().enumerate() {
        println!(
            "kp {i:3} {:40} {:?} r={:.3} {:?} aliases {:?}",
            k.name, k.kind, k.radius, pos[i], k.aliases
        );
    }
    for c in robot.chains() {
        let names: Vec<&str> = c
            .key_points
            .iter()
            .map(|&i| robot.key_points()[i].name.as_str())
            .collect();
        println!("chain closed={} {}", c.closed, names.join(" -> "));
    }
    for w in robot.warnings() {
        println!("warning: {w}");
    }
    println!("self pairs: {}", robot.self_collision_pairs().len());
    Ok(())
}
