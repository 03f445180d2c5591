//! Pictures of a joint cover: SVG for 2D scenes (obstacles, regions coloured by label, portals,
//! `G_A` over the obstacles, a legend) and binary glTF for 3D scenes (obstacles, region
//! boundaries coloured by label, portals), which opens in any glTF viewer.
//!
//! [`SvgCanvas`] is public so that higher crates can draw over a cover (paths coloured by class).

use std::fmt::Write as _;

use crate::cover::JointCover;
use crate::label::RegionLabel;
use crate::mesh::{CellKind, NONE};
use crate::scene::{Geometry, ObstacleId, Scene};

/// A colour as `(r, g, b)` in 0..=255.
pub type Rgb = (u8, u8, u8);

/// A stable pastel colour for a region label (the same label gets the same colour everywhere).
pub fn label_color(label: &RegionLabel) -> Rgb {
    // FNV-1a over the label text: stable across runs and platforms.
    let mut h: u32 = 0x811c_9dc5;
    for b in label.to_string().bytes() {
        h ^= u32::from(b);
        h = h.wrapping_mul(0x0100_0193);
    }
    hsl(f64::from(h % 360), 0.55, 0.72)
}

/// A saturated colour for the `i`-th of several items (path classes, chains).
pub fn categorical_color(i: usize) -> Rgb {
    const PALETTE: [Rgb; 10] = [
        (31, 119, 180),
        (214, 39, 40),
        (44, 160, 44),
        (255, 127, 14),
        (148, 103, 189),
        (23, 190, 207),
        (227, 119, 194),
        (140, 86, 75),
        (188, 189, 34),
        (127, 127, 127),
    ];
    PALETTE[i % PALETTE.len()]
}

fn hsl(h: f64, s: f64, l: f64) -> Rgb {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    (to(r), to(g), to(b))
}

