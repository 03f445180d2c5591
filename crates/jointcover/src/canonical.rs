//! A numbering of a cell mesh that depends on its geometry only.
//!
//! A triangulation's vertex and triangle numbers come from how it was built (insertion order,
//! slot reuse after edits). The joint cover's regions are mostly defined geometrically, but a
//! few steps (breadth-first bisection of non-contractible regions, tie-breaks) visit cells in
//! index order. Renumbering points lexicographically by coordinates and triangles by their
//! sorted vertex numbers makes the whole cover a function of the triangle set, so an updated
//! triangulation and a rebuilt one give the same cover.

use rayon::prelude::*;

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
    canonical_planar_with_orders(mesh).0
}

/// [`canonical_planar`], with the old index of every new point and of every new cell.
pub(crate) fn canonical_planar_with_orders(mesh: CellMesh) -> (CellMesh, Vec<u32>, Vec<u32>) {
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
    let canonical = CellMesh {
        dim: 2,
        points: order.iter().map(|&i| mesh.points[i as usize]).collect(),
        cells,
        neighbors,
        kind,
        owner_start,
        owner_ids,
    };
    (canonical, order, cell_order)
}

/// The even permutations of a tetrahedron's vertices that put its vertex `s` first, for each
/// `s`: the rotations of the other three (even, so the orientation is kept).
const EVEN_FROM: [[[usize; 4]; 3]; 4] = [
    [[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2]],
    [[1, 0, 3, 2], [1, 2, 0, 3], [1, 3, 2, 0]],
    [[2, 0, 1, 3], [2, 1, 3, 0], [2, 3, 0, 1]],
    [[3, 0, 2, 1], [3, 1, 0, 2], [3, 2, 1, 0]],
];

/// The even permutation of a tetrahedron's vertices (orientation kept) that lists them
/// smallest first by `v`, as [`canonical_spatial`] orders them.
pub(crate) fn smallest_even_permutation<K: Ord + Copy>(v: [K; 4]) -> [usize; 4] {
    let s = (0..4).min_by_key(|&k| v[k]).unwrap_or(0);
    EVEN_FROM[s]
        .iter()
        .min_by_key(|p| p.map(|k| v[k]))
        .copied()
        .unwrap_or([0, 1, 2, 3])
}

