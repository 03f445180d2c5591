//! Times decomposition of the large generated benchmark scenes (development aid).
#[path = "../benches/common/mod.rs"]
mod common;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let which = std::env::args().nth(1).unwrap_or_else(|| "2d".into());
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
