//! The [`Robot`]: a kinematic model, its key points and `S_B`, its collision body.

use std::path::PathBuf;

use nalgebra::{Isometry3, Point3};

use crate::body::Body;
use crate::error::{Result, RobotError, RobotErrorKind};
use crate::kinematics::Kinematics;
use crate::topology::{Bond, BondKind, Chain, KeyPoint, KeyPointKind, Topology};

/// At most this many pieces per bond when inserting extra key points.
pub const MAX_PIECES: usize = 10_000;

/// Parameters of the key-point construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopologyOptions {
    /// Longest allowed fixed-distance bond (metres): longer rigid bonds get extra key points
    /// spaced evenly along them (at most [`MAX_PIECES`] pieces per bond). Default 0.25.
    pub spacing: f64,
    /// URDF only: a side branch at a junction whose reach from the junction is at most this
    /// (metres) — gripper fingers, small sensor mounts — is folded into the junction's body: its
    /// collision shapes stay, its key points go. Default 0.2.
    pub min_branch: f64,
    /// URDF only: radius of the capsule used in place of a collision mesh that cannot be loaded.
    /// Default 0.05.
    pub fallback_radius: f64,
}

impl Default for TopologyOptions {
    fn default() -> Self {
        TopologyOptions {
            spacing: 0.25,
            min_branch: 0.2,
            fallback_radius: 0.05,
        }
    }
}

impl TopologyOptions {
    pub(crate) fn validate(&self) -> Result<()> {
        if self.spacing.is_nan() || self.spacing <= 0.0 {
            return Err(RobotError::invalid(
                "options.spacing",
                format!("must be positive, got {}", self.spacing),
            ));
        }
        if !self.min_branch.is_finite() || self.min_branch < 0.0 {
            return Err(RobotError::invalid(
                "options.min_branch",
                format!("must be a non-negative number, got {}", self.min_branch),
            ));
        }
        if !self.fallback_radius.is_finite() || self.fallback_radius < 0.0 {
            return Err(RobotError::invalid(
                "options.fallback_radius",
                format!(
                    "must be a non-negative number, got {}",
                    self.fallback_radius
                ),
            ));
        }
        Ok(())
    }
}

/// Which kind of robot this is (as in the scene format).
#[derive(Debug, Clone, PartialEq)]
pub enum RobotModel {
    /// A point; configuration = position.
    Point,
    /// A disc (2D) or ball (3D); configuration = position.
    Disc {
        /// Radius.
        radius: f64,
    },
    /// A planar chain of capsule links.
    PlanarChain {
        /// `true`: configuration `[x, y, theta, q1 ..]`; `false`: fixed at `base_pose`.
        free_base: bool,
        /// Link lengths, base to tip.
        link_lengths: Vec<f64>,
        /// Capsule radius of every link.
        link_radius: f64,
    },
    /// A URDF robot with a fixed base pose.
    Urdf {
        /// The URDF file, when read from one.
        file: Option<PathBuf>,
        /// The `<robot name>`.
        name: String,
    },
}

/// Where a key point is: fixed in a frame, or at a fixed fraction of a rigid bond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Anchor {
    /// `world(frame) * offset`.
    Frame { frame: usize, offset: Point3<f64> },
    /// `(1 - t) * p[a] + t * p[b]` for two `Frame` key points `a`, `b` on one rigid body.
    Between { a: usize, b: usize, t: f64 },
}

/// A robot: kinematics, key points, `S_B` and its chains, collision body.
#[derive(Debug, Clone)]
pub struct Robot {
    pub(crate) model: RobotModel,
    pub(crate) dim: usize,
    pub(crate) kin: Kinematics,
    pub(crate) var_names: Vec<String>,
    pub(crate) limits: Vec<[f64; 2]>,
    pub(crate) anchors: Vec<Anchor>,
    pub(crate) topology: Topology,
    pub(crate) body: Body,
    pub(crate) warnings: Vec<String>,
    pub(crate) reference: Vec<f64>,
}

/// Key point under construction (before subdivision and radii).
#[derive(Debug, Clone)]
pub(crate) struct RawKeyPoint {
    pub name: String,
    pub kind: KeyPointKind,
    pub aliases: Vec<String>,
    pub anchor: Anchor,
}

/// Bond under construction: `groups` are the collision-shape groups (links) that form the body
/// along it, used for its radius.
#[derive(Debug, Clone)]
pub(crate) struct RawBond {
    pub a: usize,
    pub b: usize,
    pub kind: BondKind,
    pub groups: Vec<usize>,
}

