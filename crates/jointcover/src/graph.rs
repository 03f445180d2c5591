//! The two complexes of the paper's Section 3: the region complex `S_W` (regions, portals and
//! the 2-cells that make loops around free edges contractible) and the obstacle adjacency
//! complex `G_A` (the nerve of obstacle adjacency).

use std::collections::BTreeSet;

use crate::cover::{Portal, PortalId, RegionId};
use crate::mesh::{CellMesh, NONE};
use crate::scene::ObstacleId;

/// One crossing of a portal: the portal and whether it goes from its first region to its
/// second (`forward`) or back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Crossing {
    /// The portal crossed.
    pub portal: PortalId,
    /// From `regions[0]` to `regions[1]`.
    pub forward: bool,
}

impl Crossing {
    /// The same portal crossed the other way.
    pub fn inverse(self) -> Crossing {
        Crossing {
            portal: self.portal,
            forward: !self.forward,
        }
    }
}

/// The region complex `S_W`: regions are its vertices, portals its edges, and its 2-cells are
/// the loops of portal crossings around free interior edges (3D), which bound discs of free
/// space. A walk in `S_W` is homotopically trivial exactly when these 2-cells reduce it to
/// nothing; in 2D there are none (every triangulation vertex lies on an obstacle).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionComplex {
    /// Number of regions.
    pub region_count: usize,
    /// `edges[p]` are the two regions of portal `p`.
    pub edges: Vec<[RegionId; 2]>,
    /// 2-cells as cyclic sequences of crossings, each in a canonical rotation and direction,
    /// without repeats, sorted.
    pub cells: Vec<Vec<Crossing>>,
}

impl RegionComplex {
    pub(crate) fn build(
        mesh: &CellMesh,
        region_of: &[u32],
        face_portal: &[[u32; 4]],
        portals: &[Portal],
        region_count: usize,
    ) -> RegionComplex {
        let cycles = if mesh.dim == 3 {
            let faces = portals.iter().flat_map(|p| p.faces.iter().copied());
            edge_cycles(mesh, region_of, face_portal, portals, faces)
        } else {
            Vec::new()
        };
        RegionComplex::from_cycles(portals, region_count, cycles.into_iter().map(|(_, c)| c))
    }

    /// The complex of `portals` whose 2-cells are `cycles` (repeats allowed).
    pub(crate) fn from_cycles(
        portals: &[Portal],
        region_count: usize,
        cycles: impl IntoIterator<Item = Vec<Crossing>>,
    ) -> RegionComplex {
        let cells: BTreeSet<Vec<Crossing>> = cycles.into_iter().collect();
        RegionComplex {
            region_count,
            edges: portals.iter().map(|p| p.regions).collect(),
            cells: cells.into_iter().collect(),
        }
    }
}

/// The loops of portal crossings around the edges of `faces` (3D; portal faces as (cell,
/// face index)), by edge (its two points, smaller first), for the edges that have one. A loop
/// of crossings around an edge crosses a portal face holding that edge, so only the edges of
/// portal faces need their fans walked (each once, from a cell of such a face; the canonical
/// form does not depend on where the walk starts).
pub(crate) fn edge_cycles(
    mesh: &CellMesh,
    region_of: &[u32],
    face_portal: &[[u32; 4]],
    portals: &[Portal],
    faces: impl Iterator<Item = (u32, u8)>,
) -> Vec<([u32; 2], Vec<Crossing>)> {
    let mut edges_of_faces: Vec<(u32, u32, u32)> = Vec::new();
    for (c, k) in faces {
        let (f, _) = mesh.face_array(c, k as usize);
        for (i, j) in [(0, 1), (1, 2), (0, 2)] {
            edges_of_faces.push((f[i].min(f[j]), f[i].max(f[j]), c));
        }
    }
    edges_of_faces.sort_unstable();
    edges_of_faces.dedup_by_key(|e| (e.0, e.1));
    edges_of_faces
        .into_iter()
        .filter_map(|(a, b, c)| {
            edge_cycle(mesh, region_of, face_portal, portals, c, a, b).map(|cycle| ([a, b], cycle))
        })
        .collect()
}

