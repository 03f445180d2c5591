//! Reading robots from the scene format: the `"robot"` object of a scene, a `*.robot.json` file,
//! a `.urdf` file (see `SCENE_FORMAT.md`, section "Robots"). Unknown fields are errors.

use std::path::Path;

use serde::Deserialize;

use crate::error::{Result, RobotError, RobotErrorKind};
use crate::models::{PlanarBase, disc_robot, planar_chain, point_robot};
use crate::robot::{Robot, TopologyOptions};
use crate::urdf::urdf_from_file;

#[derive(Debug, Deserialize)]
#[serde(rename_all = "lowercase")]
enum BaseSpec {
    Free,
    Fixed,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RobotSpec {
    Point {},
    Disc {
        radius: f64,
    },
    PlanarChain {
        #[serde(default = "default_base")]
        base: BaseSpec,
        link_lengths: Vec<f64>,
        #[serde(default)]
        link_radius: f64,
        #[serde(default)]
        joint_limits: Option<Vec<[f64; 2]>>,
        #[serde(default)]
        base_pose: Option<[f64; 3]>,
    },
    Urdf {
        file: String,
        #[serde(default)]
        base_pose: Option<[f64; 7]>,
    },
}

fn default_base() -> BaseSpec {
    BaseSpec::Free
}

fn json_error(e: serde_json::Error) -> RobotErrorKind {
    RobotErrorKind::Syntax(e.to_string())
}

/// Builds the robot described by a scene's `"robot"` object. `dim` is the scene's workspace
/// dimension; a URDF `file` is resolved relative to `base_dir`.
///
/// # Errors
/// Unknown kind or fields, missing fields, invalid values, a robot that does not fit `dim`
/// (planar chains need 2, URDF robots 3), or any URDF error (naming the URDF file).
pub fn robot_from_value(
    value: &serde_json::Value,
    dim: usize,
    base_dir: Option<&Path>,
    options: &TopologyOptions,
) -> Result<Robot> {
    let spec: RobotSpec =
        RobotSpec::deserialize(value).map_err(|e| RobotError::new("robot", json_error(e)))?;
    match spec {
        RobotSpec::Point {} => point_robot(dim),
        RobotSpec::Disc { radius } => disc_robot(dim, radius),
        RobotSpec::PlanarChain {
            base,
            link_lengths,
            link_radius,
            joint_limits,
            base_pose,
        } => {
            if dim != 2 {
                return Err(RobotError::invalid(
                    "robot",
                    format!("a planar chain needs a 2D workspace, the scene is {dim}D"),
                ));
            }
            let base = match (base, base_pose) {
                (BaseSpec::Free, None) => PlanarBase::Free,
                (BaseSpec::Free, Some(_)) => {
                    return Err(RobotError::invalid(
                        "robot.base_pose",
                        "only applies to \"base\": \"fixed\"",
                    ));
                }
                (BaseSpec::Fixed, pose) => PlanarBase::Fixed(pose.unwrap_or([0.0; 3])),
            };
            planar_chain(
                base,
                &link_lengths,
                link_radius,
                joint_limits.as_deref(),
                options,
            )
        }
        RobotSpec::Urdf { file, base_pose } => {
            if dim != 3 {
                return Err(RobotError::invalid(
                    "robot",
                    format!("a URDF robot needs a 3D workspace, the scene is {dim}D"),
                ));
            }
            let path = match base_dir {
                Some(d) => d.join(&file),
                None => Path::new(&file).to_path_buf(),
            };
            urdf_from_file(&path, base_pose, options)
        }
    }
}

/// Reads a `*.robot.json` file: the same object as a scene's `"robot"`, plus an optional
/// `"dim"` (2 or 3; default 2 for point and disc robots, 2 for planar chains, 3 for URDF) and a
/// free-form `"meta"`.
///
/// # Errors
/// As [`robot_from_value`], plus unreadable files and JSON syntax errors (with line and column).
pub fn robot_from_json_file(path: &Path, options: &TopologyOptions) -> Result<Robot> {
    let text = read(path)?;
    let mut value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| RobotError::bare(json_error(e)).in_file(path))?;
    let Some(obj) = value.as_object_mut() else {
        return Err(RobotError::invalid("robot", "must be a JSON object").in_file(path));
    };
    obj.remove("meta");
    let dim = match obj.remove("dim") {
        None => {
            if obj.get("kind").and_then(|k| k.as_str()) == Some("urdf") {
                3
            } else {
                2
            }
        }
        Some(d) => match d.as_u64() {
            Some(2) => 2,
            Some(3) => 3,
            _ => {
                return Err(
                    RobotError::invalid("robot.dim", format!("must be 2 or 3, got {d}"))
                        .in_file(path),
                );
            }
        },
    };
    robot_from_value(&value, dim, path.parent(), options).map_err(|e| e.in_file(path))
}

/// Reads the robot of a `*.scene.json` file (only `"dim"` and `"robot"` are looked at).
///
/// # Errors
/// As [`robot_from_value`]; a scene without `"robot"` or with a bad `"dim"`.
pub fn robot_from_scene_file(path: &Path, options: &TopologyOptions) -> Result<Robot> {
    let text = read(path)?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| RobotError::bare(json_error(e)).in_file(path))?;
    robot_from_scene_value(&value, path.parent(), options).map_err(|e| e.in_file(path))
}

/// The robot of a parsed scene (`"dim"` and `"robot"` fields).
///
/// # Errors
/// As [`robot_from_value`]; a scene without `"robot"` or with a bad `"dim"`.
pub fn robot_from_scene_value(
    scene: &serde_json::Value,
    base_dir: Option<&Path>,
    options: &TopologyOptions,
) -> Result<Robot> {
    let dim = match scene.get("dim").and_then(|d| d.as_u64()) {
        Some(2) => 2,
        Some(3) => 3,
        _ => {
            return Err(RobotError::invalid("scene.dim", "must be 2 or 3"));
        }
    };
    let robot = scene
        .get("robot")
        .ok_or_else(|| RobotError::invalid("scene", "has no \"robot\" object"))?;
    robot_from_value(robot, dim, base_dir, options)
}

/// Reads a robot from a `.urdf`, a `*.robot.json` or a `*.scene.json` file (by its name; other
/// `.json` files are read as scenes when they have `"format": "finer-scene/1"`, else as robots).
///
/// # Errors
/// Any error of the reader used.
pub fn robot_from_path(path: &Path, options: &TopologyOptions) -> Result<Robot> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if name.ends_with(".urdf") {
        return urdf_from_file(path, None, options);
    }
    if name.ends_with(".robot.json") {
        return robot_from_json_file(path, options);
    }
    if name.ends_with(".scene.json") {
        return robot_from_scene_file(path, options);
    }
    if name.ends_with(".json") {
        let text = read(path)?;
        let value: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| RobotError::bare(json_error(e)).in_file(path))?;
        if value.get("format").and_then(|f| f.as_str()) == Some("finer-scene/1") {
            return robot_from_scene_value(&value, path.parent(), options)
                .map_err(|e| e.in_file(path));
        }
        return robot_from_json_file(path, options);
    }
    Err(RobotError::invalid("file", "is neither .urdf, .robot.json nor .scene.json").in_file(path))
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path)
        .map_err(|e| RobotError::bare(RobotErrorKind::Io(e.to_string())).in_file(path))
}
