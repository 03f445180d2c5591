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
//! and a far part, repeatedly, until every part has `χ = 1`; then pieces are merged back
//! pairwise while a union stays contractible (how many cuts the distance rule makes depends on
//! the sampling; the merge keeps only those the loops need).
//!
//! In 3D, [`absorb_fragments`] then removes *sampling fragments*: a component that touches a
//! larger component of the same set at a vertex or edge but shares no face with it is a piece
//! of the same sheet of the medial structure, cut off where the sheet is narrower than the
//! samples (at its tips, where it ends in a point equidistant from four obstacles). Whether
//! such a piece is separate depends on the sampling, so halving `h` made and unmade extra
//! labelled copies of the set; the piece joins a neighbour whose set contains its own, so
//! every cell still lies in a region whose set holds all its vertices' obstacles.

use std::collections::{BTreeMap, VecDeque};

use crate::canonical::Renumbering;
use crate::mesh::{CellMesh, NONE};
use crate::scene::ObstacleId;

/// What the region flood fill needs of a set of cells: their count, vertices, neighbours across
/// faces ([`NONE`] beyond) and centroids. The whole [`CellMesh`] is one; [`SubMesh`], some of
/// its cells renumbered in order, is another (the incremental update re-floods only those).
pub(crate) trait Cells {
    /// 2 or 3.
    fn dim(&self) -> usize;
    /// Number of cells.
    fn count(&self) -> usize;
    /// Vertices of cell `c` (3 or 4).
    fn corners(&self, c: u32) -> &[u32];
    /// Neighbours of cell `c` across its faces (3 or 4; [`NONE`] beyond).
    fn adjacent(&self, c: u32) -> &[u32];
    /// Centroid of cell `c`.
    fn center(&self, c: u32) -> [f64; 3];
}

impl Cells for CellMesh {
    #[inline]
    fn dim(&self) -> usize {
        self.dim
    }
    #[inline]
    fn count(&self) -> usize {
        self.cells.len()
    }
    #[inline]
    fn corners(&self, c: u32) -> &[u32] {
        self.vertices(c)
    }
    #[inline]
    fn adjacent(&self, c: u32) -> &[u32] {
        &self.neighbors[c as usize][..self.arity()]
    }
    #[inline]
    fn center(&self, c: u32) -> [f64; 3] {
        self.centroid(c)
    }
}

/// Some cells of a mesh, numbered `0..` in the order of their mesh indices, with neighbours
/// outside the subset cut off. Flooding it gives the regions of the whole mesh those cells
/// form, cell for cell, when the subset is a union of whole components of free cells with one
/// adjacency set: every tie-break of the flood compares cell indices, and the renumbering keeps
/// their order.
pub(crate) struct SubMesh<'a> {
    mesh: &'a CellMesh,
    /// The mesh index of each cell, ascending.
    pub(crate) cells: Vec<u32>,
    neighbors: Vec<[u32; 4]>,
}

impl<'a> SubMesh<'a> {
    /// The subset `cells` (mesh indices, ascending, no repeats) of `mesh`.
    pub(crate) fn new(mesh: &'a CellMesh, cells: Vec<u32>) -> Self {
        let local = |c: u32| {
            if c == NONE {
                NONE
            } else {
                cells.binary_search(&c).map_or(NONE, |i| i as u32)
            }
        };
        let neighbors = cells
            .iter()
            .map(|&c| mesh.neighbors[c as usize].map(local))
            .collect();
        SubMesh {
            mesh,
            cells,
            neighbors,
        }
    }
}

impl Cells for SubMesh<'_> {
    #[inline]
    fn dim(&self) -> usize {
        self.mesh.dim
    }
    #[inline]
    fn count(&self) -> usize {
        self.cells.len()
    }
    #[inline]
    fn corners(&self, c: u32) -> &[u32] {
        self.mesh.vertices(self.cells[c as usize])
    }
    #[inline]
    fn adjacent(&self, c: u32) -> &[u32] {
        &self.neighbors[c as usize][..self.mesh.arity()]
    }
    #[inline]
    fn center(&self, c: u32) -> [f64; 3] {
        self.mesh.centroid(self.cells[c as usize])
    }
}

