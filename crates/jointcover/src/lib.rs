//! Scenes and the joint cover: free regions, labels, portals, `S_W` and `G_A` (the paper's
//! section 3, Algorithm `algorithm:joint-cover`, Definition `def:jhjc`).
//!
//! The question a reader asks first — *why are scene checks exact when the scene is given in
//! floating point?* — has the same answer as for the triangulation below: the joint cover's
//! regions are defined by which obstacles a sample point touches, and a decision that flips
//! with rounding (does this pillar touch the ceiling? do these two boxes overlap?) changes the
//! regions, the labels and so the path classes. So every such decision in [`scene`] is made by
//! exact predicates; floating point is used only where nothing is decided (distances, feature
//! sizes for the default resolution).
//!
//! * [`scene`]: loading and validating `finer-scene/1` files into uniform geometry (2D
//!   counter-clockwise polygons, 3D outward triangle meshes, walls as boundary pieces), with
//!   point queries and feature sizes.
//! * [`bundled`]: the small scenes shipped with finer (box in a room, the paper's two pillars,
//!   three boxes with a narrow gap, random polygons, a maze).
//! * [`decompose`]: the joint cover [`JointCover`] of a scene — boundary samples, a constrained
//!   (2D) or conforming (3D) Delaunay triangulation, free cells grouped into labelled regions by
//!   Algorithm `algorithm:joint-cover`, [`Portal`]s, the region complex `S_W`
//!   ([`RegionComplex`]) and the obstacle adjacency complex `G_A` ([`ObstacleGraph`]).
//! * [`IncrementalCover2`] and [`IncrementalCover3`]: covers that follow moved, added and
//!   removed obstacles, equal to a rebuild after every edit.
#![deny(missing_docs)]

mod assembly_memo;
mod build2;
mod build3;
pub mod bundled;
mod canonical;
mod cover;
pub mod draw;
mod graph;
mod incremental;
mod incremental3;
pub mod label;
pub mod mesh;
mod numbering;
mod numbering3;
mod reassemble;
mod regions;
mod report;
mod sample2;
mod sample3;
pub mod scene;
mod walk;
mod walk_direct;
mod walk_index;

pub use cover::{JointCover, ObstacleInfo, Portal, PortalId, Region, RegionId, Stats};
pub use graph::{Crossing, ObstacleGraph, RegionComplex};
pub use incremental::{IncrementalCover2, UpdateError, UpdateStats};
pub use incremental3::{IncrementalCover3, UpdateStats3};
pub use label::RegionLabel;
pub use report::{
    DecompositionReport, ObstacleEntry, ObstacleGraphEntry, PortalEntry, RegionEntry, StatsEntry,
};
pub use walk::{Location, TraceEnd, WalkError, WalkStep};

use scene::{Geometry, Scene, SceneError};

/// Why a decomposition failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CoverError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The resolution is not a positive finite number.
    #[error("resolution {0} is not a positive finite number")]
    BadResolution(f64),
    /// The resolution would need too many sample points.
    #[error(
        "resolution {resolution} needs about {points} sample points, more than finer allows; use a coarser --resolution"
    )]
    ResolutionTooFine {
        /// The resolution asked for.
        resolution: f64,
        /// Estimated number of samples.
        points: usize,
    },
    /// 3D conforming refinement was still adding points after its last round: the scene has a
    /// feature (a gap, a step between two faces) far smaller than the resolution.
    #[error(
        "conforming refinement did not finish in {rounds} rounds at resolution {resolution}: the scene has features much smaller than that; use a smaller --resolution"
    )]
    RefinementIncomplete {
        /// Rounds run.
        rounds: usize,
        /// The resolution used.
        resolution: f64,
    },
    /// The triangulation failed.
    #[error("triangulation failed: {0}")]
    Triangulation(#[from] finer_triangulate::Error),
    /// A broken invariant (a bug): reported rather than panicking.
    #[error("internal error: {0}")]
    Internal(String),
}

/// Options for [`decompose`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DecomposeOptions {
    /// Boundary sampling resolution; `None` picks [`default_resolution`].
    pub resolution: Option<f64>,
}

/// The default sampling resolution of a scene, from its smallest gap or feature `s` and its
/// diameter `d`: `s` in 2D (obstacle edges are constrained, so the samples only shape the
/// region boundaries, which are stable from this spacing down) and in 3D the smaller of `s / 2`
/// and the narrowest medial sheet between facing faces
/// ([`FeatureSizes::min_sheet`](scene::FeatureSizes::min_sheet): a region narrower than the
/// sample spacing is found or missed by chance, so halving `h` would change the labels), kept
/// between `d / 2000` and `d / 40`.
pub fn default_resolution(scene: &Scene) -> f64 {
    let fs = scene.feature_sizes();
    let d = fs.diameter.max(f64::MIN_POSITIVE);
    let gap = fs.min_gap.unwrap_or(d);
    let size = gap.min(fs.min_feature).max(0.0);
    let h = if scene.dim() == 2 {
        size
    } else {
        (0.5 * size).min(fs.min_sheet.unwrap_or(f64::INFINITY))
    };
    h.clamp(d / 2000.0, d / 40.0)
}

/// The joint cover of a scene.
///
/// # Errors
/// A bad resolution, a resolution too fine for the scene, or a triangulation failure.
///
/// # Example
/// ```
/// use finer_jointcover::{decompose, DecomposeOptions, bundled};
///
/// let scene = bundled::load("box-room-2d").expect("bundled")?;
/// let cover = decompose(&scene, &DecomposeOptions::default())?;
/// let total: f64 = cover.regions.iter().map(|r| r.measure).sum();
/// assert!((total - cover.free_measure).abs() < 1e-9 * cover.free_measure);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn decompose(scene: &Scene, options: &DecomposeOptions) -> Result<JointCover, CoverError> {
    let started = std::time::Instant::now();
    let h = resolution(scene, options)?;
    match &scene.geometry {
        Geometry::Planar(plane) => build2::decompose_planar(scene, plane, h, started),
        Geometry::Spatial(space) => build3::decompose_spatial(scene, space, h, started),
    }
}

/// The resolution `options` ask for on `scene`: the given one if it is finite and positive,
/// else [`default_resolution`].
pub(crate) fn resolution(scene: &Scene, options: &DecomposeOptions) -> Result<f64, CoverError> {
    match options.resolution {
        Some(h) if h.is_finite() && h > 0.0 => Ok(h),
        Some(h) => Err(CoverError::BadResolution(h)),
        None => Ok(default_resolution(scene)),
    }
}
