//! Constrained Delaunay triangulation in 2D: segments forced to be edges.
//!
//! Segments are inserted one at a time into a Delaunay mesh. A segment that passes exactly
//! through a vertex is split there; a segment that crosses an earlier constrained edge is split at
//! the crossing point, which becomes a new vertex (both segments are split), and the crossing is
//! reported. Otherwise the edges the segment crosses are flipped until it is an edge (Sloan's
//! method), and Lawson flips with the same perturbed in-circle test as unconstrained insertion
//! restore the constrained Delaunay property, so the result is the unique constrained Delaunay
//! triangulation of the points and (split) segments.
//!
//! Crossing points are rounded, so the two halves of a split segment bend by a rounding error.
//! Bent pieces can then appear to cross other pieces near the crossing; since two straight
//! segments cross at most once, such apparent crossings are resolved by routing through the
//! existing vertex instead of creating new ones, and vertices lying exactly on an input segment
//! stay on it even where its piece is bent. Repeated segments share their first occurrence's
//! pieces.

use std::collections::{BTreeMap, HashMap};

use crate::mesh2::{Mesh2, NONE, Obstruction, next, prev};
use crate::predicates::orient2d;
use crate::tri2::{Built, Triangulation2, build_mesh};
use crate::{Error, MAX_POINTS};

/// Where two input segments crossed and the vertex created there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Crossing {
    /// The two input segments (indices into the `segments` argument), smaller first.
    pub segments: [u32; 2],
    /// Index (into [`Triangulation2::points`]) of the new vertex at the crossing.
    pub point: u32,
}

/// A constrained Delaunay triangulation and what happened to each input segment.
#[derive(Debug, Clone)]
pub struct ConstrainedTriangulation2 {
    triangulation: Triangulation2,
    pieces: Vec<Vec<u32>>,
    crossings: Vec<Crossing>,
}

impl ConstrainedTriangulation2 {
    /// The triangulation; its constrained edges answer [`Triangulation2::is_constrained`].
    pub fn triangulation(&self) -> &Triangulation2 {
        &self.triangulation
    }

    /// Consumes `self`, returning the triangulation.
    pub fn into_triangulation(self) -> Triangulation2 {
        self.triangulation
    }

    /// For input segment `i`, the vertices it passes through from its first to its last end
    /// point: two entries if it was not split, more if it ran through vertices or crossed other
    /// segments. Consecutive entries are constrained edges of the triangulation.
    pub fn pieces(&self, i: usize) -> &[u32] {
        &self.pieces[i]
    }

    /// Every crossing of two input segments, in the order they were found.
    pub fn crossings(&self) -> &[Crossing] {
        &self.crossings
    }
}

/// Constrained Delaunay triangulation of `points` with `segments` (pairs of point indices) as
/// edges.
///
/// Segments may touch, overlap collinearly, pass through points and cross each other; crossings
/// create new points (appended after the input in [`Triangulation2::points`]) and are reported by
/// [`ConstrainedTriangulation2::crossings`]. A crossing point is the rounded intersection, so the
/// two halves of a split segment may bend by a rounding error.
///
/// # Errors
///
/// Everything [`crate::delaunay_2d`] reports, and [`Error::BadConstraint`] for a segment whose end
/// point index is out of range or whose two ends are the same point.
///
/// # Example
///
/// ```
/// use finer_triangulate::constrained_delaunay_2d;
///
/// // A thin rhombus: the Delaunay edge is the short diagonal; force the long one.
/// let points = [[0.0, 0.0], [2.0, -0.5], [4.0, 0.0], [2.0, 0.5]];
/// let cdt = constrained_delaunay_2d(&points, &[[0, 2]])?;
/// assert_eq!(cdt.pieces(0), &[0, 2]);
/// assert!(cdt.triangulation().triangles().iter().all(|t| t.contains(&0) && t.contains(&2)));
/// # Ok::<(), finer_triangulate::Error>(())
/// ```
pub fn constrained_delaunay_2d(
    points: &[[f64; 2]],
    segments: &[[u32; 2]],
) -> Result<ConstrainedTriangulation2, Error> {
    for (index, s) in segments.iter().enumerate() {
        let [a, b] = *s;
        if a as usize >= points.len() || b as usize >= points.len() {
            return Err(Error::BadConstraint {
                index,
                a,
                b,
                problem: "end point index out of range",
            });
        }
    }
    constrain(build_mesh(points)?, segments)
}

