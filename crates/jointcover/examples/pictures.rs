//! Writes the SVG or glTF picture of a bundled scene's cover into /tmp (development aid).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "box-room-2d".into());
    let scene = finer_jointcover::bundled::load(&name).ok_or("no such scene")??;
    let cover = finer_jointcover::decompose(&scene, &Default::default())?;
    if let Some(svg) = finer_jointcover::draw::svg(&scene, &cover, &name) {
        std::fs::write(format!("/tmp/{name}.svg"), svg)?;
    }
    if let Some(glb) = finer_jointcover::draw::glb(&cover) {
        std::fs::write(format!("/tmp/{name}.glb"), glb)?;
    }
    Ok(())
}
