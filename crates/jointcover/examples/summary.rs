//! Prints a one-screen summary of the joint cover of each bundled 2D scene.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    for (name, _) in finer_jointcover::bundled::SCENES {
        let Some(scene) = finer_jointcover::bundled::load(name) else {
            continue;
        };
        let scene = scene?;
        let cover = finer_jointcover::decompose(&scene, &Default::default())?;
        let total: f64 = cover.regions.iter().map(|r| r.measure).sum();
        println!(
            "{name}: h={:.3} points={} cells={} regions={} portals={} free={:.4} sum={:.4} noncontractible={} split={} {:.3}s",
            cover.resolution,
            cover.stats.points,
            cover.stats.simplices,
            cover.regions.len(),
            cover.portals.len(),
            cover.free_measure,
            total,
            cover.regions.iter().filter(|r| !r.contractible).count(),
            cover.regions.iter().filter(|r| r.split).count(),
            cover.stats.seconds
        );
        println!(
            "   rounds={} cells2={}",
            cover.stats.refinement_rounds,
            cover.complex.cells.len()
        );
        for r in cover.regions.iter().take(60) {
            println!(
                "   {} cells={} measure={:.3} at ({:.2},{:.2},{:.2}) portals={:?}",
                r.label,
                r.cells,
                r.measure,
                r.centroid[0],
                r.centroid[1],
                r.centroid[2],
                r.portals.iter().map(|p| p.0).collect::<Vec<_>>()
            );
        }
    }
    Ok(())
}