/// A connected set of free cells with one adjacency set, before ordering and labelling.
#[derive(Debug, Clone)]
pub(crate) struct RawRegion {
    pub(crate) set: u32,
    pub(crate) cells: Vec<u32>,
    /// Whether it came from splitting a non-contractible component.
    pub(crate) split: bool,
    /// Whether it is contractible (χ = 1).
    pub(crate) contractible: bool,
    /// How many of its cells came from absorbed sampling fragments (3D).
    pub(crate) absorbed: usize,
    /// Its measure and centroid, when known already (from an earlier assembly).
    pub(crate) summary: Option<(f64, [f64; 3])>,
}

/// Interned adjacency sets.
#[derive(Debug, Clone, Default)]
pub(crate) struct SetTable {
    pub(crate) sets: Vec<Vec<ObstacleId>>,
    index: std::collections::HashMap<Vec<ObstacleId>, u32>,
}

impl SetTable {
    /// The id of `set` (sorted, deduplicated), adding it if new. Ids follow first appearance,
    /// so they are deterministic; the hash map is only looked up, never iterated.
    pub(crate) fn intern(&mut self, set: &[ObstacleId]) -> u32 {
        if let Some(&i) = self.index.get(set) {
            return i;
        }
        let i = self.sets.len() as u32;
        self.sets.push(set.to_vec());
        self.index.insert(set.to_vec(), i);
        i
    }
}

/// [`cell_sets`], taking the sets of the cells that did not change from `memo` (interned in
/// the same order, so the ids are those [`cell_sets`] gives; see
/// [`FloodMemo::remember_sets`]).
pub(crate) fn cell_sets_remembering(
    mesh: &CellMesh,
    table: &mut SetTable,
    memo: Option<&FloodMemo>,
) -> Vec<u32> {
    let Some(memo) = memo.filter(|m| m.set_of.len() == mesh.cells.len()) else {
        return cell_sets(mesh, table);
    };
    let mut buffer = Vec::new();
    let mut new_id = vec![NONE; memo.sets.len()];
    let set_of: Vec<u32> = (0..mesh.cells.len() as u32)
        .map(|c| {
            if !mesh.is_free(c) {
                return NONE;
            }
            match memo.set_of[c as usize] {
                UNKNOWN | NONE => {
                    mesh.adjacency_set_into(c, &mut buffer);
                    table.intern(&buffer)
                }
                old => {
                    let id = &mut new_id[old as usize];
                    if *id == NONE {
                        *id = table.intern(&memo.sets[old as usize]);
                    }
                    *id
                }
            }
        })
        .collect();
    set_of
}

/// The adjacency set id of every free cell (`NONE` for obstacle cells).
pub(crate) fn cell_sets(mesh: &CellMesh, table: &mut SetTable) -> Vec<u32> {
    let mut buffer = Vec::new();
    (0..mesh.cells.len() as u32)
        .map(|c| {
            if mesh.is_free(c) {
                mesh.adjacency_set_into(c, &mut buffer);
                table.intern(&buffer)
            } else {
                NONE
            }
        })
        .collect()
}

/// Algorithm `algorithm:joint-cover`: connected components of free cells across shared faces,
/// joining a neighbour only when its adjacency set is the same. Components are split until
/// contractible (see the module documentation).
pub(crate) fn flood_regions(mesh: &impl Cells, set_of: &[u32]) -> Vec<RawRegion> {
    flood_regions_remembering(mesh, set_of, None)
}

/// The components of a flood and the regions flooding made of each, kept so that the flood
/// of an edited mesh can take over the components that did not change instead of flooding,
/// checking and splitting them again (a component's regions depend on its cells alone, and an
/// edit keeps the order of kept cells); with the cells' adjacency sets.
#[derive(Debug, Clone, Default)]
pub(crate) struct FloodMemo {
    /// The component of each cell ([`NONE`]: an obstacle cell, or a cell changed since).
    component_of: Vec<u32>,
    /// The components.
    components: Vec<Component>,
    /// The adjacency set of each cell, as an id into `sets` ([`NONE`]: obstacle cell;
    /// [`UNKNOWN`]: a cell changed since).
    set_of: Vec<u32>,
    /// The interned sets `set_of` refers to.
    sets: Vec<Vec<ObstacleId>>,
}

