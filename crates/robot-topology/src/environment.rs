//! Obstacles as plain geometry, for collision queries: 2D polygons and 3D closed triangle meshes.
//!
//! This crate does not depend on the scene crates; whoever reads a scene hands its obstacles
//! over as vertex loops (2D) or vertices plus triangles (3D). A robot collides with an obstacle
//! when its body meets the obstacle's boundary or lies inside it.

use parry2d_f64::bounding_volume::Aabb as Aabb2;
use parry2d_f64::math::Vector as V2;
use parry2d_f64::shape::Polyline;
use parry3d_f64::bounding_volume::Aabb as Aabb3;
use parry3d_f64::math::Vector as V3;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use crate::error::{Result, RobotError};

/// A 2D polygon obstacle.
#[derive(Clone)]
pub(crate) struct Polygon {
    pub vertices: Vec<V2>,
    pub boundary: Polyline,
    pub aabb: Aabb2,
}

/// A 3D mesh obstacle.
#[derive(Clone)]
pub(crate) struct Mesh {
    pub mesh: TriMesh,
    pub aabb: Aabb3,
}

/// A triangle mesh as plain data: vertices and triangles (indices into the vertices).
pub type MeshData = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// The obstacles a robot's configurations are checked against.
#[derive(Clone)]
pub struct Environment {
    dim: usize,
    pub(crate) polygons: Vec<Polygon>,
    pub(crate) meshes: Vec<Mesh>,
}

impl std::fmt::Debug for Environment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Environment")
            .field("dim", &self.dim)
            .field("obstacles", &self.len())
            .finish()
    }
}

impl Environment {
    /// An empty environment of dimension 2 or 3.
    ///
    /// # Errors
    /// Any other dimension.
    pub fn new(dim: usize) -> Result<Environment> {
        if dim != 2 && dim != 3 {
            return Err(RobotError::invalid(
                "environment",
                format!("dimension must be 2 or 3, got {dim}"),
            ));
        }
        Ok(Environment {
            dim,
            polygons: Vec::new(),
            meshes: Vec::new(),
        })
    }

    /// A 2D environment of simple polygons (vertex loops, either orientation, first vertex not
    /// repeated).
    pub fn from_polygons(loops: &[Vec<[f64; 2]>]) -> Result<Environment> {
        let mut env = Environment::new(2)?;
        for l in loops {
            env.add_polygon(l)?;
        }
        Ok(env)
    }

    /// A 3D environment of closed, oriented triangle meshes `(vertices, triangles)`.
    pub fn from_meshes(meshes: &[MeshData]) -> Result<Environment> {
        let mut env = Environment::new(3)?;
        for (v, t) in meshes {
            env.add_mesh(v, t)?;
        }
        Ok(env)
    }

    /// Dimension (2 or 3).
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.polygons.len() + self.meshes.len()
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Adds a 2D polygon obstacle; returns its index.
    ///
    /// # Errors
    /// A 3D environment, fewer than 3 vertices, or non-finite coordinates.
    pub fn add_polygon(&mut self, vertices: &[[f64; 2]]) -> Result<usize> {
        let object = format!("obstacle {}", self.len());
        if self.dim != 2 {
            return Err(RobotError::invalid(
                object,
                "a polygon needs a 2D environment",
            ));
        }
        if vertices.len() < 3 {
            return Err(RobotError::invalid(
                object,
                format!(
                    "a polygon needs at least 3 vertices, got {}",
                    vertices.len()
                ),
            ));
        }
        if vertices.iter().flatten().any(|c| !c.is_finite()) {
            return Err(RobotError::invalid(object, "polygon vertex is not finite"));
        }
        let pts: Vec<V2> = vertices.iter().map(|v| V2::new(v[0], v[1])).collect();
        let n = pts.len() as u32;
        let indices: Vec<[u32; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
        let aabb = Aabb2::from_points(pts.iter().copied());
        let boundary = Polyline::new(pts.clone(), Some(indices));
        self.polygons.push(Polygon {
            vertices: pts,
            boundary,
            aabb,
        });
        Ok(self.len() - 1)
    }

    /// Adds a 3D obstacle given as a closed, consistently oriented triangle mesh; returns its
    /// index.
    ///
    /// # Errors
    /// A 2D environment, an empty mesh, non-finite coordinates, out-of-range indices, or a mesh
    /// parry rejects.
    pub fn add_mesh(&mut self, vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<usize> {
        let object = format!("obstacle {}", self.len());
        if self.dim != 3 {
            return Err(RobotError::invalid(object, "a mesh needs a 3D environment"));
        }
        if vertices.is_empty() || triangles.is_empty() {
            return Err(RobotError::invalid(object, "mesh has no triangles"));
        }
        if vertices.iter().flatten().any(|c| !c.is_finite()) {
            return Err(RobotError::invalid(object, "mesh vertex is not finite"));
        }
        if let Some(t) = triangles
            .iter()
            .find(|t| t.iter().any(|&i| i as usize >= vertices.len()))
        {
            return Err(RobotError::invalid(
                object,
                format!(
                    "triangle {t:?} refers to a vertex beyond the {} given",
                    vertices.len()
                ),
            ));
        }
        let pts: Vec<V3> = vertices.iter().map(|v| V3::new(v[0], v[1], v[2])).collect();
        let aabb = Aabb3::from_points(pts.iter().copied());
        let mesh = TriMesh::with_flags(pts, triangles.to_vec(), TriMeshFlags::ORIENTED)
            .map_err(|e| RobotError::invalid(object, format!("invalid triangle mesh: {e}")))?;
        self.meshes.push(Mesh { mesh, aabb });
        Ok(self.len() - 1)
    }

    /// Adds an axis-aligned box (`min`, `max` of length `dim()`); returns its index.
    ///
    /// # Errors
    /// Wrong lengths or `min >= max` in some coordinate.
    pub fn add_box(&mut self, min: &[f64], max: &[f64]) -> Result<usize> {
        let object = format!("obstacle {}", self.len());
        if min.len() != self.dim || max.len() != self.dim {
            return Err(RobotError::invalid(
                object,
                format!("box corners need {} coordinates", self.dim),
            ));
        }
        if min
            .iter()
            .zip(max)
            .any(|(a, b)| a.partial_cmp(b) != Some(std::cmp::Ordering::Less))
        {
            return Err(RobotError::invalid(
                object,
                "box needs min < max in every coordinate",
            ));
        }
        if self.dim == 2 {
            self.add_polygon(&[
                [min[0], min[1]],
                [max[0], min[1]],
                [max[0], max[1]],
                [min[0], max[1]],
            ])
        } else {
            let v = |i: usize| {
                [
                    if i & 1 == 0 { min[0] } else { max[0] },
                    if i & 2 == 0 { min[1] } else { max[1] },
                    if i & 4 == 0 { min[2] } else { max[2] },
                ]
            };
            let vertices: Vec<[f64; 3]> = (0..8).map(v).collect();
            // Outward-oriented (counter-clockwise seen from outside).
            let triangles = [
                [0, 2, 3],
                [0, 3, 1], // z = min
                [4, 5, 7],
                [4, 7, 6], // z = max
                [0, 1, 5],
                [0, 5, 4], // y = min
                [2, 6, 7],
                [2, 7, 3], // y = max
                [0, 4, 6],
                [0, 6, 2], // x = min
                [1, 3, 7],
                [1, 7, 5], // x = max
            ];
            self.add_mesh(&vertices, &triangles)
        }
    }
}
