//! A picture of `S_B`: bonds coloured by chain, junctions, leaves and the root marked, a legend.
//! Planar robots are drawn in their plane; 3D robots in two orthographic views side by side,
//! front (looking along −x: right = +y, up = +z) and side (looking along +y: right = +x,
//! up = +z).

use std::fmt::Write as _;

use crate::error::Result;
use crate::robot::Robot;
use crate::topology::{BondKind, KeyPointKind};

const PALETTE: [&str; 12] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#7f7f7f", "#393b79", "#ad494a",
];

/// Colour of chain `i` (the legend uses the same).
pub fn chain_colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Renders the key-point graph of `robot` at configuration `q` as an SVG document.
///
/// # Errors
/// A bad configuration.
pub fn render_svg(robot: &Robot, q: &[f64], title: &str) -> Result<String> {
    let pos = robot.positions_vec(q)?;
    let topo = robot.topology();
    let views: Vec<(&str, [[f64; 3]; 2])> = if robot.dim() == 2 {
        vec![("plane (x right, y up)", [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])]
    } else {
        vec![
            (
                "front (looking along -x: y right, z up)",
                [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            ),
            ("oblique (azimuth 30°, elevation 25°)", oblique(30.0, 25.0)),
        ]
    };
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    // Projected coordinates of every key point in every view.
    let projected: Vec<Vec<(f64, f64)>> = views
        .iter()
        .map(|(_, [r, u])| pos.iter().map(|p| (dot(p, r), dot(p, u))).collect())
        .collect();
    let bounds: Vec<[f64; 4]> = projected
        .iter()
        .map(|pts| {
            pts.iter().fold(
                [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ],
                |b, &(x, y)| [b[0].min(x), b[1].max(x), b[2].min(y), b[3].max(y)],
            )
        })
        .collect();
    let panel = 440.0;
    let margin = 30.0;
    // One scale for all views, fitted to the largest extent.
    let extent = bounds
        .iter()
        .map(|b| (b[1] - b[0]).max(b[3] - b[2]))
        .fold(0.0f64, f64::max)
        .max(1e-6);
    let scale = (panel - 2.0 * margin) / extent;
    let legend_w = 480.0;
    let header = 50.0;
    let chains = &topo.chains;
    let legend_h = 30.0 + 18.0 * (chains.len() as f64 + 7.0);
    let width = panel * views.len() as f64 + legend_w;
    let height = (panel + header).max(legend_h + header);
    let deg = topo.degrees();

    let mut chain_of_bond = vec![0usize; topo.bonds.len()];
    for (ci, c) in chains.iter().enumerate() {
        for &b in &c.bonds {
            chain_of_bond[b] = ci;
        }
    }

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="12" y="22" font-size="16" font-weight="bold">{}</text>"#,
        esc(title)
    );
    let _ = writeln!(
        s,
        r#"<text x="12" y="40" font-size="12">{} key points, {} bonds, {} chains, {} dof — S_B at the reference configuration</text>"#,
        topo.key_points.len(),
        topo.bonds.len(),
        chains.len(),
        robot.dof()
    );
    for (vi, (name, _)) in views.iter().enumerate() {
        let ox = vi as f64 * panel;
        let b = bounds[vi];
        let (cu, cv) = ((b[0] + b[1]) / 2.0, (b[2] + b[3]) / 2.0);
        let pts = &projected[vi];
        let map = |i: usize| -> (f64, f64) {
            (
                ox + panel / 2.0 + (pts[i].0 - cu) * scale,
                header + panel / 2.0 - (pts[i].1 - cv) * scale,
            )
        };
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{header}" width="{:.1}" height="{:.1}" fill="none" stroke="#ccc"/>"##,
            ox + 4.0,
            panel - 8.0,
            panel - 8.0
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="12" fill="#555">{}</text>"##,
            ox + 10.0,
            header + 16.0,
            esc(name)
        );
        for (bi, b) in topo.bonds.iter().enumerate() {
            let (x1, y1) = map(b.a);
            let (x2, y2) = map(b.b);
            let dash = match b.kind {
                BondKind::Rigid => "",
                BondKind::Sliding => r#" stroke-dasharray="4 3""#,
                BondKind::Grasp => r#" stroke-dasharray="8 4""#,
            };
            let _ = writeln!(
                s,
                r#"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="{}" stroke-width="3" stroke-linecap="round"{dash}/>"#,
                chain_colour(chain_of_bond[bi])
            );
        }
        for (i, &d) in deg.iter().enumerate() {
            let (x, y) = map(i);
            if i == topo.root {
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{:.1}" width="10" height="10" fill="black"/>"#,
                    x - 5.0,
                    y - 5.0
                );
            } else if d >= 3 {
                let _ = writeln!(s, r#"<circle cx="{x:.1}" cy="{y:.1}" r="5" fill="black"/>"#);
            } else if d <= 1 {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{x:.1}" cy="{y:.1}" r="4.5" fill="white" stroke="black" stroke-width="1.5"/>"#
                );
            } else if topo.key_points[i].kind == KeyPointKind::Extra {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{x:.1}" cy="{y:.1}" r="2" fill="#aaa"/>"##
                );
            } else {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{x:.1}" cy="{y:.1}" r="3" fill="#333"/>"##
                );
            }
            if i == topo.root || d != 2 {
                let _ = writeln!(
                    s,
                    r##"<text x="{:.1}" y="{:.1}" font-size="9" fill="#222">{}</text>"##,
                    x + 6.0,
                    y - 6.0,
                    esc(&topo.key_points[i].name)
                );
            }
        }
    }
    // Legend.
    let lx = panel * views.len() as f64 + 10.0;
    let mut ly = header + 16.0;
    let _ = writeln!(
        s,
        r#"<text x="{lx:.1}" y="{ly:.1}" font-size="13" font-weight="bold">chains</text>"#
    );
    for (ci, c) in chains.iter().enumerate() {
        ly += 18.0;
        let first = &topo.key_points[c.key_points[0]].name;
        let last = &topo.key_points[*c.key_points.last().unwrap_or(&c.key_points[0])].name;
        let shape = if c.closed { "closed" } else { "open" };
        let _ = writeln!(
            s,
            r#"<line x1="{lx:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="4"/>"#,
            ly - 4.0,
            lx + 22.0,
            ly - 4.0,
            chain_colour(ci)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{ly:.1}" font-size="11">{ci}: {} → {} ({} pts, {shape})</text>"#,
            lx + 28.0,
            esc(first),
            esc(last),
            c.key_points.len()
        );
    }
    ly += 26.0;
    let items: [(&str, &str); 5] = [
        (
            r#"<rect x="X" y="Y" width="10" height="10" fill="black"/>"#,
            "root (base)",
        ),
        (
            r#"<circle cx="X" cy="Y" r="5" fill="black"/>"#,
            "junction (degree ≥ 3)",
        ),
        (
            r#"<circle cx="X" cy="Y" r="4.5" fill="white" stroke="black" stroke-width="1.5"/>"#,
            "leaf (chain tip)",
        ),
        (
            r##"<circle cx="X" cy="Y" r="3" fill="#333"/>"##,
            "joint key point",
        ),
        (
            r##"<circle cx="X" cy="Y" r="2" fill="#aaa"/>"##,
            "extra key point (bond spacing)",
        ),
    ];
    for (shape, label) in items {
        let is_rect = shape.starts_with("<rect");
        let (x, y) = if is_rect {
            (lx + 6.0, ly - 9.0)
        } else {
            (lx + 11.0, ly - 4.0)
        };
        let _ = writeln!(
            s,
            "{}",
            shape
                .replace("\"X\"", &format!("\"{x:.1}\""))
                .replace("\"Y\"", &format!("\"{y:.1}\""))
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{ly:.1}" font-size="11">{label}</text>"#,
            lx + 28.0
        );
        ly += 18.0;
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{ly:.1}" font-size="11" fill="#555">dashed: sliding (prismatic) or grasp bond</text>"##,
        lx
    );
    s.push_str("</svg>\n");
    Ok(s)
}

/// Right and up screen vectors of an orthographic camera looking at the origin from azimuth
/// `az` (degrees, from +x towards +y) and elevation `el` (degrees above the xy plane).
fn oblique(az: f64, el: f64) -> [[f64; 3]; 2] {
    let (az, el) = (az.to_radians(), el.to_radians());
    let d = [az.cos() * el.cos(), az.sin() * el.cos(), el.sin()];
    // forward f = -d; right = f x z (normalised); up = right x f.
    let f = [-d[0], -d[1], -d[2]];
    let r = [f[1], -f[0], 0.0];
    let n = (r[0] * r[0] + r[1] * r[1]).sqrt();
    let r = [r[0] / n, r[1] / n, 0.0];
    let u = [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0],
    ];
    [r, u]
}
