//! The uniform 3D geometry: closed outward triangle meshes and wall rectangles, with exact
//! point-in-obstacle tests and tolerance-based boundary queries for computed sample points.

use parry3d_f64::math::Vector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;

use super::features::{self, FeatureSizes};
use super::grid::Grid;
use super::mesh3::{QueryPoint, point_in_mesh, triangle_boxes};
use super::sweep::Aabb;
use super::{Containment, ObstacleId, ShapeKind, Side};

/// A 3D obstacle: a closed, manifold, non-self-intersecting triangle mesh with outward
/// orientation (counter-clockwise seen from outside, so `(b-a)×(c-a)` points out).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Its id (`1..=N`, file order).
    pub id: ObstacleId,
    /// Its name.
    pub name: String,
    /// The file shape it came from.
    pub shape: ShapeKind,
    /// Vertex positions (equal positions merged).
    pub vertices: Vec<[f64; 3]>,
    /// Outward triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [[f64; 3]; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }
}

/// One side of the workspace box as (part of) a wall obstacle: the rectangle `[min, max]`
/// with `min[side.axis] == max[side.axis]`.
#[derive(Debug, Clone, PartialEq)]
pub struct WallRect {
    /// The wall obstacle's id (`N+1..`; all six sides share one id in `single` mode).
    pub id: ObstacleId,
    /// `wall-x-min`, ..., `wall-z-max` (floor `wall-z-min`, ceiling `wall-z-max`) or `walls`.
    pub name: String,
    /// Which side of the box.
    pub side: Side,
    /// Smallest corner.
    pub min: [f64; 3],
    /// Largest corner.
    pub max: [f64; 3],
}

impl WallRect {
    /// The four corners, ordered so that the right-hand normal points into the workspace.
    pub fn corners(&self) -> [[f64; 3]; 4] {
        let a = self.side.axis;
        let (u, v) = ((a + 1) % 3, (a + 2) % 3);
        let at = |su: f64, sv: f64| {
            let mut p = [0.0; 3];
            p[a] = self.min[a];
            p[u] = su;
            p[v] = sv;
            p
        };
        let (u0, u1, v0, v1) = (self.min[u], self.max[u], self.min[v], self.max[v]);
        // (u, v, a) is right-handed: counter-clockwise in (u, v) has normal +a.
        if self.side.upper {
            [at(u0, v0), at(u0, v1), at(u1, v1), at(u1, v0)]
        } else {
            [at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)]
        }
    }

    /// Whether `p` lies on the closed rectangle. Exact.
    pub fn contains(&self, p: &[f64; 3]) -> bool {
        (0..3).all(|k| self.min[k] <= p[k] && p[k] <= self.max[k])
    }

    /// Distance from `p` to the rectangle.
    pub fn distance(&self, p: &[f64; 3]) -> f64 {
        Aabb {
            min: self.min,
            max: self.max,
        }
        .distance_to_point(p)
    }
}

/// A validated 3D scene's geometry.
#[derive(Debug, Clone)]
pub struct Spatial {
    /// The workspace box.
    pub bounds: Aabb<3>,
    /// Obstacles `1..=N`, index `i` holding id `i + 1`.
    pub meshes: Vec<Mesh>,
    /// Wall pieces (none in `walls: "none"` mode).
    pub walls: Vec<WallRect>,
    /// Pairs of distinct obstacles (walls included) whose boundaries meet, sorted, `a < b`.
    pub touching: Vec<[ObstacleId; 2]>,
    pub(crate) boxes: Vec<Aabb<3>>,
    pub(crate) triangle_boxes: Vec<Vec<Aabb<3>>>,
    pub(crate) grid: Grid<3>,
    /// Whether obstacle `i + 1` is an axis-aligned box (its mesh is exactly `boxes[i]`), so
    /// containment and distance are box tests.
    pub(crate) is_box: Vec<bool>,
    /// The same meshes for parry's accelerated distance queries (`None` if parry refused one).
    distance_meshes: Vec<Option<TriMesh>>,
}

