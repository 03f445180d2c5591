//! Parallel divide and conquer for large 2D point sets, giving exactly the sequential result.
//!
//! The perturbed Delaunay triangulation `DT(P)` is unique, and a triangle belongs to it exactly
//! when its (perturbed) circumcircle is empty of the other points of `P`. So:
//!
//! 1. Cut `P` into vertical strips `P_1, …, P_k` at lexicographic quantiles (equal points always
//!    fall into the same strip) and triangulate the strips in parallel with the sequential code.
//! 2. A triangle of `DT(P_j)` whose closed circumdisk lies strictly inside the open slab between
//!    the neighbouring strips' points contains no point of any other strip, so it is in `DT(P)`:
//!    it is *final*. The test is a floating-point computation with a rigorous error bound
//!    ([`disk_within`]); in doubt a triangle is not final.
//! 3. The *seam* points `S` are the vertices of all other triangles of the strips, ghosts included
//!    (so every strip's hull vertex is in `S`, and the hull of `S` is the hull of `P`). A vertex not
//!    in `S` has only final triangles around it in its strip, and these are its whole star in
//!    `DT(P)`; so every triangle of `DT(P)` that is not final has its vertices in `S`, and being
//!    empty of `P` it is empty of `S`: it is a triangle of `DT(S)`, which the sequential code
//!    builds.
//! 4. `DT(S)` tiles the hull; its triangles inside the union `F` of the final triangles are
//!    dropped, the others kept. The boundary edges of `F` are edges of both `DT(P)` and `DT(S)`
//!    (*barriers*): the triangles of `DT(S)` on the `F` side of a barrier seed a flood fill that
//!    does not cross barriers, and marks exactly the triangles inside `F`.
//! 5. The final triangles and the kept seam triangles (with `DT(S)`'s ghosts, which are `DT(P)`'s)
//!    are stitched along the barriers into one [`Mesh2`].
//!
//! Any inconsistency (a degenerate strip, a barrier missing from `DT(S)`, a count that does not
//! match Euler's formula) makes [`build_parallel`] return `None`, and the caller falls back to
//! the sequential build.

use rayon::prelude::*;

use crate::mesh2::{DEAD, GHOST, Mesh2, NONE, Storage, Tri, next, prev};
use crate::predicates::lex_cmp;
use crate::tri2::{Built, build_sequential, build_sequential_in};

/// Smallest strip worth building on its own.
const MIN_STRIP: usize = 64;

/// Unit roundoff of `f64`.
const U: f64 = f64::EPSILON / 2.0;

/// A computed value `v` with a bound `e` on its distance from the exact value.
#[derive(Debug, Clone, Copy)]
struct Approx {
    v: f64,
    e: f64,
}

impl Approx {
    fn exact(v: f64) -> Self {
        Approx { v, e: 0.0 }
    }

    fn add(self, o: Approx) -> Self {
        let v = self.v + o.v;
        Approx {
            v,
            e: self.e + o.e + U * v.abs(),
        }
    }

    fn sub(self, o: Approx) -> Self {
        let v = self.v - o.v;
        Approx {
            v,
            e: self.e + o.e + U * v.abs(),
        }
    }

    fn mul(self, o: Approx) -> Self {
        let v = self.v * o.v;
        Approx {
            v,
            e: self.v.abs() * o.e + o.v.abs() * self.e + self.e * o.e + U * v.abs(),
        }
    }
}

/// Values below this are treated as possibly underflowed (their rounding error is then not
/// relative), so the disk test gives up on them.
const TINY: f64 = 1e-270;

