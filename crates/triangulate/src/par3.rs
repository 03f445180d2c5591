//! Inserting one BRIO round of points into a 3D mesh on two threads.
//!
//! The round's points are sorted along the Hilbert curve, so its first half and its second half
//! lie in two parts of space separated by a surface of small area. Every vertex of the mesh is
//! given the *side* of the curve it lies on (its Hilbert key below or above the round's median
//! key), and a tetrahedron *belongs* to a side when all its finite vertices lie on that side;
//! the others are *mixed*. Each thread inserts the points of one side, by the same Bowyer–Watson
//! step as a sequential build, as long as the point's walk and its conflict region stay within
//! the tetrahedra of its side; a point whose walk or cavity would reach a mixed tetrahedron is
//! *deferred* and inserted afterwards on one thread.
//!
//! Why the threads cannot disturb each other:
//!
//! * Two tetrahedra sharing a facet share at least two finite vertices, so a tetrahedron of one
//!   side is never adjacent to one of the other side: a thread reaches only its own and mixed
//!   tetrahedra.
//! * A thread destroys only its own tetrahedra, and the tetrahedra it creates join the new point
//!   (of its side) to facets of its own tetrahedra: they belong to its side too. Mixed
//!   tetrahedra are never destroyed or created during the phase, so their vertices are fixed.
//! * Of a mixed tetrahedron, a thread reads only the vertices (and, for a mixed ghost, the
//!   neighbour under its hull facet, which is mixed as well and so never replaced), and it
//!   writes only the neighbour entry of a facet shared with one of its own tetrahedra. The two
//!   threads therefore never write the same word, and each reads only words that it alone
//!   writes or that nobody writes.
//! * Each thread takes new slots from a range of fresh slots reserved for it and from the slots
//!   it freed itself.
//!
//! So each thread's work depends only on its own points and the mesh at the start of the
//! phase, never on timing: which points are deferred, and every slot id, are the same on every
//! run and for any number of threads (with one thread the two halves simply run one after the
//! other). The final tetrahedra are the (perturbed, hence unique) Delaunay tetrahedralization,
//! as for any insertion order.

use std::ops::Range;

use rayon::prelude::*;

use crate::Error;
use crate::mesh3::{CavityScratch, DEAD, GHOST, Inserted, MAX_SLOTS, Mesh3, NONE, Walk};

/// Rounds with fewer points than this are inserted on one thread: below it the deferred points
/// near the dividing surface are too large a share of the round.
pub(crate) const PARALLEL_ROUND: usize = 1 << 15;

/// Fresh slots reserved per point of a side: a point adds about 6.75 tetrahedra to a uniform
/// mesh; a side that runs out defers its remaining points.
const SLOTS_PER_POINT: usize = 7;

/// Whether tetrahedron vertices `v` all lie on side `side` (the vertex at infinity aside).
/// Dead slots and vertices not yet sided (ids past `sides`) belong to no side.
#[inline]
fn belongs(v: [u32; 4], sides: &[u8], side: u8) -> bool {
    v[0] != DEAD
        && v.iter()
            .all(|&x| x == GHOST || sides.get(x as usize) == Some(&side))
}

/// A worker on cache lines of its own. The two workers' fields (the scratch buffers' lengths,
/// the walk start, the counters) change at every insertion; side by side in one array they
/// shared a cache line, and that false sharing slowed one thread by up to a quarter.
#[repr(align(128))]
struct Padded<T>(T);

/// One thread's state while it inserts the points of its side.
struct SideWorker<'a> {
    side: u8,
    sides: &'a [u8],
    scratch: CavityScratch,
    /// Slots this worker freed, reused first.
    free: Vec<u32>,
    /// Scratch: the slots of the tetrahedra an insertion creates.
    ids: Vec<u32>,
    /// Fresh slots reserved for this worker.
    fresh: Range<u32>,
    /// A live finite tetrahedron of this side to start the next walk from, or [`NONE`].
    last: u32,
    rng: u32,
    /// Points left for the sequential pass, in order.
    deferred: Vec<u32>,
    /// `(point, vertex)` for points equal to an existing vertex.
    duplicates: Vec<(u32, u32)>,
    /// Change of the mesh's live and ghost tetrahedron counts.
    live_delta: isize,
    ghost_delta: isize,
}

