//! Scenes: loading `finer-scene/1` files, validating them, and the uniform geometry the joint
//! cover works on.
//!
//! A scene file (see `SCENE_FORMAT.md`) lists obstacles of several shapes. [`Scene::load`] turns
//! them into one form per dimension ([`Geometry`]): in 2D every obstacle is a simple
//! counter-clockwise [`Polygon`]; in 3D a closed, outward-oriented triangle [`Mesh`]. Obstacles
//! are numbered `1..=N` in file order ([`ObstacleId`]); the walls of the workspace box follow as
//! `N+1..` ([`WallSegment`], [`WallRect`]) according to the [`WallsMode`]. These ids are the
//! obstacle labels of the paper's adjacency sets (Algorithm `algorithm:joint-cover`,
//! Definition `def:jhjc`).
//!
//! Every decision that the decomposition depends on is exact: overlap and touching of
//! obstacles, point-in-obstacle and point-on-boundary tests use the exact predicates of
//! [`finer_triangulate::predicates`]. Distances and [`FeatureSizes`] are floating point; they
//! only choose a resolution.
//!
//! ```
//! use finer_jointcover::scene::{Containment, Geometry, ObstacleId, Scene};
//!
//! let text = r#"{
//!   "format": "finer-scene/1", "dim": 2,
//!   "bounds": { "min": [0, 0], "max": [10, 6] },
//!   "obstacles": [ { "name": "A", "polygon": [[1, 1], [1, 4], [3, 4], [3, 1]] } ],
//!   "robot": { "kind": "point" }
//! }"#;
//! let scene = Scene::from_json_str(text, None)?;
//! let Geometry::Planar(plane) = &scene.geometry else { unreachable!() };
//! // Given clockwise, stored counter-clockwise:
//! assert_eq!(plane.polygons[0].vertices, vec![[3.0, 1.0], [3.0, 4.0], [1.0, 4.0], [1.0, 1.0]]);
//! assert_eq!(plane.containment(ObstacleId(1), &[2.0, 2.0]), Containment::Inside);
//! // Walls "split" (the default): wall-x-min is obstacle 2, ... wall-y-max is 5.
//! assert_eq!(plane.boundaries_at(&[0.0, 0.0]), vec![ObstacleId(2), ObstacleId(4)]);
//! # Ok::<(), finer_jointcover::scene::SceneError>(())
//! ```

use std::path::Path;

use serde::Deserialize;

mod build;
mod distance;
mod edit2;
mod error;
mod features;
mod format;
mod grid;
mod mesh3;
mod meshfile;
mod planar;
mod poly2;
mod shapes;
mod sheets;
mod spatial;
mod sweep;

pub(crate) use edit2::{PolygonEdit, apply_edit, move_in_place};
pub use error::{ProblemKind, SceneError, Within};
pub use features::FeatureSizes;
pub use planar::{Planar, Polygon, WallSegment};
pub use spatial::{Mesh, Spatial, WallRect};
pub use sweep::Aabb;

/// The number of an obstacle: `1..=N` for the file's obstacles in file order, then the walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObstacleId(pub u32);

impl std::fmt::Display for ObstacleId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// Where a point is relative to an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Containment {
    /// In the open interior.
    Inside,
    /// On the boundary.
    Boundary,
    /// In the open exterior.
    Outside,
}

/// How two obstacles relate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PairRelation {
    /// No common point.
    Disjoint,
    /// Their boundaries meet, their interiors do not.
    Touching,
    /// Their interiors intersect (an error in a scene).
    Overlapping,
}

/// How the workspace box's boundary takes part in the decomposition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallsMode {
    /// Every side of the box is its own obstacle (`wall-x-min`, `wall-x-max`, ...).
    #[default]
    Split,
    /// The whole boundary is one obstacle named `walls`.
    Single,
    /// No wall obstacles; the box only clips.
    None,
}

/// One side of the workspace box: the face where coordinate `axis` is at its minimum
/// (`upper == false`) or maximum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Side {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: usize,
    /// Whether this is the maximum side.
    pub upper: bool,
}

