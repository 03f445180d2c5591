//! Turning the file's shapes into the uniform forms: counter-clockwise polygons in 2D, closed
//! outward triangle meshes in 3D.

use std::collections::BTreeMap;

use super::mesh3::P3;
use super::poly2::{self, P2};

/// The counter-clockwise rectangle `[lo, hi]`.
pub fn rectangle(lo: &P2, hi: &P2) -> Vec<P2> {
    vec![
        [lo[0], lo[1]],
        [hi[0], lo[1]],
        [hi[0], hi[1]],
        [lo[0], hi[1]],
    ]
}

/// The counter-clockwise form of a simple polygon (reversed if it was clockwise).
pub fn counter_clockwise(mut poly: Vec<P2>) -> Vec<P2> {
    if poly2::orientation(&poly) < 0 {
        poly.reverse();
    }
    poly
}

/// The outward triangle mesh of a vertical prism over a simple counter-clockwise polygon,
/// from `z0` to `z1` (`z0 < z1`). Caps are ear-clipped; `None` if that fails.
pub fn prism_mesh(poly: &[P2], z0: f64, z1: f64) -> Option<(Vec<P3>, Vec<[u32; 3]>)> {
    let n = poly.len() as u32;
    let cap = poly2::ear_clip(poly)?;
    let mut verts: Vec<P3> = poly.iter().map(|p| [p[0], p[1], z0]).collect();
    verts.extend(poly.iter().map(|p| [p[0], p[1], z1]));
    let mut tris = Vec::with_capacity(4 * poly.len());
    for t in &cap {
        tris.push([t[0], t[2], t[1]]);
    }
    for t in &cap {
        tris.push([t[0] + n, t[1] + n, t[2] + n]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        tris.push([i, j, j + n]);
        tris.push([i, j + n, i + n]);
    }
    Some((verts, tris))
}

/// The outward 12-triangle mesh of the box `[lo, hi]`.
pub fn box_mesh(lo: &P3, hi: &P3) -> (Vec<P3>, Vec<[u32; 3]>) {
    let base = rectangle(&[lo[0], lo[1]], &[hi[0], hi[1]]);
    let n = 4u32;
    let mut verts: Vec<P3> = base.iter().map(|p| [p[0], p[1], lo[2]]).collect();
    verts.extend(base.iter().map(|p| [p[0], p[1], hi[2]]));
    let mut tris = vec![[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7]];
    for i in 0..n {
        let j = (i + 1) % n;
        tris.push([i, j, j + n]);
        tris.push([i, j + n, i + n]);
    }
    (verts, tris)
}

/// Makes vertices with equal coordinates (as mesh files repeat them per face) one: every index
/// is replaced by the first index with the same position. The vertex list is unchanged, so
/// messages can use the file's numbering. Indices must be in range.
pub fn merge_vertices(verts: &[P3], tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let key = |p: &P3| p.map(|x| if x == 0.0 { 0u64 } else { x.to_bits() });
    let mut first: BTreeMap<[u64; 3], u32> = BTreeMap::new();
    let canon: Vec<u32> = verts
        .iter()
        .enumerate()
        .map(|(i, p)| *first.entry(key(p)).or_insert(i as u32))
        .collect();
    tris.iter().map(|t| t.map(|i| canon[i as usize])).collect()
}

/// Drops vertices no triangle uses and renumbers the triangles, keeping the order.
pub fn compact(verts: &[P3], tris: &[[u32; 3]]) -> (Vec<P3>, Vec<[u32; 3]>) {
    let mut remap = vec![u32::MAX; verts.len()];
    for t in tris {
        for &i in t {
            remap[i as usize] = 0;
        }
    }
    let mut out = Vec::new();
    for (i, r) in remap.iter_mut().enumerate() {
        if *r == 0 {
            *r = out.len() as u32;
            out.push(verts[i]);
        }
    }
    let tris = tris.iter().map(|t| t.map(|i| remap[i as usize])).collect();
    (out, tris)
}