/// A component of a flood: its cells (sorted), its regions, and whether it is known to be
/// the same since (no cell of it or next to it changed).
#[derive(Debug, Clone, Default)]
struct Component {
    cells: Vec<u32>,
    regions: Vec<RawRegion>,
    clean: bool,
}

/// A cell whose adjacency set is to be found again.
const UNKNOWN: u32 = NONE - 1;

impl FloodMemo {
    /// Follows an edit of `mesh` (already edited): `cells` renumbers the old cells (its
    /// `inserted_at` are the new ones), and `changed` are the kept cells (new numbers) that
    /// may have changed their adjacency set or kind. Components holding a changed cell or
    /// next to a new or changed one are flooded again.
    pub(crate) fn renumber(&mut self, mesh: &CellMesh, cells: &Renumbering, changed: &[u32]) {
        let mut dirty = vec![false; self.components.len()];
        for o in cells.old_changed() {
            let k = self.component_of.get(o).copied().unwrap_or(NONE);
            if k != NONE && cells.apply(o as u32) == NONE {
                dirty[k as usize] = true;
            }
        }
        let fresh = cells.inserted_at.len();
        cells.splice(&mut self.component_of, vec![NONE; fresh], || NONE);
        cells.splice(&mut self.set_of, vec![UNKNOWN; fresh], || UNKNOWN);
        let mut touched: Vec<u32> = cells.inserted_at.clone();
        for &c in changed {
            let c = c as usize;
            if self.set_of.get(c).is_some_and(|&s| s != UNKNOWN) {
                if let Some(d) = dirty.get_mut(self.component_of[c] as usize) {
                    *d = true;
                }
                self.component_of[c] = NONE;
                self.set_of[c] = UNKNOWN;
                touched.push(c as u32);
            }
        }
        for c in touched {
            for &nb in &mesh.neighbors[c as usize] {
                if nb != NONE
                    && let Some(d) = dirty.get_mut(self.component_of[nb as usize] as usize)
                {
                    *d = true;
                }
            }
        }
        use rayon::prelude::*;
        self.components
            .par_iter_mut()
            .zip(dirty)
            .for_each(|(component, dirty)| {
                component.clean = !dirty;
                cells.apply_all(&mut component.cells);
                for r in &mut component.regions {
                    cells.apply_all(&mut r.cells);
                }
            });
    }

    /// Remembers the cells' adjacency sets (`set_of`, ids into `sets`).
    pub(crate) fn remember_sets(&mut self, set_of: Vec<u32>, sets: Vec<Vec<ObstacleId>>) {
        self.set_of = set_of;
        self.sets = sets;
    }

    /// Notes the measure and centroid of the remembered regions that lack them.
    pub(crate) fn summarize(&mut self, mesh: &CellMesh) {
        for component in &mut self.components {
            for r in &mut component.regions {
                if r.summary.is_none() {
                    r.summary = Some(crate::cover::measure_and_centroid(mesh, &r.cells));
                }
            }
        }
    }

    /// The regions remembered for the component starting at cell `start`, if it is clean.
    fn clean_at(&mut self, start: u32) -> Option<Component> {
        let k = *self.component_of.get(start as usize)?;
        let component = self.components.get_mut(k as usize)?;
        (component.clean && component.cells.first() == Some(&start))
            .then(|| std::mem::take(component))
    }

    /// The component remembered with exactly the cells `cells` (sorted), moved out (each is
    /// asked for at most once: components are disjoint).
    fn recall(&mut self, cells: &[u32]) -> Option<Component> {
        let k = *self.component_of.get(*cells.first()? as usize)?;
        let component = self.components.get_mut(k as usize)?;
        let same = component.cells.len() == cells.len()
            && cells.iter().all(|&c| self.component_of[c as usize] == k);
        same.then(|| std::mem::take(component))
    }
}

