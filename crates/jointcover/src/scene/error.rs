//! [`SceneError`]: every problem a scene file can have, each displayed as one line that names the
//! file, the object (obstacle or query, by name) and what is wrong.

/// One problem with a scene file.
///
/// `Display` gives the one line the CLI prints: `FILE: obstacle "NAME": what is wrong`, or
/// `FILE:LINE:COLUMN: ...` when the problem has a position in the JSON text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// The scene file could not be read.
    #[error("{file}: cannot read the scene file: {message}")]
    Io {
        /// The scene file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// Invalid JSON, or JSON that does not have the shape of a scene (unknown or missing field,
    /// wrong type, number out of range), at a position in the text.
    #[error("{file}:{line}:{column}: {}{message}", prefix(.within))]
    Json {
        /// The scene file.
        file: String,
        /// Line in the file, from 1.
        line: usize,
        /// Column in the line, from 1.
        column: usize,
        /// The obstacle or query the problem is inside, if any.
        within: Option<Within>,
        /// What is wrong.
        message: String,
    },
    /// Something about the scene as a whole (format, dim, bounds, walls, emptiness).
    #[error("{file}: {message}")]
    Scene {
        /// The scene file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// Something wrong with one obstacle's shape (wrong dimension, too few vertices, not
    /// simple, not closed, outside the bounds, ...).
    #[error("{file}: obstacle \"{obstacle}\": {message}")]
    Obstacle {
        /// The scene file.
        file: String,
        /// The obstacle's name.
        obstacle: String,
        /// The kind of problem, for programs.
        kind: ProblemKind,
        /// What is wrong, for people.
        message: String,
    },
    /// Two obstacles whose interiors intersect.
    #[error("{file}: obstacles \"{first}\" and \"{second}\" overlap (their interiors intersect)")]
    Overlap {
        /// The scene file.
        file: String,
        /// The obstacle that comes first in the file.
        first: String,
        /// The other obstacle.
        second: String,
    },
    /// Two obstacles (or an obstacle and a wall) with the same name.
    #[error("{file}: obstacle \"{name}\": the name is used more than once{note}")]
    DuplicateName {
        /// The scene file.
        file: String,
        /// The repeated name.
        name: String,
        /// Extra explanation (e.g. that a wall has that name), with a leading separator.
        note: String,
    },
    /// A bad query (non-finite coordinates, repeated name).
    #[error("{file}: query \"{query}\": {message}")]
    Query {
        /// The scene file.
        file: String,
        /// The query's name.
        query: String,
        /// What is wrong.
        message: String,
    },
}

impl SceneError {
    /// The obstacle this problem is about, if it is about one (the first of two for overlaps).
    pub fn obstacle(&self) -> Option<&str> {
        match self {
            SceneError::Obstacle { obstacle, .. } => Some(obstacle),
            SceneError::Overlap { first, .. } => Some(first),
            SceneError::DuplicateName { name, .. } => Some(name),
            SceneError::Json {
                within: Some(Within::Obstacle(name)),
                ..
            } => Some(name),
            _ => None,
        }
    }

    /// The kind of an obstacle problem, if this is one.
    pub fn kind(&self) -> Option<ProblemKind> {
        match self {
            SceneError::Obstacle { kind, .. } => Some(*kind),
            _ => None,
        }
    }
}

/// The object inside the scene file that a JSON problem is in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Within {
    /// An obstacle, by name (or `#k` when it has no readable name, k counting from 1).
    Obstacle(String),
    /// A query, by name (or `#k`).
    Query(String),
}

fn prefix(within: &Option<Within>) -> String {
    match within {
        Some(Within::Obstacle(name)) => format!("obstacle \"{name}\": "),
        Some(Within::Query(name)) => format!("query \"{name}\": "),
        None => String::new(),
    }
}

/// The kinds of problems one obstacle's shape can have.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum ProblemKind {
    /// No shape, or more than one of `polygon`, `box`, `mesh`, `mesh_file`, `prism`.
    ShapeCount,
    /// A shape that does not exist in the scene's dimension (a polygon in 3D, a mesh in 2D).
    WrongDim,
    /// A box or bounds corner with the wrong number of coordinates.
    WrongLength,
    /// A coordinate that is not finite, or outside the range of the exact predicates.
    BadNumber,
    /// A polygon with fewer than 3 vertices.
    TooFewVertices,
    /// A polygon repeating a vertex (its first at the end, or two equal neighbours).
    RepeatedVertex,
    /// A polygon whose boundary crosses or touches itself.
    SelfIntersecting,
    /// A box whose `min` is not below its `max`, or a prism whose `z` is not increasing.
    EmptyBox,
    /// A mesh triangle index that is out of range, or a triangle that repeats a vertex or has no
    /// area.
    DegenerateTriangle,
    /// A mesh with an edge that belongs to only one triangle.
    OpenMesh,
    /// A mesh with an edge on more than two triangles, or a vertex whose triangles do not form
    /// one fan.
    NonManifold,
    /// A mesh whose neighbouring triangles traverse their shared edge in the same direction.
    InconsistentOrientation,
    /// A mesh whose surface crosses or touches itself.
    SelfIntersectingMesh,
    /// A mesh that encloses no volume.
    NoVolume,
    /// A mesh file that is missing, unreadable, or of an unknown format.
    MeshFile,
    /// A shape that reaches outside the scene bounds.
    OutsideBounds,
}