impl SideWorker<'_> {
    /// Inserts `points` (of this side) in order, deferring those it cannot insert alone.
    fn run(&mut self, mesh: &Mesh3, points: impl Iterator<Item = u32>) {
        for i in points {
            match self.try_insert(mesh, i) {
                Some(Inserted::New) => {}
                Some(Inserted::Duplicate(v)) => self.duplicates.push((i, v)),
                None => self.deferred.push(i),
            }
        }
    }

    /// Inserts point `i` if its walk and cavity stay on this side and the reserved slots
    /// suffice; `None` (mesh untouched) otherwise.
    fn try_insert(&mut self, mesh: &Mesh3, i: u32) -> Option<Inserted> {
        if self.last == NONE {
            return None;
        }
        let p = mesh.pts[i as usize];
        let owns = |t: u32| belongs(mesh.tets[t as usize].v(), self.sides, self.side);
        let mut rng = self.rng;
        let walk = mesh.walk_within(&p, self.last, &mut rng, owns);
        self.rng = rng;
        let seed = match walk? {
            Walk::Inside(t) => {
                for v in mesh.tets[t as usize].v() {
                    if mesh.pts[v as usize] == p {
                        return Some(Inserted::Duplicate(v));
                    }
                }
                t
            }
            Walk::Outside(g) => g,
        };
        let complete = mesh.search_cavity(i, seed, &mut self.scratch, owns);
        self.scratch.clear_marks();
        let needed = self.scratch.boundary.len();
        let available = self.scratch.cavity.len() + self.free.len() + self.fresh.len();
        if !complete || needed > available {
            return None;
        }
        let cavity = &self.scratch.cavity;
        for &t in cavity {
            if mesh.tets[t as usize].vk(3) == GHOST {
                self.ghost_delta -= 1;
            }
        }
        self.live_delta += needed as isize - cavity.len() as isize;
        // New tetrahedra take the cavity's slots first, then freed ones, then fresh ones.
        let reused = needed.min(cavity.len());
        for &t in &cavity[reused..] {
            mesh.tets[t as usize].set_v([DEAD; 4]);
            self.free.push(t);
        }
        let extra = needed - reused;
        let from_free = extra.min(self.free.len());
        let mut ids = std::mem::take(&mut self.ids);
        ids.clear();
        ids.extend_from_slice(&cavity[..reused]);
        ids.extend(self.free.drain(self.free.len() - from_free..));
        ids.extend(self.fresh.by_ref().take(extra - from_free));
        for (&t, b) in ids.iter().zip(&self.scratch.boundary) {
            mesh.tets[t as usize].set_v(b.v);
            if b.v[3] == GHOST {
                self.ghost_delta += 1;
            }
        }
        self.scratch.link(&mesh.tets, &ids);

        // Start the next walk in a finite new tetrahedron (one always exists: the star of
        // the new point is a closed surface, not all of it at infinity).
        if let Some(&t) = ids.iter().find(|&&t| mesh.tets[t as usize].vk(3) != GHOST) {
            self.last = t;
        }
        self.ids = ids;
        Some(Inserted::New)
    }
}

/// A live finite tetrahedron of side `side` to start that side's walks from: the one the walk
/// to one of its points ends in, trying points from the middle of the list outwards (the first
/// points along the curve lie next to the other side), else any.
fn start_for(mesh: &mut Mesh3, sides: &[u8], side: u8, points: &[u32]) -> u32 {
    let probes = (1..=4).flat_map(|level| {
        let parts = 1usize << level;
        (1..parts).step_by(2).map(move |j| points.len() * j / parts)
    });
    for at in probes {
        let Some(&i) = points.get(at) else { continue };
        let p = mesh.pts[i as usize];
        let t = match mesh.walk(&p, NONE) {
            Walk::Inside(t) => t,
            Walk::Outside(g) => mesh.tets[g as usize].nk(3) >> 2,
        };
        if belongs(mesh.tets[t as usize].v(), sides, side) {
            return t;
        }
    }
    (0..mesh.tets.len() as u32)
        .find(|&t| {
            let v = mesh.tets[t as usize].v();
            v[3] != GHOST && belongs(v, sides, side)
        })
        .unwrap_or(NONE)
}