/// Whether the closed circumdisk of the counter-clockwise triangle `a, b, c` lies strictly
/// inside the open slab `lo < x < hi` (either bound may be infinite). Errs only towards `false`.
///
/// With `b, c` relative to `a`, `D = 2 (b × c) > 0` and the circumcentre `a + (Nx, Ny) / D`,
/// `Nx = c_y |b|² - b_y |c|²`, `Ny = b_x |c|² - c_x |b|²`, the radius is `√(Nx² + Ny²) / D`, so
/// the disk stays left of `hi` exactly when `L = (hi - a_x) D - Nx > 0` and `L² > Nx² + Ny²`
/// (and symmetrically for `lo`): polynomials, evaluated with tracked error bounds.
pub(crate) fn disk_within(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], lo: f64, hi: f64) -> bool {
    let ax = Approx::exact(a[0]);
    let ay = Approx::exact(a[1]);
    let bx = Approx::exact(b[0]).sub(ax);
    let by = Approx::exact(b[1]).sub(ay);
    let cx = Approx::exact(c[0]).sub(ax);
    let cy = Approx::exact(c[1]).sub(ay);
    let b2 = bx.mul(bx).add(by.mul(by));
    let c2 = cx.mul(cx).add(cy.mul(cy));
    let det = bx.mul(cy).sub(by.mul(cx));
    let d = det.add(det);
    let nx = cy.mul(b2).sub(by.mul(c2));
    let ny = bx.mul(c2).sub(cx.mul(b2));
    let q = nx.mul(nx).add(ny.mul(ny));
    // An upper bound on Nx² + Ny², rounded up.
    let q_hi = (q.v + 2.0 * q.e) * (1.0 + 8.0 * U);
    // `l` must be certainly positive with `l²` certainly above `q`.
    let clears = |l: Approx| {
        let l_lo = l.v - 2.0 * l.e;
        l_lo > TINY && q.v > TINY && l_lo * l_lo * (1.0 - 8.0 * U) > q_hi
    };
    if hi.is_finite() && !clears(Approx::exact(hi).sub(ax).mul(d).sub(nx)) {
        return false;
    }
    if lo.is_finite() && !clears(nx.sub(Approx::exact(lo).sub(ax).mul(d))) {
        return false;
    }
    true
}

/// A boundary edge `u → w` of the final region (global vertex ids) with the final triangle on
/// its left: that triangle's global slot and the edge's index in it.
type Barrier = (u32, u32, u32, u8);

/// One strip: its input indices (increasing) and its triangulation.
struct Strip {
    /// Strip-local point index → input index.
    input: Vec<u32>,
    built: Built,
    /// First global vertex id and first global triangle slot of this strip.
    vertex_offset: u32,
    slot_offset: u32,
    /// Per triangle slot: whether it is a final triangle.
    final_tri: Vec<bool>,
    /// The live slots that are not final (ghosts included), increasing.
    nonfinal: Vec<u32>,
}

/// Lexicographic split points cutting `points` into about `pieces` strips of similar size.
fn split_points(points: &[[f64; 2]], pieces: usize) -> Vec<[f64; 2]> {
    let n = points.len();
    let m = n.min(2048 * pieces);
    let mut sample: Vec<[f64; 2]> = (0..m).map(|i| points[i * n / m]).collect();
    sample.sort_unstable_by(lex_cmp);
    let mut splits: Vec<[f64; 2]> = (1..pieces).map(|i| sample[i * m / pieces]).collect();
    splits.dedup_by(|a, b| lex_cmp(a, b).is_eq());
    splits
}