/// Inserts `segments` (end points in range) into the Delaunay mesh `built` of the input points.
pub(crate) fn constrain(
    built: Built,
    segments: &[[u32; 2]],
) -> Result<ConstrainedTriangulation2, Error> {
    let Built {
        mesh,
        representative,
        mut to_input,
    } = built;
    let mut to_internal = vec![0u32; to_input.len()];
    for (k, &i) in to_input.iter().enumerate() {
        to_internal[i as usize] = k as u32;
    }
    let mut inserter = ConstraintInserter {
        mesh,
        owners: HashMap::new(),
        pieces: Vec::with_capacity(segments.len()),
        crossings: Vec::new(),
        steiner_owners: BTreeMap::new(),
        crossing_vertices: std::collections::BTreeSet::new(),
        inputs: Vec::with_capacity(segments.len()),
        last_crossing: NONE,
        tangled: false,
    };
    // Looked up only, never iterated, so a hash map cannot make the result depend on its order.
    let mut first_occurrence: HashMap<(u32, u32), usize> = HashMap::new();
    let mut repeats = Vec::new();
    for (index, s) in segments.iter().enumerate() {
        let a = to_internal[representative[s[0] as usize] as usize];
        let b = to_internal[representative[s[1] as usize] as usize];
        if a == b {
            return Err(Error::BadConstraint {
                index,
                a: s[0],
                b: s[1],
                problem: "both ends are the same point",
            });
        }
        inserter.pieces.push(vec![a, b]);
        inserter.inputs.push([a, b]);
        // A repeated segment shares the pieces of its first occurrence.
        match first_occurrence.entry(key(a, b)) {
            std::collections::hash_map::Entry::Occupied(e) => {
                repeats.push((index, *e.get()));
                continue;
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(index);
            }
        }
        inserter.insert(index as u32, a, b)?;
        #[cfg(test)]
        if let Err(e) = inserter.mesh.check() {
            panic!("mesh broken after segment {index}: {e}");
        }
    }
    for (index, first) in repeats {
        let mut chain = inserter.pieces[first].clone();
        if chain.first() != Some(&inserter.inputs[index][0]) {
            chain.reverse();
        }
        inserter.pieces[index] = chain;
        let first = first as u32;
        let copies: Vec<Crossing> = inserter
            .crossings
            .iter()
            .filter(|c| c.segments.contains(&first))
            .map(|c| {
                let other = if c.segments[0] == first {
                    c.segments[1]
                } else {
                    c.segments[0]
                };
                let index = index as u32;
                Crossing {
                    segments: [other.min(index), other.max(index)],
                    point: c.point,
                }
            })
            .collect();
        inserter.crossings.extend(copies);
    }
    let ConstraintInserter {
        mesh,
        mut pieces,
        mut crossings,
        ..
    } = inserter;
    // Points added at crossings keep their mesh ids, which follow the input's.
    to_input.extend(to_input.len() as u32..mesh.pts.len() as u32);
    for chain in &mut pieces {
        for v in chain.iter_mut() {
            *v = to_input[*v as usize];
        }
    }
    for c in &mut crossings {
        c.point = to_input[c.point as usize];
    }
    let built = Built {
        mesh,
        representative,
        to_input,
    };
    Ok(ConstrainedTriangulation2 {
        triangulation: Triangulation2::from_built(built),
        pieces,
        crossings,
    })
}

fn key(a: u32, b: u32) -> (u32, u32) {
    if a < b { (a, b) } else { (b, a) }
}

/// Bookkeeping for inserting segments into a mesh.
pub(crate) struct ConstraintInserter {
    pub(crate) mesh: Mesh2,
    /// Which input segments own each constrained edge (an edge can be owned by several when
    /// segments overlap).
    owners: HashMap<(u32, u32), Owners>,
    pieces: Vec<Vec<u32>>,
    crossings: Vec<Crossing>,
    /// Vertices at crossings (new, or existing ones a rounded crossing fell on), with the input
    /// segments passing through each.
    steiner_owners: BTreeMap<u32, Vec<u32>>,
    crossing_vertices: std::collections::BTreeSet<u32>,
    /// The input segments' end points (mesh ids).
    inputs: Vec<[u32; 2]>,
    /// The vertex made by the latest [`Self::split_at_crossing`].
    last_crossing: u32,
    /// Set when a piece would have looped back through its own segment's chain.
    tangled: bool,
}