/// The canonical loop of portal crossings around edge `(a, b)` of cell `c`, if the fan of cells
/// around the edge is closed and all free and its crossings do not cancel.
fn edge_cycle(
    mesh: &CellMesh,
    region_of: &[u32],
    face_portal: &[[u32; 4]],
    portals: &[Portal],
    c: u32,
    a: u32,
    b: u32,
) -> Option<Vec<Crossing>> {
    let mut crossings = Vec::new();
    let mut current = c;
    let mut previous = NONE;
    let mut steps = 0usize;
    loop {
        // The two faces containing the edge are opposite the two other vertices; leave through
        // the one we did not come in by.
        let next = mesh.fan_step(current, previous, a, b);
        let (k, nb) = next?;
        if nb == NONE || region_of[nb as usize] == NONE {
            return None;
        }
        let p = face_portal[current as usize][k];
        if p != NONE {
            let forward = RegionId(region_of[current as usize]) == portals[p as usize].regions[0];
            crossings.push(Crossing {
                portal: PortalId(p),
                forward,
            });
        }
        previous = current;
        current = nb;
        steps += 1;
        if current == c {
            break;
        }
        if steps > 4096 {
            return None;
        }
    }
    let reduced = reduce_cyclic(crossings);
    if reduced.is_empty() {
        return None;
    }
    Some(canonical_cycle(&reduced))
}

/// Cancels adjacent inverse crossings, cyclically.
pub(crate) fn reduce_cyclic(word: Vec<Crossing>) -> Vec<Crossing> {
    let mut out: Vec<Crossing> = Vec::with_capacity(word.len());
    for x in word {
        if out.last() == Some(&x.inverse()) {
            out.pop();
        } else {
            out.push(x);
        }
    }
    while out.len() >= 2 && out[0] == out[out.len() - 1].inverse() {
        out.pop();
        out.remove(0);
    }
    out
}

/// The smallest rotation of the cycle or of its inverse.
pub(crate) fn canonical_cycle(cycle: &[Crossing]) -> Vec<Crossing> {
    let inverse: Vec<Crossing> = cycle.iter().rev().map(|x| x.inverse()).collect();
    let mut best: Option<Vec<Crossing>> = None;
    for seq in [cycle.to_vec(), inverse] {
        for r in 0..seq.len() {
            let mut rotated = seq[r..].to_vec();
            rotated.extend_from_slice(&seq[..r]);
            if best.as_ref().is_none_or(|b| rotated < *b) {
                best = Some(rotated);
            }
        }
    }
    best.unwrap_or_default()
}

/// The obstacle adjacency complex `G_A`: obstacles (walls included) are its vertices, and a set
/// of obstacles spans a simplex when some region is adjacent to all of them (paper Section 3:
/// an edge for a region between two obstacles, a triangle for one among three, ...).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObstacleGraph {
    /// All obstacle ids.
    pub vertices: Vec<ObstacleId>,
    /// The maximal simplices with at least two vertices, each sorted; the list sorted.
    pub simplices: Vec<Vec<ObstacleId>>,
}

