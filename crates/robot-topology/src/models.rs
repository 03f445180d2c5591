//! The simple robot models of the scene format: point, disc, planar chain.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::body::Body;
use crate::error::{Result, RobotError};
use crate::kinematics::{Frame, Kinematics, Motion};
use crate::robot::{Anchor, RawBond, RawKeyPoint, RawRobot, Robot, RobotModel, TopologyOptions};
use crate::topology::{BondKind, KeyPointKind};

/// How a planar chain's base is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanarBase {
    /// The base moves: configuration `[x, y, theta, q1 .. q(n-1)]`.
    Free,
    /// The base is fixed at `[x, y, theta0]`: configuration `[q1 .. qn]`.
    Fixed([f64; 3]),
}

fn check_dim(dim: usize, object: &str) -> Result<()> {
    if dim == 2 || dim == 3 {
        Ok(())
    } else {
        Err(RobotError::invalid(
            object,
            format!("workspace dimension must be 2 or 3, got {dim}"),
        ))
    }
}

fn translation_frames(dim: usize) -> (Vec<Frame>, Vec<String>) {
    let axes = [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()];
    let names = ["x", "y", "z"];
    let frames = (0..dim)
        .map(|i| Frame {
            parent: i,
            origin: Isometry3::identity(),
            motion: Motion::Prismatic(axes[i]),
            var: i,
            multiplier: 1.0,
            offset: 0.0,
        })
        .collect();
    (frames, names[..dim].iter().map(|s| s.to_string()).collect())
}

fn single_point(dim: usize, model: RobotModel, body: Body, radius: f64) -> RawRobot {
    let (frames, var_names) = translation_frames(dim);
    let last = frames.len();
    RawRobot {
        model,
        dim,
        kin: Kinematics {
            base: Isometry3::identity(),
            frames,
        },
        limits: vec![[f64::NEG_INFINITY, f64::INFINITY]; dim],
        var_names,
        key_points: vec![RawKeyPoint {
            name: "center".into(),
            kind: KeyPointKind::Root,
            aliases: Vec::new(),
            anchor: Anchor::Frame {
                frame: last,
                offset: Point3::origin(),
            },
        }],
        bonds: Vec::new(),
        root: 0,
        body,
        warnings: Vec::new(),
        uniform_radius: Some(radius),
    }
}

/// A point robot in `dim` dimensions: configuration = position; one key point, no bonds.
///
/// # Errors
/// `dim` other than 2 or 3.
pub fn point_robot(dim: usize) -> Result<Robot> {
    check_dim(dim, "robot")?;
    Ok(single_point(dim, RobotModel::Point, Body::Point, 0.0).finish(&TopologyOptions::default()))
}

/// A disc (2D) or ball (3D) robot of `radius`: configuration = position; one key point.
///
/// # Errors
/// `dim` other than 2 or 3, or a radius that is not positive and finite.
pub fn disc_robot(dim: usize, radius: f64) -> Result<Robot> {
    check_dim(dim, "robot")?;
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(RobotError::invalid(
            "robot.radius",
            format!("must be a positive number, got {radius}"),
        ));
    }
    Ok(single_point(
        dim,
        RobotModel::Disc { radius },
        Body::Ball { radius },
        radius,
    )
    .finish(&TopologyOptions::default()))
}

