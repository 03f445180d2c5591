//! Pictures of classes: the cover's regions and obstacles with paths drawn over them, one colour
//! per class, and existence certificates (the cut of impassable portals).

use finer_jointcover::JointCover;
use finer_jointcover::draw::{SvgCanvas, categorical_color, draw_cover};
use finer_jointcover::scene::Scene;

/// A path to draw: its points (2D or more; the first two coordinates are used), its legend text
/// and its colour index.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnPath {
    /// Workspace points along the path.
    pub points: Vec<[f64; 2]>,
    /// Legend text.
    pub label: String,
    /// Colour index (paths of one class share it).
    pub color: usize,
}

/// An SVG of a 2D cover with paths over it; `cut` lists portals to highlight (an existence
/// certificate). `None` for a 3D cover.
pub fn svg_with_paths(
    scene: &Scene,
    cover: &JointCover,
    paths: &[DrawnPath],
    cut: &[finer_jointcover::PortalId],
    title: &str,
) -> Option<String> {
    if cover.dim() != 2 {
        return None;
    }
    let (lo, hi) = cover.bounds;
    let mut canvas = SvgCanvas::new([lo[0], lo[1]], [hi[0], hi[1]], 900.0);
    draw_cover(&mut canvas, scene, cover);
    let mesh = &cover.mesh;
    let cut_color = (230, 20, 20);
    for p in cut {
        if let Some(portal) = cover.portals.get(p.0 as usize) {
            for &(c, k) in &portal.faces {
                let (f, _) = mesh.face_array(c, k as usize);
                let a = mesh.points[f[0] as usize];
                let b = mesh.points[f[1] as usize];
                canvas.polyline(&[[a[0], a[1]], [b[0], b[1]]], cut_color, 5.0, false);
            }
        }
    }
    if !cut.is_empty() {
        canvas.legend("impassable portal (cut)", cut_color, "line");
    }
    for p in paths {
        let color = categorical_color(p.color);
        canvas.polyline(&p.points, (255, 255, 255), 5.0, false);
        canvas.polyline(&p.points, color, 2.8, false);
        if let (Some(s), Some(g)) = (p.points.first(), p.points.last()) {
            canvas.dot(*s, 5.0, (0, 0, 0));
            canvas.dot(*g, 5.0, (0, 0, 0));
        }
        canvas.legend(p.label.clone(), color, "line");
    }
    Some(canvas.finish(title))
}