impl ObstacleGraph {
    /// The nerve of the given adjacency sets over `vertices`.
    pub fn from_sets(
        vertices: Vec<ObstacleId>,
        sets: impl IntoIterator<Item = Vec<ObstacleId>>,
    ) -> ObstacleGraph {
        let all: BTreeSet<Vec<ObstacleId>> = sets
            .into_iter()
            .map(|mut s| {
                s.sort_unstable();
                s.dedup();
                s
            })
            .filter(|s| s.len() >= 2)
            .collect();
        let list: Vec<Vec<ObstacleId>> = all.into_iter().collect();
        // Keep only maximal sets: a superset of `s` contains each of its elements, so only
        // sets listed under its rarest element need checking (walls are in many sets).
        let ids = list.iter().flatten().map(|o| o.0 as usize + 1).max();
        let mut by_member: Vec<Vec<usize>> = vec![Vec::new(); ids.unwrap_or(0)];
        for (i, s) in list.iter().enumerate() {
            for &x in s {
                by_member[x.0 as usize].push(i);
            }
        }
        let maximal = |s: &Vec<ObstacleId>| {
            let candidates = s
                .iter()
                .map(|x| &by_member[x.0 as usize])
                .min_by_key(|l| l.len())
                .map_or(&[][..], Vec::as_slice);
            !candidates.iter().any(|&j| {
                let t = &list[j];
                t.len() > s.len() && s.iter().all(|x| t.binary_search(x).is_ok())
            })
        };
        let simplices = list.iter().filter(|s| maximal(s)).cloned().collect();
        ObstacleGraph {
            vertices,
            simplices,
        }
    }

    /// All `k`-element faces (`k = 2`: edges, `k = 3`: triangles), sorted.
    pub fn faces(&self, k: usize) -> Vec<Vec<ObstacleId>> {
        let mut out = BTreeSet::new();
        for s in &self.simplices {
            subsets(s, k, &mut Vec::new(), 0, &mut out);
        }
        out.into_iter().collect()
    }

    /// The edges `(i, j)`, `i < j`.
    pub fn edges(&self) -> Vec<[ObstacleId; 2]> {
        self.faces(2).into_iter().map(|f| [f[0], f[1]]).collect()
    }

    /// The triangles `(i, j, k)`, ascending.
    pub fn triangles(&self) -> Vec<[ObstacleId; 3]> {
        self.faces(3)
            .into_iter()
            .map(|f| [f[0], f[1], f[2]])
            .collect()
    }

    /// Whether obstacles `a` and `b` share a region.
    pub fn adjacent(&self, a: ObstacleId, b: ObstacleId) -> bool {
        self.simplices
            .iter()
            .any(|s| s.binary_search(&a).is_ok() && s.binary_search(&b).is_ok())
    }

    /// The complex with obstacle `a` removed ("what if A were moved away"): the paper's query on
    /// `G_A`. Every simplex loses `a`; what remains is the adjacency of the other obstacles
    /// through the regions they still share.
    pub fn without(&self, a: ObstacleId) -> ObstacleGraph {
        ObstacleGraph::from_sets(
            self.vertices.iter().copied().filter(|&v| v != a).collect(),
            self.simplices
                .iter()
                .map(|s| s.iter().copied().filter(|&v| v != a).collect()),
        )
    }

    /// Connected components of the 1-skeleton, each sorted; isolated obstacles are their own
    /// components.
    pub fn components(&self) -> Vec<Vec<ObstacleId>> {
        let mut parent: std::collections::BTreeMap<ObstacleId, ObstacleId> =
            self.vertices.iter().map(|&v| (v, v)).collect();
        fn find(
            parent: &mut std::collections::BTreeMap<ObstacleId, ObstacleId>,
            x: ObstacleId,
        ) -> ObstacleId {
            let mut r = x;
            while let Some(&p) = parent.get(&r) {
                if p == r {
                    break;
                }
                r = p;
            }
            parent.insert(x, r);
            r
        }
        for s in &self.simplices {
            for w in s.windows(2) {
                let (ra, rb) = (find(&mut parent, w[0]), find(&mut parent, w[1]));
                if ra != rb {
                    parent.insert(ra.max(rb), ra.min(rb));
                }
            }
        }
        let mut groups: std::collections::BTreeMap<ObstacleId, Vec<ObstacleId>> =
            Default::default();
        for &v in &self.vertices {
            let r = find(&mut parent, v);
            groups.entry(r).or_default().push(v);
        }
        groups.into_values().collect()
    }
}