/// A remembered component's regions given set `set`, moved out.
fn with_set(regions: Vec<RawRegion>, set: u32) -> Vec<RawRegion> {
    regions
        .into_iter()
        .map(|r| RawRegion { set, ..r })
        .collect()
}

/// [`flood_regions`], taking over the unchanged components remembered in `memo` and
/// remembering this flood's components there.
pub(crate) fn flood_regions_remembering(
    mesh: &impl Cells,
    set_of: &[u32],
    mut memo: Option<&mut FloodMemo>,
) -> Vec<RawRegion> {
    let n = mesh.count();
    // label[c]: the part cell c currently belongs to (NONE: obstacle or not yet reached).
    let mut label = vec![NONE; n];
    let mut next_label = 0u32;
    let mut out = Vec::new();
    let remember = memo.is_some();
    let mut component_of = if remember { vec![NONE; n] } else { Vec::new() };
    let mut components: Vec<Component> = Vec::new();
    for start in 0..n as u32 {
        if label[start as usize] != NONE || set_of[start as usize] == NONE {
            continue;
        }
        let set = set_of[start as usize];
        let id = next_label;
        next_label += 1;
        let clean = memo.as_deref_mut().and_then(|m| m.clean_at(start));
        let (cells, regions) = if let Some(component) = clean {
            for &c in &component.cells {
                label[c as usize] = id;
            }
            (component.cells, with_set(component.regions, set))
        } else {
            let cells = grow(mesh, start, &mut label, id, |c| set_of[c as usize] == set);
            let regions = match memo.as_deref_mut().and_then(|m| m.recall(&cells)) {
                Some(component) => with_set(component.regions, set),
                None => component_regions(mesh, set, cells.clone(), &mut label, &mut next_label),
            };
            (cells, regions)
        };
        if remember {
            let k = components.len() as u32;
            for &c in &cells {
                component_of[c as usize] = k;
            }
            components.push(Component {
                cells,
                regions: regions.clone(),
                clean: false,
            });
        }
        out.extend(regions);
    }
    if let Some(m) = memo {
        m.component_of = component_of;
        m.components = components;
    }
    out
}

/// The regions of one component (`cells` sorted, labelled `id = *next_label - 1`).
fn component_regions(
    mesh: &impl Cells,
    set: u32,
    cells: Vec<u32>,
    label: &mut [u32],
    next_label: &mut u32,
) -> Vec<RawRegion> {
    let id = *next_label - 1;
    let chi = euler_of(mesh, label, id, &cells);
    if chi == 1 {
        vec![RawRegion {
            set,
            cells,
            split: false,
            contractible: true,
            absorbed: 0,
            summary: None,
        }]
    } else {
        split_until_contractible(mesh, set, cells, label, next_label)
    }
}

/// Breadth-first growth from `start` over cells accepted by `accept` that are not yet labelled
/// `id`, labelling them `id`. Returns the cells, sorted.
fn grow(
    mesh: &impl Cells,
    start: u32,
    label: &mut [u32],
    id: u32,
    accept: impl Fn(u32) -> bool,
) -> Vec<u32> {
    let mut cells = Vec::new();
    let mut queue = VecDeque::new();
    label[start as usize] = id;
    queue.push_back(start);
    while let Some(c) = queue.pop_front() {
        cells.push(c);
        for &nb in mesh.adjacent(c) {
            if nb != NONE && label[nb as usize] != id && accept(nb) {
                label[nb as usize] = id;
                queue.push_back(nb);
            }
        }
    }
    cells.sort_unstable();
    cells
}

