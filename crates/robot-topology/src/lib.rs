//! Robot topology for finer: key points, bonds, the key-point complex `S_B` and its chains,
//! forward kinematics, Jacobians, and collision queries, for point, disc, planar-chain and URDF
//! robots.
//!
//! # Design
//!
//! The paper ("Towards Constructing Finer than Homotopy Path Classes", section 3, the topology of
//! the robot) describes a robot not by its configuration space but by a few *key points* whose
//! distances along the body are fixed (the bonds, `A_p`), and by the chains they form: a
//! humanoid is two legs, two arms and a head meeting at the torso. The path-class code traces
//! each chain's polyline through the workspace regions, so this crate's job is to produce that
//! graph and to place its points quickly for any configuration.
//!
//! Every model — point, disc, planar chain, URDF — compiles to one kinematic tree of *moving
//! frames* (one per movable joint; fixed joints are folded away when loading), and every key
//! point is either fixed in one frame or at a fixed fraction of a rigid bond. So
//! [`Robot::positions`] is one rigid-transform product per movable joint plus one point transform
//! per key point, without allocation: about 0.3 µs for the Panda arm (see `docs/benchmarks.md`).
//! The same frames give the Jacobian of any key point ([`Robot::jacobian`]) and place the
//! collision shapes ([`Robot::in_collision`], counted in [`QueryCount`]).
//!
//! Obstacles come in as plain geometry ([`Environment`]: 2D polygons, 3D triangle meshes), so
//! the crate depends on no other finer crate.
//!
//! # Example
//!
//! ```
//! use finer_robot_topology::{PlanarBase, TopologyOptions, planar_chain};
//!
//! let robot = planar_chain(PlanarBase::Free, &[1.0, 1.0], 0.05, None, &TopologyOptions::default())?;
//! assert_eq!(robot.dof(), 4); // x, y, theta, q1
//! assert_eq!(robot.chains().len(), 1); // one open chain, base to tip
//! let mut out = vec![[0.0; 3]; robot.key_points().len()];
//! robot.positions(&[0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2], &mut out)?;
//! let tip = out[robot.key_point("tip")?];
//! assert!((tip[0] - 1.0).abs() < 1e-12 && (tip[1] - 1.0).abs() < 1e-12);
//! # Ok::<(), finer_robot_topology::RobotError>(())
//! ```
#![deny(missing_docs)]

mod body;
mod collision;
mod environment;
mod error;
mod kinematics;
mod models;
mod report;
mod robot;
mod spec;
mod svg;
mod topology;
mod urdf;

pub use collision::QueryCount;
pub use environment::{Environment, MeshData};
pub use error::{Result, RobotError, RobotErrorKind};
pub use models::{PlanarBase, disc_robot, planar_chain, point_robot};
pub use report::{ReportChain, ReportKeyPoint, RobotReport, robot_report};
pub use robot::{MAX_PIECES, Robot, RobotModel, TopologyOptions};
pub use spec::{
    robot_from_json_file, robot_from_path, robot_from_scene_file, robot_from_scene_value,
    robot_from_value,
};
pub use svg::{chain_colour, render_svg};
pub use topology::{Bond, BondKind, Chain, KeyPoint, KeyPointKind, Topology, decompose_chains};
pub use urdf::{urdf_from_file, urdf_from_str};

#[cfg(test)]
mod tests {
    /// The planner shares robots and environments across threads.
    #[test]
    fn robot_and_environment_are_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<crate::Robot>();
        check::<crate::Environment>();
    }
}