/// `mesh` (3D) with points in lexicographic order of their coordinates (points no cell uses
/// dropped), each tetrahedron's vertices permuted evenly (orientation kept) to the smallest
/// list, and tetrahedra in lexicographic order of their vertex lists: the 3D form of
/// [`canonical_planar`], so the cover is a function of the tetrahedron set.
/// Also returns the old index of every new point and of every new cell.
pub(crate) fn canonical_spatial(mesh: CellMesh) -> (CellMesh, Vec<u32>, Vec<u32>) {
    let n = mesh.points.len();
    let mut used = vec![false; n];
    for c in &mesh.cells {
        for &v in c {
            used[v as usize] = true;
        }
    }
    // Sorted as (key, index) records: contiguous, no lookups inside the comparisons.
    let mut keyed: Vec<((u64, u64, u64), u32)> = (0..n as u32)
        .filter(|&i| used[i as usize])
        .map(|i| (point_key3(&mesh.points[i as usize]), i))
        .collect();
    keyed.par_sort_unstable();
    let order: Vec<u32> = keyed.into_iter().map(|(_, i)| i).collect();
    let mut rank = vec![NONE; n];
    for (r, &i) in order.iter().enumerate() {
        rank[i as usize] = r as u32;
    }
    let permuted: Vec<([u32; 4], [u32; 4])> = mesh
        .cells
        .par_iter()
        .zip(&mesh.neighbors)
        .map(|(c, nb)| {
            let v = c.map(|x| rank[x as usize]);
            let best = smallest_even_permutation(v);
            (best.map(|k| v[k]), best.map(|k| nb[k]))
        })
        .collect();
    // Cells by first vertex (a counting sort: each point is the first of a few cells), then
    // each bucket by the other three.
    let mut start = vec![0u32; order.len() + 1];
    for (v, _) in &permuted {
        start[v[0] as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut cell_order = vec![0u32; permuted.len()];
    let mut next = start.clone();
    for (c, (v, _)) in permuted.iter().enumerate() {
        let slot = &mut next[v[0] as usize];
        cell_order[*slot as usize] = c as u32;
        *slot += 1;
    }
    let mut buckets: Vec<&mut [u32]> = Vec::with_capacity(order.len());
    let mut rest = &mut cell_order[..];
    for w in start.windows(2) {
        let (head, tail) = rest.split_at_mut((w[1] - w[0]) as usize);
        buckets.push(head);
        rest = tail;
    }
    buckets.par_iter_mut().for_each(|b| {
        b.sort_unstable_by_key(|&c| {
            let v = permuted[c as usize].0;
            [v[1], v[2], v[3]]
        })
    });
    let mut cell_rank = vec![NONE; permuted.len()];
    for (r, &c) in cell_order.iter().enumerate() {
        cell_rank[c as usize] = r as u32;
    }
    let (cells, neighbors): (Vec<[u32; 4]>, Vec<[u32; 4]>) = cell_order
        .par_iter()
        .map(|&c| {
            let (v, nb) = permuted[c as usize];
            let nb = nb.map(|u| {
                if u == NONE {
                    NONE
                } else {
                    cell_rank[u as usize]
                }
            });
            (v, nb)
        })
        .unzip();
    let kind = cell_order.iter().map(|&c| mesh.kind[c as usize]).collect();
    let owners: Vec<&[crate::scene::ObstacleId]> = order.iter().map(|&i| mesh.owners(i)).collect();
    let (owner_start, owner_ids) = CellMesh::pack_owners(&owners);
    let canonical = CellMesh {
        dim: 3,
        points: order.iter().map(|&i| mesh.points[i as usize]).collect(),
        cells,
        neighbors,
        kind,
        owner_start,
        owner_ids,
    };
    (canonical, order, cell_order)
}

/// The key [`canonical_planar`] orders points by.
pub(crate) fn point_key(p: &[f64; 3]) -> (u64, u64) {
    (total_order_key(p[0]), total_order_key(p[1]))
}

/// The key [`canonical_spatial`] orders points by.
pub(crate) fn point_key3(p: &[f64; 3]) -> (u64, u64, u64) {
    (
        total_order_key(p[0]),
        total_order_key(p[1]),
        total_order_key(p[2]),
    )
}

/// The order [`canonical_spatial`] gives tetrahedra (vertices already permuted), from the
/// coordinates of their vertices instead of their numbers (see [`cell_coordinate_key`]).
pub(crate) fn tetrahedron_coordinate_key(
    points: &[[f64; 3]],
    v: &[u32; 4],
) -> [(u64, u64, u64); 4] {
    v.map(|k| point_key3(&points[k as usize]))
}

/// The order [`canonical_planar`] gives cells, from the coordinates of their (rotated)
/// vertices instead of their numbers: it holds
/// for a mesh before and after an edit alike, so new cells can be placed among old ones.
pub(crate) fn cell_coordinate_key(points: &[[f64; 3]], v: &[u32]) -> [(u64, u64); 3] {
    [0, 1, 2].map(|k| point_key(&points[v[k] as usize]))
}

/// How positions in an ordered list change when some entries are deleted and others inserted,
/// the order of the rest kept (the canonical numbering after an edit: lexicographic ranks of
/// kept points and cells shift monotonically). Positions below `lo` stay, positions at or
/// above `hi` move by `delta`, positions in between are looked up.
#[derive(Debug, Clone)]
pub(crate) struct Renumbering {
    lo: u32,
    hi: u32,
    table: Vec<u32>,
    delta: i64,
    /// The new position of each inserted entry, in insertion order (ascending).
    pub(crate) inserted_at: Vec<u32>,
    /// The old position each inserted entry goes before.
    before: Vec<u32>,
    old_len: usize,
    new_len: usize,
}

impl Renumbering {
    /// The renumbering of a list of `old_len` entries losing `removed` (ascending old
    /// positions) and gaining entries placed before old positions `before` (one per inserted
    /// entry, non-decreasing; equal values keep the inserted entries' order).
    pub(crate) fn new(old_len: usize, removed: &[u32], before: &[u32]) -> Self {
        let first = removed
            .first()
            .copied()
            .into_iter()
            .chain(before.first().copied());
        let last = removed
            .last()
            .map(|&r| r + 1)
            .into_iter()
            .chain(before.last().copied());
        let lo = first.min().unwrap_or(old_len as u32);
        let hi = last.max().unwrap_or(old_len as u32).max(lo);
        let delta = before.len() as i64 - removed.len() as i64;
        let mut table = Vec::with_capacity((hi - lo) as usize);
        let mut inserted_at = Vec::with_capacity(before.len());
        let (mut r, mut b) = (0, 0);
        let mut next = lo;
        for i in lo..=hi {
            while b < before.len() && before[b] <= i {
                inserted_at.push(next);
                next += 1;
                b += 1;
            }
            if i == hi {
                break;
            }
            if r < removed.len() && removed[r] == i {
                table.push(crate::mesh::NONE);
                r += 1;
            } else {
                table.push(next);
                next += 1;
            }
        }
        Renumbering {
            lo,
            hi,
            table,
            delta,
            inserted_at,
            before: before.to_vec(),
            old_len,
            new_len: (old_len as i64 + delta) as usize,
        }
    }

    /// Whether the list keeps its length (then only [`Self::old_changed`] moves).
    pub(crate) fn keeps_length(&self) -> bool {
        self.delta == 0
    }

    /// The old positions whose entries may move (below them nothing does; past them, when
    /// the counts are equal, nothing does either).
    pub(crate) fn old_changed(&self) -> std::ops::Range<usize> {
        let end = if self.delta == 0 {
            self.hi as usize
        } else {
            self.old_len
        };
        self.lo as usize..end
    }

    /// The new position of old position `i` ([`NONE`](crate::mesh::NONE) for a deleted entry
    /// and for `NONE` itself).
    #[inline]
    pub(crate) fn apply(&self, i: u32) -> u32 {
        if i < self.lo {
            i
        } else if i < self.hi {
            self.table[(i - self.lo) as usize]
        } else if i == crate::mesh::NONE {
            i
        } else {
            (i as i64 + self.delta) as u32
        }
    }

    /// Applies the renumbering to every entry of `ids` (a fast pass: most entries stay).
    pub(crate) fn apply_all(&self, ids: &mut [u32]) {
        let (lo, hi) = (self.lo, self.hi);
        if self.delta == 0 {
            let w = hi - lo;
            for x in ids {
                let o = x.wrapping_sub(lo);
                if o < w {
                    *x = self.table[o as usize];
                }
            }
        } else {
            for x in ids {
                *x = self.apply(*x);
            }
        }
    }

    /// The first new position whose entry may differ from the old entry at that position.
    pub(crate) fn first_changed(&self) -> usize {
        self.lo as usize
    }

    /// One past the last new position whose entry may differ from the old one at it.
    pub(crate) fn end_changed(&self) -> usize {
        if self.delta == 0 {
            self.hi as usize
        } else {
            self.new_len
        }
    }

    /// The list after the edit: `list` without the deleted entries, with `inserted` (in
    /// order) at their places. Works on the window alone (`vacant` fills the slots it empties
    /// meanwhile); the tail moves only if the length changes.
    pub(crate) fn splice<T>(
        &self,
        list: &mut Vec<T>,
        inserted: Vec<T>,
        mut vacant: impl FnMut() -> T,
    ) {
        let (lo, hi) = (self.lo as usize, self.hi as usize);
        let mut out = Vec::with_capacity(hi - lo + inserted.len());
        let mut inserted = inserted.into_iter().zip(&self.before).peekable();
        for i in lo..hi {
            while let Some((x, _)) = inserted.next_if(|&(_, &b)| b as usize <= i) {
                out.push(x);
            }
            let item = std::mem::replace(&mut list[i], vacant());
            if self.table[i - lo] != crate::mesh::NONE {
                out.push(item);
            }
        }
        out.extend(inserted.map(|(x, _)| x));
        if out.len() == hi - lo {
            for (slot, x) in list[lo..hi].iter_mut().zip(out) {
                *slot = x;
            }
        } else {
            list.splice(lo..hi, out);
        }
    }
}

/// The first position in `0..len` whose entry is not less than the probe, by `less(i)`
/// ("entry `i` is less than the probe"), looking only at entries with `live(i)`: the others
/// are being deleted and need not be in order.
pub(crate) fn insertion_point(
    len: usize,
    live: impl Fn(usize) -> bool,
    less: impl Fn(usize) -> bool,
) -> usize {
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        // The nearest live entry at or after mid; if there is none up to hi, the nearest
        // before mid (then everything from it to hi is dead).
        if let Some(p) = (mid..hi).find(|&i| live(i)) {
            if less(p) {
                lo = p + 1;
            } else {
                hi = p;
            }
        } else {
            match (lo..mid).rev().find(|&i| live(i)) {
                Some(p) if !less(p) => hi = p,
                _ => return hi,
            }
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NONE;

    #[test]
    fn renumbering_matches_a_merge() {
        // Old list 0..10 (values = positions); delete 2, 3, 7; insert two before 3 and one at
        // the end.
        let r = Renumbering::new(10, &[2, 3, 7], &[3, 3, 10]);
        let mapped: Vec<u32> = (0..10).map(|i| r.apply(i)).collect();
        assert_eq!(mapped, vec![0, 1, NONE, NONE, 4, 5, 6, NONE, 7, 8]);
        assert_eq!(r.inserted_at, vec![2, 3, 9]);
        let mut list: Vec<i32> = (0..10).collect();
        r.splice(&mut list, vec![-1, -2, -3], || 0);
        assert_eq!(list, vec![0, 1, -1, -2, 4, 5, 6, 8, 9, -3]);
        let mut ids = vec![0, 4, 9, NONE, 8];
        r.apply_all(&mut ids);
        assert_eq!(ids, vec![0, 4, 8, NONE, 7]);
        // Equal counts: positions after the window stay.
        let r = Renumbering::new(10, &[4], &[2]);
        assert_eq!(
            (0..10).map(|i| r.apply(i)).collect::<Vec<_>>(),
            vec![0, 1, 3, 4, NONE, 5, 6, 7, 8, 9]
        );
        assert_eq!(r.end_changed(), 5);
        assert_eq!(r.old_changed(), 2..5);
        let mut list: Vec<i32> = (0..10).collect();
        r.splice(&mut list, vec![-1], || 0);
        assert_eq!(list, vec![0, 1, -1, 2, 3, 5, 6, 7, 8, 9]);
        let r = Renumbering::new(5, &[], &[]);
        assert_eq!(
            (0..5).map(|i| r.apply(i)).collect::<Vec<_>>(),
            vec![0, 1, 2, 3, 4]
        );
        assert!(r.old_changed().is_empty());
    }

    #[test]
    fn applying_to_a_list_is_applying_to_each_entry() {
        // Count grows (two more inserted than removed), shrinks, and stays.
        for (removed, before) in [
            (&[4u32][..], &[2u32, 5, 5][..]),
            (&[1, 2, 6, 7][..], &[3][..]),
            (&[3][..], &[8][..]),
        ] {
            let r = Renumbering::new(12, removed, before);
            let mut ids: Vec<u32> = (0..12).rev().chain([NONE, 0, 11]).collect();
            let each: Vec<u32> = ids.iter().map(|&i| r.apply(i)).collect();
            r.apply_all(&mut ids);
            assert_eq!(ids, each, "{removed:?} {before:?}");
        }
    }

    #[test]
    fn insertion_point_skips_dead_entries() {
        let v = [1, 3, 99, 5, 0, 7];
        let live = |i: usize| v[i] != 99 && v[i] != 0;
        for probe in 0..9 {
            let at = insertion_point(v.len(), live, |i| v[i] < probe);
            for i in (0..v.len()).filter(|&i| live(i)) {
                assert_eq!(v[i] < probe, i < at, "probe {probe}: {at}");
            }
        }
    }
}
