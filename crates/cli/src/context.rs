//! What the class, existence and planning commands share: the scene, its robot and its joint
//! cover, and the choice of a query.

use std::path::{Path, PathBuf};

use finer_jointcover::JointCover;
use finer_jointcover::scene::{Query, Scene};
use finer_robot_topology::{Robot, TopologyOptions, point_robot, robot_from_value};

use crate::CliError;
use crate::decompose::{cover_of, load_scene};

/// A loaded scene with its robot and cover.
pub struct Context {
    /// The scene file.
    pub path: PathBuf,
    /// The scene.
    pub scene: Scene,
    /// The scene's robot (a point robot when the scene names none).
    pub robot: Robot,
    /// The joint cover.
    pub cover: JointCover,
}

impl Context {
    /// Loads `path`, its robot and its cover at `resolution` (or the default).
    pub fn load(path: &Path, resolution: Option<f64>) -> Result<Context, CliError> {
        let scene = load_scene(path)?;
        Context::from_scene(path, scene, resolution)
    }

    /// A context for a scene already loaded (`path` names it in messages and locates a URDF).
    pub fn from_scene(
        path: &Path,
        scene: Scene,
        resolution: Option<f64>,
    ) -> Result<Context, CliError> {
        let robot = match &scene.robot {
            Some(value) => robot_from_value(
                value,
                scene.dim(),
                path.parent(),
                &TopologyOptions::default(),
            )
            .map_err(|e| CliError::in_file(path, format!("robot: {e}")))?,
            None => point_robot(scene.dim()).map_err(|e| CliError::in_file(path, e))?,
        };
        let cover = cover_of(path, &scene, resolution)?;
        Ok(Context {
            path: path.to_path_buf(),
            scene,
            robot,
            cover,
        })
    }

    /// The query named `name`, or the scene's first query.
    pub fn query(&self, name: Option<&str>) -> Result<&Query, CliError> {
        match name {
            Some(n) => self
                .scene
                .queries
                .iter()
                .find(|q| q.name == n)
                .ok_or_else(|| {
                    let names: Vec<&str> =
                        self.scene.queries.iter().map(|q| q.name.as_str()).collect();
                    CliError::in_file(
                        &self.path,
                        format!(
                            "no query named \"{n}\" (the scene has: {})",
                            names.join(", ")
                        ),
                    )
                }),
            None => self
                .scene
                .queries
                .first()
                .ok_or_else(|| CliError::in_file(&self.path, "the scene has no queries")),
        }
    }

    /// Checks that a query's start and goal fit the robot's configuration.
    pub fn check_query(&self, q: &Query) -> Result<(), CliError> {
        let dof = self.robot.dof();
        for (what, c) in [("start", &q.start), ("goal", &q.goal)] {
            if c.len() != dof {
                return Err(CliError::in_file(
                    &self.path,
                    format!(
                        "query \"{}\": {what} has {} numbers, the robot's configuration has {dof}",
                        q.name,
                        c.len()
                    ),
                ));
            }
        }
        Ok(())
    }
}