/// Euler characteristic of the open region made of `cells`, all labelled `id`: cells minus inner
/// faces plus inner edges (3D) minus inner vertices (3D; plus in 2D). A face, edge or vertex is
/// inner when every cell around it is in the region, which is decided locally: each cell of the
/// region holding it must have region cells across all its faces that contain it.
pub(crate) fn euler_of(mesh: &impl Cells, label: &[u32], id: u32, cells: &[u32]) -> i64 {
    let arity = mesh.dim() + 1;
    let inside = |c: u32| c != NONE && label[c as usize] == id;
    let mut faces = 0i64;
    let mut vertex_closed: Vec<(u32, bool)> = Vec::with_capacity(cells.len() * arity);
    let mut edge_closed: Vec<((u32, u32), bool)> = Vec::new();
    for &c in cells {
        let v = mesh.corners(c);
        let nb = mesh.adjacent(c);
        for &x in nb {
            if inside(x) && x > c {
                faces += 1;
            }
        }
        // The faces containing vertex v[i] are those opposite the other vertices.
        for i in 0..arity {
            let closed = (0..arity).filter(|&k| k != i).all(|k| inside(nb[k]));
            vertex_closed.push((v[i], closed));
        }
        if arity == 4 {
            for i in 0..4 {
                for j in i + 1..4 {
                    let closed = (0..4).filter(|&k| k != i && k != j).all(|k| inside(nb[k]));
                    edge_closed.push(((v[i].min(v[j]), v[i].max(v[j])), closed));
                }
            }
        }
    }
    fn inner_count<K: Ord + Copy>(mut pairs: Vec<(K, bool)>) -> i64 {
        pairs.sort_unstable_by_key(|a| a.0);
        let mut count = 0;
        let mut i = 0;
        while i < pairs.len() {
            let mut j = i;
            let mut all = true;
            while j < pairs.len() && pairs[j].0 == pairs[i].0 {
                all &= pairs[j].1;
                j += 1;
            }
            if all {
                count += 1;
            }
            i = j;
        }
        count
    }
    let inner_vertices = inner_count(vertex_closed);
    if arity == 4 {
        let inner_edges = inner_count(edge_closed);
        cells.len() as i64 - faces + inner_edges - inner_vertices
    } else {
        cells.len() as i64 - faces + inner_vertices
    }
}

/// Splits a connected, non-contractible set of cells into contractible parts.
///
/// The part is cut by breadth-first distance from a seed chosen geometrically (the cell
/// farthest along the region's longest extent, so the cut lands in the same place whatever the
/// sampling): the cells nearer than half the largest distance, and the rest. A band around a
/// pillar becomes two arcs; a shell around a floating box two caps. Stray fragments of a cut
/// (a few cells whose distance jumps across the threshold) are merged back into the neighbouring
/// part when that keeps it contractible. Parts that are still not contractible are cut again.
fn split_until_contractible(
    mesh: &impl Cells,
    set: u32,
    cells: Vec<u32>,
    label: &mut [u32],
    next_label: &mut u32,
) -> Vec<RawRegion> {
    let mut done = Vec::new();
    let mut todo = vec![(label[cells[0] as usize], cells)];
    // Each cut at least halves a part's depth; bound the work anyway.
    let mut budget = 32usize;
    while let Some((id, part)) = todo.pop() {
        let chi = euler_of(mesh, label, id, &part);
        if chi == 1 || part.len() < 2 || budget == 0 {
            done.push(RawRegion {
                set,
                contractible: chi == 1,
                cells: part,
                split: true,
                absorbed: 0,
                summary: None,
            });
            continue;
        }
        budget -= 1;
        let (near, far) = bisect(mesh, label, id, &part);
        let mut pieces: Vec<(u32, Vec<u32>)> = Vec::new();
        for half in [near, far] {
            let half_id = *next_label;
            *next_label += 1;
            for &c in &half {
                label[c as usize] = half_id;
            }
            for &c in &half {
                if label[c as usize] != half_id {
                    continue;
                }
                let comp_id = *next_label;
                *next_label += 1;
                let comp = grow(mesh, c, label, comp_id, |x| half.binary_search(&x).is_ok());
                pieces.push((comp_id, comp));
            }
        }
        merge_fragments(mesh, label, &mut pieces, part.len());
        todo.extend(pieces);
    }
    merge_pieces(mesh, label, &mut done);
    done
}

