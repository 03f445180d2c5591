//! `locate` and `trace_into` (walks over the walk index: cell records in Hilbert order, the
//! jump grid, the shared-cross-product orientation filter) against the straightforward walks
//! over `CellMesh` that run before the index is built (`locate_direct`, `trace_direct_into`;
//! the walks as they were written before the index): the same cells, the same steps and the
//! same regions, portals and obstacles in the same order, on random segments and on
//! degenerate ones: between mesh vertices, through vertices, along and near edges, in the
//! axis-parallel planes of the boxes' faces, of length zero; from near, far and out-of-range
//! hints. Cases per scene and kind: `WALK_CASES` (default 150).

#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../benches/common/mod.rs"]
mod common;

use finer_jointcover::scene::Scene;
use finer_jointcover::{DecomposeOptions, JointCover, WalkStep, bundled, decompose};

fn cases() -> usize {
    std::env::var("WALK_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(150)
}

/// The cover of `scene`, its walk index built (so that `locate` and `trace_into` use it).
fn cover_of(scene: &Scene) -> JointCover {
    let c = decompose(scene, &DecomposeOptions::default()).unwrap();
    c.prepare_walks();
    c
}

fn bundled_cover(name: &str) -> JointCover {
    cover_of(&bundled::load(name).unwrap().unwrap())
}

fn boxes_cover(side: usize) -> JointCover {
    cover_of(&Scene::from_json_str(&common::boxes_3d(side), None).unwrap())
}

/// Random points, mesh vertices and cells of one cover.
struct Sampler<'a> {
    c: &'a JointCover,
    rng: common::Lcg,
}

impl Sampler<'_> {
    fn index(&mut self, n: usize) -> usize {
        ((self.rng.next() * n as f64) as usize).min(n - 1)
    }

    fn random_point(&mut self) -> Vec<f64> {
        let (lo, hi) = self.c.bounds;
        (0..self.c.dim())
            .map(|k| lo[k] + (hi[k] - lo[k]) * self.rng.next())
            .collect()
    }

    fn vertex(&mut self) -> Vec<f64> {
        let i = self.index(self.c.mesh.points.len());
        self.c.mesh.points[i][..self.c.dim()].to_vec()
    }

    fn cell(&mut self) -> u32 {
        self.index(self.c.mesh.cells.len()) as u32
    }

    /// Two distinct corners of a random cell: the ends of one of its edges.
    fn edge(&mut self) -> (Vec<f64>, Vec<f64>) {
        let c = self.cell();
        let v = self.c.mesh.vertices(c).to_vec();
        let i = self.index(v.len());
        let j = (i + 1 + self.index(v.len() - 1)) % v.len();
        let d = self.c.dim();
        (
            self.c.mesh.points[v[i] as usize][..d].to_vec(),
            self.c.mesh.points[v[j] as usize][..d].to_vec(),
        )
    }

    fn inside(&self, p: &[f64]) -> bool {
        let (lo, hi) = self.c.bounds;
        (0..self.c.dim()).all(|k| lo[k] <= p[k] && p[k] <= hi[k])
    }

    /// A random point with coordinate `axis` replaced by that of `v` (on an axis-parallel
    /// plane through a vertex: in the box scenes, the plane of obstacle faces).
    fn on_plane_of(&mut self, v: &[f64], axis: usize) -> Vec<f64> {
        let mut p = self.random_point();
        p[axis] = v[axis];
        p
    }

    /// A hint: 0, out of range, a random cell, or `near` (the cell of the last walk).
    fn hint(&mut self, near: u32) -> u32 {
        match self.index(4) {
            0 => 0,
            1 => u32::MAX,
            2 => self.cell(),
            _ => near,
        }
    }

    /// A segment of kind `kind` (see the module documentation).
    fn segment(&mut self, kind: usize) -> (Vec<f64>, Vec<f64>) {
        let d = self.c.dim();
        match kind {
            0 => (self.random_point(), self.random_point()),
            1 => (self.vertex(), self.vertex()),
            2 => {
                // Through a vertex: from p to the mirror of p in v, pulled in if outside.
                let p = self.random_point();
                let v = self.vertex();
                let mut s = 1.0;
                loop {
                    let q: Vec<f64> = (0..d).map(|k| v[k] + s * (v[k] - p[k])).collect();
                    if self.inside(&q) {
                        return (p, q);
                    }
                    s *= 0.5;
                    if s < 1e-3 {
                        return (p, v);
                    }
                }
            }
            3 => self.edge(),
            4 => {
                // Along an edge's line, from a quarter of the way to past its end.
                let (a, b) = self.edge();
                let p: Vec<f64> = (0..d).map(|k| a[k] + 0.25 * (b[k] - a[k])).collect();
                let q: Vec<f64> = (0..d).map(|k| a[k] + 1.5 * (b[k] - a[k])).collect();
                if self.inside(&q) { (p, q) } else { (p, b) }
            }
            5 => {
                let v = self.vertex();
                let axis = self.index(d);
                (self.on_plane_of(&v, axis), self.on_plane_of(&v, axis))
            }
            6 => {
                let v = self.vertex();
                if self.rng.next() < 0.5 {
                    (v, self.random_point())
                } else {
                    (self.random_point(), v)
                }
            }
            _ => {
                let p = if self.rng.next() < 0.5 {
                    self.vertex()
                } else {
                    self.random_point()
                };
                (p.clone(), p)
            }
        }
    }

    fn point(&mut self, kind: usize) -> Vec<f64> {
        match kind % 4 {
            0 => self.random_point(),
            1 => self.vertex(),
            2 => {
                let (a, b) = self.edge();
                a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect()
            }
            _ => {
                let v = self.vertex();
                let axis = self.index(self.c.dim());
                self.on_plane_of(&v, axis)
            }
        }
    }
}