/// Everything a model builder produces; [`RawRobot::finish`] adds extra key points, lengths,
/// radii and chains.
#[derive(Debug, Clone)]
pub(crate) struct RawRobot {
    pub model: RobotModel,
    pub dim: usize,
    pub kin: Kinematics,
    pub var_names: Vec<String>,
    pub limits: Vec<[f64; 2]>,
    pub key_points: Vec<RawKeyPoint>,
    pub bonds: Vec<RawBond>,
    pub root: usize,
    pub body: Body,
    pub warnings: Vec<String>,
    /// Radius to use when the body has a uniform thickness (point, disc, planar chain).
    pub uniform_radius: Option<f64>,
}

impl RawRobot {
    pub(crate) fn finish(self, options: &TopologyOptions) -> Robot {
        let reference: Vec<f64> = self
            .limits
            .iter()
            .map(|&[lo, hi]| 0.0f64.clamp(lo, hi))
            .collect();
        let mut key_points = self.key_points;
        let mut anchors: Vec<Anchor> = key_points.iter().map(|k| k.anchor).collect();
        // Positions of the original key points at the reference configuration.
        let mut ref_pos = vec![[0.0; 3]; anchors.len()];
        self.kin.with_world_frames(&reference, |w| {
            fill_positions(&anchors, w, &mut ref_pos);
        });
        let dist = |p: [f64; 3], q: [f64; 3]| {
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
        };

        // Subdivide rigid bonds longer than the spacing.
        let mut bonds: Vec<RawBond> = Vec::with_capacity(self.bonds.len());
        for b in self.bonds {
            let len = dist(ref_pos[b.a], ref_pos[b.b]);
            let both_framed = matches!(anchors[b.a], Anchor::Frame { .. })
                && matches!(anchors[b.b], Anchor::Frame { .. });
            let pieces = if b.kind == BondKind::Rigid && both_framed && len > options.spacing {
                // Capped so an absurd spacing cannot exhaust memory.
                (len / options.spacing).ceil().min(MAX_PIECES as f64) as usize
            } else {
                1
            };
            if pieces <= 1 {
                bonds.push(b);
                continue;
            }
            let mut prev = b.a;
            for k in 1..pieces {
                let t = k as f64 / pieces as f64;
                let name = format!(
                    "{}~{}#{k}",
                    key_points[b.a].name.clone(),
                    key_points[b.b].name.clone()
                );
                let anchor = Anchor::Between { a: b.a, b: b.b, t };
                key_points.push(RawKeyPoint {
                    name,
                    kind: KeyPointKind::Extra,
                    aliases: Vec::new(),
                    anchor,
                });
                anchors.push(anchor);
                let idx = anchors.len() - 1;
                bonds.push(RawBond {
                    a: prev,
                    b: idx,
                    kind: b.kind,
                    groups: b.groups.clone(),
                });
                prev = idx;
            }
            bonds.push(RawBond {
                a: prev,
                b: b.b,
                kind: b.kind,
                groups: b.groups,
            });
        }

        let mut pos = vec![[0.0; 3]; anchors.len()];
        self.kin.with_world_frames(&reference, |w| {
            fill_positions(&anchors, w, &mut pos);
        });
        let world = {
            let mut w = vec![Isometry3::identity(); self.kin.frame_count()];
            self.kin.world_frames(&reference, &mut w);
            w
        };

        let final_bonds: Vec<Bond> = bonds
            .iter()
            .map(|b| {
                let radius = match self.uniform_radius {
                    Some(r) => r,
                    None => {
                        let (pa, pb) = (pos[b.a], pos[b.b]);
                        (0..=4)
                            .map(|i| {
                                let t = i as f64 / 4.0;
                                let s = [
                                    pa[0] + t * (pb[0] - pa[0]),
                                    pa[1] + t * (pb[1] - pa[1]),
                                    pa[2] + t * (pb[2] - pa[2]),
                                ];
                                self.body.depth(&world, &b.groups, s)
                            })
                            .fold(f64::INFINITY, f64::min)
                    }
                };
                Bond {
                    a: b.a,
                    b: b.b,
                    kind: b.kind,
                    length: dist(pos[b.a], pos[b.b]),
                    radius,
                }
            })
            .collect();

        let final_points: Vec<KeyPoint> = key_points
            .into_iter()
            .enumerate()
            .map(|(i, k)| {
                let radius = match self.uniform_radius {
                    Some(r) => r,
                    None => {
                        let mut groups: Vec<usize> = bonds
                            .iter()
                            .filter(|b| b.a == i || b.b == i)
                            .flat_map(|b| b.groups.iter().copied())
                            .collect();
                        groups.sort_unstable();
                        groups.dedup();
                        self.body.depth(&world, &groups, pos[i])
                    }
                };
                KeyPoint {
                    name: k.name,
                    kind: k.kind,
                    radius,
                    aliases: k.aliases,
                }
            })
            .collect();

        Robot {
            model: self.model,
            dim: self.dim,
            kin: self.kin,
            var_names: self.var_names,
            limits: self.limits,
            anchors,
            topology: Topology::new(final_points, final_bonds, self.root),
            body: self.body,
            warnings: self.warnings,
            reference,
        }
    }
}

