//! The straightforward walks over [`CellMesh`](crate::mesh::CellMesh)'s arrays: what
//! [`JointCover::locate`] and [`JointCover::trace_into`] use until the walk index
//! (`crate::walk_index`) is worth building, and what the tests compare the indexed walks against.
//!
//! They make exactly the decisions of the indexed walks: the same exact orientation signs, the
//! same floating-point crossing parameters in the same face order, the same pseudo-random face
//! order in [`locate_cell`]. A walk here costs a few cache misses per step (the cell arrays are
//! in construction order), but needs nothing built first, which is what a cover just built or
//! just edited by an incremental update wants for its first few walks.

use finer_triangulate::predicates::{orient2d, orient3d};

use crate::cover::{JointCover, PortalId, RegionId};
use crate::graph::Crossing;
use crate::mesh::{CellKind, NONE};
use crate::walk::WalkStep;
use crate::walk_index::face_crossing;

/// Exact orientation of `p` against the face of cell `c` opposite corner `k`: negative when
/// `p` is strictly beyond it.
fn side_of_face(cover: &JointCover, c: u32, k: usize, p: &[f64; 3]) -> f64 {
    let v = cover.mesh.vertices(c);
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

/// The cell a remembering stochastic walk from cell `hint` (cell 0 if out of range) to `q`
/// ends in, and the number of cells it visited.
pub(crate) fn locate_cell(cover: &JointCover, q: &[f64; 3], hint: u32) -> (u32, usize) {
    let n = cover.mesh.cells.len() as u32;
    let arity = cover.mesh.arity();
    let mut c = if hint < n { hint } else { 0 };
    let mut came_from = NONE;
    let mut rng = (q[0].to_bits() ^ q[1].to_bits().rotate_left(21) ^ q[2].to_bits()) as u32 | 1;
    // The walk terminates with probability one; the bound only guards a broken mesh.
    for steps in 1..4 * n as usize + 16 {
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
            if side_of_face(cover, c, k, q) < 0.0 {
                came_from = c;
                c = nb;
                moved = true;
                break;
            }
        }
        if !moved {
            return (c, steps);
        }
    }
    (c, 4 * n as usize + 16)
}

/// Where the segment `p + t dir` meets the face of cell `c` opposite corner `k`
/// ([`face_crossing`] of its points).
fn crossing_parameter(cover: &JointCover, c: u32, k: usize, p: &[f64; 3], dir: &[f64; 3]) -> f64 {
    let (f, n) = cover.mesh.face_array(c, k);
    let pt = |i: usize| &cover.mesh.points[f[if i < n { i } else { 0 }] as usize];
    face_crossing(cover.mesh.dim, [pt(0), pt(1), pt(2)], p, dir)
}

/// The walk of [`JointCover::trace_into`] from `p` to `q` (both inside the box) over the cell
/// arrays: appends to `out`, returns the end cell and the number of cells visited.
pub(crate) fn trace_into(
    cover: &JointCover,
    p: &[f64; 3],
    q: &[f64; 3],
    hint: u32,
    out: &mut Vec<WalkStep>,
) -> (u32, usize) {
    let (mut c, _) = locate_cell(cover, p, hint);
    cover.push_cell(c, out);
    let arity = cover.mesh.arity();
    let dir = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
    let mut steps = 1usize;
    let limit = 4 * cover.mesh.cells.len() + 16;
    let mut t_here = 0.0f64;
    let mut previous = NONE;
    loop {
        // Faces with q strictly beyond them; leave through the one the segment meets first.
        // The face just entered by is tried only if no other face qualifies (a degenerate walk
        // along a face plane).
        let mut best: Option<(f64, usize)> = None;
        for pass in 0..2 {
            for k in 0..arity {
                let nb = cover.mesh.neighbors[c as usize][k];
                if nb == NONE || (nb == previous) != (pass == 1) {
                    continue;
                }
                if side_of_face(cover, c, k, q) >= 0.0 {
                    continue;
                }
                let t = crossing_parameter(cover, c, k, p, &dir).max(t_here);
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
        steps += 1;
        if steps > limit {
            break;
        }
    }
    (c, steps)
}