/// Builds the triangulation of `points` (already checked) from `pieces` strips in parallel;
/// `None` when the input does not split well or anything is inconsistent (the caller then builds
/// sequentially).
pub(crate) fn build_parallel(points: &[[f64; 2]], pieces: usize) -> Option<Built> {
    let n = points.len();
    let splits = split_points(points, pieces);
    let k = splits.len() + 1;
    if k < 2 {
        return None;
    }
    // Partition, keeping input order inside each strip; record each strip's x-range.
    let mut input: Vec<Vec<u32>> = vec![Vec::with_capacity(n / k + n / 8); k];
    let mut min_x = vec![f64::INFINITY; k];
    let mut max_x = vec![f64::NEG_INFINITY; k];
    for (i, p) in points.iter().enumerate() {
        let s = splits.partition_point(|q| lex_cmp(q, p).is_le());
        input[s].push(i as u32);
        min_x[s] = min_x[s].min(p[0]);
        max_x[s] = max_x[s].max(p[0]);
    }
    if input.iter().any(|v| v.len() < MIN_STRIP) {
        return None;
    }
    // The open slab strip j's final triangles must stay in: beyond every other strip's points.
    let slab: Vec<(f64, f64)> = (0..k)
        .map(|j| {
            let lo = max_x[..j].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let hi = min_x[j + 1..].iter().copied().fold(f64::INFINITY, f64::min);
            (lo, hi)
        })
        .collect();
    // The strips' long-lived arrays are allocated here, on the calling thread: blocks allocated by
    // a worker can stay in its allocator arena after they are freed, and the stitched mesh reuses
    // the first strip's slot array in place.
    let storage: Vec<Storage> = input
        .iter()
        .enumerate()
        .map(|(j, v)| Storage::with_room(v.len(), if j == 0 { n } else { v.len() }))
        .collect();
    type StripBuild = Option<(Built, Vec<bool>, Vec<u32>)>;
    let built: Vec<StripBuild> = input
        .par_iter()
        .zip(slab.par_iter())
        .zip(storage.into_par_iter())
        .map(|((idx, &(lo, hi)), storage)| {
            let pts: Vec<[f64; 2]> = idx.iter().map(|&i| points[i as usize]).collect();
            let built = build_sequential_in(&pts, storage).ok()?;
            let m = &built.mesh;
            let final_tri = m
                .tri
                .iter()
                .map(|t| {
                    t.v[0] != DEAD && t.v[2] != GHOST && {
                        let [a, b, c] = t.v.map(|v| &m.pts[v as usize]);
                        disk_within(a, b, c, lo, hi)
                    }
                })
                .collect::<Vec<bool>>();
            let nonfinal = (0..m.tri.len() as u32)
                .filter(|&t| m.tri[t as usize].v[0] != DEAD && !final_tri[t as usize])
                .collect();
            Some((built, final_tri, nonfinal))
        })
        .collect();
    let mut strips = Vec::with_capacity(k);
    let (mut vertex_offset, mut slot_offset) = (0u32, 0u32);
    for (idx, b) in input.into_iter().zip(built) {
        let (built, final_tri, nonfinal) = b?;
        let (nv, nt) = (built.mesh.pts.len() as u32, built.mesh.tri.len() as u32);
        strips.push(Strip {
            input: idx,
            built,
            vertex_offset,
            slot_offset,
            final_tri,
            nonfinal,
        });
        vertex_offset += nv;
        slot_offset = slot_offset.checked_add(nt)?;
    }
    stitch(points, strips)
}