/// The input segments owning one constrained edge, in the order they claimed it: usually one,
/// so the first is stored inline and only further owners allocate.
#[derive(Debug, Clone, Default)]
struct Owners {
    first: Option<u32>,
    rest: Vec<u32>,
}

impl Owners {
    fn contains(&self, o: u32) -> bool {
        self.first == Some(o) || self.rest.contains(&o)
    }

    fn push(&mut self, o: u32) {
        if self.first.is_none() {
            self.first = Some(o);
        } else {
            self.rest.push(o);
        }
    }

    fn iter(&self) -> impl Iterator<Item = u32> + '_ {
        self.first.into_iter().chain(self.rest.iter().copied())
    }

    fn to_vec(&self) -> Vec<u32> {
        self.iter().collect()
    }
}

impl ConstraintInserter {
    /// Forces segment `(a, b)` of input segment `owner` into the mesh.
    fn insert(&mut self, owner: u32, a: u32, b: u32) -> Result<(), Error> {
        // Most segments are already edges (dense boundary samples): no allocation then.
        if let Some((t, k)) = self
            .mesh
            .find_edge(a, b)
            .or_else(|| self.mesh.find_edge(b, a))
        {
            self.mesh.mark_edge(t, k);
            self.record_owner(owner, a, b);
            return Ok(());
        }
        let mut work = vec![(a, b)];
        // Each detour through an existing vertex uses one unit; there are at most as many useful
        // detours as vertices.
        let mut steiner_budget = self.mesh.pts.len() + 16;
        while let Some((a, b)) = work.pop() {
            if self.tangled {
                break;
            }
            if a == b {
                continue;
            }
            if let Some((t, k)) = self
                .mesh
                .find_edge(a, b)
                .or_else(|| self.mesh.find_edge(b, a))
            {
                self.mesh.mark_edge(t, k);
                self.record_owner(owner, a, b);
                continue;
            }
            let (crossed, obstruction) = self.trace(owner, a, b);
            match obstruction {
                Obstruction::Stuck => {
                    return Err(Error::TangledConstraints {
                        index: owner as usize,
                    });
                }
                Obstruction::OnInput(v) => {
                    // Route the piece through the vertex; both halves are traced afresh.
                    self.split_piece(owner, a, b, v);
                    self.pass_through(owner, v);
                    work.push((v, b));
                    work.push((a, v));
                }
                Obstruction::Vertex(v) => {
                    if v != b {
                        self.split_piece(owner, a, b, v);
                        self.pass_through(owner, v);
                        work.push((v, b));
                    }
                    self.retriangulate(a, v, &crossed);
                    self.constrain(owner, a, v);
                }
                Obstruction::Constraint(u, w) => {
                    let others = self
                        .owners
                        .get(&key(u, w))
                        .map(Owners::to_vec)
                        .unwrap_or_default();
                    let genuine = others.iter().any(|&o| {
                        o != owner
                            && self.inputs_cross(owner, o)
                            && !self.share_vertex(owner, o)
                            && !self.collinear_shares_crossing(owner, o)
                    });
                    let shared = if genuine {
                        self.concurrent_crossing(owner, u, w, &others)
                    } else {
                        None
                    };
                    if let Some(x) = shared {
                        // Three or more segments meet at one (unrepresentable) point: pass through
                        // the vertex already made for it.
                        self.split_piece(owner, a, b, x);
                        self.pass_through(owner, x);
                        work.push((x, b));
                        work.push((a, x));
                    } else if genuine {
                        self.split_at_crossing(owner, a, b, u, w, others.to_vec())?;
                        let x = self.last_crossing;
                        work.push((x, b));
                        work.push((a, x));
                    } else {
                        // Two straight segments cross at most once: this crossing of pieces
                        // that already meet (or whose segments do not cross at all) is an
                        // artefact of rounded crossing points bending the pieces. Route the
                        // segment through an end of the crossed piece instead of creating
                        // another point.
                        steiner_budget = steiner_budget.saturating_sub(1);
                        if steiner_budget == 0 {
                            return Err(Error::TangledConstraints {
                                index: owner as usize,
                            });
                        }
                        // Prefer the end nearer the segment's line (not already on its chain).
                        let chain = &self.pieces[owner as usize];
                        let (pa, pb) = (&self.mesh.pts[a as usize], &self.mesh.pts[b as usize]);
                        let du = orient2d(pa, pb, &self.mesh.pts[u as usize]).abs();
                        let dw = orient2d(pa, pb, &self.mesh.pts[w as usize]).abs();
                        let (near, far) = if du <= dw { (u, w) } else { (w, u) };
                        let r = if !chain.contains(&near) { near } else { far };
                        self.split_piece(owner, a, b, r);
                        self.pass_through(owner, r);
                        work.push((r, b));
                        work.push((a, r));
                    }
                }
            }
        }
        if self.tangled {
            return Err(Error::TangledConstraints {
                index: owner as usize,
            });
        }
        Ok(())
    }

