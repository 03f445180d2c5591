//! Regions and portals from a marked cell mesh: the paper's Algorithm `algorithm:joint-cover`,
//! the contractibility check behind Lemma `lemma:contract_config`, and the shared boundaries.
//!
//! Algorithm 1 grows a region from a free cell across shared free faces, taking a neighbour only
//! when its adjacency set equals the region's. Its result is one region per connected component
//! of free cells with equal adjacency sets, which is what [`flood_regions`] computes.
//!
//! Lemma 5 needs every region contractible. A region is an open set: the interiors of its cells
//! and of the faces, edges and vertices whose whole star lies in it. Its Euler characteristic is
//! `χ = C − F + E − V` over those cells `C`, inner faces `F`, inner edges `E` (3D) and inner
//! vertices `V`. In the plane a connected region is contractible exactly when `χ = 1`; in space
//! `χ = 1 − b1 + b2`, so `χ ≠ 1` always means a loop or a void, and `χ = 1` is checked as the
//! necessary condition. A region with `χ ≠ 1` (a band around a pillar standing on the floor, a
//! shell around a floating box) is split by breadth-first distance from a seed cell into a near
//! and a far part, repeatedly, until every part has `χ = 1`.

use std::collections::{BTreeMap, VecDeque};

use crate::mesh::{CellMesh, NONE};
use crate::scene::ObstacleId;

/// A connected set of free cells with one adjacency set, before ordering and labelling.
#[derive(Debug, Clone)]
pub(crate) struct RawRegion {
    pub(crate) set: u32,
    pub(crate) cells: Vec<u32>,
    /// Whether it came from splitting a non-contractible component.
    pub(crate) split: bool,
    /// Whether it is contractible (χ = 1).
    pub(crate) contractible: bool,
}

/// Interned adjacency sets.
#[derive(Debug, Clone, Default)]
pub(crate) struct SetTable {
    pub(crate) sets: Vec<Vec<ObstacleId>>,
    index: BTreeMap<Vec<ObstacleId>, u32>,
}

impl SetTable {
    pub(crate) fn intern(&mut self, set: Vec<ObstacleId>) -> u32 {
        if let Some(&i) = self.index.get(&set) {
            return i;
        }
        let i = self.sets.len() as u32;
        self.sets.push(set.clone());
        self.index.insert(set, i);
        i
    }
}

/// The adjacency set id of every free cell (`NONE` for obstacle cells).
pub(crate) fn cell_sets(mesh: &CellMesh, table: &mut SetTable) -> Vec<u32> {
    (0..mesh.cells.len() as u32)
        .map(|c| {
            if mesh.is_free(c) {
                table.intern(mesh.adjacency_set(c))
            } else {
                NONE
            }
        })
        .collect()
}

/// Algorithm `algorithm:joint-cover`: connected components of free cells across shared faces,
/// joining a neighbour only when its adjacency set is the same. Components are split until
/// contractible (see the module documentation).
pub(crate) fn flood_regions(mesh: &CellMesh, set_of: &[u32]) -> Vec<RawRegion> {
    let n = mesh.cells.len();
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    let mut queue = VecDeque::new();
    for start in 0..n as u32 {
        if seen[start as usize] || set_of[start as usize] == NONE {
            continue;
        }
        let set = set_of[start as usize];
        let mut cells = Vec::new();
        seen[start as usize] = true;
        queue.push_back(start);
        while let Some(c) = queue.pop_front() {
            cells.push(c);
            for &nb in &mesh.neighbors[c as usize][..mesh.arity()] {
                if nb != NONE && !seen[nb as usize] && set_of[nb as usize] == set {
                    seen[nb as usize] = true;
                    queue.push_back(nb);
                }
            }
        }
        cells.sort_unstable();
        let chi = euler_characteristic(mesh, &cells);
        if chi == 1 {
            out.push(RawRegion {
                set,
                cells,
                split: false,
                contractible: true,
            });
        } else {
            out.extend(split_until_contractible(mesh, set, cells));
        }
    }
    out
}

/// Euler characteristic of the open region made of `cells` (sorted).
pub(crate) fn euler_characteristic(mesh: &CellMesh, cells: &[u32]) -> i64 {
    let inside = |c: u32| c != NONE && cells.binary_search(&c).is_ok();
    let arity = mesh.arity();
    let mut inner_faces = 0i64;
    for &c in cells {
        for &nb in &mesh.neighbors[c as usize][..arity] {
            if nb != NONE && nb > c && inside(nb) {
                inner_faces += 1;
            }
        }
    }
    let mut chi = cells.len() as i64 - inner_faces;
    // Inner vertices: every cell around them is in the region. In 2D and 3D all vertices lie on
    // obstacle or wall boundaries except clip points of a walls-"none" scene, so they are rare;
    // count them through their stars all the same.
    let mut vertex_cells: BTreeMap<u32, u32> = BTreeMap::new();
    for &c in cells {
        for &v in mesh.vertices(c) {
            *vertex_cells.entry(v).or_insert(0) += 1;
        }
    }
    if mesh.dim == 3 {
        // Inner edges: the cells around the edge form a closed cycle inside the region.
        let mut edge_cells: BTreeMap<(u32, u32), u32> = BTreeMap::new();
        for &c in cells {
            let v = mesh.vertices(c);
            for i in 0..4 {
                for j in i + 1..4 {
                    let e = (v[i].min(v[j]), v[i].max(v[j]));
                    *edge_cells.entry(e).or_insert(0) += 1;
                }
            }
        }
        for (&(a, b), &count) in &edge_cells {
            if count >= 3 && edge_is_inner(mesh, cells, a, b) {
                chi += 1;
            }
        }
        for (&v, &count) in &vertex_cells {
            if count >= 4 && vertex_is_inner(mesh, cells, v) {
                chi -= 1;
            }
        }
    } else {
        for (&v, &count) in &vertex_cells {
            if count >= 3 && vertex_is_inner(mesh, cells, v) {
                chi += 1;
            }
        }
    }
    chi
}

