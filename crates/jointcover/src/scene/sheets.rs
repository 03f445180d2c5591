//! Widths of thin medial sheets between facing axis-aligned faces (3D).
//!
//! Between two parallel faces `a` and `b` that face each other at distance `D` (the floor and
//! the ceiling, a box's top and the ceiling, a box's side and a wall) the points equally near
//! both lie on their mid-plane `M`, at clearance `r = D / 2`. The joint cover has an `{a, b}`
//! region there wherever no third obstacle comes nearer than `r`. A third obstacle `c` covers
//! the *shadow* `{p ∈ M : |p − c| < r}` of `M`; between the shadows of two obstacles the
//! `{a, b}` sheet can be much narrower than any gap between obstacles (box-room-3d: a box side
//! 4.1 from a wall, floor and ceiling 4 apart, box top 0.4 below the mid-plane, leaves a sheet
//! 0.14 wide). The boundary samples must resolve such a sheet, or whether its region exists is
//! decided by the sampling, and it changes when the resolution is halved.
//!
//! For an axis-aligned box or wall `c` at distance `z` from `M`, the shadow is its projected
//! rectangle grown by `√(r² − z²)`, so the gap between two shadows is exact: the rectangles'
//! distance minus both growths. Only axis-aligned boxes and walls are looked at (other meshes
//! neither bound nor cast shadows here), and only scenes of at most [`MAX_OBSTACLES`]
//! obstacles (the scan is cubic in their number; large scenes have a fine default anyway).

use super::ObstacleId;
use super::spatial::Spatial;

/// Scenes with more obstacles (walls included) are not scanned.
pub(crate) const MAX_OBSTACLES: usize = 64;

/// An axis-aligned rectangle of an obstacle's boundary: plane `x[axis] = at`, outward normal
/// `+axis` when `outward_up`, extent `lo..hi` in the other two axes `(axis + 1) % 3`,
/// `(axis + 2) % 3`.
struct Face {
    id: ObstacleId,
    axis: usize,
    at: f64,
    outward_up: bool,
    lo: [f64; 2],
    hi: [f64; 2],
}

/// An axis-aligned box (a wall rectangle is a flat one) that may cast a shadow.
struct Solid {
    id: ObstacleId,
    min: [f64; 3],
    max: [f64; 3],
}

fn other_axes(axis: usize) -> [usize; 2] {
    [(axis + 1) % 3, (axis + 2) % 3]
}

/// Distance between two closed intervals (0 when they meet).
fn interval_gap(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    (b0 - a1).max(a0 - b1).max(0.0)
}

/// A closest pair of points between two closed 2D rectangles. Along an axis where their
/// projections overlap, both points take the centre of the overlap, clipped to `within..upto`
/// when that part of it is not empty (the part of the mid-plane over both faces).
fn closest_points(
    r1: ([f64; 2], [f64; 2]),
    r2: ([f64; 2], [f64; 2]),
    within: [f64; 2],
    upto: [f64; 2],
) -> [[f64; 2]; 2] {
    let ((lo1, hi1), (lo2, hi2)) = (r1, r2);
    let mut p = [[0.0; 2]; 2];
    for j in 0..2 {
        if hi1[j] < lo2[j] {
            p[0][j] = hi1[j];
            p[1][j] = lo2[j];
        } else if hi2[j] < lo1[j] {
            p[0][j] = lo1[j];
            p[1][j] = hi2[j];
        } else {
            let (a, b) = (lo1[j].max(lo2[j]), hi1[j].min(hi2[j]));
            let (ca, cb) = (a.max(within[j]), b.min(upto[j]));
            let m = if ca <= cb {
                0.5 * (ca + cb)
            } else {
                0.5 * (a + b)
            };
            p[0][j] = m;
            p[1][j] = m;
        }
    }
    p
}

fn rect_point_distance(lo: [f64; 2], hi: [f64; 2], p: [f64; 2]) -> f64 {
    let d0 = interval_gap(lo[0], hi[0], p[0], p[0]);
    let d1 = interval_gap(lo[1], hi[1], p[1], p[1]);
    d0.hypot(d1)
}

/// A shadow on a mid-plane: rectangle `lo..hi` grown by `grow`.
struct Shadow {
    lo: [f64; 2],
    hi: [f64; 2],
    grow: f64,
}

impl Shadow {
    fn covers(&self, p: [f64; 2]) -> bool {
        rect_point_distance(self.lo, self.hi, p) < self.grow
    }
}

fn faces_and_solids(g: &Spatial) -> (Vec<Face>, Vec<Solid>) {
    let mut faces = Vec::new();
    let mut solids = Vec::new();
    for w in &g.walls {
        let axis = w.side.axis;
        let [u, v] = other_axes(axis);
        faces.push(Face {
            id: w.id,
            axis,
            at: w.min[axis],
            // A wall's obstacle is outside the box: its free side faces inwards.
            outward_up: !w.side.upper,
            lo: [w.min[u], w.min[v]],
            hi: [w.max[u], w.max[v]],
        });
        solids.push(Solid {
            id: w.id,
            min: w.min,
            max: w.max,
        });
    }
    for (i, m) in g.meshes.iter().enumerate() {
        if !g.is_box.get(i).copied().unwrap_or(false) {
            continue;
        }
        let b = &g.boxes[i];
        for axis in 0..3 {
            let [u, v] = other_axes(axis);
            for (at, outward_up) in [(b.min[axis], false), (b.max[axis], true)] {
                faces.push(Face {
                    id: m.id,
                    axis,
                    at,
                    outward_up,
                    lo: [b.min[u], b.min[v]],
                    hi: [b.max[u], b.max[v]],
                });
            }
        }
        solids.push(Solid {
            id: m.id,
            min: b.min,
            max: b.max,
        });
    }
    (faces, solids)
}

