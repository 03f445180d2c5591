//! The uniform 2D geometry: counter-clockwise polygons and wall segments, with exact point
//! queries.

use super::distance::point_segment2;
use super::features::{self, FeatureSizes};
use super::grid::Grid;
use super::poly2::{on_segment, point_in_polygon};
use super::sweep::Aabb;
use super::{Containment, ObstacleId, ShapeKind, Side};

/// A 2D obstacle: a simple polygon, counter-clockwise, first vertex not repeated at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Its id (`1..=N`, file order).
    pub id: ObstacleId,
    /// Its name.
    pub name: String,
    /// The file shape it came from (`Polygon` or `Box`).
    pub shape: ShapeKind,
    /// Vertices in counter-clockwise order.
    pub vertices: Vec<[f64; 2]>,
}

impl Polygon {
    /// Edge `i`: from vertex `i` to vertex `i + 1` (cyclically).
    pub fn edge(&self, i: usize) -> ([f64; 2], [f64; 2]) {
        let n = self.vertices.len();
        (self.vertices[i % n], self.vertices[(i + 1) % n])
    }
}

/// One side of the workspace rectangle as (part of) a wall obstacle. The segment runs
/// counter-clockwise around the box, so the workspace is on its left.
#[derive(Debug, Clone, PartialEq)]
pub struct WallSegment {
    /// The wall obstacle's id (`N+1..`; all four sides share one id in `single` mode).
    pub id: ObstacleId,
    /// `wall-x-min`, ... or `walls`.
    pub name: String,
    /// Which side of the box.
    pub side: Side,
    /// Start point.
    pub a: [f64; 2],
    /// End point.
    pub b: [f64; 2],
}

/// A validated 2D scene's geometry.
#[derive(Debug, Clone)]
pub struct Planar {
    /// The workspace rectangle.
    pub bounds: Aabb<2>,
    /// Obstacles `1..=N`, index `i` holding id `i + 1`.
    pub polygons: Vec<Polygon>,
    /// Wall pieces (none in `walls: "none"` mode).
    pub walls: Vec<WallSegment>,
    /// Pairs of distinct obstacles (walls included) whose boundaries meet, sorted, `a < b`.
    pub touching: Vec<[ObstacleId; 2]>,
    pub(crate) boxes: Vec<Aabb<2>>,
    pub(crate) grid: Grid<2>,
}

impl Planar {
    pub(crate) fn new(
        bounds: Aabb<2>,
        polygons: Vec<Polygon>,
        walls: Vec<WallSegment>,
        touching: Vec<[ObstacleId; 2]>,
    ) -> Self {
        let boxes: Vec<Aabb<2>> = polygons
            .iter()
            .map(|p| Aabb::of_points(&p.vertices))
            .collect();
        let grid = Grid::new(&bounds, &boxes);
        Planar {
            bounds,
            polygons,
            walls,
            touching,
            boxes,
            grid,
        }
    }

    /// Number of obstacle ids, walls included.
    pub fn obstacle_count(&self) -> usize {
        self.walls
            .iter()
            .map(|w| w.id.0 as usize)
            .max()
            .unwrap_or(self.polygons.len())
    }

    /// The name of an obstacle or wall.
    pub fn name(&self, id: ObstacleId) -> Option<&str> {
        self.polygon(id).map(|p| p.name.as_str()).or_else(|| {
            self.walls
                .iter()
                .find(|w| w.id == id)
                .map(|w| w.name.as_str())
        })
    }

    /// The polygon with this id (`None` for walls and unknown ids).
    pub fn polygon(&self, id: ObstacleId) -> Option<&Polygon> {
        (id.0 as usize)
            .checked_sub(1)
            .and_then(|i| self.polygons.get(i))
    }

    /// Where `p` is relative to obstacle `id`. Exact. Walls have no interior: a point on a wall
    /// segment is `Boundary`, anything else `Outside`. Unknown ids give `Outside`.
    pub fn containment(&self, id: ObstacleId, p: &[f64; 2]) -> Containment {
        if let Some(poly) = self.polygon(id) {
            if !self.boxes[id.0 as usize - 1].contains(p) {
                return Containment::Outside;
            }
            return point_in_polygon(&poly.vertices, p);
        }
        if self
            .walls
            .iter()
            .any(|w| w.id == id && on_segment(&w.a, &w.b, p))
        {
            Containment::Boundary
        } else {
            Containment::Outside
        }
    }

    /// The obstacle whose open interior contains `p` (at most one: interiors are disjoint).
    /// Exact.
    pub fn obstacle_at(&self, p: &[f64; 2]) -> Option<ObstacleId> {
        self.grid
            .near(p, 0.0)
            .into_iter()
            .map(|i| ObstacleId(i + 1))
            .find(|&id| self.containment(id, p) == Containment::Inside)
    }

    /// The obstacles and walls whose boundary contains `p`, sorted. Exact: meant for vertices
    /// given in the scene (a vertex shared by touching obstacles belongs to all of them).
    pub fn boundaries_at(&self, p: &[f64; 2]) -> Vec<ObstacleId> {
        let mut out: Vec<ObstacleId> = self
            .grid
            .near(p, 0.0)
            .into_iter()
            .map(|i| ObstacleId(i + 1))
            .filter(|&id| self.containment(id, p) == Containment::Boundary)
            .collect();
        out.extend(
            self.walls
                .iter()
                .filter(|w| on_segment(&w.a, &w.b, p))
                .map(|w| w.id),
        );
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The obstacles and walls whose boundary is within `tol` of `p` (by floating-point
    /// distance), sorted. With `tol == 0` this is [`Planar::boundaries_at`].
    pub fn boundaries_near(&self, p: &[f64; 2], tol: f64) -> Vec<ObstacleId> {
        if tol <= 0.0 {
            return self.boundaries_at(p);
        }
        let mut out: Vec<ObstacleId> = self
            .grid
            .near(p, tol)
            .into_iter()
            .map(|i| ObstacleId(i + 1))
            .filter(|&id| self.boundary_distance(id, p) <= tol)
            .collect();
        out.extend(
            self.walls
                .iter()
                .filter(|w| point_segment2(p, &w.a, &w.b).sqrt() <= tol)
                .map(|w| w.id),
        );
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Distance from `p` to the boundary of obstacle `id` (infinite for unknown ids).
    pub fn boundary_distance(&self, id: ObstacleId, p: &[f64; 2]) -> f64 {
        if let Some(poly) = self.polygon(id) {
            let n = poly.vertices.len();
            return (0..n)
                .map(|i| point_segment2(p, &poly.vertices[i], &poly.vertices[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min)
                .sqrt();
        }
        self.walls
            .iter()
            .filter(|w| w.id == id)
            .map(|w| point_segment2(p, &w.a, &w.b))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// Distance from `p` to obstacle `id`: 0 inside or on it, else the distance to its boundary
    /// (for walls, to the wall segments). Infinite for unknown ids.
    pub fn distance(&self, id: ObstacleId, p: &[f64; 2]) -> f64 {
        if self.polygon(id).is_some() && self.containment(id, p) != Containment::Outside {
            return 0.0;
        }
        self.boundary_distance(id, p)
    }

    /// Smallest gap, smallest feature and diameter; see [`FeatureSizes`].
    pub fn feature_sizes(&self) -> FeatureSizes {
        features::planar(self)
    }
}
