//! Feature sizes of a scene: the smallest gap between obstacles that do not touch, the smallest
//! feature of a single obstacle, and the diameter. The joint cover derives its default sampling
//! resolution from them.

use std::collections::BTreeSet;

use super::ObstacleId;
use super::distance::{point_segment2, segment_segment2_2d, triangle_triangle2};
use super::planar::Planar;
use super::spatial::Spatial;
use super::sweep::{Aabb, sweep_pairs};

/// Sizes from which the default resolution is derived. Floating point (they choose a
/// resolution; no decision depends on them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeatureSizes {
    /// Smallest distance between two distinct obstacles (walls included) that do not touch;
    /// `None` when every pair touches (or there is at most one obstacle).
    pub min_gap: Option<f64>,
    /// The two obstacles at `min_gap`, lower id first.
    pub min_gap_between: Option<[ObstacleId; 2]>,
    /// Smallest feature of a single obstacle or wall: its shortest edge, or the smallest
    /// distance between two parts of its boundary that share no vertex and face each other
    /// (outward normals more than 120 degrees apart: a thin slot or plate).
    pub min_feature: f64,
    /// Length of the workspace box's diagonal.
    pub diameter: f64,
    /// 3D: the narrowest medial sheet between two facing axis-aligned faces, left between the
    /// shadows of two other obstacles on their mid-plane (`scene/sheets.rs`); `None` in 2D,
    /// when there is none, or when the scene is too large to scan.
    pub min_sheet: Option<f64>,
}

struct Gap {
    best: f64,
    between: Option<[ObstacleId; 2]>,
}

impl Gap {
    fn offer(&mut self, d: f64, a: ObstacleId, b: ObstacleId) {
        if d < self.best {
            self.best = d;
            self.between = Some([a.min(b), a.max(b)]);
        }
    }
}

/// Smallest distance between an element of `left` and one of `right`, looking only at element
/// pairs closer (by box) than `best`; returns the better of `best` and what it found.
fn cross_min_d<const D: usize>(
    left: &[Aabb<D>],
    right: &[Aabb<D>],
    best: f64,
    dist: impl Fn(usize, usize) -> f64,
) -> f64 {
    let n = left.len();
    let all: Vec<Aabb<D>> = left.iter().chain(right).copied().collect();
    let mut best = best;
    sweep_pairs(&all, best, |i, j| {
        if i < n && j >= n && all[i].distance(&all[j]) < best {
            best = best.min(dist(i, j - n));
        }
        Some(best)
    });
    best
}

/// Whether two outward normals face each other (more than 120 degrees apart): parts of one
/// boundary that bound a thin slab or slot, as opposed to neighbours around a corner.
fn facing<const D: usize>(n1: &[f64; D], n2: &[f64; D]) -> bool {
    let dot: f64 = (0..D).map(|k| n1[k] * n2[k]).sum();
    let l1: f64 = (0..D).map(|k| n1[k] * n1[k]).sum::<f64>().sqrt();
    let l2: f64 = (0..D).map(|k| n2[k] * n2[k]).sum::<f64>().sqrt();
    dot < -0.5 * l1 * l2
}

fn normal(t: &[&[f64; 3]; 3]) -> [f64; 3] {
    let u = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
    let v = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
    [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ]
}

fn touching_set(pairs: &[[ObstacleId; 2]]) -> BTreeSet<[ObstacleId; 2]> {
    pairs.iter().copied().collect()
}

fn touch(set: &BTreeSet<[ObstacleId; 2]>, a: ObstacleId, b: ObstacleId) -> bool {
    set.contains(&[a.min(b), a.max(b)])
}