impl Side {
    /// The split-mode wall name of this side: `wall-x-min`, `wall-z-max`, ...
    pub fn wall_name(&self) -> String {
        let axis = ["x", "y", "z"].get(self.axis).copied().unwrap_or("?");
        format!("wall-{axis}-{}", if self.upper { "max" } else { "min" })
    }
}

/// Which file shape an obstacle came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShapeKind {
    /// `polygon`.
    Polygon,
    /// `box`.
    Box,
    /// `mesh`.
    Mesh,
    /// `mesh_file`.
    MeshFile,
    /// `prism`.
    Prism,
}

/// A named query: start and goal configurations of the scene's robot, as written (this crate
/// does not know robots, so it only checks that the numbers are finite).
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// The query's name.
    pub name: String,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

/// The scene's obstacles in the uniform form of its dimension.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// A 2D scene: polygons and wall segments.
    Planar(Planar),
    /// A 3D scene: triangle meshes and wall rectangles.
    Spatial(Spatial),
}

/// A loaded and validated scene.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The file it came from, as given (or `<scene>` for text without a file), for messages.
    pub file: String,
    /// The walls mode.
    pub walls: WallsMode,
    /// Obstacles and walls.
    pub geometry: Geometry,
    /// The robot description, untouched (another crate parses it).
    pub robot: Option<serde_json::Value>,
    /// The queries in file order.
    pub queries: Vec<Query>,
    /// Free-form metadata (`null` when absent).
    pub meta: serde_json::Value,
}

impl Scene {
    /// Parses and validates a scene from its JSON text. `origin` is the scene file's path: it
    /// names the file in messages and is where relative `mesh_file` paths start (without it,
    /// the current directory).
    ///
    /// # Errors
    /// The first problem found; [`Scene::problems`] lists them all.
    pub fn from_json_str(text: &str, origin: Option<&Path>) -> Result<Scene, SceneError> {
        build::build(text, origin).map_err(|mut errors| errors.swap_remove(0))
    }

    /// Reads, parses and validates a scene file.
    ///
    /// # Errors
    /// The file cannot be read, or the first problem in it.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
            file: path.display().to_string(),
            message: e.to_string(),
        })?;
        Scene::from_json_str(&text, Some(path))
    }

    /// Every problem in a scene text, in file order (empty when the scene is valid). Stops
    /// early after JSON syntax errors.
    pub fn problems(text: &str, origin: Option<&Path>) -> Vec<SceneError> {
        build::build(text, origin).err().unwrap_or_default()
    }

    /// 2 or 3.
    pub fn dim(&self) -> usize {
        match self.geometry {
            Geometry::Planar(_) => 2,
            Geometry::Spatial(_) => 3,
        }
    }

    /// Number of obstacle ids, walls included (ids are `1..=count`).
    pub fn obstacle_count(&self) -> usize {
        match &self.geometry {
            Geometry::Planar(g) => g.obstacle_count(),
            Geometry::Spatial(g) => g.obstacle_count(),
        }
    }

    /// The name of an obstacle or wall.
    pub fn name(&self, id: ObstacleId) -> Option<&str> {
        match &self.geometry {
            Geometry::Planar(g) => g.name(id),
            Geometry::Spatial(g) => g.name(id),
        }
    }

    /// The id of the obstacle or wall with this name.
    pub fn id_of(&self, name: &str) -> Option<ObstacleId> {
        (1..=self.obstacle_count() as u32)
            .map(ObstacleId)
            .find(|&id| self.name(id) == Some(name))
    }

    /// Sizes from which a default resolution is derived; see [`FeatureSizes`].
    pub fn feature_sizes(&self) -> FeatureSizes {
        match &self.geometry {
            Geometry::Planar(g) => g.feature_sizes(),
            Geometry::Spatial(g) => g.feature_sizes(),
        }
    }

    /// Pairs of distinct obstacle ids (walls included) whose boundaries meet, sorted, `a < b`.
    pub fn touching(&self) -> &[[ObstacleId; 2]] {
        match &self.geometry {
            Geometry::Planar(g) => &g.touching,
            Geometry::Spatial(g) => &g.touching,
        }
    }
}