/// A planar chain of capsule links (2D). Key points: `base`, `joint1` .. `joint(n-1)`, `tip`,
/// plus extra points on links longer than `options.spacing`.
///
/// `joint_limits` covers the relative joints (n-1 for a free base, n for a fixed one); `None`
/// means no limits.
///
/// # Errors
/// Empty or non-positive link lengths, a negative radius, limits of the wrong count or with
/// `lower > upper`, a non-finite base pose.
pub fn planar_chain(
    base: PlanarBase,
    link_lengths: &[f64],
    link_radius: f64,
    joint_limits: Option<&[[f64; 2]]>,
    options: &TopologyOptions,
) -> Result<Robot> {
    options.validate()?;
    let n = link_lengths.len();
    if n == 0 {
        return Err(RobotError::invalid(
            "robot.link_lengths",
            "needs at least one link",
        ));
    }
    for (i, &l) in link_lengths.iter().enumerate() {
        if !(l > 0.0 && l.is_finite()) {
            return Err(RobotError::invalid(
                format!("robot.link_lengths[{i}]"),
                format!("must be a positive number, got {l}"),
            ));
        }
    }
    if !(link_radius >= 0.0 && link_radius.is_finite()) {
        return Err(RobotError::invalid(
            "robot.link_radius",
            format!("must be a non-negative number, got {link_radius}"),
        ));
    }
    let free = matches!(base, PlanarBase::Free);
    let relative = if free { n - 1 } else { n };
    let mut limits: Vec<[f64; 2]> = Vec::new();
    let mut var_names: Vec<String> = Vec::new();
    let z = Vector3::z_axis();
    let mut frames: Vec<Frame> = Vec::new();
    let base_iso;
    if let PlanarBase::Fixed([x, y, th]) = base {
        if ![x, y, th].iter().all(|v| v.is_finite()) {
            return Err(RobotError::invalid(
                "robot.base_pose",
                "values must be finite numbers",
            ));
        }
        base_iso = Isometry3::from_parts(
            Translation3::new(x, y, 0.0),
            UnitQuaternion::from_axis_angle(&z, th),
        );
        frames.push(Frame {
            parent: 0,
            origin: Isometry3::identity(),
            motion: Motion::Revolute(z),
            var: 0,
            multiplier: 1.0,
            offset: 0.0,
        });
        var_names.push("q1".into());
    } else {
        let (f, names) = translation_frames(2);
        frames = f;
        var_names = names;
        limits = vec![[f64::NEG_INFINITY, f64::INFINITY]; 3];
        var_names.push("theta".into());
        frames.push(Frame {
            parent: 2,
            origin: Isometry3::identity(),
            motion: Motion::Revolute(z),
            var: 2,
            multiplier: 1.0,
            offset: 0.0,
        });
        base_iso = Isometry3::identity();
    }
    // Frame of link 1 is the last one pushed; each further link adds a revolute frame.
    let mut link_frame = vec![frames.len()];
    for i in 1..n {
        let parent = link_frame[i - 1];
        frames.push(Frame {
            parent,
            origin: Isometry3::translation(link_lengths[i - 1], 0.0, 0.0),
            motion: Motion::Revolute(z),
            var: if free { 2 + i } else { i },
            multiplier: 1.0,
            offset: 0.0,
        });
        var_names.push(format!("q{}", if free { i } else { i + 1 }));
        link_frame.push(frames.len());
    }
    // Relative-joint limits.
    let rel_limits: Vec<[f64; 2]> = match joint_limits {
        None => vec![[f64::NEG_INFINITY, f64::INFINITY]; relative],
        Some(l) => {
            if l.len() != relative {
                return Err(RobotError::invalid(
                    "robot.joint_limits",
                    format!(
                        "has {} entries but the chain has {relative} relative joints",
                        l.len()
                    ),
                ));
            }
            for (i, &[lo, hi]) in l.iter().enumerate() {
                if lo.is_nan() || hi.is_nan() || lo > hi {
                    return Err(RobotError::invalid(
                        format!("robot.joint_limits[{i}]"),
                        format!("needs lower <= upper, got [{lo}, {hi}]"),
                    ));
                }
            }
            l.to_vec()
        }
    };
    if free {
        limits.extend(rel_limits);
    } else {
        limits = rel_limits;
    }

    let mut key_points = vec![RawKeyPoint {
        name: "base".into(),
        kind: KeyPointKind::Root,
        aliases: Vec::new(),
        anchor: Anchor::Frame {
            frame: link_frame[0],
            offset: Point3::origin(),
        },
    }];
    let mut bonds = Vec::new();
    let mut segments = Vec::new();
    for i in 0..n {
        let (name, kind) = if i + 1 < n {
            (format!("joint{}", i + 1), KeyPointKind::Joint)
        } else {
            ("tip".to_string(), KeyPointKind::LinkEnd)
        };
        key_points.push(RawKeyPoint {
            name,
            kind,
            aliases: Vec::new(),
            anchor: Anchor::Frame {
                frame: link_frame[i],
                offset: Point3::new(link_lengths[i], 0.0, 0.0),
            },
        });
        bonds.push(RawBond {
            a: i,
            b: i + 1,
            kind: BondKind::Rigid,
            groups: Vec::new(),
        });
        segments.push([i, i + 1]);
    }
    let self_pairs = (0..n)
        .flat_map(|i| (i + 2..n).map(move |j| (i, j)))
        .collect();
    let raw = RawRobot {
        model: RobotModel::PlanarChain {
            free_base: free,
            link_lengths: link_lengths.to_vec(),
            link_radius,
        },
        dim: 2,
        kin: Kinematics {
            base: base_iso,
            frames,
        },
        var_names,
        limits,
        key_points,
        bonds,
        root: 0,
        body: Body::Capsules2 {
            segments,
            radius: link_radius,
            self_pairs,
        },
        warnings: Vec::new(),
        uniform_radius: Some(link_radius),
    };
    Ok(raw.finish(options))
}