/// Merges each small piece (under 5% of the part it came from) into the neighbouring piece it
/// shares most faces with, when the union stays contractible.
fn merge_fragments(
    mesh: &impl Cells,
    label: &mut [u32],
    pieces: &mut Vec<(u32, Vec<u32>)>,
    total: usize,
) {
    pieces.sort_by_key(|(_, cells)| std::cmp::Reverse(cells.len()));
    let small = (total / 20).max(1);
    let mut i = pieces.len();
    while i > 0 {
        i -= 1;
        if pieces[i].1.len() > small || pieces.len() < 2 {
            continue;
        }
        let (fid, fragment) = (pieces[i].0, pieces[i].1.clone());
        // Count shared faces with every other piece.
        let mut shared: BTreeMap<u32, usize> = BTreeMap::new();
        for &c in &fragment {
            for &nb in mesh.adjacent(c) {
                if nb != NONE && label[nb as usize] != fid {
                    *shared.entry(label[nb as usize]).or_insert(0) += 1;
                }
            }
        }
        let mut candidates: Vec<(usize, u32)> = shared
            .into_iter()
            .filter(|(l, _)| pieces.iter().any(|(pid, _)| pid == l))
            .map(|(l, n)| (n, l))
            .collect();
        candidates.sort_by(|a, b| b.cmp(a));
        for (_, target) in candidates {
            let Some(j) = pieces.iter().position(|(pid, _)| *pid == target) else {
                continue;
            };
            let mut merged = pieces[j].1.clone();
            merged.extend_from_slice(&fragment);
            merged.sort_unstable();
            for &c in &fragment {
                label[c as usize] = target;
            }
            if euler_of(mesh, label, target, &merged) == 1 {
                pieces[j].1 = merged;
                pieces.remove(i);
                break;
            }
            for &c in &fragment {
                label[c as usize] = fid;
            }
        }
    }
}