/// The adjacency sets of a cover's regions, counted, so that `G_A`'s maximal simplices can be
/// kept up to date as regions come and go: only the subsets of a set that appears or
/// disappears can change whether they are maximal.
#[derive(Debug, Clone, Default)]
pub(crate) struct Nerve {
    /// Sets of at least two obstacles, with the number of regions having each.
    count: std::collections::HashMap<Vec<ObstacleId>, u32>,
    /// The present sets containing each obstacle.
    by_member: std::collections::HashMap<ObstacleId, Vec<Vec<ObstacleId>>>,
    /// Sets that appeared or disappeared since the last [`Nerve::update`].
    flipped: Vec<Vec<ObstacleId>>,
}

/// Sets larger than this are not expanded into their subsets; the simplices are recomputed.
const MAX_EXPANDED: usize = 12;

impl Nerve {
    /// The counts of `sets` (one per region).
    pub(crate) fn new<'a>(sets: impl IntoIterator<Item = &'a [ObstacleId]>) -> Self {
        let mut nerve = Nerve::default();
        for s in sets {
            nerve.add(s);
        }
        nerve.flipped.clear();
        nerve
    }

    /// A region with adjacency set `set` appeared.
    pub(crate) fn add(&mut self, set: &[ObstacleId]) {
        if set.len() < 2 {
            return;
        }
        if let Some(n) = self.count.get_mut(set) {
            *n += 1;
            return;
        }
        self.count.insert(set.to_vec(), 1);
        for &x in set {
            self.by_member.entry(x).or_default().push(set.to_vec());
        }
        self.flipped.push(set.to_vec());
    }

    /// A region with adjacency set `set` disappeared.
    pub(crate) fn remove(&mut self, set: &[ObstacleId]) {
        let Some(n) = self.count.get_mut(set) else {
            return;
        };
        *n -= 1;
        if *n == 0 {
            self.count.remove(set);
            for &x in set {
                if let Some(list) = self.by_member.get_mut(&x)
                    && let Some(i) = list.iter().position(|t| t.as_slice() == set)
                {
                    list.swap_remove(i);
                }
            }
            self.flipped.push(set.to_vec());
        }
    }

    /// Whether `set` is present and no present set strictly contains it.
    fn is_maximal(&self, set: &[ObstacleId]) -> bool {
        if !self.count.contains_key(set) {
            return false;
        }
        let fewest = set
            .iter()
            .filter_map(|x| self.by_member.get(x))
            .min_by_key(|l| l.len());
        !fewest.is_some_and(|list| {
            list.iter()
                .any(|t| t.len() > set.len() && set.iter().all(|x| t.binary_search(x).is_ok()))
        })
    }

    /// The maximal present sets, sorted: the simplices [`ObstacleGraph::from_sets`] gives for
    /// the same sets.
    pub(crate) fn maximal_sets(&self) -> Vec<Vec<ObstacleId>> {
        let mut all: Vec<Vec<ObstacleId>> = self
            .count
            .keys()
            .filter(|s| self.is_maximal(s))
            .cloned()
            .collect();
        all.sort();
        all
    }

    /// Brings `graph`'s simplices (the maximal present sets, sorted) up to date with the adds
    /// and removes since the last call.
    pub(crate) fn update(&mut self, graph: &mut ObstacleGraph) {
        let flipped = std::mem::take(&mut self.flipped);
        if flipped.iter().any(|s| s.len() > MAX_EXPANDED) {
            graph.simplices = self.maximal_sets();
            return;
        }
        let mut candidates: BTreeSet<Vec<ObstacleId>> = BTreeSet::new();
        for s in &flipped {
            for k in 2..=s.len() {
                subsets(s, k, &mut Vec::new(), 0, &mut candidates);
            }
        }
        for t in candidates {
            let maximal = self.is_maximal(&t);
            match graph.simplices.binary_search(&t) {
                Ok(i) if !maximal => {
                    graph.simplices.remove(i);
                }
                Err(i) if maximal => graph.simplices.insert(i, t),
                _ => {}
            }
        }
    }
}

