//! Exact-predicate Delaunay triangulations in 2D (with constrained edges) and 3D.
//!
//! finer's joint cover stands on these triangulations, so the design question every reader asks —
//! *why not a floating-point triangulator with a tolerance?* — has one answer: a decomposition
//! whose regions flicker with rounding cannot give stable path classes. Every decision here is
//! made by an exact predicate ([`predicates`]), and every tie (cocircular or cospherical points,
//! integer grids) is broken by symbolic perturbation, so the output is the unique perturbed
//! Delaunay triangulation of the point set: the same for any input order, on every run, and the
//! same whether built in one go or updated incrementally.
//!
//! * [`delaunay_2d`] and [`delaunay_3d`] triangulate point sets; [`constrained_delaunay_2d`]
//!   also forces segments to be edges, splitting segments where they cross or pass through points.
//! * Results are plain arrays of indices into the input ([`Triangulation2::triangles`],
//!   [`Triangulation3::tetrahedra`]), with neighbours, a vertex-to-simplex map, the convex hull,
//!   point location by walking from a hint, and an invariant checker (`validate`).
//! * Duplicated input points are merged; [`Triangulation2::representative`] maps every input index
//!   to the index of the point that stands for it.
//!
//! Insertion is Bowyer–Watson in a biased randomized insertion order along a Hilbert curve
//! ([`order`]); see `docs/triangulate.md` in the repository for the data structures.
//!
//! # Example
//!
//! ```
//! use finer_triangulate::delaunay_2d;
//!
//! let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
//! let t = delaunay_2d(&points)?;
//! assert_eq!(t.triangles().len(), 2);
//! assert_eq!(t.hull().len(), 4);
//! # Ok::<(), finer_triangulate::Error>(())
//! ```
#![deny(missing_docs)]

mod cdt;
mod dc2;
mod dynamic2;
pub mod exact;
mod filter3;
mod incremental3;
mod mesh2;
mod mesh3;
pub mod order;
mod par3;
pub mod predicates;
mod remove3;
mod tri2;
mod tri3;

pub use cdt::{ConstrainedTriangulation2, Crossing, constrained_delaunay_2d};
pub use dynamic2::{DynamicCdt2, EditError};
pub use incremental3::{DelaunayMesh3, Insertion3};
pub use tri2::{Location2, NO_NEIGHBOR, Triangulation2, ValidationError, delaunay_2d};
pub use tri3::{Location3, Triangulation3, delaunay_3d};

/// Why a triangulation could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A coordinate is NaN or infinite.
    #[error("point {index}: coordinate {axis} is {value}, which is not a finite number")]
    NonFinite {
        /// Index of the point in the input.
        index: usize,
        /// Which coordinate (0 = x, 1 = y, 2 = z).
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// A coordinate is outside the range the exact predicates support.
    #[error(
        "point {index}: coordinate {axis} is {value}, outside the supported range \
         (zero, or a magnitude between 2^-140 and 2^140)"
    )]
    OutOfRange {
        /// Index of the point in the input.
        index: usize,
        /// Which coordinate (0 = x, 1 = y, 2 = z).
        axis: usize,
        /// The offending value.
        value: f64,
    },
    /// Fewer distinct points than a simplex needs.
    #[error("only {distinct} distinct points; a {dim}D triangulation needs at least {needed}")]
    TooFewPoints {
        /// Number of distinct input points.
        distinct: usize,
        /// Dimension asked for.
        dim: usize,
        /// Points needed (3 in 2D, 4 in 3D).
        needed: usize,
    },
    /// All points lie on a line (2D) or plane (3D).
    #[error(
        "all {distinct} distinct points lie on a {what}; a {dim}D triangulation needs them to span {dim}D"
    )]
    Degenerate {
        /// Number of distinct input points.
        distinct: usize,
        /// Dimension asked for.
        dim: usize,
        /// "line" or "plane".
        what: &'static str,
    },
    /// More points than 32-bit indices can address.
    #[error("{count} points is more than the supported maximum of {max}")]
    TooManyPoints {
        /// Number of points given.
        count: usize,
        /// The maximum.
        max: usize,
    },
    /// Rounded crossing points kept bending constraint segments into new crossings.
    #[error("constraint {index}: crossings with other constraints could not be resolved")]
    TangledConstraints {
        /// Index of the segment being inserted.
        index: usize,
    },
    /// The tetrahedralization would need more tetrahedron slots than 32-bit ids can address.
    #[error("the tetrahedralization needs more than {max} tetrahedra, the supported maximum")]
    TooManySimplices {
        /// The maximum number of tetrahedra (ghosts included).
        max: usize,
    },
    /// The point to remove is not a vertex of the triangulation.
    #[error("point {vertex} is not a vertex")]
    NotAVertex {
        /// The point's index.
        vertex: u32,
    },
    /// A vertex cannot be removed.
    #[error("vertex {vertex} cannot be removed: {reason}")]
    CannotRemove {
        /// The vertex's index.
        vertex: u32,
        /// Why.
        reason: &'static str,
    },
    /// A constraint segment refers to a missing point or joins a point to itself.
    #[error("constraint {index} ({a}, {b}): {problem}")]
    BadConstraint {
        /// Index of the segment in the input.
        index: usize,
        /// First end point index.
        a: u32,
        /// Second end point index.
        b: u32,
        /// What is wrong.
        problem: &'static str,
    },
}

/// Largest number of input points (indices are `u32`, with a few values reserved).
pub const MAX_POINTS: usize = (u32::MAX - 16) as usize;

/// Checks every coordinate of every point; the first problem found (lowest index, then axis)
/// is returned.
pub(crate) fn check_points<const D: usize>(points: &[[f64; D]]) -> Result<(), Error> {
    use rayon::prelude::*;
    if points.len() > MAX_POINTS {
        return Err(Error::TooManyPoints {
            count: points.len(),
            max: MAX_POINTS,
        });
    }
    let problem = |(index, p): (usize, &[f64; D])| {
        p.iter()
            .enumerate()
            .find_map(|(axis, &value)| match predicates::check_coordinate(value) {
                Ok(()) => None,
                Err(predicates::CoordinateProblem::NotFinite) => {
                    Some(Error::NonFinite { index, axis, value })
                }
                Err(predicates::CoordinateProblem::OutOfRange) => {
                    Some(Error::OutOfRange { index, axis, value })
                }
            })
    };
    let first = if points.len() >= 1 << 16 {
        points
            .par_iter()
            .enumerate()
            .with_min_len(1 << 14)
            .find_map_first(problem)
    } else {
        points.iter().enumerate().find_map(problem)
    };
    first.map_or(Ok(()), Err)
}