const SEGMENT_KINDS: usize = 8;

/// Every kind of segment, traced from every kind of hint, both ways; then a polyline through
/// the segments' ends traced piece by piece as the benchmark does.
fn check_traces(c: &JointCover, seed: u64) {
    let mut s = Sampler {
        c,
        rng: common::Lcg(seed),
    };
    let (mut out, mut reference) = (Vec::<WalkStep>::new(), Vec::<WalkStep>::new());
    let mut near = 0;
    let mut polyline = Vec::new();
    for i in 0..cases() * SEGMENT_KINDS {
        let kind = i % SEGMENT_KINDS;
        let (p, q) = s.segment(kind);
        for (a, b) in [(&p, &q), (&q, &p)] {
            let hint = s.hint(near);
            out.clear();
            reference.clear();
            let end = c.trace_into(a, b, hint, &mut out).unwrap();
            let reference_end = c.trace_direct_into(a, b, hint, &mut reference).unwrap();
            assert_eq!(
                (end.cell, end.steps, &out),
                (reference_end.cell, reference_end.steps, &reference),
                "segment {a:?} -> {b:?} (kind {kind}) from hint {hint}"
            );
            near = end.cell;
        }
        polyline.push(p);
    }
    let (mut hint, mut ref_hint) = (0, 0);
    out.clear();
    reference.clear();
    for w in polyline.windows(2) {
        let end = c.trace_into(&w[0], &w[1], hint, &mut out).unwrap();
        let reference_end = c
            .trace_direct_into(&w[0], &w[1], ref_hint, &mut reference)
            .unwrap();
        assert_eq!(end, reference_end);
        hint = end.cell;
        ref_hint = reference_end.cell;
    }
    assert_eq!(out, reference);
}

/// Random points, vertices, edge midpoints and points on axis-parallel planes through
/// vertices, located from every kind of hint.
fn check_locates(c: &JointCover, seed: u64) {
    let mut s = Sampler {
        c,
        rng: common::Lcg(seed),
    };
    let mut near = 0;
    for i in 0..cases() * 8 {
        let p = s.point(i);
        let hint = s.hint(near);
        let at = c.locate(&p, hint).unwrap();
        assert_eq!(
            at.cell,
            c.locate_direct(&p, hint).unwrap(),
            "point {p:?} from hint {hint}"
        );
        assert_eq!(at.region, c.cell_region(at.cell));
        near = at.cell;
    }
}

#[test]
fn walks_match_the_reference_in_the_boxes_scene() {
    let c = boxes_cover(2);
    check_traces(&c, 1);
    check_locates(&c, 2);
}

#[test]
fn walks_match_the_reference_in_the_bundled_3d_scenes() {
    for (i, name) in ["two-pillars-3d", "three-boxes-3d", "box-room-3d"]
        .into_iter()
        .enumerate()
    {
        let c = bundled_cover(name);
        check_traces(&c, 10 + i as u64);
        check_locates(&c, 20 + i as u64);
    }
}

#[test]
fn walks_match_the_reference_in_the_bundled_2d_scenes() {
    for (i, name) in ["maze-2d", "random-polygons-2d", "box-room-2d"]
        .into_iter()
        .enumerate()
    {
        let c = bundled_cover(name);
        check_traces(&c, 30 + i as u64);
        check_locates(&c, 40 + i as u64);
    }
}

/// A clone walks as the original does (the clone carries or rebuilds the walk index).
#[test]
fn a_cloned_cover_walks_the_same() {
    let c = bundled_cover("three-boxes-3d");
    let (lo, hi) = c.bounds;
    let p: Vec<f64> = (0..3).map(|k| lo[k] + 0.2 * (hi[k] - lo[k])).collect();
    let q: Vec<f64> = (0..3).map(|k| lo[k] + 0.9 * (hi[k] - lo[k])).collect();
    let before = c.trace(&p, &q, 0).unwrap();
    let copy = c.clone();
    assert_eq!(copy.trace(&p, &q, 0).unwrap(), before);
    assert_eq!(copy.locate(&q, 0).unwrap(), c.locate(&q, u32::MAX).unwrap());
}