/// Steps 3–5 of the module documentation.
fn stitch(points: &[[f64; 2]], mut strips: Vec<Strip>) -> Option<Built> {
    let n = points.len();
    // Seam vertices (global ids, increasing) and barriers (global directed edge u → w with the
    // final triangle on its left, that triangle's global slot and edge index).
    let per_strip: Vec<(Vec<u32>, Vec<Barrier>)> = strips
        .par_iter()
        .map(|s| {
            let m = &s.built.mesh;
            let mut seam = vec![false; m.pts.len()];
            let mut barriers = Vec::new();
            for &t in &s.nonfinal {
                let tr = &m.tri[t as usize];
                for e in 0..3 {
                    if tr.v[e] != GHOST {
                        seam[tr.v[e] as usize] = true;
                    }
                    let nb = tr.n[e];
                    if s.final_tri[nb as usize] {
                        let k = m.neighbor_index(nb, t);
                        let nv = m.tri[nb as usize].v;
                        barriers.push((
                            nv[next(k)] + s.vertex_offset,
                            nv[prev(k)] + s.vertex_offset,
                            nb + s.slot_offset,
                            k as u8,
                        ));
                    }
                }
            }
            let seam = (0..m.pts.len() as u32)
                .filter(|&v| seam[v as usize])
                .map(|v| v + s.vertex_offset)
                .collect();
            (seam, barriers)
        })
        .collect();
    let mut seam_ids = Vec::new();
    let mut barriers = Vec::new();
    for (s, b) in per_strip {
        seam_ids.extend(s);
        barriers.extend(b);
    }
    // A seam this large (points on a circle, say) saves nothing over the sequential build.
    if n >= 20_000 && seam_ids.len() > n / 3 {
        return None;
    }
    // Global vertex id → point.
    let global_point = |g: u32| -> [f64; 2] {
        let j = strips.partition_point(|s| s.vertex_offset <= g) - 1;
        strips[j].built.mesh.pts[(g - strips[j].vertex_offset) as usize]
    };
    let seam_pts: Vec<[f64; 2]> = seam_ids.iter().map(|&g| global_point(g)).collect();
    let seam = build_sequential(&seam_pts).ok()?;
    let mut sm = seam.mesh;
    // Seam-list index → seam mesh vertex.
    let mut seam_vertex = vec![NONE; seam_ids.len()];
    for (k, &i) in seam.to_input.iter().enumerate() {
        seam_vertex[i as usize] = k as u32;
    }
    let to_seam = |g: u32| -> Option<u32> {
        let i = seam_ids.binary_search(&g).ok()?;
        Some(seam_vertex[i])
    };
    // Locate every barrier in DT(S): the triangle on the final side is inside F; the one across
    // is kept and gets the final triangle as its neighbour.
    let mut inside = vec![false; sm.tri.len()];
    let mut stack = Vec::new();
    // (kept seam slot, its edge index, final global slot, final edge index)
    let mut links: Vec<(u32, u8, u32, u8)> = Vec::with_capacity(barriers.len());
    for &(u, w, gt, ge) in &barriers {
        let (su, sw) = (to_seam(u)?, to_seam(w)?);
        let (ts, ks) = sm.find_edge(su, sw)?;
        let out = sm.tri[ts as usize].n[ks];
        let ko = sm.neighbor_index(out, ts);
        sm.tri[ts as usize].c |= 1 << ks;
        sm.tri[out as usize].c |= 1 << ko;
        if !inside[ts as usize] {
            inside[ts as usize] = true;
            stack.push(ts);
        }
        links.push((out, ko as u8, gt, ge));
    }
    while let Some(t) = stack.pop() {
        let tr = sm.tri[t as usize];
        if tr.v[2] == GHOST {
            return None;
        }
        for e in 0..3 {
            let nb = tr.n[e];
            if tr.c & (1 << e) == 0 && !inside[nb as usize] {
                inside[nb as usize] = true;
                stack.push(nb);
            }
        }
    }
    if links.iter().any(|l| inside[l.0 as usize]) {
        return None;
    }
    let kept: Vec<u32> = (0..sm.tri.len() as u32)
        .filter(|&t| sm.is_alive(t) && !inside[t as usize])
        .collect();
    // Euler's formula for the stitched triangulation: T = 2V - h - 2, where the kept seam
    // triangles are T - finals finite ones and h ghosts.
    let vertices: usize = strips
        .iter()
        .map(|s| s.built.mesh.vt.iter().filter(|&&t| t != NONE).count())
        .sum();
    let finals: usize = strips
        .iter()
        .map(|s| s.final_tri.iter().filter(|&&f| f).count())
        .sum();
    if finals + kept.len() + 2 != 2 * vertices {
        return None;
    }
    // Assemble the slots: the first strip's array in place, the others' appended with their
    // ids shifted; marks are kept (the mesh's generation starts above all of them).
    let generation = strips
        .iter()
        .map(|s| s.built.mesh.generation())
        .max()
        .unwrap_or(0);
    let total_slots: usize = strips.iter().map(|s| s.built.mesh.tri.len()).sum();
    let mut tri = std::mem::take(&mut strips[0].built.mesh.tri);
    tri.reserve(total_slots - tri.len() + kept.len());
    for s in &strips[1..] {
        let (vo, so) = (s.vertex_offset, s.slot_offset);
        tri.par_extend(s.built.mesh.tri.par_iter().map(|t| t.shifted(vo, so)));
    }
    // Free the non-final slots; with the strips' own free slots they take the kept seam
    // triangles, lowest first, and what remains is the mesh's free list.
    let mut free = Vec::new();
    for s in &strips {
        let so = s.slot_offset;
        for &t in &s.nonfinal {
            tri[(t + so) as usize] = Tri::dead();
            free.push(t + so);
        }
        free.extend(s.built.mesh.free_slots().iter().map(|&t| t + so));
    }
    free.sort_unstable();
    let mut slot_of = vec![NONE; sm.tri.len()];
    let mut used = 0;
    let mut appended = tri.len() as u32;
    for &t in &kept {
        slot_of[t as usize] = if used < free.len() {
            used += 1;
            free[used - 1]
        } else {
            appended += 1;
            appended - 1
        };
    }
    free.drain(..used);
    free.reverse();
    let global_of = |v: u32| {
        if v == GHOST {
            GHOST
        } else {
            seam_ids[seam.to_input[v as usize] as usize]
        }
    };
    for &t in &kept {
        let tr = sm.tri[t as usize];
        let new = Tri::new(tr.v.map(global_of), tr.n.map(|nb| slot_of[nb as usize]));
        let slot = slot_of[t as usize] as usize;
        if slot < tri.len() {
            tri[slot] = new;
        } else {
            tri.push(new);
        }
    }
    for &(out, ko, gt, ge) in &links {
        let so = slot_of[out as usize];
        tri[so as usize].n[ko as usize] = gt;
        tri[gt as usize].n[ge as usize] = so;
    }
    // Points, maps back to the input and vertex-to-triangle map: the first strip's arrays
    // extended in place.
    let mut pts = std::mem::take(&mut strips[0].built.mesh.pts);
    let mut vt = std::mem::take(&mut strips[0].built.mesh.vt);
    let mut to_input = std::mem::take(&mut strips[0].built.to_input);
    {
        let first = &strips[0].input;
        to_input
            .par_iter_mut()
            .for_each(|i| *i = first[*i as usize]);
    }
    let mut representative = vec![0u32; n];
    for (j, s) in strips.iter().enumerate() {
        let b = &s.built;
        if j > 0 {
            pts.extend_from_slice(&b.mesh.pts);
            to_input.extend(b.to_input.iter().map(|&i| s.input[i as usize]));
            let so = s.slot_offset;
            vt.extend(
                b.mesh
                    .vt
                    .iter()
                    .map(|&t| if t == NONE { NONE } else { t + so }),
            );
        }
        for (i, &r) in b.representative.iter().enumerate() {
            representative[s.input[i] as usize] = s.input[r as usize];
        }
    }
    drop(strips);
    for &t in &kept {
        let slot = slot_of[t as usize];
        for &v in &tri[slot as usize].v {
            if v != GHOST {
                vt[v as usize] = slot;
            }
        }
    }
    let last = kept
        .iter()
        .map(|&t| slot_of[t as usize])
        .find(|&s| tri[s as usize].v[2] != GHOST)?;
    let mesh = Mesh2::from_parts(pts, tri, vt, free, generation, last);
    Some(Built {
        mesh,
        representative,
        to_input,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::order::SplitMix64;
    use crate::tri2::Triangulation2;

    fn geometric(t: &Triangulation2) -> Vec<[[u64; 2]; 3]> {
        let key = |v: u32| {
            let p = t.points()[v as usize];
            [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()]
        };
        let mut out: Vec<_> = t
            .triangles()
            .iter()
            .map(|tri| {
                let mut k = tri.map(key);
                k.sort_unstable();
                k
            })
            .collect();
        out.sort_unstable();
        out
    }

    /// Builds both ways; returns whether the parallel path was taken.
    fn same_as_sequential(points: &[[f64; 2]], pieces: usize) -> bool {
        let seq = build_sequential(points).map(Triangulation2::from_built);
        let Some(par) = build_parallel(points, pieces) else {
            return false;
        };
        par.mesh.check().unwrap();
        let par = Triangulation2::from_built(par);
        par.validate().unwrap();
        let seq = seq.unwrap();
        assert_eq!(geometric(&par), geometric(&seq));
        assert_eq!(par.hull(), seq.hull());
        assert_eq!(par.representative, seq.representative);
        true
    }

    #[test]
    fn disk_test_is_conservative() {
        // Unit circle through (1, 0), (0, 1), (-1, 0): reaches exactly x = ±1.
        let (a, b, c) = ([1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]);
        assert!(!disk_within(&a, &b, &c, f64::NEG_INFINITY, 1.0));
        assert!(disk_within(&a, &b, &c, f64::NEG_INFINITY, 1.0 + 1e-9));
        assert!(!disk_within(&a, &b, &c, -1.0, f64::INFINITY));
        assert!(disk_within(&a, &b, &c, -1.0 - 1e-9, 1.0 + 1e-9));
        // A needle: huge circle, never final.
        let (a, b, c) = ([0.0, 0.0], [1.0, 1e-40], [2.0, 0.0]);
        assert!(!disk_within(&a, &b, &c, -10.0, 10.0));
    }

    /// Exact version of the disk test, in rationals.
    fn exact_within(p: [[f64; 2]; 3], lo: f64, hi: f64) -> bool {
        use num_rational::BigRational;
        use num_traits::{Signed, Zero};
        let r = |x: f64| BigRational::from_float(x).unwrap();
        let [a, b, c] = p;
        let (bx, by) = (r(b[0]) - r(a[0]), r(b[1]) - r(a[1]));
        let (cx, cy) = (r(c[0]) - r(a[0]), r(c[1]) - r(a[1]));
        let b2 = &bx * &bx + &by * &by;
        let c2 = &cx * &cx + &cy * &cy;
        let d = (&bx * &cy - &by * &cx) * r(2.0);
        let nx = &cy * &b2 - &by * &c2;
        let ny = &bx * &c2 - &cx * &b2;
        let q = &nx * &nx + &ny * &ny;
        let clears = |l: BigRational| l.is_positive() && &l * &l > q;
        assert!(d.is_positive() && !q.is_zero());
        (!hi.is_finite() || clears((r(hi) - r(a[0])) * &d - &nx))
            && (!lo.is_finite() || clears(&nx - (r(lo) - r(a[0])) * &d))
    }

    #[test]
    fn disk_test_agrees_with_exact_arithmetic() {
        let mut rng = SplitMix64::new(21);
        let mut unit = || rng.next_u64() as f64 / 2f64.powi(64);
        let (mut yes, mut exact_yes) = (0, 0);
        for case in 0..4000 {
            let scale = [1.0, 1e-30, 1e30, 3.0][case % 4];
            let mut p = [[0.0; 2]; 3];
            for q in &mut p {
                *q = [unit() * scale, unit() * scale];
            }
            if crate::predicates::orient2d(&p[0], &p[1], &p[2]) <= 0.0 {
                p.swap(1, 2);
            }
            if crate::predicates::orient2d(&p[0], &p[1], &p[2]) <= 0.0 {
                continue;
            }
            // Bounds near the disk's extent, so both answers occur.
            let lo = (unit() - 0.6) * scale;
            let hi = (unit() + 0.6) * scale;
            let fast = disk_within(&p[0], &p[1], &p[2], lo, hi);
            let exact = exact_within(p, lo, hi);
            assert!(!fast || exact, "{p:?} {lo} {hi}");
            yes += usize::from(fast);
            exact_yes += usize::from(exact);
        }
        // Conservative, but not uselessly so.
        assert!(
            exact_yes > 100 && yes * 10 >= exact_yes * 9,
            "{yes} of {exact_yes}"
        );
    }

    #[test]
    fn random_points_match_the_sequential_build() {
        let mut rng = SplitMix64::new(11);
        let mut taken = 0;
        for case in 0..60 {
            let n = 300 + rng.below(3000);
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        rng.next_u64() as f64 / 2f64.powi(64),
                        rng.next_u64() as f64 / 2f64.powi(64),
                    ]
                })
                .collect();
            taken += usize::from(same_as_sequential(&pts, 2 + case % 5));
        }
        assert!(taken >= 55, "parallel path taken {taken} times");
    }

    #[test]
    fn degenerate_points_match_the_sequential_build() {
        let mut rng = SplitMix64::new(12);
        let mut taken = 0;
        for case in 0..60 {
            // Integer points: duplicates, collinear runs and cocircular quadruples at the seams.
            let side = 4 + rng.below(40);
            let n = 200 + rng.below(2500);
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.below(side) as f64, rng.below(side) as f64])
                .collect();
            taken += usize::from(same_as_sequential(&pts, 2 + case % 5));
        }
        // Full grids, whose every cell is four cocircular points.
        for side in [20usize, 31, 50] {
            let grid: Vec<[f64; 2]> = (0..side)
                .flat_map(|i| (0..side).map(move |j| [j as f64, i as f64]))
                .collect();
            for pieces in 2..6 {
                taken += usize::from(same_as_sequential(&grid, pieces));
            }
        }
        assert!(taken >= 40, "parallel path taken {taken} times");
    }

    #[test]
    fn large_inputs_match_the_sequential_build() {
        // Sizes where `build_mesh` takes the parallel path: uniform points and a full grid.
        let mut rng = SplitMix64::new(13);
        let pts: Vec<[f64; 2]> = (0..200_000)
            .map(|_| {
                [
                    rng.next_u64() as f64 / 2f64.powi(64),
                    rng.next_u64() as f64 / 2f64.powi(64),
                ]
            })
            .collect();
        assert!(same_as_sequential(&pts, 2));
        let grid: Vec<[f64; 2]> = (0..450)
            .flat_map(|i| (0..450).map(move |j| [f64::from(i), f64::from(j)]))
            .collect();
        assert!(same_as_sequential(&grid, 2));
    }

    #[test]
    fn constraints_in_a_parallel_mesh_give_the_sequential_result() {
        // Small convex polygons in grid cells, their edges as constraints.
        let mut rng = SplitMix64::new(14);
        let (mut pts, mut segs) = (Vec::new(), Vec::new());
        for i in 0..16 {
            for j in 0..16 {
                let first = pts.len() as u32;
                for k in 0..6 {
                    let a = f64::from(k) + 0.3 * (rng.next_u64() as f64 / 2f64.powi(64));
                    let a = a * std::f64::consts::TAU / 6.0;
                    pts.push([
                        f64::from(i) + 0.5 + 0.3 * a.cos(),
                        f64::from(j) + 0.5 + 0.3 * a.sin(),
                    ]);
                    segs.push([first + k, first + (k + 1) % 6]);
                }
            }
        }
        // And a few long segments crossing many polygons and each other.
        let n = pts.len() as u32;
        pts.extend([[0.0, 0.0], [16.0, 16.0], [0.0, 16.0], [16.0, 0.0]]);
        segs.extend([[n, n + 1], [n + 2, n + 3]]);
        let par = build_parallel(&pts, 3).unwrap();
        let seq = build_sequential(&pts).unwrap();
        let par = crate::cdt::constrain(par, &segs).unwrap();
        let seq = crate::cdt::constrain(seq, &segs).unwrap();
        par.triangulation().validate().unwrap();
        assert_eq!(
            geometric(par.triangulation()),
            geometric(seq.triangulation())
        );
        for i in 0..segs.len() {
            assert_eq!(par.pieces(i), seq.pieces(i));
        }
        assert_eq!(par.crossings(), seq.crossings());
    }

    #[test]
    fn points_on_a_circle_and_lines_fall_back_or_match() {
        // Cocircular points: every circumcircle is the same, nothing is final.
        let circle: Vec<[f64; 2]> = (0..1000)
            .map(|i| {
                let a = f64::from(i) * 0.00628;
                [a.cos(), a.sin()]
            })
            .collect();
        same_as_sequential(&circle, 2);
        // Two long vertical lines of points: strips are degenerate.
        let lines: Vec<[f64; 2]> = (0..2000)
            .map(|i| [f64::from(i % 2), f64::from(i / 2)])
            .collect();
        same_as_sequential(&lines, 2);
    }
}