    /// An end of the crossed piece `(u, w)` (owned by `others`) that is a crossing vertex of
    /// another segment `r` such that `owner`, an owner of the piece and `r` all pass through one
    /// point (decided exactly): `owner` crosses there too.
    fn concurrent_crossing(&self, owner: u32, u: u32, w: u32, others: &[u32]) -> Option<u32> {
        let line = |s: u32| self.inputs[s as usize].map(|v| self.mesh.pts[v as usize]);
        for x in [u, w] {
            let Some(through) = self.steiner_owners.get(&x) else {
                continue;
            };
            for &t in others {
                for &r in through {
                    // Three distinct lines, crossing pairwise (owner × t is known to cross).
                    if r == t
                        || r == owner
                        || t == owner
                        || !self.inputs_cross(owner, r)
                        || !self.inputs_cross(t, r)
                    {
                        continue;
                    }
                    let [a, b] = line(owner);
                    let [c, d] = line(t);
                    let [e, f] = line(r);
                    if crate::exact::exact_lines_concurrent(&[a, b, c, d, e, f]) {
                        return Some(x);
                    }
                }
            }
        }
        None
    }

    /// Whether vertex `v` lies exactly on the line of input segment `owner`.
    fn on_input_line(&self, owner: u32, v: u32) -> bool {
        let [sa, sb] = self.inputs[owner as usize];
        v == sa
            || v == sb
            || orient2d(
                &self.mesh.pts[sa as usize],
                &self.mesh.pts[sb as usize],
                &self.mesh.pts[v as usize],
            ) == 0.0
    }

    /// Whether input segments `s` and `t` cross at a point interior to both (exactly decided).
    fn inputs_cross(&self, s: u32, t: u32) -> bool {
        let [a, b] = self.inputs[s as usize].map(|v| &self.mesh.pts[v as usize]);
        let [c, d] = self.inputs[t as usize].map(|v| &self.mesh.pts[v as usize]);
        let side = |x: f64| x.partial_cmp(&0.0);
        let o1 = side(orient2d(a, b, c));
        let o2 = side(orient2d(a, b, d));
        let o3 = side(orient2d(c, d, a));
        let o4 = side(orient2d(c, d, b));
        use std::cmp::Ordering::{Greater, Less};
        matches!(
            (o1, o2),
            (Some(Less), Some(Greater)) | (Some(Greater), Some(Less))
        ) && matches!(
            (o3, o4),
            (Some(Less), Some(Greater)) | (Some(Greater), Some(Less))
        )
    }

    /// Whether some input segment on the same line as `s` already crosses `t` at a vertex: `s`
    /// crosses `t` at that same point, so it must reuse the vertex rather than make another.
    fn collinear_shares_crossing(&self, s: u32, t: u32) -> bool {
        let [a, b] = self.inputs[s as usize].map(|v| &self.mesh.pts[v as usize]);
        self.pieces[t as usize].iter().any(|x| {
            self.steiner_owners.get(x).is_some_and(|through| {
                through.iter().any(|&q| {
                    q != s && q != t && {
                        let [c, d] = self.inputs[q as usize].map(|v| &self.mesh.pts[v as usize]);
                        orient2d(a, b, c) == 0.0 && orient2d(a, b, d) == 0.0
                    }
                })
            })
        })
    }