impl Spatial {
    pub(crate) fn new(
        bounds: Aabb<3>,
        meshes: Vec<Mesh>,
        walls: Vec<WallRect>,
        touching: Vec<[ObstacleId; 2]>,
    ) -> Self {
        let boxes: Vec<Aabb<3>> = meshes
            .iter()
            .map(|m| Aabb::of_points(&m.vertices))
            .collect();
        let tri_boxes = meshes
            .iter()
            .map(|m| triangle_boxes(&m.vertices, &m.triangles))
            .collect();
        let grid = Grid::new(&bounds, &boxes);
        let is_box = meshes.iter().map(|m| m.shape == ShapeKind::Box).collect();
        let distance_meshes = meshes
            .iter()
            .map(|m| {
                let v = m
                    .vertices
                    .iter()
                    .map(|p| Vector::new(p[0], p[1], p[2]))
                    .collect();
                TriMesh::new(v, m.triangles.clone()).ok()
            })
            .collect();
        Spatial {
            bounds,
            meshes,
            walls,
            touching,
            boxes,
            triangle_boxes: tri_boxes,
            grid,
            is_box,
            distance_meshes,
        }
    }

    /// Number of obstacle ids, walls included.
    pub fn obstacle_count(&self) -> usize {
        self.walls
            .iter()
            .map(|w| w.id.0 as usize)
            .max()
            .unwrap_or(self.meshes.len())
    }

    /// The name of an obstacle or wall.
    pub fn name(&self, id: ObstacleId) -> Option<&str> {
        self.mesh(id).map(|m| m.name.as_str()).or_else(|| {
            self.walls
                .iter()
                .find(|w| w.id == id)
                .map(|w| w.name.as_str())
        })
    }

    /// The mesh with this id (`None` for walls and unknown ids).
    pub fn mesh(&self, id: ObstacleId) -> Option<&Mesh> {
        (id.0 as usize)
            .checked_sub(1)
            .and_then(|i| self.meshes.get(i))
    }

    /// Where `p` is relative to obstacle `id`. Exact (point in closed mesh by exact ray
    /// parity). Walls have no interior: `Boundary` on a wall rectangle, else `Outside`.
    pub fn containment(&self, id: ObstacleId, p: &[f64; 3]) -> Containment {
        if let Some(m) = self.mesh(id) {
            let i = id.0 as usize - 1;
            if self.is_box[i] {
                return box_containment(&self.boxes[i], p);
            }
            return point_in_mesh(
                &m.vertices,
                &m.triangles,
                &self.triangle_boxes[i],
                &self.boxes[i],
                QueryPoint::At(*p),
            );
        }
        if self.walls.iter().any(|w| w.id == id && w.contains(p)) {
            Containment::Boundary
        } else {
            Containment::Outside
        }
    }

    /// The obstacle whose open interior contains `p` (at most one). Exact.
    pub fn obstacle_at(&self, p: &[f64; 3]) -> Option<ObstacleId> {
        self.grid
            .at(p)
            .iter()
            .map(|&i| ObstacleId(i + 1))
            .find(|&id| self.containment(id, p) == Containment::Inside)
    }