/// Writes key-point positions from world frames: framed points first, then points on bonds.
pub(crate) fn fill_positions(anchors: &[Anchor], world: &[Isometry3<f64>], out: &mut [[f64; 3]]) {
    for (slot, anchor) in out.iter_mut().zip(anchors) {
        if let Anchor::Frame { frame, offset } = anchor {
            let p = world[*frame] * offset;
            *slot = [p.x, p.y, p.z];
        }
    }
    for i in 0..anchors.len() {
        if let Anchor::Between { a, b, t } = anchors[i] {
            let (pa, pb) = (out[a], out[b]);
            out[i] = [
                pa[0] + t * (pb[0] - pa[0]),
                pa[1] + t * (pb[1] - pa[1]),
                pa[2] + t * (pb[2] - pa[2]),
            ];
        }
    }
}

impl Robot {
    /// Which kind of robot this is.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// Workspace dimension: 2 (planar robots, positions have z = 0) or 3.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of configuration values.
    pub fn dof(&self) -> usize {
        self.limits.len()
    }

    /// Names of the configuration values (URDF: the movable joints' names in URDF order).
    pub fn joint_names(&self) -> &[String] {
        &self.var_names
    }

    /// `[lower, upper]` of every configuration value (infinite where unlimited).
    pub fn joint_limits(&self) -> &[[f64; 2]] {
        &self.limits
    }

    /// The reference configuration: all zeros, clamped into the joint limits. Bond lengths,
    /// radii and the `finer robot` output are taken here.
    pub fn reference_configuration(&self) -> &[f64] {
        &self.reference
    }

    /// Clamps `q` into the joint limits in place.
    pub fn clamp_to_limits(&self, q: &mut [f64]) {
        for (v, &[lo, hi]) in q.iter_mut().zip(&self.limits) {
            *v = v.clamp(lo, hi);
        }
    }