    /// Whether the chains of input segments `s` and `t` already share a vertex.
    fn share_vertex(&self, s: u32, t: u32) -> bool {
        let cs = &self.pieces[s as usize];
        self.pieces[t as usize].iter().any(|v| cs.contains(v))
    }

    /// Splits piece `(a, b)` of `owner` and constrained edge `(u, w)` (owned by `others`) at their
    /// crossing point, which becomes a vertex (`self.last_crossing`); the halves of `(u, w)` are
    /// re-inserted, those of `(a, b)` are left to the caller.
    fn split_at_crossing(
        &mut self,
        owner: u32,
        a: u32,
        b: u32,
        u: u32,
        w: u32,
        others: Vec<u32>,
    ) -> Result<(), Error> {
        let x = self.crossing_point(a, b, u, w)?;
        // Lift the crossed constraint (restoring Delaunay around it), add the crossing point,
        // then put the crossed segment back as two halves through it.
        self.owners.remove(&key(u, w));
        self.unconstrain(u, w);
        self.mesh.legalize(vec![(u, w)]);
        // The rounded point may coincide with an existing vertex.
        let x = match self.insert_point(x) {
            Ok(v) => v,
            Err(existing) => existing,
        };
        self.crossing_vertices.insert(x);
        for &o in &others {
            self.split_piece(o, u, w, x);
            self.pass_through(o, x);
        }
        self.split_piece(owner, a, b, x);
        self.pass_through(owner, x);
        for &o in &others {
            self.insert(o, u, x)?;
            self.insert(o, x, w)?;
        }
        self.last_crossing = x;
        Ok(())
    }

    /// Records that input segment `owner` passes through vertex `v`; if `v` is a crossing vertex,
    /// reports a crossing with every other segment through it.
    fn pass_through(&mut self, owner: u32, v: u32) {
        if !self.crossing_vertices.contains(&v) {
            return;
        }
        let through = self.steiner_owners.entry(v).or_default();
        if through.contains(&owner) {
            return;
        }
        let earlier = through.clone();
        through.push(owner);
        for o in earlier {
            if self.inputs_cross(o, owner) {
                self.crossings.push(Crossing {
                    segments: [o.min(owner), o.max(owner)],
                    point: v,
                });
            }
        }
    }

    /// Records that `v` now splits the piece `(a, b)` of input segment `owner`.
    fn split_piece(&mut self, owner: u32, a: u32, b: u32, v: u32) {
        if v == a || v == b {
            return;
        }
        let chain = &mut self.pieces[owner as usize];
        if chain.contains(&v) {
            // The piece would loop back through a vertex of its own segment: rounded crossing
            // points have bent the pieces too far for the segments to be resolved.
            self.tangled = true;
            return;
        }
        for i in 0..chain.len().saturating_sub(1) {
            if (chain[i], chain[i + 1]) == (a, b) {
                chain.insert(i + 1, v);
                return;
            }
            if (chain[i], chain[i + 1]) == (b, a) {
                chain.insert(i + 1, v);
                return;
            }
        }
    }

    fn constrain(&mut self, owner: u32, a: u32, b: u32) {
        self.mesh.mark_constrained(a, b);
        self.record_owner(owner, a, b);
    }

    fn record_owner(&mut self, owner: u32, a: u32, b: u32) {
        let owners = self.owners.entry(key(a, b)).or_default();
        if !owners.contains(owner) {
            owners.push(owner);
        }
    }

    fn unconstrain(&mut self, a: u32, b: u32) {
        if let Some((t, k)) = self
            .mesh
            .find_edge(a, b)
            .or_else(|| self.mesh.find_edge(b, a))
        {
            self.mesh.tri[t as usize].c &= !(1 << k);
            let nb = self.mesh.tri[t as usize].n[k];
            let kn = self.mesh.neighbor_index(nb, t);
            self.mesh.tri[nb as usize].c &= !(1 << kn);
        }
    }

