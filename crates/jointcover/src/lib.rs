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
#![deny(missing_docs)]

pub mod bundled;
pub mod scene;