pub(crate) fn planar(g: &Planar) -> FeatureSizes {
    let touching = touching_set(&g.touching);
    let mut gap = Gap {
        best: f64::INFINITY,
        between: None,
    };
    let mut feature = f64::INFINITY;
    // Walls against walls and against obstacles (obstacles are inside the box, so their
    // nearest point to a side is a vertex).
    for (i, w) in g.walls.iter().enumerate() {
        feature = feature.min(super::distance::dist2(&w.a, &w.b).sqrt());
        for v in &g.walls[i + 1..] {
            if v.id != w.id && !touch(&touching, w.id, v.id) {
                gap.offer(
                    segment_segment2_2d(&w.a, &w.b, &v.a, &v.b).sqrt(),
                    w.id,
                    v.id,
                );
            }
        }
        for p in &g.polygons {
            if !touch(&touching, w.id, p.id) {
                let d = p
                    .vertices
                    .iter()
                    .map(|x| point_segment2(x, &w.a, &w.b))
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                gap.offer(d, w.id, p.id);
            }
        }
    }
    // Within each polygon: shortest edge, and closest non-adjacent edges.
    for p in &g.polygons {
        let n = p.vertices.len();
        let edges = super::poly2::edge_boxes(&p.vertices);
        for e in 0..n {
            let (a, b) = p.edge(e);
            feature = feature.min(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt());
        }
        let mut best = feature;
        sweep_pairs(&edges, best, |i, j| {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if !adjacent && edges[i].distance(&edges[j]) < best {
                let (a, b) = p.edge(i);
                let (c, d) = p.edge(j);
                // Outward normals of counter-clockwise edges: (dy, -dx).
                let n1 = [b[1] - a[1], a[0] - b[0]];
                let n2 = [d[1] - c[1], c[0] - d[0]];
                if facing(&n1, &n2) {
                    best = best.min(segment_segment2_2d(&a, &b, &c, &d).sqrt());
                }
            }
            Some(best)
        });
        feature = feature.min(best);
    }
    // Between polygons that do not touch.
    let edge_boxes: Vec<Vec<Aabb<2>>> = g
        .polygons
        .iter()
        .map(|p| super::poly2::edge_boxes(&p.vertices))
        .collect();
    let mut best = gap.best;
    let mut between = gap.between;
    sweep_pairs(&g.boxes, best, |i, j| {
        let (a, b) = (&g.polygons[i], &g.polygons[j]);
        if !touch(&touching, a.id, b.id) && g.boxes[i].distance(&g.boxes[j]) < best {
            let d = cross_min_d(&edge_boxes[i], &edge_boxes[j], best, |x, y| {
                let (p, q) = a.edge(x);
                let (r, s) = b.edge(y);
                segment_segment2_2d(&p, &q, &r, &s).sqrt()
            });
            if d < best {
                best = d;
                between = Some([a.id, b.id]);
            }
        }
        Some(best)
    });
    finish(best, between, feature, g.bounds.diagonal(), None)
}

fn finish(
    best: f64,
    between: Option<[ObstacleId; 2]>,
    feature: f64,
    diameter: f64,
    min_sheet: Option<f64>,
) -> FeatureSizes {
    FeatureSizes {
        min_gap: best.is_finite().then_some(best),
        min_gap_between: if best.is_finite() { between } else { None },
        min_feature: if feature.is_finite() {
            feature
        } else {
            diameter
        },
        diameter,
        min_sheet,
    }
}

pub(crate) fn spatial(g: &Spatial) -> FeatureSizes {
    let touching = touching_set(&g.touching);
    let mut gap = Gap {
        best: f64::INFINITY,
        between: None,
    };
    let mut feature = f64::INFINITY;
    for (i, w) in g.walls.iter().enumerate() {
        for k in 0..3 {
            if k != w.side.axis {
                feature = feature.min(w.max[k] - w.min[k]);
            }
        }
        for v in &g.walls[i + 1..] {
            if v.id != w.id && !touch(&touching, w.id, v.id) {
                let d = Aabb {
                    min: w.min,
                    max: w.max,
                }
                .distance(&Aabb {
                    min: v.min,
                    max: v.max,
                });
                gap.offer(d, w.id, v.id);
            }
        }
        for m in &g.meshes {
            if !touch(&touching, w.id, m.id) {
                let d = m
                    .vertices
                    .iter()
                    .map(|x| w.distance(x))
                    .fold(f64::INFINITY, f64::min);
                gap.offer(d, w.id, m.id);
            }
        }
    }
    for (mi, m) in g.meshes.iter().enumerate() {
        for t in &m.triangles {
            for e in 0..3 {
                let (a, b) = (
                    m.vertices[t[e] as usize],
                    m.vertices[t[(e + 1) % 3] as usize],
                );
                feature = feature.min(super::distance::dist2(&a, &b).sqrt());
            }
        }
        let boxes = &g.triangle_boxes[mi];
        let mut best = feature;
        sweep_pairs(boxes, best, |i, j| {
            let (ti, tj) = (&m.triangles[i], &m.triangles[j]);
            let shares = ti.iter().any(|v| tj.contains(v));
            if !shares && boxes[i].distance(&boxes[j]) < best {
                let a = ti.map(|k| &m.vertices[k as usize]);
                let b = tj.map(|k| &m.vertices[k as usize]);
                if facing(&normal(&a), &normal(&b)) {
                    best = best.min(triangle_triangle2(&a, &b).sqrt());
                }
            }
            Some(best)
        });
        feature = feature.min(best);
    }
    let mut best = gap.best;
    let mut between = gap.between;
    sweep_pairs(&g.boxes, best, |i, j| {
        let (a, b) = (&g.meshes[i], &g.meshes[j]);
        if !touch(&touching, a.id, b.id) && g.boxes[i].distance(&g.boxes[j]) < best {
            let d = cross_min_d(&g.triangle_boxes[i], &g.triangle_boxes[j], best, |x, y| {
                let p = a.triangles[x].map(|k| &a.vertices[k as usize]);
                let q = b.triangles[y].map(|k| &b.vertices[k as usize]);
                triangle_triangle2(&p, &q).sqrt()
            });
            if d < best {
                best = d;
                between = Some([a.id, b.id]);
            }
        }
        Some(best)
    });
    finish(
        best,
        between,
        feature,
        g.bounds.diagonal(),
        super::sheets::min_sheet_width(g),
    )
}
