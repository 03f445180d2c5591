//! Prints the regions of a bundled scene at h and h/2 (development aid).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "box-room-3d".into());
    let scene = finer_jointcover::bundled::load(&name).ok_or("no scene")??;
    let h = finer_jointcover::default_resolution(&scene);
    for f in [1.0, 2.0] {
        let c = finer_jointcover::decompose(
            &scene,
            &finer_jointcover::DecomposeOptions {
                resolution: Some(h / f),
            },
        )?;
        println!("h/{f}: {} regions", c.regions.len());
        for r in &c.regions {
            println!(
                "  {:12} cells={:6} vol={:8.4} at ({:5.2},{:5.2},{:5.2}) split={} portals={}",
                r.label.to_string(),
                r.cells,
                r.measure,
                r.centroid[0],
                r.centroid[1],
                r.centroid[2],
                r.split,
                r.portals.len()
            );
        }
    }
    Ok(())
}