    /// Adds a new point and inserts it; `Err(v)` if it coincides with vertex `v`.
    /// A point landing exactly on a constrained edge splits it (the mesh marks both halves);
    /// the owners' chains are split here to match.
    fn insert_point(&mut self, p: [f64; 2]) -> Result<u32, u32> {
        let i = self.mesh.push_point(p);
        match self.mesh.insert(i) {
            crate::mesh2::Inserted::New => {
                self.crossing_vertices.insert(i);
                let mut ends = Vec::new();
                for t in self.mesh.star(i) {
                    let tri = self.mesh.tri[t as usize];
                    let k = self.mesh.index_of(t, i);
                    // Edge (i, next) is opposite prev(k).
                    if tri.c & (1 << prev(k)) != 0 {
                        ends.push(tri.v[next(k)]);
                    }
                }
                for x in 0..ends.len() {
                    for y in x + 1..ends.len() {
                        let (p, q) = (ends[x], ends[y]);
                        if let Some(owners) = self.owners.remove(&key(p, q)) {
                            for o in owners.iter() {
                                self.split_piece(o, p, q, i);
                                self.pass_through(o, i);
                            }
                            for half in [key(p, i), key(i, q)] {
                                let entry = self.owners.entry(half).or_default();
                                for o in owners.iter() {
                                    entry.push(o);
                                }
                            }
                        }
                    }
                }
                Ok(i)
            }
            crate::mesh2::Inserted::Duplicate(v) => {
                self.mesh.pop_point();
                Err(v)
            }
        }
    }

    /// The rounded intersection of segments `(a, b)` and `(u, w)`, which cross properly.
    fn crossing_point(&self, a: u32, b: u32, u: u32, w: u32) -> Result<[f64; 2], Error> {
        if self.mesh.pts.len() >= MAX_POINTS {
            return Err(Error::TooManyPoints {
                count: self.mesh.pts.len() + 1,
                max: MAX_POINTS,
            });
        }
        let (pa, pb) = (self.mesh.pts[a as usize], self.mesh.pts[b as usize]);
        let (pu, pw) = (self.mesh.pts[u as usize], self.mesh.pts[w as usize]);
        // Parameter along (u, w) from the exact-sign areas: t = A(a,b,u) / (A(a,b,u) - A(a,b,w)).
        let au = orient2d(&pa, &pb, &pu);
        let aw = orient2d(&pa, &pb, &pw);
        let t = (au / (au - aw)).clamp(0.0, 1.0);
        let mut x = [pu[0] + t * (pw[0] - pu[0]), pu[1] + t * (pw[1] - pu[1])];
        // Keep the rounded point inside the bounding box of both segments.
        for k in 0..2 {
            let lo = pa[k].min(pb[k]).max(pu[k].min(pw[k]));
            let hi = pa[k].max(pb[k]).min(pu[k].max(pw[k]));
            if lo <= hi {
                x[k] = x[k].clamp(lo, hi);
            }
            // A coordinate too small for the exact predicates (see `check_coordinate`) is rounded
            // to zero, which lies in the box too: its bounds are zero or at least that large.
            if x[k].abs() < crate::predicates::MIN_COORDINATE {
                x[k] = 0.0;
            }
        }
        Ok(x)
    }

    /// Walks from vertex `a` towards `b` along a piece of input segment `owner`, returning the
    /// finite triangles crossed (in order) and what stopped the walk: a vertex on the piece, a
    /// vertex exactly on the input segment itself (which a piece bent by a rounded crossing point
    /// can pass beside), or a constrained edge crossing the piece.
    fn trace(&self, owner: u32, a: u32, b: u32) -> (Vec<u32>, Obstruction) {
        let m = &self.mesh;
        let pa = m.pts[a as usize];
        let pb = m.pts[b as usize];
        let [sa, sb] = self.inputs[owner as usize];
        let bent = !(self.on_input_line(owner, a) && self.on_input_line(owner, b));
        let (ps, pe) = (m.pts[sa as usize], m.pts[sb as usize]);
        let along =
            |p: &[f64; 2]| (p[0] - ps[0]) * (pe[0] - ps[0]) + (p[1] - ps[1]) * (pe[1] - ps[1]);
        let (ta, tb) = (along(&pa), along(&pb));
        // A vertex exactly on the input segment, strictly between the piece's ends.
        let on_input = |v: u32| {
            let pv = &m.pts[v as usize];
            bent && orient2d(&ps, &pe, pv) == 0.0 && {
                let tv = along(pv);
                (ta < tv && tv < tb) || (tb < tv && tv < ta)
            }
        };
        m.walk_segment(a, b, on_input)
    }