/// Breadth-first distances from the part's seed cell (the first along its longest extent);
/// cells nearer than half the largest distance form the near half. Both halves sorted.
fn bisect(mesh: &impl Cells, label: &[u32], id: u32, part: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let index = |c: u32| {
        if c != NONE && label[c as usize] == id {
            part.binary_search(&c).ok()
        } else {
            None
        }
    };
    let centroids: Vec<[f64; 3]> = part.iter().map(|&c| mesh.center(c)).collect();
    let axis = longest_axis(mesh.dim(), &centroids);
    let seed = (0..part.len())
        .min_by(|&i, &j| {
            centroids[i][axis]
                .total_cmp(&centroids[j][axis])
                .then(part[i].cmp(&part[j]))
        })
        .unwrap_or(0);
    let mut dist = vec![u32::MAX; part.len()];
    let mut queue = VecDeque::new();
    dist[seed] = 0;
    queue.push_back(seed);
    let mut max = 0;
    while let Some(i) = queue.pop_front() {
        let c = part[i];
        for &nb in mesh.adjacent(c) {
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

fn longest_axis(dim: usize, points: &[[f64; 3]]) -> usize {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..dim)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0)
}

/// Regions beside a fragment, with the faces each shares with it: `(faces, region)`.
type FacesShared = Vec<(usize, u32)>;

/// 3D: absorbs *sampling fragments* into a neighbouring region. A fragment is a component of
/// free cells with set `S`, not cut by the contractibility split, that shares a vertex but no
/// face with a larger component of the same set `S` (ties: the later one), through free space
/// around the shared vertex: one sheet of the medial structure, cut apart where it is
/// narrower than the samples (near its tips and narrow necks), so whether the piece is
/// separate depends on the sampling. (Two components meeting only on a contact of two
/// obstacles, like the two wedges of a pair of boxes along their shared edge, lie on either
/// side of it, with no free path around the vertex between them, and are two regions.) Its
/// cells join the face neighbours of the set
/// `T ⊋ S` it shares most faces with, as if their set were `T`: all unsplit regions of `T` it
/// touches merge with it into one (if all are split, the one it shares most faces with), when
/// the union has `χ = 1`; otherwise the next such set is tried, and if none will do, it stays
/// a region. `sets` are the interned sets.
pub(crate) fn absorb_fragments(
    mesh: &CellMesh,
    raw: Vec<RawRegion>,
    sets: &[Vec<ObstacleId>],
) -> Vec<RawRegion> {
    let mut raw = raw;
    let mut label = vec![NONE; mesh.count()];
    for (i, r) in raw.iter().enumerate() {
        for &c in &r.cells {
            label[c as usize] = i as u32;
        }
    }
    // Regions by set, and the sorted vertices of the regions whose set has more than one.
    let mut by_set: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (i, r) in raw.iter().enumerate() {
        by_set.entry(r.set).or_default().push(i);
    }
    let vertices = |r: &RawRegion| {
        let mut v: Vec<u32> = r
            .cells
            .iter()
            .flat_map(|&c| mesh.corners(c).iter().copied())
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let common = |a: &[u32], b: &[u32]| {
        let (mut i, mut j) = (0, 0);
        let mut out = Vec::new();
        while i < a.len() && j < b.len() {
            match a[i].cmp(&b[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => {
                    out.push(a[i]);
                    i += 1;
                    j += 1;
                }
            }
        }
        out
    };
    // Whether regions `i` and `j` meet at vertex `v` through free space: a walk from a cell
    // of `i` around `v`, across faces of free cells, reaches a cell of `j`. On a contact of
    // two obstacles (two boxes' shared edge) the free cells around `v` can fall into two
    // groups, one on either side; regions in different groups do not touch there.
    let meet_at = |v: u32, i: usize, j: usize| {
        let Some(&start) = raw[i].cells.iter().find(|&&c| mesh.corners(c).contains(&v)) else {
            return false;
        };
        let mut seen = vec![start];
        let mut stack = vec![start];
        while let Some(c) = stack.pop() {
            for &nb in mesh.adjacent(c) {
                if nb == NONE
                    || label[nb as usize] == NONE
                    || !mesh.corners(nb).contains(&v)
                    || seen.contains(&nb)
                {
                    continue;
                }
                if label[nb as usize] == j as u32 {
                    return true;
                }
                seen.push(nb);
                stack.push(nb);
            }
        }
        false
    };
    let mut fragments: Vec<usize> = Vec::new();
    for members in by_set.values().filter(|m| m.len() > 1) {
        let verts: Vec<Vec<u32>> = members.iter().map(|&i| vertices(&raw[i])).collect();
        for (a, &i) in members.iter().enumerate() {
            if raw[i].split {
                continue;
            }
            let bigger = |j: usize| {
                (raw[j].cells.len(), std::cmp::Reverse(j))
                    > (raw[i].cells.len(), std::cmp::Reverse(i))
            };
            if members.iter().enumerate().any(|(b, &j)| {
                j != i
                    && bigger(j)
                    && common(&verts[a], &verts[b])
                        .into_iter()
                        .any(|v| meet_at(v, i, j))
            }) {
                fragments.push(i);
            }
        }
    }
    fragments.sort_by_key(|&i| (raw[i].cells.len(), i));
    let listed: Vec<usize> = raw.iter().map(|r| r.cells.len()).collect();
    let mut gone = vec![false; raw.len()];
    for f in fragments {
        // A fragment that has grown since (a smaller one merged it with its parent) is no
        // longer a cut-off piece.
        if gone[f] || raw[f].cells.len() != listed[f] {
            continue;
        }
        let mut shared: BTreeMap<u32, usize> = BTreeMap::new();
        for &c in &raw[f].cells {
            for &nb in mesh.adjacent(c) {
                if nb != NONE && label[nb as usize] != NONE && label[nb as usize] != f as u32 {
                    *shared.entry(label[nb as usize]).or_insert(0) += 1;
                }
            }
        }
        let own = &sets[raw[f].set as usize];
        // Face neighbours whose set holds the fragment's, by set: (faces shared, regions with
        // the faces each shares).
        let mut by_target_set: BTreeMap<u32, (usize, FacesShared)> = BTreeMap::new();
        for (l, n) in shared {
            let theirs = &sets[raw[l as usize].set as usize];
            if raw[l as usize].set != raw[f].set
                && own.iter().all(|o| theirs.binary_search(o).is_ok())
            {
                let e = by_target_set.entry(raw[l as usize].set).or_default();
                e.0 += n;
                e.1.push((n, l));
            }
        }
        let mut candidates: Vec<(usize, u32, FacesShared)> = by_target_set
            .into_iter()
            .map(|(set, (n, regions))| (n, set, regions))
            .collect();
        candidates.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        for (_, _, regions) in candidates {
            // The fragment's cells take the set's regions' set, so (as Algorithm 1 would
            // flood them) every unsplit region of that set it touches joins too; if all are
            // split, the one it shares most faces with (ties: the lower label).
            let unsplit: Vec<u32> = regions
                .iter()
                .map(|&(_, l)| l)
                .filter(|&l| !raw[l as usize].split)
                .collect();
            let members = if unsplit.is_empty() {
                let best = regions
                    .iter()
                    .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)))
                    .map_or(NONE, |&(_, l)| l);
                vec![best]
            } else {
                unsplit
            };
            let target = members[0];
            let mut union = raw[f].cells.clone();
            for &m in &members {
                union.extend_from_slice(&raw[m as usize].cells);
            }
            union.sort_unstable();
            for &c in &union {
                label[c as usize] = target;
            }
            if euler_of(mesh, &label, target, &union) == 1 {
                // Every cell of the fragment (its own and any it absorbed) has a smaller set
                // than the target's.
                let mut absorbed = raw[f].cells.len();
                for &m in &members[1..] {
                    let m = m as usize;
                    absorbed += raw[m].absorbed;
                    raw[m].cells.clear();
                    gone[m] = true;
                }
                let t = target as usize;
                raw[t].cells = union;
                raw[t].summary = None;
                raw[t].absorbed += absorbed;
                raw[t].contractible = true;
                raw[f].cells.clear();
                gone[f] = true;
                break;
            }
            for &c in &raw[f].cells {
                label[c as usize] = f as u32;
            }
            for &m in &members {
                for &c in &raw[m as usize].cells {
                    label[c as usize] = m;
                }
            }
        }
    }
    raw.into_iter()
        .zip(gone)
        .filter(|(_, g)| !g)
        .map(|(r, _)| r)
        .collect()
}

