//! URDF robots: the kinematic tree (via `urdf-rs`), forward kinematics frames, key points and
//! collision shapes.
//!
//! * Configuration: the revolute, continuous and prismatic joints that are not `<mimic>`, in
//!   URDF order; a mimic joint follows its master (`multiplier * q + offset`).
//! * Key points: the root link's origin; every joint origin, except that a revolute or fixed
//!   joint at zero offset shares its parent's point (it never moves relative to it; its name
//!   becomes an alias); and the far end of every link without children, taken from its collision
//!   primitives. Frames with no body (fixed-joint links without collision geometry and without
//!   such descendants: sensor frames, tool frames) get no key points. A side branch at a junction
//!   that reaches no farther than `min_branch` from it (fingers, small mounts) is folded into the
//!   junction: its shapes still collide, it has no key points.
//! * Collision: `<collision>` boxes, cylinders, capsules, spheres, and meshes (`.stl`, `.obj`)
//!   as their convex hull. A mesh that cannot be loaded (every `package://` mesh here) is replaced
//!   by capsules of `fallback_radius` from the link origin to its child joints and end point, with
//!   a warning naming the link.

mod prepass;

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::SharedShape;

use crate::body::{Body, BodyShape, Shapes3, to_pose};
use crate::error::{Result, RobotError, RobotErrorKind};
use crate::kinematics::{Frame, Kinematics, Motion};
use crate::robot::{Anchor, RawBond, RawKeyPoint, RawRobot, Robot, RobotModel, TopologyOptions};
use crate::topology::{BondKind, KeyPointKind};

/// Reads a URDF file. Meshes are resolved relative to the file's directory.
///
/// # Errors
/// An unreadable file, malformed XML, an invalid kinematic tree (missing link, cycle, unknown
/// joint type, non-finite numbers ...), each reported with the file and the joint or link.
pub fn urdf_from_file(
    path: &Path,
    base_pose: Option<[f64; 7]>,
    options: &TopologyOptions,
) -> Result<Robot> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| RobotError::bare(RobotErrorKind::Io(e.to_string())).in_file(path))?;
    let dir = path.parent().map(Path::to_path_buf);
    urdf_from_str(&text, dir.as_deref(), base_pose, options)
        .map(|mut r| {
            if let RobotModel::Urdf { file, .. } = &mut r.model {
                *file = Some(path.to_path_buf());
            }
            r
        })
        .map_err(|e| e.in_file(path))
}

/// Builds a robot from URDF text; `mesh_dir` is where relative mesh paths are resolved.
///
/// # Errors
/// As [`urdf_from_file`], without the file name.
pub fn urdf_from_str(
    text: &str,
    mesh_dir: Option<&Path>,
    base_pose: Option<[f64; 7]>,
    options: &TopologyOptions,
) -> Result<Robot> {
    options.validate()?;
    let pre = prepass::prepass(text)?;
    let urdf = urdf_rs::read_from_string(&pre.text)
        .map_err(|e| RobotError::bare(RobotErrorKind::Syntax(format!("invalid URDF: {e}"))))?;
    let base = base_isometry(base_pose)?;
    let mut raw = build(&urdf, mesh_dir, base, options)?;
    let mut warnings = pre.warnings;
    warnings.append(&mut raw.warnings);
    raw.warnings = warnings;
    Ok(raw.finish(options))
}