/// Whether every cell around edge `(a, b)` belongs to `cells` (the edge is not on the hull).
fn edge_is_inner(mesh: &CellMesh, cells: &[u32], a: u32, b: u32) -> bool {
    let Some(&start) = cells
        .iter()
        .find(|&&c| mesh.vertices(c).contains(&a) && mesh.vertices(c).contains(&b))
    else {
        return false;
    };
    let mut current = start;
    let mut previous = NONE;
    for _ in 0..cells.len() + 1 {
        // Step to the neighbour across one of the two faces containing the edge.
        let v = mesh.vertices(current);
        let mut next = NONE;
        for k in 0..4 {
            // The faces containing the edge are those opposite the other two vertices.
            if v[k] != a && v[k] != b {
                let nb = mesh.neighbors[current as usize][k];
                if nb == NONE {
                    return false;
                }
                if nb != previous {
                    next = nb;
                    break;
                }
            }
        }
        if next == NONE || cells.binary_search(&next).is_err() {
            return false;
        }
        if next == start {
            return true;
        }
        previous = current;
        current = next;
    }
    false
}

/// Whether every cell around vertex `v` belongs to `cells`.
fn vertex_is_inner(mesh: &CellMesh, cells: &[u32], v: u32) -> bool {
    let Some(&start) = cells.iter().find(|&&c| mesh.vertices(c).contains(&v)) else {
        return false;
    };
    let mut seen = vec![start];
    let mut stack = vec![start];
    while let Some(c) = stack.pop() {
        let vs = mesh.vertices(c);
        for (k, &nb) in mesh.neighbors[c as usize][..mesh.arity()].iter().enumerate() {
            if vs[k] == v {
                continue; // the face opposite v does not contain it
            }
            if nb == NONE || cells.binary_search(&nb).is_err() {
                return false;
            }
            if !seen.contains(&nb) {
                seen.push(nb);
                stack.push(nb);
            }
        }
    }
    true
}

/// Splits a connected, non-contractible set of cells into contractible parts.
fn split_until_contractible(mesh: &CellMesh, set: u32, cells: Vec<u32>) -> Vec<RawRegion> {
    let mut done = Vec::new();
    let mut todo = vec![cells];
    // Each split at least halves a part's diameter in the dual graph; bound the work anyway.
    let mut budget = 64usize;
    while let Some(part) = todo.pop() {
        let chi = euler_characteristic(mesh, &part);
        if chi == 1 || part.len() < 2 || budget == 0 {
            done.push(RawRegion {
                set,
                contractible: chi == 1,
                cells: part,
                split: true,
            });
            continue;
        }
        budget -= 1;
        let (near, far) = bisect(mesh, &part);
        for half in [near, far] {
            todo.extend(components(mesh, half));
        }
    }
    done
}

/// Breadth-first distances from the part's first cell; cells closer than half the largest
/// distance form the near part.
fn bisect(mesh: &CellMesh, part: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let index = |c: u32| part.binary_search(&c).ok();
    let mut dist = vec![u32::MAX; part.len()];
    let mut queue = VecDeque::new();
    dist[0] = 0;
    queue.push_back(0usize);
    let mut max = 0;
    while let Some(i) = queue.pop_front() {
        let c = part[i];
        for &nb in &mesh.neighbors[c as usize][..mesh.arity()] {
            if let Some(j) = index(nb)
                && dist[j] == u32::MAX
            {
                dist[j] = dist[i] + 1;
                max = max.max(dist[j]);
                queue.push_back(j);
            }
        }
    }
    let cut = max.div_ceil(2).max(1);
    let mut near = Vec::new();
    let mut far = Vec::new();
    for (i, &c) in part.iter().enumerate() {
        if dist[i] < cut {
            near.push(c);
        } else {
            far.push(c);
        }
    }
    (near, far)
}

/// Connected components (across shared faces) of a sorted cell set.
fn components(mesh: &CellMesh, cells: Vec<u32>) -> Vec<Vec<u32>> {
    let mut seen = vec![false; cells.len()];
    let mut out = Vec::new();
    for s in 0..cells.len() {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        let mut comp = vec![cells[s]];
        let mut stack = vec![cells[s]];
        while let Some(c) = stack.pop() {
            for &nb in &mesh.neighbors[c as usize][..mesh.arity()] {
                if let Ok(j) = cells.binary_search(&nb)
                    && !seen[j]
                {
                    seen[j] = true;
                    comp.push(nb);
                    stack.push(nb);
                }
            }
        }
        comp.sort_unstable();
        out.push(comp);
    }
    out
}