/// Merges split pieces back while two face-adjacent ones have a contractible union: smallest
/// piece first, into the neighbour it shares most faces with (ties: the lower label). The cut
/// by distance can leave more pieces than needed (a part whose first cut left a loop is cut
/// again), and how many depends on the sampling; this keeps only the cuts the loops need.
fn merge_pieces(mesh: &impl Cells, label: &mut [u32], done: &mut Vec<RawRegion>) {
    loop {
        let ids: BTreeMap<u32, usize> = done
            .iter()
            .enumerate()
            .map(|(i, r)| (label[r.cells[0] as usize], i))
            .collect();
        let mut order: Vec<usize> = (0..done.len()).collect();
        order.sort_by_key(|&i| (done[i].cells.len(), done[i].cells[0]));
        let mut merged = None;
        'pieces: for &i in &order {
            if !done[i].contractible {
                continue;
            }
            let own = label[done[i].cells[0] as usize];
            let mut shared: BTreeMap<u32, usize> = BTreeMap::new();
            for &c in &done[i].cells {
                for &nb in mesh.adjacent(c) {
                    if nb != NONE
                        && label[nb as usize] != own
                        && ids.contains_key(&label[nb as usize])
                    {
                        *shared.entry(label[nb as usize]).or_insert(0) += 1;
                    }
                }
            }
            let mut candidates: Vec<(usize, u32)> =
                shared.into_iter().map(|(l, n)| (n, l)).collect();
            candidates.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
            for (_, target) in candidates {
                let j = ids[&target];
                if !done[j].contractible {
                    continue;
                }
                for &c in &done[i].cells {
                    label[c as usize] = target;
                }
                let mut union = done[j].cells.clone();
                union.extend_from_slice(&done[i].cells);
                union.sort_unstable();
                if euler_of(mesh, label, target, &union) == 1 {
                    merged = Some((i, j, union));
                    break 'pieces;
                }
                for &c in &done[i].cells {
                    label[c as usize] = own;
                }
            }
        }
        let Some((i, j, union)) = merged else {
            return;
        };
        done[j].cells = union;
        done[j].summary = None;
        done.remove(i);
    }
}
