//! Times decomposition of the large generated benchmark scenes (development aid).
#[path = "../benches/common/mod.rs"]
mod common;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let which = std::env::args().nth(1).unwrap_or_else(|| "2d".into());
    if which == "3dmove" {
        return move_3d();
    }
    let text = match which.as_str() {
        "2d" => common::polygons_2d(100),
        "2dsmall" => common::polygons_2d(32),
        _ => common::boxes_3d(10),
    };
    let scene = finer_jointcover::scene::Scene::from_json_str(&text, None)?;
    let t = std::time::Instant::now();
    let cover = finer_jointcover::decompose(&scene, &Default::default())?;
    println!(
        "{which}: h={:.4} points={} cells={} regions={} portals={} rounds={} {:.3}s",
        cover.resolution,
        cover.stats.points,
        cover.stats.simplices,
        cover.regions.len(),
        cover.portals.len(),
        cover.stats.refinement_rounds,
        t.elapsed().as_secs_f64()
    );
    for (name, t) in &cover.stats.phases {
        println!("  {name:24} {t:.3}s");
    }
    Ok(())
}

/// `3dmove [N]`: one box of the 1,000-box scene moved and back, N updates in all (3 by
/// default), each update's steps timed.
fn move_3d() -> Result<(), Box<dyn std::error::Error>> {
    let moves: usize = match std::env::args().nth(2) {
        Some(n) => n.parse()?,
        None => 3,
    };
    use finer_jointcover::scene::Scene;
    let original = Scene::from_json_str(&common::boxes_3d(10), None)?;
    let moved = Scene::from_json_str(
        &common::boxes_3d_with(10, Some(([5, 5, 5], [0.03, 0.02, 0.01]))),
        None,
    )?;
    let t = std::time::Instant::now();
    let mut inc = finer_jointcover::IncrementalCover3::new(&original, &Default::default())?;
    println!("built in {:.3}s", t.elapsed().as_secs_f64());
    for target in [&moved, &original].into_iter().cycle().take(moves) {
        let t = std::time::Instant::now();
        inc.update(target)?;
        let s = inc.last_update();
        println!(
            "update {:.3}s: {} out, {} in, {} rounds, {} local points",
            t.elapsed().as_secs_f64(),
            s.points_removed,
            s.points_inserted,
            s.rounds,
            s.local_points
        );
        for (name, t) in &s.phases {
            println!("  {name:24} {t:.3}s");
        }
        for (name, t) in &s.replay {
            println!("    replay: {name:16} {t:.3}s");
        }
    }
    Ok(())
}