/// Inserts the points `round` (mesh point ids, sorted along the curve; `keys` are the Hilbert
/// keys of all mesh points) into `mesh`, skipping `skip`, on two threads and then one (see the
/// module documentation). Returns `(point, vertex)` for the points that equal an existing
/// vertex.
///
/// The points deferred by the first pass lie along the surface between the two halves of the
/// curve; a second two-thread pass divides them again by a plane across that surface, so that
/// only the few near both surfaces are left for one thread.
///
/// # Errors
///
/// [`Error::TooManySimplices`] if the mesh would outgrow [`MAX_SLOTS`].
pub(crate) fn insert_round(
    mesh: &mut Mesh3,
    round: Range<usize>,
    keys: &[u64],
    skip: [u32; 4],
) -> Result<Vec<(u32, u32)>, Error> {
    let wanted = |i: &u32| !skip.contains(i);
    let median = keys[round.start + round.len() / 2];
    let split = round.start + keys[round.clone()].partition_point(|&k| k < median);
    let halves: [Vec<u32>; 2] = [
        (round.start as u32..split as u32).filter(wanted).collect(),
        (split as u32..round.end as u32).filter(wanted).collect(),
    ];
    let sides: Vec<u8> = keys.par_iter().map(|&k| u8::from(k >= median)).collect();
    let mut duplicates = Vec::new();
    let mut deferred = insert_on_two_threads(mesh, halves, &sides, &mut duplicates);
    if deferred.len() >= SECOND_PASS {
        let (axis, cut) = crossing_plane(&mesh.pts, &deferred);
        let sides: Vec<u8> = mesh
            .pts
            .par_iter()
            .map(|p| u8::from(p[axis] >= cut))
            .collect();
        let (upper, lower): (Vec<u32>, Vec<u32>) =
            deferred.iter().partition(|&&i| sides[i as usize] == 1);
        deferred = insert_on_two_threads(mesh, [lower, upper], &sides, &mut duplicates);
    }
    duplicates.extend(insert_sequentially(mesh, deferred.into_iter())?);
    Ok(duplicates)
}

/// Boundary facets each worker's buffers have room for from the start (cavities of a uniform
/// mesh have about 30).
const RESERVED_FACETS: usize = 512;

/// Deferred points of a first pass from which a second pass pays.
const SECOND_PASS: usize = 1 << 12;

/// A plane `x[axis] = cut` dividing `points` in two: across their widest extent, at the median.
fn crossing_plane(pts: &[[f64; 3]], points: &[u32]) -> (usize, f64) {
    let extent = |k: usize| {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                let x = pts[i as usize][k];
                (lo.min(x), hi.max(x))
            });
        hi - lo
    };
    let axis = (0..3)
        .max_by(|&a, &b| extent(a).total_cmp(&extent(b)))
        .unwrap_or(0);
    let mut coords: Vec<f64> = points.iter().map(|&i| pts[i as usize][axis]).collect();
    let mid = coords.len() / 2;
    let (_, &mut cut, _) = coords.select_nth_unstable_by(mid, f64::total_cmp);
    (axis, cut)
}

/// Inserts `halves[s]` (points of side `s` of `sides`, each in order) on two threads, one per
/// side. Records duplicates in `duplicates`; returns the points deferred, side 0's first.
fn insert_on_two_threads(
    mesh: &mut Mesh3,
    halves: [Vec<u32>; 2],
    sides: &[u8],
    duplicates: &mut Vec<(u32, u32)>,
) -> Vec<u32> {
    let reserve: [usize; 2] = halves.each_ref().map(|h| SLOTS_PER_POINT * h.len() + 1024);
    let base = mesh.tets.len();
    if base + reserve[0] + reserve[1] > MAX_SLOTS {
        // The sequential insertion reports the overflow when it happens.
        return halves.into_iter().flatten().collect();
    }
    let starts = [
        start_for(mesh, sides, 0, &halves[0]),
        start_for(mesh, sides, 1, &halves[1]),
    ];
    mesh.grow_dead(reserve[0] + reserve[1]);
    let mut free = mesh.take_free();
    let free_1 = free.split_off(free.len() / 2);
    let fresh = [
        base as u32..(base + reserve[0]) as u32,
        (base + reserve[0]) as u32..(base + reserve[0] + reserve[1]) as u32,
    ];
    let slots = mesh.tets.len();
    let [scratch_0, scratch_1] = std::mem::take(&mut mesh.side_scratch);
    let worker = |side: u8, free: Vec<u32>, mut scratch: CavityScratch| {
        scratch.fit(slots);
        scratch.reserve(RESERVED_FACETS);
        SideWorker {
            side,
            sides,
            scratch,
            free,
            ids: Vec::with_capacity(RESERVED_FACETS),
            fresh: fresh[side as usize].clone(),
            last: starts[side as usize],
            rng: 0x9e37_79b9 ^ u32::from(side),
            deferred: Vec::new(),
            duplicates: Vec::new(),
            live_delta: 0,
            ghost_delta: 0,
        }
    };
    let mut workers = [
        Padded(worker(0, free, scratch_0)),
        Padded(worker(1, free_1, scratch_1)),
    ];
    {
        let shared: &Mesh3 = mesh;
        let [Padded(w0), Padded(w1)] = &mut workers;
        rayon::join(
            || w0.run(shared, halves[0].iter().copied()),
            || w1.run(shared, halves[1].iter().copied()),
        );
    }
    let mut deferred = Vec::new();
    let mut free = Vec::new();
    for (s, Padded(w)) in workers.into_iter().enumerate() {
        mesh.side_scratch[s] = w.scratch;
        mesh.adjust_counts(w.live_delta, w.ghost_delta);
        if w.last != NONE {
            mesh.set_last(w.last);
        }
        free.extend(w.free);
        free.extend(w.fresh.rev());
        duplicates.extend(w.duplicates);
        deferred.extend(w.deferred);
    }
    mesh.give_free(free);
    deferred
}

