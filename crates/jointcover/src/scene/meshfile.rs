//! Reading `mesh_file` obstacles: Wavefront `.obj` (via `tobj`) and `.stl`, ASCII or binary
//! (via `stl_io`).

use std::path::Path;

use super::mesh3::P3;

/// Reads a triangle mesh from an `.obj` or `.stl` file. Polygons in OBJ files are triangulated
/// as fans; all objects in the file become one mesh. The error is a short reason.
pub fn read_mesh_file(path: &Path) -> Result<(Vec<P3>, Vec<[u32; 3]>), String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    if !path.exists() {
        return Err(format!("mesh file {} does not exist", path.display()));
    }
    match ext.as_str() {
        "obj" => read_obj(path),
        "stl" => read_stl(path),
        _ => Err(format!(
            "mesh file {} has an unknown format (expected .obj or .stl)",
            path.display()
        )),
    }
}

fn read_obj(path: &Path) -> Result<(Vec<P3>, Vec<[u32; 3]>), String> {
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj(path, &options)
        .map_err(|e| format!("cannot read mesh file {}: {e}", path.display()))?;
    let mut verts: Vec<P3> = Vec::new();
    let mut tris = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = verts.len() as u32;
        verts.extend(m.positions.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        tris.extend(
            m.indices
                .chunks_exact(3)
                .map(|c| [c[0] + base, c[1] + base, c[2] + base]),
        );
    }
    if tris.is_empty() {
        return Err(format!(
            "mesh file {} contains no triangles",
            path.display()
        ));
    }
    Ok((verts, tris))
}

fn read_stl(path: &Path) -> Result<(Vec<P3>, Vec<[u32; 3]>), String> {
    let mut file = std::fs::File::open(path)
        .map_err(|e| format!("cannot open mesh file {}: {e}", path.display()))?;
    let mesh = stl_io::read_stl(&mut file)
        .map_err(|e| format!("cannot read mesh file {}: {e}", path.display()))?;
    let verts: Vec<P3> = mesh
        .vertices
        .iter()
        .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])])
        .collect();
    let tris: Vec<[u32; 3]> = mesh
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| u32::try_from(i).unwrap_or(u32::MAX)))
        .collect();
    if tris.is_empty() {
        return Err(format!(
            "mesh file {} contains no triangles",
            path.display()
        ));
    }
    Ok((verts, tris))
}