/// The narrowest `{a, b}` sheet between the shadows of two other obstacles on the mid-plane of
/// two facing axis-aligned faces `a`, `b` (see the module docs), over all such face pairs; `None`
/// when there is none, or the scene has more than [`MAX_OBSTACLES`] obstacles or non-box meshes
/// only.
pub(crate) fn min_sheet_width(g: &Spatial) -> Option<f64> {
    if g.meshes.len() + g.walls.len() > MAX_OBSTACLES {
        return None;
    }
    let (faces, solids) = faces_and_solids(g);
    let mut best = f64::INFINITY;
    for a in faces.iter().filter(|f| f.outward_up) {
        for b in faces.iter().filter(|f| !f.outward_up && f.axis == a.axis) {
            let depth = b.at - a.at;
            if depth <= 0.0 {
                continue;
            }
            // The part of the mid-plane over both faces.
            let lo = [a.lo[0].max(b.lo[0]), a.lo[1].max(b.lo[1])];
            let hi = [a.hi[0].min(b.hi[0]), a.hi[1].min(b.hi[1])];
            if lo[0] >= hi[0] || lo[1] >= hi[1] {
                continue;
            }
            let mid = 0.5 * (a.at + b.at);
            let r = 0.5 * depth;
            let [u, v] = other_axes(a.axis);
            let shadows: Vec<Shadow> = solids
                .iter()
                .filter(|c| c.id != a.id && c.id != b.id)
                .filter_map(|c| {
                    let z = interval_gap(c.min[a.axis], c.max[a.axis], mid, mid);
                    let grow = (r * r - z * z).max(0.0).sqrt();
                    let s = Shadow {
                        lo: [c.min[u], c.min[v]],
                        hi: [c.max[u], c.max[v]],
                        grow,
                    };
                    let reach = interval_gap(s.lo[0], s.hi[0], lo[0], hi[0])
                        .hypot(interval_gap(s.lo[1], s.hi[1], lo[1], hi[1]));
                    (z < r && reach < grow).then_some(s)
                })
                .collect();
            for (i, s) in shadows.iter().enumerate() {
                for t in &shadows[i + 1..] {
                    let [q, p] = closest_points((s.lo, s.hi), (t.lo, t.hi), lo, hi);
                    let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                    let width = d - s.grow - t.grow;
                    if width <= 0.0 || width >= best {
                        continue;
                    }
                    // The middle of the sheet between the two shadows: over both faces and in
                    // no other shadow, else there is no sheet there.
                    let f = (s.grow + 0.5 * width) / d;
                    let m = [q[0] + f * (p[0] - q[0]), q[1] + f * (p[1] - q[1])];
                    let inside = (0..2).all(|j| lo[j] <= m[j] && m[j] <= hi[j]);
                    if inside && !shadows.iter().any(|o| o.covers(m)) {
                        best = width;
                    }
                }
            }
        }
    }
    best.is_finite().then_some(best)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use crate::scene::Scene;

    fn room_with_box(min_x: f64, max_x: f64) -> Option<f64> {
        let text = format!(
            r#"{{"format": "finer-scene/1", "dim": 3, "bounds": {{"min": [0, 0, 0], "max": [10, 6, 4]}},
                "walls": "split",
                "obstacles": [{{"name": "box", "box": {{"min": [{min_x}, 2.1, 0], "max": [{max_x}, 3.8, 1.6]}}}}]}}"#
        );
        Scene::from_json_str(&text, None)
            .unwrap()
            .feature_sizes()
            .min_sheet
    }

    /// box-room-3d: the `{floor, ceiling}` sheet between the box (top 0.4 below the mid-plane)
    /// and `wall-x-max` is `10 − 2 − 5.9 − √(2² − 0.4²)` wide; the other side's is wider.
    #[test]
    fn box_room_sheet_beside_the_box() {
        let expect = 10.0 - 2.0 - 5.9 - (4.0f64 - 0.16).sqrt();
        let w = room_with_box(4.3, 5.9).unwrap();
        assert!((w - expect).abs() < 1e-12, "{w} vs {expect}");
        // Mirrored: the narrow sheet is on the x-min side.
        let w = room_with_box(4.1, 5.7).unwrap();
        let expect = 4.1 - 2.0 - (4.0f64 - 0.16).sqrt();
        assert!((w - expect).abs() < 1e-12, "{w} vs {expect}");
    }

    /// When the box's shadow reaches past the wall's, there is no sheet on that side.
    #[test]
    fn no_sheet_where_shadows_overlap() {
        // Box side at 6.1: 10 - 2 - 6.1 < 1.96, the x-max sheet is gone; the x-min sheet is
        // 4.5 - 2 - 1.96 wide.
        let w = room_with_box(4.5, 6.1).unwrap();
        let expect = 4.5 - 2.0 - (4.0f64 - 0.16).sqrt();
        assert!((w - expect).abs() < 1e-12, "{w} vs {expect}");
    }

    /// two-pillars-3d: between the tall pillar's `+y` side and `wall-y-max` (3.8 apart) the
    /// floor's and the ceiling's shadows leave a band `4.37 − 3.8` wide, over the pillar only
    /// (the closest points of the two shadows are taken over both faces).
    #[test]
    fn two_pillars_band_between_floor_and_ceiling() {
        let scene = crate::bundled::load("two-pillars-3d").unwrap().unwrap();
        let w = scene.feature_sizes().min_sheet.unwrap();
        assert!((w - 0.57).abs() < 1e-9, "{w}");
    }
}