/// Inserts `points` one by one; returns `(point, vertex)` for duplicates.
pub(crate) fn insert_sequentially(
    mesh: &mut Mesh3,
    points: impl Iterator<Item = u32>,
) -> Result<Vec<(u32, u32)>, Error> {
    let mut duplicates = Vec::new();
    for i in points {
        if let Inserted::Duplicate(v) = mesh.insert(i)? {
            duplicates.push((i, v));
        }
    }
    Ok(duplicates)
}

#[cfg(test)]
mod tests {
    use crate::order::SplitMix64;
    use crate::tri3::{Built, build_mesh_with};
    use crate::{Triangulation3, delaunay_3d};

    /// The tetrahedra of a build as sorted input-index quadruples, each rotated to an even
    /// permutation starting at its smallest vertex.
    fn tetrahedron_set(points: &[[f64; 3]], built: &Built) -> Vec<[u32; 4]> {
        let t = Triangulation3::from_mesh(
            &built.mesh,
            Some(&built.order),
            points.to_vec(),
            &built.representative,
        );
        t.validate().unwrap();
        let mut set: Vec<[u32; 4]> = t
            .tetrahedra()
            .iter()
            .map(|&v| {
                // Even permutations keep the orientation.
                let rots = [
                    [v[0], v[1], v[2], v[3]],
                    [v[1], v[0], v[3], v[2]],
                    [v[2], v[3], v[0], v[1]],
                    [v[3], v[2], v[1], v[0]],
                ];
                let r = rots.iter().min_by_key(|r| r[0]).unwrap();
                // Then rotate the last three so the second is smallest.
                let tail = [[r[1], r[2], r[3]], [r[2], r[3], r[1]], [r[3], r[1], r[2]]];
                let s = tail.iter().min().unwrap();
                [r[0], s[0], s[1], s[2]]
            })
            .collect();
        set.sort_unstable();
        set
    }

    fn check_parallel_equals_sequential(points: &[[f64; 3]]) {
        let sequential = build_mesh_with(points, usize::MAX).unwrap();
        let parallel = build_mesh_with(points, 64).unwrap();
        assert_eq!(sequential.representative, parallel.representative);
        assert_eq!(
            tetrahedron_set(points, &sequential),
            tetrahedron_set(points, &parallel)
        );
        assert_eq!(
            parallel.mesh.finite_count(),
            parallel.mesh.finite_tetrahedra().count()
        );
        assert_eq!(
            parallel.mesh.ghost_count(),
            parallel.mesh.ghost_tetrahedra().count()
        );
    }

    fn uniform(n: usize, seed: u64) -> Vec<[f64; 3]> {
        let mut rng = SplitMix64::new(seed);
        let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        (0..n).map(|_| [unit(), unit(), unit()]).collect()
    }

    #[test]
    fn parallel_rounds_give_the_sequential_tetrahedra_on_random_points() {
        for seed in 0..4 {
            check_parallel_equals_sequential(&uniform(6000, seed));
        }
    }

    #[test]
    fn parallel_rounds_give_the_sequential_tetrahedra_on_degenerate_points() {
        // A grid (cospherical everywhere) with every point twice, and a clustered set.
        let mut grid: Vec<[f64; 3]> = (0..12 * 12 * 12)
            .map(|i| [(i % 12) as f64, (i / 12 % 12) as f64, (i / 144) as f64])
            .collect();
        grid.extend(grid.clone());
        check_parallel_equals_sequential(&grid);
        let mut clustered = uniform(3000, 9);
        clustered.extend(uniform(3000, 10).iter().map(|p| p.map(|x| 0.5 + x * 1e-3)));
        check_parallel_equals_sequential(&clustered);
    }

    #[test]
    fn parallel_builds_are_deterministic() {
        let points = uniform(50_000, 3);
        let a = delaunay_3d(&points).unwrap();
        let b = delaunay_3d(&points).unwrap();
        assert_eq!(a.tetrahedra(), b.tetrahedra());
        assert_eq!(a.neighbors(), b.neighbors());
        // With one thread the two sides run one after the other, to the same result.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let c = pool.install(|| delaunay_3d(&points)).unwrap();
        assert_eq!(a.tetrahedra(), c.tetrahedra());
    }
}