    /// The obstacles and walls whose boundary contains `p` exactly, sorted.
    pub fn boundaries_at(&self, p: &[f64; 3]) -> Vec<ObstacleId> {
        let mut out: Vec<ObstacleId> = self
            .grid
            .near(p, 0.0)
            .into_iter()
            .map(|i| ObstacleId(i + 1))
            .filter(|&id| self.containment(id, p) == Containment::Boundary)
            .collect();
        out.extend(self.walls.iter().filter(|w| w.contains(p)).map(|w| w.id));
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The obstacles and walls whose boundary is within distance `tol` of `p`, sorted: for
    /// sample points computed in floating point on a face, which may miss the exact surface by
    /// rounding. With `tol <= 0` this is the exact [`Spatial::boundaries_at`].
    pub fn boundaries_near(&self, p: &[f64; 3], tol: f64) -> Vec<ObstacleId> {
        if tol <= 0.0 {
            return self.boundaries_at(p);
        }
        let mut out: Vec<ObstacleId> = self
            .grid
            .near(p, tol)
            .into_iter()
            .filter(|&i| self.boxes[i as usize].distance_to_point(p) <= tol)
            .map(|i| ObstacleId(i + 1))
            .filter(|&id| self.boundary_distance(id, p) <= tol)
            .collect();
        out.extend(
            self.walls
                .iter()
                .filter(|w| w.distance(p) <= tol)
                .map(|w| w.id),
        );
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Distance from `p` to the boundary surface of obstacle `id` (infinite for unknown ids).
    pub fn boundary_distance(&self, id: ObstacleId, p: &[f64; 3]) -> f64 {
        if let Some(m) = self.mesh(id) {
            let i = id.0 as usize - 1;
            if self.is_box[i] {
                return box_boundary_distance(&self.boxes[i], p);
            }
            if let Some(Some(tm)) = self.distance_meshes.get(i) {
                return tm.distance_to_local_point(Vector::new(p[0], p[1], p[2]), false);
            }
            return (0..m.triangles.len())
                .map(|t| {
                    let [a, b, c] = m.triangle(t);
                    super::distance::point_triangle2(p, &a, &b, &c)
                })
                .fold(f64::INFINITY, f64::min)
                .sqrt();
        }
        self.walls
            .iter()
            .filter(|w| w.id == id)
            .map(|w| w.distance(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The point of obstacle `id`'s surface nearest to `p` (`None` for walls and unknown ids).
    /// Floating point.
    pub fn closest_boundary_point(&self, id: ObstacleId, p: &[f64; 3]) -> Option<[f64; 3]> {
        self.mesh(id)?;
        let i = id.0 as usize - 1;
        if self.is_box[i] {
            return Some(box_closest_boundary_point(&self.boxes[i], p));
        }
        let tm = self.distance_meshes.get(id.0 as usize - 1)?.as_ref()?;
        let proj = tm.project_local_point(Vector::new(p[0], p[1], p[2]), false);
        Some([proj.point.x, proj.point.y, proj.point.z])
    }

    /// Distance from `p` to obstacle `id`: 0 inside or on it, else to its surface (for walls,
    /// to the wall rectangles). Infinite for unknown ids.
    pub fn distance(&self, id: ObstacleId, p: &[f64; 3]) -> f64 {
        if let Some(true) = (id.0 as usize)
            .checked_sub(1)
            .and_then(|i| self.is_box.get(i))
        {
            return self.boxes[id.0 as usize - 1].distance_to_point(p);
        }
        if self.mesh(id).is_some() && self.containment(id, p) != Containment::Outside {
            return 0.0;
        }
        self.boundary_distance(id, p)
    }

    /// Smallest gap, smallest feature and diameter; see [`FeatureSizes`].
    pub fn feature_sizes(&self) -> FeatureSizes {
        features::spatial(self)
    }
}

/// Where `p` is relative to the closed box `b`. Exact (coordinate comparisons).
fn box_containment(b: &Aabb<3>, p: &[f64; 3]) -> Containment {
    if (0..3).any(|k| p[k] < b.min[k] || p[k] > b.max[k]) {
        Containment::Outside
    } else if (0..3).all(|k| b.min[k] < p[k] && p[k] < b.max[k]) {
        Containment::Inside
    } else {
        Containment::Boundary
    }
}

/// Distance from `p` to the surface of box `b` (inside: to the nearest face).
fn box_boundary_distance(b: &Aabb<3>, p: &[f64; 3]) -> f64 {
    if (0..3).all(|k| b.min[k] <= p[k] && p[k] <= b.max[k]) {
        (0..3)
            .map(|k| (p[k] - b.min[k]).min(b.max[k] - p[k]))
            .fold(f64::INFINITY, f64::min)
    } else {
        b.distance_to_point(p)
    }
}

/// The point of box `b`'s surface nearest to `p`.
fn box_closest_boundary_point(b: &Aabb<3>, p: &[f64; 3]) -> [f64; 3] {
    let mut q: [f64; 3] = std::array::from_fn(|k| p[k].clamp(b.min[k], b.max[k]));
    if (0..3).all(|k| b.min[k] < p[k] && p[k] < b.max[k]) {
        // Inside: move to the nearest face.
        let mut best = (f64::INFINITY, 0, b.min[0]);
        for k in 0..3 {
            for face in [b.min[k], b.max[k]] {
                let d = (p[k] - face).abs();
                if d < best.0 {
                    best = (d, k, face);
                }
            }
        }
        q[best.1] = best.2;
    }
    q
}
