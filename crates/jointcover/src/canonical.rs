//! A numbering of a 2D cell mesh that depends on its geometry only.
//!
//! A triangulation's vertex and triangle numbers come from how it was built (insertion order,
//! slot reuse after edits). The joint cover's regions are mostly defined geometrically, but a
//! few steps (breadth-first bisection of non-contractible regions, tie-breaks) visit cells in
//! index order. Renumbering points lexicographically by coordinates and triangles by their
//! sorted vertex numbers makes the whole cover a function of the triangle set, so an updated
//! triangulation and a rebuilt one give the same cover.

use rayon::slice::ParallelSliceMut;

use crate::mesh::{CellMesh, NONE};

/// A key whose unsigned order is `f64::total_cmp`'s order.
fn total_order_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | (1 << 63) }
}

/// `mesh` (2D) with points in lexicographic order of their coordinates, each triangle's
/// vertices rotated to start at its smallest (orientation kept), and triangles in
/// lexicographic order of their vertex lists.
pub(crate) fn canonical_planar(mesh: CellMesh) -> CellMesh {
    let n = mesh.points.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.par_sort_unstable_by_key(|&a| {
        let p = &mesh.points[a as usize];
        (total_order_key(p[0]), total_order_key(p[1]))
    });
    let mut rank = vec![0u32; n];
    for (r, &i) in order.iter().enumerate() {
        rank[i as usize] = r as u32;
    }
    let rotated: Vec<([u32; 3], [u32; 3])> = mesh
        .cells
        .iter()
        .zip(&mesh.neighbors)
        .map(|(c, nb)| {
            let v = [c[0], c[1], c[2]].map(|x| rank[x as usize]);
            let s = (0..3).min_by_key(|&k| v[k]).unwrap_or(0);
            (
                [v[s], v[(s + 1) % 3], v[(s + 2) % 3]],
                [nb[s], nb[(s + 1) % 3], nb[(s + 2) % 3]],
            )
        })
        .collect();
    let mut cell_order: Vec<u32> = (0..rotated.len() as u32).collect();
    cell_order.par_sort_unstable_by_key(|&c| {
        let v = rotated[c as usize].0;
        (u128::from(v[0]) << 64) | (u128::from(v[1]) << 32) | u128::from(v[2])
    });
    let mut cell_rank = vec![NONE; rotated.len()];
    for (r, &c) in cell_order.iter().enumerate() {
        cell_rank[c as usize] = r as u32;
    }
    let mut cells = Vec::with_capacity(rotated.len());
    let mut neighbors = Vec::with_capacity(rotated.len());
    let mut kind = Vec::with_capacity(rotated.len());
    for &c in &cell_order {
        let (v, nb) = rotated[c as usize];
        cells.push([v[0], v[1], v[2], NONE]);
        let nb = nb.map(|u| {
            if u == NONE {
                NONE
            } else {
                cell_rank[u as usize]
            }
        });
        neighbors.push([nb[0], nb[1], nb[2], NONE]);
        kind.push(mesh.kind[c as usize]);
    }
    let owners: Vec<&[crate::scene::ObstacleId]> = order.iter().map(|&i| mesh.owners(i)).collect();
    let (owner_start, owner_ids) = CellMesh::pack_owners(&owners);
    CellMesh {
        dim: 2,
        points: order.iter().map(|&i| mesh.points[i as usize]).collect(),
        cells,
        neighbors,
        kind,
        owner_start,
        owner_ids,
    }
}