    /// Whether every value of `q` lies within its joint limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(&self.limits)
                .all(|(v, &[lo, hi])| *v >= lo && *v <= hi)
    }

    /// `S_B`: key points, bonds, chains and root.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The key points.
    pub fn key_points(&self) -> &[KeyPoint] {
        &self.topology.key_points
    }

    /// The bonds.
    pub fn bonds(&self) -> &[Bond] {
        &self.topology.bonds
    }

    /// The maximal chains of `S_B`.
    pub fn chains(&self) -> &[Chain] {
        &self.topology.chains
    }

    /// The root key point (the base).
    pub fn root(&self) -> usize {
        self.topology.root
    }

    /// Index of a key point by name (or alias).
    pub fn key_point(&self, name: &str) -> Result<usize> {
        self.topology.find(name).ok_or_else(|| {
            RobotError::new(
                format!("key point '{name}'"),
                RobotErrorKind::UnknownKeyPoint,
            )
        })
    }

    /// The link pairs checked for self-collision (URDF: by link name; planar chain: `link{i}`).
    pub fn self_collision_pairs(&self) -> Vec<(String, String)> {
        match &self.body {
            Body::Shapes3(sh) => sh
                .self_pairs
                .iter()
                .map(|&(a, b)| (sh.group_names[a].clone(), sh.group_names[b].clone()))
                .collect(),
            Body::Capsules2 { self_pairs, .. } => self_pairs
                .iter()
                .map(|&(a, b)| (format!("link{}", a + 1), format!("link{}", b + 1)))
                .collect(),
            Body::Point | Body::Ball { .. } => Vec::new(),
        }
    }

    /// Warnings gathered while loading (e.g. a missing mesh replaced by a capsule).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Checks that `q` has `dof()` finite values.
    pub fn check_configuration(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(RobotError::bare(RobotErrorKind::WrongDof {
                expected: self.dof(),
                got: q.len(),
            }));
        }
        if let Some(i) = q.iter().position(|v| !v.is_finite()) {
            return Err(RobotError::new(
                format!("configuration value {i} ({})", self.var_names[i]),
                RobotErrorKind::NotFinite("the value".into()),
            ));
        }
        Ok(())
    }

    /// Writes the position of every key point for configuration `q` into `out` (one slot per
    /// key point; z = 0 for planar robots). Does not allocate for robots of up to 47 movable
    /// joints.
    ///
    /// # Errors
    /// A configuration of the wrong length or with non-finite values, or a wrongly sized `out`.
    pub fn positions(&self, q: &[f64], out: &mut [[f64; 3]]) -> Result<()> {
        self.check_configuration(q)?;
        if out.len() != self.anchors.len() {
            return Err(RobotError::invalid(
                "positions output",
                format!(
                    "has {} slots but the robot has {} key points",
                    out.len(),
                    self.anchors.len()
                ),
            ));
        }
        self.kin
            .with_world_frames(q, |w| fill_positions(&self.anchors, w, out));
        Ok(())
    }

    /// Key-point positions for `q` in a new vector (convenience over [`Robot::positions`]).
    pub fn positions_vec(&self, q: &[f64]) -> Result<Vec<[f64; 3]>> {
        let mut out = vec![[0.0; 3]; self.anchors.len()];
        self.positions(q, &mut out)?;
        Ok(out)
    }

    /// The Jacobian of key point `key_point` at `q`: `out[j]` is the velocity `[dx, dy, dz]` of
    /// the point per unit of configuration value `j` (`out.len() == dof()`), for damped
    /// least-squares inverse kinematics.
    ///
    /// # Errors
    /// A bad configuration, an unknown key point, or a wrongly sized `out`.
    pub fn jacobian(&self, q: &[f64], key_point: usize, out: &mut [[f64; 3]]) -> Result<()> {
        self.check_configuration(q)?;
        if key_point >= self.anchors.len() {
            return Err(RobotError::new(
                format!("key point {key_point}"),
                RobotErrorKind::UnknownKeyPoint,
            ));
        }
        if out.len() != self.dof() {
            return Err(RobotError::invalid(
                "jacobian output",
                format!(
                    "has {} columns but the robot has {} dof",
                    out.len(),
                    self.dof()
                ),
            ));
        }
        out.iter_mut().for_each(|c| *c = [0.0; 3]);
        self.kin.with_world_frames(q, |w| {
            let add = |k: usize, weight: f64, out: &mut [[f64; 3]]| {
                if let Anchor::Frame { frame, offset } = self.anchors[k] {
                    let p = w[frame] * offset;
                    self.kin.add_point_jacobian(w, frame, &p, weight, out);
                }
            };
            match self.anchors[key_point] {
                Anchor::Frame { .. } => add(key_point, 1.0, out),
                Anchor::Between { a, b, t } => {
                    add(a, 1.0 - t, out);
                    add(b, t, out);
                }
            }
        });
        Ok(())
    }

    /// Joins two key points (typically two end effectors) by a grasp at configuration `q`:
    /// a [`BondKind::Grasp`] bond of their current distance. The chains through them become one
    /// closed chain, marked `rigid` (planned as one rigid body).
    ///
    /// # Errors
    /// Unknown or equal key points, points already bonded, or a bad configuration.
    pub fn with_grasp(&self, a: usize, b: usize, q: &[f64]) -> Result<Robot> {
        let n = self.anchors.len();
        if a >= n || b >= n {
            return Err(RobotError::new(
                format!("key point {}", a.max(b)),
                RobotErrorKind::UnknownKeyPoint,
            ));
        }
        let name = |i: usize| self.topology.key_points[i].name.clone();
        if a == b {
            return Err(RobotError::invalid(
                format!("grasp of '{}'", name(a)),
                "a key point cannot grasp itself",
            ));
        }
        if self
            .topology
            .bonds
            .iter()
            .any(|x| (x.a == a && x.b == b) || (x.a == b && x.b == a))
        {
            return Err(RobotError::invalid(
                format!("grasp of '{}' and '{}'", name(a), name(b)),
                "the key points are already bonded",
            ));
        }
        let p = self.positions_vec(q)?;
        let length = ((p[a][0] - p[b][0]).powi(2)
            + (p[a][1] - p[b][1]).powi(2)
            + (p[a][2] - p[b][2]).powi(2))
        .sqrt();
        let radius = self.topology.key_points[a]
            .radius
            .min(self.topology.key_points[b].radius);
        let mut bonds = self.topology.bonds.clone();
        bonds.push(Bond {
            a,
            b,
            kind: BondKind::Grasp,
            length,
            radius,
        });
        let mut robot = self.clone();
        robot.topology = Topology::new(self.topology.key_points.clone(), bonds, self.topology.root);
        Ok(robot)
    }
}