fn subsets(
    s: &[ObstacleId],
    k: usize,
    prefix: &mut Vec<ObstacleId>,
    from: usize,
    out: &mut BTreeSet<Vec<ObstacleId>>,
) {
    if prefix.len() == k {
        out.insert(prefix.clone());
        return;
    }
    for i in from..s.len() {
        prefix.push(s[i]);
        subsets(s, k, prefix, i + 1, out);
        prefix.pop();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn o(i: u32) -> ObstacleId {
        ObstacleId(i)
    }

    #[test]
    fn nerve_keeps_maximal_sets_and_lists_faces() {
        let g = ObstacleGraph::from_sets(
            (1..=5).map(o).collect(),
            vec![
                vec![o(1), o(2)],
                vec![o(1), o(2), o(3)],
                vec![o(3), o(4)],
                vec![o(4)],
            ],
        );
        assert_eq!(g.simplices, vec![vec![o(1), o(2), o(3)], vec![o(3), o(4)]]);
        assert_eq!(
            g.edges(),
            vec![[o(1), o(2)], [o(1), o(3)], [o(2), o(3)], [o(3), o(4)]]
        );
        assert_eq!(g.triangles(), vec![[o(1), o(2), o(3)]]);
        assert_eq!(
            g.components(),
            vec![vec![o(1), o(2), o(3), o(4)], vec![o(5)]]
        );
        // Removing obstacle 3 disconnects 4 from 1 and 2.
        let h = g.without(o(3));
        assert_eq!(h.edges(), vec![[o(1), o(2)]]);
        assert_eq!(
            h.components(),
            vec![vec![o(1), o(2)], vec![o(4)], vec![o(5)]]
        );
    }

    /// The nerve kept up to date region by region has the simplices of a fresh nerve.
    #[test]
    fn nerve_updates_match_from_sets() {
        let sets: Vec<Vec<ObstacleId>> = vec![
            vec![o(1), o(2)],
            vec![o(1), o(2), o(3)],
            vec![o(3), o(4)],
            vec![o(2), o(3)],
            vec![o(1), o(2), o(3)],
            vec![o(4)],
            vec![o(2), o(4), o(5)],
        ];
        let mut nerve = Nerve::new(std::iter::empty());
        let mut graph = ObstacleGraph::from_sets((1..=5).map(o).collect(), Vec::new());
        let mut present: Vec<Vec<ObstacleId>> = Vec::new();
        // Add them one by one, then remove them in another order, checking every step.
        let order: Vec<(bool, usize)> = (0..sets.len())
            .map(|i| (true, i))
            .chain([4, 1, 6, 0, 2, 3, 5].map(|i| (false, i)))
            .collect();
        for (add, i) in order {
            if add {
                nerve.add(&sets[i]);
                present.push(sets[i].clone());
            } else {
                nerve.remove(&sets[i]);
                let at = present.iter().position(|s| *s == sets[i]).unwrap();
                present.remove(at);
            }
            nerve.update(&mut graph);
            let fresh = ObstacleGraph::from_sets((1..=5).map(o).collect(), present.clone());
            assert_eq!(graph.simplices, fresh.simplices, "{add} {i}");
            assert_eq!(nerve.maximal_sets(), fresh.simplices);
        }
    }

    #[test]
    fn cycles_are_reduced_and_canonical() {
        let x = |p: u32, forward: bool| Crossing {
            portal: PortalId(p),
            forward,
        };
        let cycle = vec![x(3, true), x(1, false), x(2, true)];
        let rotated = vec![x(2, true), x(3, true), x(1, false)];
        let inverse: Vec<Crossing> = cycle.iter().rev().map(|c| c.inverse()).collect();
        assert_eq!(canonical_cycle(&cycle), canonical_cycle(&rotated));
        assert_eq!(canonical_cycle(&cycle), canonical_cycle(&inverse));
        assert!(reduce_cyclic(vec![x(1, true), x(2, true), x(2, false), x(1, false)]).is_empty());
        assert_eq!(
            reduce_cyclic(vec![x(1, true), x(2, true), x(3, true), x(1, false)]),
            vec![x(2, true), x(3, true)]
        );
    }
}