    /// Makes `(a, v)` an edge by flipping the edges it crosses (Sloan, "A fast algorithm for
    /// generating constrained Delaunay triangulations", 1993), then restores the constrained
    /// Delaunay property around the new edges by Lawson flips. `crossed` lists the triangles the
    /// segment passes through, in order; no vertex lies on the open segment.
    ///
    /// Flipping never deletes a vertex, which matters: the triangles a segment crosses can
    /// surround a vertex that the segment does not touch, so deleting them and retriangulating
    /// the two sides would lose it.
    fn retriangulate(&mut self, a: u32, v: u32, crossed: &[u32]) {
        self.mesh.force_edge(a, v, crossed);
    }
}

impl Mesh2 {
    /// Makes `(a, v)` a constrained edge by flipping the edges the segment crosses (`crossed`
    /// lists the triangles it passes through, in order; no vertex lies on the open segment), then
    /// restores the constrained Delaunay property around the new edges by Lawson flips.
    pub(crate) fn force_edge(&mut self, a: u32, v: u32, crossed: &[u32]) {
        let m = self;
        let (pa, pv) = (m.pts[a as usize], m.pts[v as usize]);
        let mut queue: std::collections::VecDeque<(u32, u32)> = crossed
            .windows(2)
            .map(|pair| {
                let tv = m.tri[pair[0] as usize].v;
                let k = m.neighbor_index(pair[0], pair[1]);
                (tv[next(k)], tv[prev(k)])
            })
            .collect();
        let mut fresh = Vec::new();
        let mut stalls = 0usize;
        while let Some((u, w)) = queue.pop_front() {
            let Some((t, k)) = m.find_edge(u, w) else {
                continue;
            };
            let tv = m.tri[t as usize].v;
            let x = tv[k];
            let nb = m.tri[t as usize].n[k];
            let d = m.tri[nb as usize].v[m.neighbor_index(nb, t)];
            let (px, pu, pw, pd) = (
                m.pts[x as usize],
                m.pts[u as usize],
                m.pts[w as usize],
                m.pts[d as usize],
            );
            // t = [x, u, w], nb = [d, w, u]; the flip makes [x, u, d] and [x, d, w].
            let convex = orient2d(&px, &pu, &pd) > 0.0 && orient2d(&px, &pd, &pw) > 0.0;
            if !convex {
                queue.push_back((u, w));
                stalls += 1;
                if stalls > 4 * (queue.len() + 1) * (queue.len() + 1) {
                    // Sloan's argument guarantees progress; this guard only protects against a
                    // corrupted mesh.
                    break;
                }
                continue;
            }
            stalls = 0;
            m.flip(t, k);
            let ox = orient2d(&pa, &pv, &px);
            let od = orient2d(&pa, &pv, &pd);
            if (ox > 0.0 && od < 0.0) || (ox < 0.0 && od > 0.0) {
                queue.push_back((x, d));
            } else {
                fresh.push((x, d));
            }
        }
        fresh.retain(|&(p, q)| !((p == a && q == v) || (p == v && q == a)));
        // The new edge is constrained before legalizing, so it is never flipped away.
        m.mark_constrained(a, v);
        m.legalize(fresh);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::order::SplitMix64;

    #[test]
    fn random_small_cases_keep_the_mesh_valid() {
        let mut rng = SplitMix64::new(3);
        let only: Option<usize> = std::env::var("CASE").ok().and_then(|s| s.parse().ok());
        for case in 0..3000 {
            let n = 6 + rng.below(40);
            let grid = case % 2 == 0;
            let points: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    if grid {
                        [rng.below(6) as f64, rng.below(6) as f64]
                    } else {
                        [
                            rng.next_u64() as f64 / 2f64.powi(64),
                            rng.next_u64() as f64 / 2f64.powi(64),
                        ]
                    }
                })
                .collect();
            let segments: Vec<[u32; 2]> = (0..rng.below(10))
                .map(|_| [rng.below(n) as u32, rng.below(n) as u32])
                .filter(|[a, b]| points[*a as usize] != points[*b as usize])
                .collect();
            if only.is_some_and(|c| c != case) {
                continue;
            }
            match constrained_delaunay_2d(&points, &segments) {
                Ok(cdt) => cdt.triangulation().validate().unwrap(),
                Err(Error::Degenerate { .. } | Error::TooFewPoints { .. }) => {}
                Err(e) => panic!("{e}"),
            }
        }
    }
}
