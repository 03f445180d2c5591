//! The straightforward walks over [`CellMesh`]'s arrays, as `locate` and `trace_into` were
//! written before the walk index: the reference the differential tests (and the `walkprof`
//! example) compare the library's walks against. Points must be inside the box.
#![allow(dead_code)]

use finer_jointcover::mesh::{CellKind, NONE};
use finer_jointcover::{Crossing, JointCover, PortalId, RegionId, WalkStep};
use finer_triangulate::predicates::{orient2d, orient3d};

fn point3(c: &JointCover, p: &[f64]) -> [f64; 3] {
    [p[0], p[1], if c.dim() == 3 { p[2] } else { 0.0 }]
}

fn side_of_face(cover: &JointCover, c: u32, k: usize, p: &[f64; 3]) -> f64 {
    let v = &cover.mesh.cells[c as usize];
    let pt = |i: usize| &cover.mesh.points[v[i] as usize];
    if cover.mesh.dim == 2 {
        let a = pt((k + 1) % 3);
        let b = pt((k + 2) % 3);
        orient2d(&[a[0], a[1]], &[b[0], b[1]], &[p[0], p[1]])
    } else {
        let mut q = [pt(0), pt(1), pt(2), pt(3)];
        q[k] = p;
        orient3d(q[0], q[1], q[2], q[3])
    }
}

/// The cell a remembering stochastic walk from `hint` ends in.
pub fn locate_cell(cover: &JointCover, p: &[f64], hint: u32) -> u32 {
    let q = point3(cover, p);
    let n = cover.mesh.cells.len() as u32;
    let arity = cover.mesh.arity();
    let mut c = if hint < n { hint } else { 0 };
    let mut came_from = NONE;
    let mut rng = (q[0].to_bits() ^ q[1].to_bits().rotate_left(21) ^ q[2].to_bits()) as u32 | 1;
    for _ in 0..4 * n as usize + 16 {
        rng ^= rng << 13;
        rng ^= rng >> 17;
        rng ^= rng << 5;
        let start = rng as usize % arity;
        let mut moved = false;
        for i in 0..arity {
            let k = (start + i) % arity;
            let nb = cover.mesh.neighbors[c as usize][k];
            if nb == NONE || nb == came_from {
                continue;
            }
            if side_of_face(cover, c, k, &q) < 0.0 {
                came_from = c;
                c = nb;
                moved = true;
                break;
            }
        }
        if !moved {
            return c;
        }
    }
    c
}

fn crossing_parameter(cover: &JointCover, c: u32, k: usize, p: &[f64; 3], dir: &[f64; 3]) -> f64 {
    let (f, n) = cover.mesh.face_array(c, k);
    let a = cover.mesh.points[f[0] as usize];
    let b = cover.mesh.points[f[1] as usize];
    let normal = if n == 2 {
        [-(b[1] - a[1]), b[0] - a[0], 0.0]
    } else {
        let cpt = cover.mesh.points[f[2] as usize];
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [cpt[0] - a[0], cpt[1] - a[1], cpt[2] - a[2]];
        [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ]
    };
    let denom = normal[0] * dir[0] + normal[1] * dir[1] + normal[2] * dir[2];
    let num = normal[0] * (a[0] - p[0]) + normal[1] * (a[1] - p[1]) + normal[2] * (a[2] - p[2]);
    if denom == 0.0 {
        f64::INFINITY
    } else {
        let t = num / denom;
        if t.is_finite() { t } else { f64::INFINITY }
    }
}

fn push_cell(cover: &JointCover, c: u32, out: &mut Vec<WalkStep>) {
    let step = match cover.mesh.kind[c as usize] {
        CellKind::Free => WalkStep::Region(RegionId(cover.region_of[c as usize])),
        CellKind::Obstacle(o) => WalkStep::Obstacle(o),
    };
    if out.last() != Some(&step) {
        out.push(step);
    }
}

/// The walk of `trace_into`: appends to `out`, returns (end cell, steps), optionally recording
/// every cell visited in `cells`.
pub fn trace_into(
    cover: &JointCover,
    p: &[f64],
    q: &[f64],
    hint: u32,
    out: &mut Vec<WalkStep>,
    mut cells: Option<&mut Vec<u32>>,
) -> (u32, usize) {
    let mut c = locate_cell(cover, p, hint);
    let p = point3(cover, p);
    let q = point3(cover, q);
    push_cell(cover, c, out);
    if let Some(v) = cells.as_deref_mut() {
        v.push(c);
    }
    let arity = cover.mesh.arity();
    let dir = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    let mut steps = 1usize;
    let limit = 4 * cover.mesh.cells.len() + 16;
    let mut t_here = 0.0f64;
    let mut previous = NONE;
    loop {
        let mut best: Option<(f64, usize)> = None;
        for pass in 0..2 {
            for k in 0..arity {
                let nb = cover.mesh.neighbors[c as usize][k];
                if nb == NONE || (nb == previous) != (pass == 1) {
                    continue;
                }
                if side_of_face(cover, c, k, &q) >= 0.0 {
                    continue;
                }
                let t = crossing_parameter(cover, c, k, &p, &dir).max(t_here);
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, k));
                }
            }
            if best.is_some() || previous == NONE {
                break;
            }
        }
        let Some((t, k)) = best else {
            break;
        };
        t_here = t;
        let nb = cover.mesh.neighbors[c as usize][k];
        let (rc, rn) = (cover.region_of[c as usize], cover.region_of[nb as usize]);
        if rc != NONE && rn != NONE && rc != rn {
            let portal = cover.face_portal[c as usize][k];
            if portal != NONE {
                out.push(WalkStep::Portal(Crossing {
                    portal: PortalId(portal),
                    forward: cover.portals[portal as usize].regions[0] == RegionId(rc),
                }));
            }
            out.push(WalkStep::Region(RegionId(rn)));
        } else if rn != NONE && rc != rn {
            out.push(WalkStep::Region(RegionId(rn)));
        } else if let CellKind::Obstacle(o) = cover.mesh.kind[nb as usize]
            && cover.mesh.kind[c as usize] != CellKind::Obstacle(o)
        {
            out.push(WalkStep::Obstacle(o));
        }
        previous = c;
        c = nb;
        if let Some(v) = cells.as_deref_mut() {
            v.push(c);
        }
        steps += 1;
        if steps > limit {
            break;
        }
    }
    (c, steps)
}