/// `[x, y, z, qw, qx, qy, qz]` → isometry (the quaternion is normalised).
pub(crate) fn base_isometry(pose: Option<[f64; 7]>) -> Result<Isometry3<f64>> {
    let Some(p) = pose else {
        return Ok(Isometry3::identity());
    };
    if p.iter().any(|v| !v.is_finite()) {
        return Err(RobotError::new(
            "robot.base_pose",
            RobotErrorKind::NotFinite("a value".into()),
        ));
    }
    let q = Quaternion::new(p[3], p[4], p[5], p[6]);
    if q.norm() < 1e-12 {
        return Err(RobotError::invalid(
            "robot.base_pose",
            "the quaternion [qw, qx, qy, qz] has zero length",
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}

fn finite3(v: &[f64; 3], object: &str, what: &str) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(RobotError::new(
            object,
            RobotErrorKind::NotFinite(what.into()),
        ))
    }
}

fn pose_iso(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = *p.xyz;
    let [r, pi, ya] = *p.rpy;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

fn is_movable(t: &urdf_rs::JointType) -> bool {
    matches!(
        t,
        urdf_rs::JointType::Revolute
            | urdf_rs::JointType::Continuous
            | urdf_rs::JointType::Prismatic
    )
}

/// The checked tree: parent joint of each link, children (joint indices) in URDF order.
struct Tree {
    parent_joint: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    root: usize,
    /// Links in depth-first order from the root.
    order: Vec<usize>,
    child_of: Vec<usize>,
    parent_of: Vec<usize>,
}

fn check_tree(urdf: &urdf_rs::Robot) -> Result<Tree> {
    let links = &urdf.links;
    if links.is_empty() {
        return Err(RobotError::invalid("robot", "has no links"));
    }
    let mut names = std::collections::BTreeMap::new();
    for (i, l) in links.iter().enumerate() {
        if names.insert(l.name.as_str(), i).is_some() {
            return Err(RobotError::new(
                format!("link '{}'", l.name),
                RobotErrorKind::DuplicateName,
            ));
        }
    }
    let mut jnames = std::collections::BTreeSet::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut children = vec![Vec::new(); links.len()];
    let mut child_of = Vec::with_capacity(urdf.joints.len());
    let mut parent_of = Vec::with_capacity(urdf.joints.len());
    for (j, joint) in urdf.joints.iter().enumerate() {
        let object = format!("joint '{}'", joint.name);
        if !jnames.insert(joint.name.as_str()) {
            return Err(RobotError::new(object, RobotErrorKind::DuplicateName));
        }
        let p = *names.get(joint.parent.link.as_str()).ok_or_else(|| {
            RobotError::new(
                object.clone(),
                RobotErrorKind::MissingLink {
                    role: "parent",
                    link: joint.parent.link.clone(),
                },
            )
        })?;
        let c = *names.get(joint.child.link.as_str()).ok_or_else(|| {
            RobotError::new(
                object.clone(),
                RobotErrorKind::MissingLink {
                    role: "child",
                    link: joint.child.link.clone(),
                },
            )
        })?;
        if p == c {
            return Err(RobotError::new(
                object,
                RobotErrorKind::Cycle(joint.child.link.clone()),
            ));
        }
        if let Some(other) = parent_joint[c] {
            return Err(RobotError::new(
                format!("link '{}'", links[c].name),
                RobotErrorKind::TwoParents(urdf.joints[other].name.clone(), joint.name.clone()),
            ));
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        child_of.push(c);
        parent_of.push(p);
        finite3(&joint.origin.xyz, &object, "origin xyz")?;
        finite3(&joint.origin.rpy, &object, "origin rpy")?;
        finite3(&joint.axis.xyz, &object, "axis")?;
        match joint.joint_type {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => {
                let (lo, hi) = (joint.limit.lower, joint.limit.upper);
                if lo.is_nan() || hi.is_nan() {
                    return Err(RobotError::new(
                        object,
                        RobotErrorKind::NotFinite("limit".into()),
                    ));
                }
                if lo > hi {
                    return Err(RobotError::invalid(
                        object,
                        format!("limit lower {lo} is above upper {hi}"),
                    ));
                }
            }
            urdf_rs::JointType::Continuous | urdf_rs::JointType::Fixed => {}
            ref other => {
                return Err(RobotError::new(
                    object,
                    RobotErrorKind::UnsupportedJointType(format!("{other:?}").to_lowercase()),
                ));
            }
        }
        if is_movable(&joint.joint_type) {
            let a = Vector3::from(*joint.axis.xyz);
            if a.norm() < 1e-12 {
                return Err(RobotError::new(object, RobotErrorKind::ZeroAxis));
            }
        }
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    if roots.is_empty() {
        return Err(RobotError::new(
            "robot",
            RobotErrorKind::Cycle(links[0].name.clone()),
        ));
    }
    // A cycle elsewhere leaves its links unreachable; several roots mean several trees.
    let root = roots[0];
    let mut order = Vec::with_capacity(links.len());
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        order.push(l);
        for &j in children[l].iter().rev() {
            stack.push(child_of[j]);
        }
    }
    if order.len() < links.len() {
        let mut reached = vec![false; links.len()];
        order.iter().for_each(|&l| reached[l] = true);
        if roots.len() > 1 {
            let names: Vec<String> = roots
                .iter()
                .map(|&r| format!("'{}'", links[r].name))
                .collect();
            return Err(RobotError::new(
                "robot",
                RobotErrorKind::SeveralRoots(names.join(", ")),
            ));
        }
        let stuck = (0..links.len()).find(|&l| !reached[l]).unwrap_or(0);
        return Err(RobotError::new(
            "robot",
            RobotErrorKind::Cycle(links[stuck].name.clone()),
        ));
    }
    Ok(Tree {
        parent_joint,
        children,
        root,
        order,
        child_of,
        parent_of,
    })
}

/// A collision primitive read from the URDF, in link coordinates.
struct Primitive {
    local: Isometry3<f64>,
    shape: SharedShape,
    /// Points that mark how far the shape reaches (for the link's end point).
    marks: Vec<Point3<f64>>,
}

/// Reads a link's collision elements. Returns primitives and the first mesh that failed (with
/// the reason), if any.
fn link_primitives(
    link: &urdf_rs::Link,
    mesh_dir: Option<&Path>,
) -> Result<(Vec<Primitive>, Option<String>)> {
    let object = format!("link '{}'", link.name);
    let mut prims = Vec::new();
    let mut failed = None;
    for c in &link.collision {
        finite3(&c.origin.xyz, &object, "collision origin xyz")?;
        finite3(&c.origin.rpy, &object, "collision origin rpy")?;
        let o = pose_iso(&c.origin);
        let nonneg = |v: f64, what: &str| -> Result<f64> {
            if v.is_finite() && v >= 0.0 {
                Ok(v)
            } else {
                Err(RobotError::invalid(
                    object.clone(),
                    format!("collision {what} must be a non-negative number, got {v}"),
                ))
            }
        };
        match &c.geometry {
            urdf_rs::Geometry::Box { size } => {
                let [x, y, z] = **size;
                let (x, y, z) = (
                    nonneg(x, "box size")?,
                    nonneg(y, "box size")?,
                    nonneg(z, "box size")?,
                );
                // Marks: the centre and both ends of the longest axis (a box-shaped link).
                let mut axis = Vector3::zeros();
                let longest = x.max(y).max(z);
                let k = if longest == x {
                    0
                } else if longest == y {
                    1
                } else {
                    2
                };
                axis[k] = longest / 2.0;
                prims.push(Primitive {
                    local: o,
                    shape: SharedShape::cuboid(x / 2.0, y / 2.0, z / 2.0),
                    marks: vec![
                        o * Point3::origin(),
                        o * Point3::from(axis),
                        o * Point3::from(-axis),
                    ],
                });
            }
            urdf_rs::Geometry::Cylinder { radius, length } => {
                let (r, l) = (
                    nonneg(*radius, "cylinder radius")?,
                    nonneg(*length, "cylinder length")?,
                );
                // parry's cylinder runs along y, URDF's along z.
                let to_z = UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    std::f64::consts::FRAC_PI_2,
                );
                prims.push(Primitive {
                    local: o * Isometry3::from_parts(Translation3::identity(), to_z),
                    shape: SharedShape::cylinder(l / 2.0, r),
                    marks: vec![
                        o * Point3::new(0.0, 0.0, l / 2.0),
                        o * Point3::new(0.0, 0.0, -l / 2.0),
                    ],
                });
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                let (r, l) = (
                    nonneg(*radius, "capsule radius")?,
                    nonneg(*length, "capsule length")?,
                );
                prims.push(Primitive {
                    local: o,
                    shape: SharedShape::capsule_z(l / 2.0, r),
                    marks: vec![
                        o * Point3::new(0.0, 0.0, l / 2.0),
                        o * Point3::new(0.0, 0.0, -l / 2.0),
                    ],
                });
            }
            urdf_rs::Geometry::Sphere { radius } => {
                let r = nonneg(*radius, "sphere radius")?;
                prims.push(Primitive {
                    local: o,
                    shape: SharedShape::ball(r),
                    marks: vec![o * Point3::origin()],
                });
            }
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let scale = scale.map(|s| *s).unwrap_or([1.0, 1.0, 1.0]);
                match load_mesh_hull(filename, mesh_dir, scale) {
                    Ok((shape, centre)) => prims.push(Primitive {
                        local: o,
                        shape,
                        marks: vec![o * centre],
                    }),
                    Err(why) => {
                        if failed.is_none() {
                            failed = Some(format!("collision mesh '{filename}' {why}"));
                        }
                    }
                }
            }
        }
    }
    Ok((prims, failed))
}

/// Loads an `.stl` or `.obj` mesh as its (scaled) convex hull; returns the hull and the centre of
/// its bounding box. The error says why not (missing file, unsupported format, ...).
fn load_mesh_hull(
    filename: &str,
    dir: Option<&Path>,
    scale: [f64; 3],
) -> std::result::Result<(SharedShape, Point3<f64>), String> {
    if filename.starts_with("package://") {
        return Err("is not found (package:// paths are not resolved)".into());
    }
    let raw = filename.strip_prefix("file://").unwrap_or(filename);
    let mut path = PathBuf::from(raw);
    if path.is_relative()
        && let Some(d) = dir
    {
        path = d.join(path);
    }
    if !path.is_file() {
        return Err("is not found".into());
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let points: Vec<[f64; 3]> = match ext.as_str() {
        "stl" => {
            let mut f = std::fs::File::open(&path).map_err(|e| format!("cannot be read: {e}"))?;
            let mesh = stl_io::read_stl(&mut f).map_err(|e| format!("is not valid STL: {e}"))?;
            mesh.vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
                .collect()
        }
        "obj" => {
            let (models, _) = tobj::load_obj(&path, &tobj::LoadOptions::default())
                .map_err(|e| format!("is not valid OBJ: {e}"))?;
            models
                .iter()
                .flat_map(|m| m.mesh.positions.chunks_exact(3))
                .map(|c| [c[0], c[1], c[2]])
                .collect()
        }
        _ => {
            return Err(format!(
                "has an unsupported format '{ext}' (use .stl or .obj)"
            ));
        }
    };
    let pts: Vec<PVec> = points
        .iter()
        .map(|p| PVec::new(p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]))
        .collect();
    if pts.iter().any(|p| !p.is_finite()) {
        return Err("has non-finite vertices".into());
    }
    let shape = SharedShape::convex_hull(&pts)
        .ok_or_else(|| "is degenerate (flat or empty)".to_string())?;
    let aabb = shape.compute_local_aabb();
    let c = aabb.center();
    Ok((shape, Point3::new(c.x, c.y, c.z)))
}

fn build(
    urdf: &urdf_rs::Robot,
    mesh_dir: Option<&Path>,
    base: Isometry3<f64>,
    options: &TopologyOptions,
) -> Result<RawRobot> {
    let tree = check_tree(urdf)?;
    let n_links = urdf.links.len();
    let joints = &urdf.joints;

    // Configuration variables: movable, non-mimic joints in URDF order.
    let mut var_of_joint: Vec<Option<usize>> = vec![None; joints.len()];
    let mut var_names = Vec::new();
    let mut limits = Vec::new();
    for (j, joint) in joints.iter().enumerate() {
        if is_movable(&joint.joint_type) && joint.mimic.is_none() {
            var_of_joint[j] = Some(var_names.len());
            var_names.push(joint.name.clone());
            limits.push(match joint.joint_type {
                urdf_rs::JointType::Continuous => [f64::NEG_INFINITY, f64::INFINITY],
                _ => [joint.limit.lower, joint.limit.upper],
            });
        }
    }
    // Mimic joints: (var, multiplier, offset), following chains of mimics.
    let joint_index = |name: &str| joints.iter().position(|j| j.name == name);
    let mut drive: Vec<Option<(usize, f64, f64)>> = vec![None; joints.len()];
    for (j, joint) in joints.iter().enumerate() {
        if !is_movable(&joint.joint_type) {
            continue;
        }
        let (mut m, mut c) = (1.0, 0.0);
        let mut cur = j;
        let mut steps = 0;
        loop {
            if let Some(v) = var_of_joint[cur] {
                drive[j] = Some((v, m, c));
                break;
            }
            let object = format!("joint '{}'", joints[cur].name);
            let Some(mimic) = &joints[cur].mimic else {
                break;
            };
            let mult = mimic.multiplier.unwrap_or(1.0);
            let off = mimic.offset.unwrap_or(0.0);
            if !mult.is_finite() || !off.is_finite() {
                return Err(RobotError::new(
                    object,
                    RobotErrorKind::NotFinite("mimic multiplier or offset".into()),
                ));
            }
            let Some(master) = joint_index(&mimic.joint) else {
                return Err(RobotError::invalid(
                    object,
                    format!("mimics joint '{}', which is not defined", mimic.joint),
                ));
            };
            if !is_movable(&joints[master].joint_type) {
                return Err(RobotError::invalid(
                    object,
                    format!("mimics joint '{}', which does not move", mimic.joint),
                ));
            }
            // value = mult * master + off, master = m' * q + c'.
            c += m * off;
            m *= mult;
            cur = master;
            steps += 1;
            if steps > joints.len() {
                return Err(RobotError::invalid(object, "mimic joints form a cycle"));
            }
        }
    }

    // Frames: each link's (frame, pose in frame).
    let mut frames: Vec<Frame> = Vec::new();
    let mut link_frame = vec![0usize; n_links];
    let mut link_iso = vec![Isometry3::identity(); n_links];
    for &l in &tree.order {
        let Some(j) = tree.parent_joint[l] else {
            continue;
        };
        let joint = &joints[j];
        let p = tree.parent_of[j];
        let origin = link_iso[p] * pose_iso(&joint.origin);
        match drive[j] {
            Some((var, multiplier, offset)) => {
                let axis = Unit::new_normalize(Vector3::from(*joint.axis.xyz));
                let motion = if joint.joint_type == urdf_rs::JointType::Prismatic {
                    Motion::Prismatic(axis)
                } else {
                    Motion::Revolute(axis)
                };
                frames.push(Frame {
                    parent: link_frame[p],
                    origin,
                    motion,
                    var,
                    multiplier,
                    offset,
                });
                link_frame[l] = frames.len();
                link_iso[l] = Isometry3::identity();
            }
            None => {
                link_frame[l] = link_frame[p];
                link_iso[l] = origin;
            }
        }
    }

    // Collision primitives per link.
    let mut prims = Vec::with_capacity(n_links);
    let mut mesh_failures = vec![None; n_links];
    for (i, link) in urdf.links.iter().enumerate() {
        let (p, failed) = link_primitives(link, mesh_dir)?;
        prims.push(p);
        mesh_failures[i] = failed;
    }
    let has_geometry: Vec<bool> = (0..n_links)
        .map(|i| !urdf.links[i].collision.is_empty())
        .collect();

    // Pruning (bottom-up over reversed DFS order).
    let mut kept = vec![false; n_links];
    for &l in tree.order.iter().rev() {
        let movable = tree.parent_joint[l].is_some_and(|j| is_movable(&joints[j].joint_type));
        kept[l] = l == tree.root
            || has_geometry[l]
            || movable
            || tree.children[l].iter().any(|&j| kept[tree.child_of[j]]);
    }
    // Far end of each link from its primitives (link coordinates).
    let end_point: Vec<Option<Point3<f64>>> = prims
        .iter()
        .map(|ps| {
            ps.iter()
                .flat_map(|p| p.marks.iter().copied())
                .max_by(|a, b| a.coords.norm().total_cmp(&b.coords.norm()))
                .filter(|p| p.coords.norm() > 1e-9)
        })
        .collect();
    // Reach of each kept subtree from its parent's origin.
    let mut reach = vec![0.0f64; n_links];
    for &l in tree.order.iter().rev() {
        if !kept[l] {
            continue;
        }
        let sub = tree.children[l]
            .iter()
            .map(|&j| tree.child_of[j])
            .filter(|&c| kept[c])
            .map(|c| reach[c])
            .fold(end_point[l].map_or(0.0, |p| p.coords.norm()), f64::max);
        reach[l] = match tree.parent_joint[l] {
            None => sub,
            Some(j) => {
                let joint = &joints[j];
                let slide = if joint.joint_type == urdf_rs::JointType::Prismatic {
                    joint.limit.lower.abs().max(joint.limit.upper.abs())
                } else {
                    0.0
                };
                Vector3::from(*joint.origin.xyz).norm() + slide + sub
            }
        };
    }
    // Folding small side branches at junctions.
    let mut folded = vec![false; n_links];
    for &l in &tree.order {
        if !kept[l] || folded[l] {
            continue;
        }
        let kids: Vec<usize> = tree.children[l]
            .iter()
            .map(|&j| tree.child_of[j])
            .filter(|&c| kept[c])
            .collect();
        if kids.len() >= 2 {
            for c in kids {
                if reach[c] <= options.min_branch {
                    folded[c] = true;
                }
            }
        }
        if folded[l] {
            continue;
        }
    }
    // Propagate folding down.
    for &l in &tree.order {
        if let Some(j) = tree.parent_joint[l]
            && folded[tree.parent_of[j]]
        {
            folded[l] = true;
        }
    }
    let active = |l: usize| kept[l] && !folded[l];

    // Key points and bonds.
    // World frames at the reference configuration (zero clamped into the limits), used to orient
    // end points along the chain.
    let reference: Vec<f64> = limits
        .iter()
        .map(|&[lo, hi]| 0.0f64.clamp(lo, hi))
        .collect();
    let kin = Kinematics { base, frames };
    let mut ref_world = vec![Isometry3::identity(); kin.frame_count()];
    kin.world_frames(&reference, &mut ref_world);
    let world_of = |frame: usize, offset: &Point3<f64>| ref_world[frame] * offset;
    let mut key_points: Vec<RawKeyPoint> = Vec::new();
    // The key point each key point was reached from (its incoming bond), for end-point direction.
    let mut incoming: Vec<Option<usize>> = Vec::new();
    let mut kp_links: Vec<Vec<usize>> = Vec::new();
    let mut kp_of = vec![usize::MAX; n_links];
    let mut bonds: Vec<(usize, usize, BondKind)> = Vec::new();
    for &l in &tree.order {
        if !active(l) {
            continue;
        }
        match tree.parent_joint[l] {
            None => {
                key_points.push(RawKeyPoint {
                    name: urdf.links[l].name.clone(),
                    kind: KeyPointKind::Root,
                    aliases: Vec::new(),
                    anchor: Anchor::Frame {
                        frame: link_frame[l],
                        offset: Point3::from(link_iso[l].translation.vector),
                    },
                });
                kp_links.push(vec![l]);
                incoming.push(None);
                kp_of[l] = key_points.len() - 1;
            }
            Some(j) => {
                let joint = &joints[j];
                let p = tree.parent_of[j];
                let prismatic = joint.joint_type == urdf_rs::JointType::Prismatic;
                let t = Vector3::from(*joint.origin.xyz);
                if !prismatic && t.norm() <= 1e-12 {
                    let k = kp_of[p];
                    key_points[k].aliases.push(joint.name.clone());
                    kp_links[k].push(l);
                    kp_of[l] = k;
                } else {
                    key_points.push(RawKeyPoint {
                        name: joint.name.clone(),
                        kind: KeyPointKind::Joint,
                        aliases: Vec::new(),
                        anchor: Anchor::Frame {
                            frame: link_frame[l],
                            offset: Point3::from(link_iso[l].translation.vector),
                        },
                    });
                    kp_links.push(vec![l]);
                    incoming.push(Some(kp_of[p]));
                    let k = key_points.len() - 1;
                    kp_of[l] = k;
                    let kind = if prismatic {
                        BondKind::Sliding
                    } else {
                        BondKind::Rigid
                    };
                    bonds.push((kp_of[p], k, kind));
                }
            }
        }
        let is_leaf = !tree.children[l].iter().any(|&j| active(tree.child_of[j]));
        if is_leaf && let Some(far) = end_point[l] {
            // The end is where the link's geometry stops along the chain's last direction (the
            // tip of an arm, the sole of a foot); no end point when nothing reaches beyond the
            // link's origin. A lone root link takes its farthest geometry point.
            let k = kp_of[l];
            let pos = |i: usize| match key_points[i].anchor {
                Anchor::Frame { frame, offset } => Some(world_of(frame, &offset)),
                Anchor::Between { .. } => None,
            };
            let direction = incoming[k]
                .and_then(|prev| Some(pos(k)? - pos(prev)?))
                .filter(|d| d.norm() > 1e-9);
            let end = match direction {
                None => Some(far),
                Some(d_world) => {
                    let link_pose = ref_world[link_frame[l]] * link_iso[l];
                    let d = link_pose.rotation.inverse() * d_world.normalize();
                    let marks = || prims[l].iter().flat_map(|p| p.marks.iter());
                    let reach = marks()
                        .map(|m| m.coords.dot(&d))
                        .fold(f64::NEG_INFINITY, f64::max);
                    if reach > 1e-9 {
                        Some(Point3::from(d * reach))
                    } else {
                        // The link turns away from the chain: its farthest point that does not
                        // lie behind it.
                        marks()
                            .filter(|m| m.coords.dot(&d) >= -1e-9 && m.coords.norm() > 1e-9)
                            .max_by(|a, b| a.coords.norm().total_cmp(&b.coords.norm()))
                            .copied()
                    }
                }
            };
            if let Some(e) = end {
                key_points.push(RawKeyPoint {
                    name: format!("{}:end", urdf.links[l].name),
                    kind: KeyPointKind::LinkEnd,
                    aliases: Vec::new(),
                    anchor: Anchor::Frame {
                        frame: link_frame[l],
                        offset: link_iso[l] * e,
                    },
                });
                kp_links.push(vec![l]);
                incoming.push(Some(k));
                bonds.push((k, key_points.len() - 1, BondKind::Rigid));
            }
        }
    }
    // Folded links' shapes belong to the key point they were folded into.
    for &l in &tree.order {
        if folded[l]
            && let Some(j) = tree.parent_joint[l]
        {
            let p = tree.parent_of[j];
            let k = kp_of[p];
            if k != usize::MAX {
                kp_of[l] = k;
                kp_links[k].push(l);
            }
        }
    }
    let raw_bonds: Vec<RawBond> = bonds
        .into_iter()
        .map(|(a, b, kind)| {
            let mut groups: Vec<usize> = kp_links[a].iter().chain(&kp_links[b]).copied().collect();
            groups.sort_unstable();
            groups.dedup();
            RawBond { a, b, kind, groups }
        })
        .collect();

    // Collision shapes, with fallbacks for meshes that could not be loaded.
    let mut warnings = Vec::new();
    let mut shapes = Shapes3 {
        group_names: urdf.links.iter().map(|l| l.name.clone()).collect(),
        group_shapes: vec![Vec::new(); n_links],
        ..Shapes3::default()
    };
    for l in 0..n_links {
        let frame = link_frame[l];
        for p in &prims[l] {
            shapes.group_shapes[l].push(shapes.shapes.len());
            shapes.shapes.push(BodyShape::new(
                l,
                frame,
                link_iso[l] * p.local,
                p.shape.clone(),
            ));
        }
        if let Some(why) = &mesh_failures[l] {
            let mut ends: Vec<Point3<f64>> = tree.children[l]
                .iter()
                .map(|&j| Point3::from(Vector3::from(*joints[j].origin.xyz)))
                .filter(|p| p.coords.norm() > 1e-9)
                .collect();
            if let Some(e) = end_point[l] {
                ends.push(e);
            }
            let r = options.fallback_radius;
            let fallback: Vec<SharedShape> = if ends.is_empty() {
                vec![SharedShape::ball(r)]
            } else {
                ends.iter()
                    .map(|e| SharedShape::capsule(PVec::ZERO, PVec::new(e.x, e.y, e.z), r))
                    .collect()
            };
            warnings.push(format!(
                "link '{}': {why}; using a capsule of radius {r} around the link's key points",
                urdf.links[l].name
            ));
            for s in fallback {
                shapes.group_shapes[l].push(shapes.shapes.len());
                shapes.shapes.push(BodyShape::new(l, frame, link_iso[l], s));
            }
        }
    }

    // Self-collision pairs: links on different frames, not joined by a joint, not touching at
    // the reference configuration.
    let world = &ref_world;
    let poses: Vec<_> = shapes
        .shapes
        .iter()
        .map(|s| to_pose(&(world[s.frame] * s.local)))
        .collect();
    let with_shapes: Vec<usize> = (0..n_links)
        .filter(|&l| !shapes.group_shapes[l].is_empty())
        .collect();
    let adjacent = |a: usize, b: usize| {
        let parent = |x: usize| tree.parent_joint[x].map(|j| tree.parent_of[j]);
        parent(a) == Some(b) || parent(b) == Some(a)
    };
    for (ia, &a) in with_shapes.iter().enumerate() {
        for &b in &with_shapes[ia + 1..] {
            if link_frame[a] == link_frame[b] || adjacent(a, b) {
                continue;
            }
            let touching = shapes.group_shapes[a].iter().any(|&i| {
                shapes.group_shapes[b].iter().any(|&j| {
                    parry3d_f64::query::intersection_test(
                        &poses[i],
                        shapes.shapes[i].shape.as_ref(),
                        &poses[j],
                        shapes.shapes[j].shape.as_ref(),
                    )
                    .map_or(true, |r| r.intersecting)
                })
            });
            if !touching {
                shapes.self_pairs.push((a, b));
            }
        }
    }

    let root = kp_of[tree.root];
    Ok(RawRobot {
        model: RobotModel::Urdf {
            file: None,
            name: urdf.name.clone(),
        },
        dim: 3,
        kin,
        var_names,
        limits,
        key_points,
        bonds: raw_bonds,
        root,
        body: Body::Shapes3(shapes),
        warnings,
        uniform_radius: None,
    })
}