fn css(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// A 2D drawing surface mapping workspace coordinates to an SVG image (y up in the workspace,
/// down in the image), with room on the right for a legend.
#[derive(Debug, Clone)]
pub struct SvgCanvas {
    lo: [f64; 2],
    scale: f64,
    plot: [f64; 2],
    legend_width: f64,
    body: String,
    legend: Vec<(String, Rgb, &'static str)>,
}

impl SvgCanvas {
    /// A canvas for the workspace rectangle `lo..hi`, `width_px` wide for the plot.
    pub fn new(lo: [f64; 2], hi: [f64; 2], width_px: f64) -> Self {
        let w = (hi[0] - lo[0]).max(f64::MIN_POSITIVE);
        let h = (hi[1] - lo[1]).max(f64::MIN_POSITIVE);
        let scale = width_px / w;
        SvgCanvas {
            lo,
            scale,
            plot: [width_px, h * scale],
            legend_width: 340.0,
            body: String::new(),
            legend: Vec::new(),
        }
    }

    /// Pixel coordinates of a workspace point.
    pub fn px(&self, p: [f64; 2]) -> (f64, f64) {
        let margin = 20.0;
        (
            margin + (p[0] - self.lo[0]) * self.scale,
            margin + self.plot[1] - (p[1] - self.lo[1]) * self.scale,
        )
    }

    fn points_attr(&self, pts: &[[f64; 2]]) -> String {
        let mut s = String::new();
        for p in pts {
            let (x, y) = self.px(*p);
            let _ = write!(s, "{x:.2},{y:.2} ");
        }
        s
    }

    /// A filled polygon.
    pub fn polygon(
        &mut self,
        pts: &[[f64; 2]],
        fill: Rgb,
        stroke: Option<(Rgb, f64)>,
        opacity: f64,
    ) {
        let stroke = match stroke {
            Some((c, w)) => format!(r#" stroke="{}" stroke-width="{w:.2}""#, css(c)),
            None => format!(r#" stroke="{}" stroke-width="0.4""#, css(fill)),
        };
        let _ = writeln!(
            self.body,
            r#"<polygon points="{}" fill="{}" fill-opacity="{opacity:.2}"{stroke} stroke-linejoin="round"/>"#,
            self.points_attr(pts),
            css(fill)
        );
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[[f64; 2]], color: Rgb, width: f64, dashed: bool) {
        let dash = if dashed {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="{width:.2}" stroke-linecap="round" stroke-linejoin="round"{dash}/>"#,
            self.points_attr(pts),
            css(color)
        );
    }

    /// A dot.
    pub fn dot(&mut self, p: [f64; 2], radius_px: f64, color: Rgb) {
        let (x, y) = self.px(p);
        let _ = writeln!(
            self.body,
            r#"<circle cx="{x:.2}" cy="{y:.2}" r="{radius_px:.2}" fill="{}"/>"#,
            css(color)
        );
    }

    /// A text label at a workspace point.
    pub fn text(&mut self, p: [f64; 2], text: &str, size_px: f64, color: Rgb) {
        let (x, y) = self.px(p);
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-family="sans-serif" font-size="{size_px:.1}" fill="{}" text-anchor="middle" dominant-baseline="middle">{}</text>"#,
            css(color),
            escape(text)
        );
    }

    /// Adds a legend entry; `kind` is `"fill"`, `"line"` or `"dot"`.
    pub fn legend(&mut self, text: impl Into<String>, color: Rgb, kind: &'static str) {
        self.legend.push((text.into(), color, kind));
    }

    /// The finished SVG document, with a title.
    pub fn finish(&self, title: &str) -> String {
        let margin = 20.0;
        let width = self.plot[0] + 2.0 * margin + self.legend_width;
        let rows = self.legend.len().min(60);
        let height = (self.plot[1] + 2.0 * margin + 24.0).max(60.0 + 16.0 * rows as f64);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{margin}" y="{:.0}" font-family="sans-serif" font-size="14" fill="black">{}</text>"#,
            self.plot[1] + 2.0 * margin + 10.0,
            escape(title)
        );
        s.push_str(&self.body);
        let x0 = self.plot[0] + 2.0 * margin;
        for (i, (text, color, kind)) in self.legend.iter().take(rows).enumerate() {
            let y = margin + 16.0 * i as f64;
            match *kind {
                "line" => {
                    let _ = writeln!(
                        s,
                        r#"<line x1="{x0:.0}" y1="{:.1}" x2="{:.0}" y2="{:.1}" stroke="{}" stroke-width="3"/>"#,
                        y + 6.0,
                        x0 + 14.0,
                        y + 6.0,
                        css(*color)
                    );
                }
                "dot" => {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.0}" cy="{:.1}" r="4" fill="{}"/>"#,
                        x0 + 7.0,
                        y + 6.0,
                        css(*color)
                    );
                }
                _ => {
                    let _ = writeln!(
                        s,
                        r##"<rect x="{x0:.0}" y="{y:.0}" width="14" height="12" fill="{}" stroke="#555555" stroke-width="0.5"/>"##,
                        css(*color)
                    );
                }
            }
            let _ = writeln!(
                s,
                r#"<text x="{:.0}" y="{:.1}" font-family="sans-serif" font-size="11" fill="black">{}</text>"#,
                x0 + 20.0,
                y + 10.0,
                escape(text)
            );
        }
        if self.legend.len() > rows {
            let _ = writeln!(
                s,
                r#"<text x="{x0:.0}" y="{:.0}" font-family="sans-serif" font-size="11" fill="gray">… and {} more</text>"#,
                margin + 16.0 * rows as f64 + 10.0,
                self.legend.len() - rows
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const OBSTACLE_FILL: Rgb = (90, 90, 96);
const PORTAL: Rgb = (20, 20, 20);
const GRAPH: Rgb = (200, 30, 30);

/// Where `G_A` draws an obstacle: its vertex centroid, or for a wall the middle of its side
/// pulled slightly into the room.
fn anchor(scene: &Scene, id: ObstacleId) -> Option<[f64; 2]> {
    let Geometry::Planar(plane) = &scene.geometry else {
        return None;
    };
    if let Some(p) = plane.polygon(id) {
        let n = p.vertices.len() as f64;
        let s = p
            .vertices
            .iter()
            .fold([0.0, 0.0], |a, v| [a[0] + v[0], a[1] + v[1]]);
        return Some([s[0] / n, s[1] / n]);
    }
    let segs: Vec<_> = plane.walls.iter().filter(|w| w.id == id).collect();
    let w = segs.first()?;
    let mid = [(w.a[0] + w.b[0]) / 2.0, (w.a[1] + w.b[1]) / 2.0];
    let span =
        (plane.bounds.max[0] - plane.bounds.min[0]).min(plane.bounds.max[1] - plane.bounds.min[1]);
    // The room is to the left of a wall segment.
    let d = [w.b[0] - w.a[0], w.b[1] - w.a[1]];
    let len = (d[0] * d[0] + d[1] * d[1]).sqrt().max(f64::MIN_POSITIVE);
    let inward = [-d[1] / len, d[0] / len];
    let off = 0.03 * span;
    Some([mid[0] + inward[0] * off, mid[1] + inward[1] * off])
}

/// Draws a 2D cover's regions, obstacles and portals onto a canvas (no legend entries for
/// regions; see [`svg`]).
pub fn draw_cover(canvas: &mut SvgCanvas, scene: &Scene, cover: &JointCover) {
    let mesh = &cover.mesh;
    let pt = |v: u32| [mesh.points[v as usize][0], mesh.points[v as usize][1]];
    let colors: Vec<Rgb> = cover
        .regions
        .iter()
        .map(|r| label_color(&r.label))
        .collect();
    for c in 0..mesh.cells.len() as u32 {
        let tri: Vec<[f64; 2]> = mesh.vertices(c).iter().map(|&v| pt(v)).collect();
        match mesh.kind[c as usize] {
            CellKind::Free => {
                let r = cover.region_of[c as usize];
                if r != NONE {
                    canvas.polygon(&tri, colors[r as usize], None, 1.0);
                }
            }
            CellKind::Obstacle(_) => canvas.polygon(&tri, OBSTACLE_FILL, None, 1.0),
        }
    }
    if let Geometry::Planar(plane) = &scene.geometry {
        for p in &plane.polygons {
            canvas.polygon(&p.vertices, OBSTACLE_FILL, Some(((30, 30, 30), 1.2)), 1.0);
        }
    }
    for p in &cover.portals {
        for &(c, k) in &p.faces {
            let (f, _) = mesh.face_array(c, k as usize);
            canvas.polyline(&[pt(f[0]), pt(f[1])], PORTAL, 2.2, false);
        }
    }
}

/// Draws `G_A` over the obstacles: a red dot per obstacle, a line per edge, a light triangle per
/// triangle.
pub fn draw_obstacle_graph(canvas: &mut SvgCanvas, scene: &Scene, cover: &JointCover) {
    for t in cover.obstacle_graph.triangles() {
        let pts: Option<Vec<[f64; 2]>> = t.iter().map(|&o| anchor(scene, o)).collect();
        if let Some(pts) = pts {
            canvas.polygon(&pts, GRAPH, Some((GRAPH, 0.3)), 0.05);
        }
    }
    for [a, b] in cover.obstacle_graph.edges() {
        if let (Some(p), Some(q)) = (anchor(scene, a), anchor(scene, b)) {
            canvas.polyline(&[p, q], GRAPH, 1.0, true);
        }
    }
    for o in &cover.obstacles {
        if let Some(p) = anchor(scene, o.id) {
            canvas.dot(p, 3.5, GRAPH);
        }
    }
}

/// The SVG picture of a 2D cover: regions coloured by label, obstacles, portals, `G_A` and a
/// legend. `None` for a 3D cover.
pub fn svg(scene: &Scene, cover: &JointCover, title: &str) -> Option<String> {
    if cover.dim() != 2 {
        return None;
    }
    let (lo, hi) = cover.bounds;
    let mut canvas = SvgCanvas::new([lo[0], lo[1]], [hi[0], hi[1]], 900.0);
    draw_cover(&mut canvas, scene, cover);
    draw_obstacle_graph(&mut canvas, scene, cover);
    canvas.legend("obstacle", OBSTACLE_FILL, "fill");
    canvas.legend("portal", PORTAL, "line");
    canvas.legend("G_A (obstacle adjacency)", GRAPH, "line");
    for r in &cover.regions {
        let names: Vec<&str> = r
            .label
            .obstacles
            .iter()
            .map(|&o| {
                cover
                    .obstacles
                    .get(o.0 as usize - 1)
                    .map(|x| x.name.as_str())
                    .unwrap_or("?")
            })
            .collect();
        canvas.legend(
            format!("{}  {}", r.label, names.join(" + ")),
            label_color(&r.label),
            "fill",
        );
    }
    Some(canvas.finish(title))
}

/// The binary glTF (`.glb`) picture of a 3D cover: obstacles, the boundary of every region
/// coloured by its label (translucent), and portals. `None` for a 2D cover.
pub fn glb(cover: &JointCover) -> Option<Vec<u8>> {
    glb_with_paths(cover, &[])
}

/// [`glb`] with polylines drawn over the cover (as glTF line strips), each in its colour.
pub fn glb_with_paths(cover: &JointCover, paths: &[(Vec<[f64; 3]>, Rgb)]) -> Option<Vec<u8>> {
    if cover.dim() != 3 {
        return None;
    }
    let mesh = &cover.mesh;
    // One primitive per material: obstacles, portals, and each region's boundary.
    let mut groups: Vec<(Rgb, f64, Vec<[u32; 3]>)> = Vec::new();
    let mut obstacle_faces = Vec::new();
    let mut portal_faces = Vec::new();
    let mut region_faces: Vec<Vec<[u32; 3]>> = vec![Vec::new(); cover.regions.len()];
    for c in 0..mesh.cells.len() as u32 {
        for k in 0..4 {
            let nb = mesh.neighbors[c as usize][k];
            let (f, _) = mesh.face_array(c, k);
            let face = [f[0], f[1], f[2]];
            let mine = cover.region_of[c as usize];
            let theirs = if nb == NONE {
                NONE
            } else {
                cover.region_of[nb as usize]
            };
            match mesh.kind[c as usize] {
                CellKind::Obstacle(_) => {
                    if nb != NONE && mesh.kind[nb as usize] == CellKind::Free {
                        obstacle_faces.push(face);
                    }
                }
                CellKind::Free => {
                    if mine != theirs {
                        region_faces[mine as usize].push(face);
                        if theirs != NONE && mine < theirs {
                            portal_faces.push(face);
                        }
                    }
                }
            }
        }
    }
    groups.push((OBSTACLE_FILL, 1.0, obstacle_faces));
    groups.push(((230, 40, 40), 0.8, portal_faces));
    for (r, faces) in cover.regions.iter().zip(region_faces) {
        groups.push((label_color(&r.label), 0.25, faces));
    }
    Some(write_glb(&mesh.points, &groups, paths))
}

/// A minimal glTF 2.0 binary: one buffer with the positions and one index range per group,
/// one mesh with a primitive per group, each with its own material.
fn write_glb(
    points: &[[f64; 3]],
    groups: &[(Rgb, f64, Vec<[u32; 3]>)],
    paths: &[(Vec<[f64; 3]>, Rgb)],
) -> Vec<u8> {
    let mut bin: Vec<u8> = Vec::new();
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            let x = p[k] as f32;
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
            bin.extend_from_slice(&x.to_le_bytes());
        }
    }
    let positions_len = bin.len();
    let mut accessors = vec![serde_json::json!({
        "bufferView": 0, "componentType": 5126, "count": points.len(), "type": "VEC3",
        "min": lo, "max": hi
    })];
    let mut views = vec![serde_json::json!({
        "buffer": 0, "byteOffset": 0, "byteLength": positions_len, "target": 34962
    })];
    let mut materials = Vec::new();
    let mut primitives = Vec::new();
    for (color, alpha, faces) in groups {
        if faces.is_empty() {
            continue;
        }
        let offset = bin.len();
        for f in faces {
            for &v in f {
                bin.extend_from_slice(&v.to_le_bytes());
            }
        }
        views.push(serde_json::json!({
            "buffer": 0, "byteOffset": offset, "byteLength": bin.len() - offset, "target": 34963
        }));
        accessors.push(serde_json::json!({
            "bufferView": views.len() - 1, "componentType": 5125, "count": faces.len() * 3,
            "type": "SCALAR"
        }));
        let rgba = [
            f64::from(color.0) / 255.0,
            f64::from(color.1) / 255.0,
            f64::from(color.2) / 255.0,
            *alpha,
        ];
        materials.push(serde_json::json!({
            "pbrMetallicRoughness": { "baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 0.9 },
            "alphaMode": if *alpha < 1.0 { "BLEND" } else { "OPAQUE" },
            "doubleSided": true
        }));
        primitives.push(serde_json::json!({
            "attributes": { "POSITION": 0 }, "indices": accessors.len() - 1,
            "material": materials.len() - 1, "mode": 4
        }));
    }
    // Paths: their own positions, one line-strip primitive each.
    for (pts, color) in paths {
        if pts.len() < 2 {
            continue;
        }
        let offset = bin.len();
        let mut plo = [f32::INFINITY; 3];
        let mut phi = [f32::NEG_INFINITY; 3];
        for p in pts {
            for k in 0..3 {
                let x = p[k] as f32;
                plo[k] = plo[k].min(x);
                phi[k] = phi[k].max(x);
                bin.extend_from_slice(&x.to_le_bytes());
            }
        }
        views.push(serde_json::json!({
            "buffer": 0, "byteOffset": offset, "byteLength": bin.len() - offset, "target": 34962
        }));
        accessors.push(serde_json::json!({
            "bufferView": views.len() - 1, "componentType": 5126, "count": pts.len(),
            "type": "VEC3", "min": plo, "max": phi
        }));
        let rgba = [
            f64::from(color.0) / 255.0,
            f64::from(color.1) / 255.0,
            f64::from(color.2) / 255.0,
            1.0,
        ];
        materials.push(serde_json::json!({
            "pbrMetallicRoughness": { "baseColorFactor": rgba, "metallicFactor": 0.0, "roughnessFactor": 1.0 },
            "emissiveFactor": [rgba[0], rgba[1], rgba[2]]
        }));
        primitives.push(serde_json::json!({
            "attributes": { "POSITION": accessors.len() - 1 },
            "material": materials.len() - 1, "mode": 3
        }));
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let doc = serde_json::json!({
        "asset": { "version": "2.0", "generator": "finer" },
        "scene": 0,
        "scenes": [ { "nodes": [0] } ],
        "nodes": [ { "mesh": 0 } ],
        "meshes": [ { "primitives": primitives } ],
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [ { "byteLength": bin.len() } ]
    });
    let mut json = doc.to_string().into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
