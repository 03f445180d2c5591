//! Collision and clearance queries for a configuration (exact, via parry), counting the
//! shape-pair queries made so planners can be compared by it.
//!
//! * Environment collision: a body shape collides with an obstacle when it meets the obstacle's
//!   boundary (touching counts) or lies inside it. Axis-aligned bounding boxes cull pairs first;
//!   only the pairs that survive are counted as queries.
//! * Self-collision: planar chains check every pair of non-adjacent links; URDF robots check
//!   every pair of links that are not joined by a joint (or by a fixed-joint body) and do not
//!   already touch at the reference configuration (the usual "always in contact" exclusion).

use nalgebra::Isometry3;
use parry2d_f64::bounding_volume::BoundingVolume as _;
use parry2d_f64::math::{Pose as Pose2, Vector as V2};
use parry2d_f64::query::PointQuery as _;
use parry2d_f64::shape::{Capsule as Capsule2, Shape as Shape2};
use parry3d_f64::bounding_volume::BoundingVolume as _;
use parry3d_f64::math::{Pose as Pose3, Vector as V3};
use parry3d_f64::query::PointQuery as _;
use parry3d_f64::shape::{Ball as Ball3, Shape as Shape3};

use crate::body::{Body, to_pose};
use crate::environment::Environment;
use crate::error::{Result, RobotError};
use crate::robot::{Robot, fill_positions};

/// How much collision work was done: configurations checked and narrow-phase shape-pair
/// queries made. Benchmarks compare planners by these.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, Hash)]
pub struct QueryCount {
    /// Configurations checked (calls to a collision or clearance method).
    pub configurations: u64,
    /// Narrow-phase shape-pair queries (after bounding-box culling).
    pub shape_pairs: u64,
}

/// A robot body part placed in the world for one configuration.
enum Placed2 {
    Point(V2),
    Shape(Box<dyn Shape2>),
}

fn unsupported(what: &str) -> RobotError {
    RobotError::invalid("collision query", format!("parry does not support {what}"))
}

impl Robot {
    fn check_env(&self, env: &Environment) -> Result<()> {
        if env.dim() != self.dim {
            return Err(RobotError::invalid(
                "environment",
                format!("is {}D but the robot moves in {}D", env.dim(), self.dim),
            ));
        }
        Ok(())
    }

    /// Calls `f` with world frames and key-point positions for `q`.
    fn with_state<R>(
        &self,
        q: &[f64],
        f: impl FnOnce(&[Isometry3<f64>], &[[f64; 3]]) -> R,
    ) -> Result<R> {
        self.check_configuration(q)?;
        Ok(self.kin.with_world_frames(q, |w| {
            let mut pos = vec![[0.0; 3]; self.anchors.len()];
            fill_positions(&self.anchors, w, &mut pos);
            f(w, &pos)
        }))
    }

    fn placed_2d(&self, pos: &[[f64; 3]]) -> Vec<Placed2> {
        let v = |i: usize| V2::new(pos[i][0], pos[i][1]);
        match &self.body {
            Body::Point => vec![Placed2::Point(v(0))],
            Body::Ball { radius } => {
                // A ball placed by its centre: shapes are used in world coordinates.
                vec![Placed2::Shape(Box::new(Capsule2::new(v(0), v(0), *radius)))]
            }
            Body::Capsules2 {
                segments, radius, ..
            } => segments
                .iter()
                .map(|&[a, b]| Placed2::Shape(Box::new(Capsule2::new(v(a), v(b), *radius))))
                .collect(),
            Body::Shapes3(_) => Vec::new(),
        }
    }

    /// Placed 3D shapes: (pose, shape, a point inside it).
    fn placed_3d<'a>(
        &'a self,
        w: &[Isometry3<f64>],
        pos: &[[f64; 3]],
        ball: &'a Ball3,
    ) -> Vec<(Pose3, &'a dyn Shape3, V3)> {
        match &self.body {
            Body::Point => vec![(
                Pose3::from_translation(V3::new(pos[0][0], pos[0][1], pos[0][2])),
                ball as &dyn Shape3,
                V3::new(pos[0][0], pos[0][1], pos[0][2]),
            )],
            Body::Ball { .. } => vec![(
                Pose3::from_translation(V3::new(pos[0][0], pos[0][1], pos[0][2])),
                ball as &dyn Shape3,
                V3::new(pos[0][0], pos[0][1], pos[0][2]),
            )],
            Body::Shapes3(sh) => sh
                .shapes
                .iter()
                .map(|s| {
                    let pose = to_pose(&(w[s.frame] * s.local));
                    let inner = pose.transform_point(s.inner);
                    (pose, s.shape.as_ref(), inner)
                })
                .collect(),
            Body::Capsules2 { .. } => Vec::new(),
        }
    }

    fn ball3(&self) -> Ball3 {
        match self.body {
            Body::Ball { radius } => Ball3::new(radius),
            _ => Ball3::new(0.0),
        }
    }

    /// Whether the robot at `q` meets any obstacle of `env`.
    ///
    /// # Errors
    /// A bad configuration or an environment of another dimension.
    pub fn env_collision(
        &self,
        q: &[f64],
        env: &Environment,
        count: &mut QueryCount,
    ) -> Result<bool> {
        self.check_env(env)?;
        count.configurations += 1;
        self.with_state(q, |w, pos| self.env_collision_at(w, pos, env, count))?
    }

    fn env_collision_at(
        &self,
        w: &[Isometry3<f64>],
        pos: &[[f64; 3]],
        env: &Environment,
        count: &mut QueryCount,
    ) -> Result<bool> {
        if self.dim == 2 {
            let id = Pose2::IDENTITY;
            for part in self.placed_2d(pos) {
                for poly in &env.polygons {
                    match &part {
                        Placed2::Point(p) => {
                            if !poly.aabb.contains_local_point(*p) {
                                continue;
                            }
                            count.shape_pairs += 1;
                            if parry2d_f64::utils::point_in_poly2d(*p, &poly.vertices)
                                || poly.boundary.distance_to_point(&id, *p, false) <= 0.0
                            {
                                return Ok(true);
                            }
                        }
                        Placed2::Shape(s) => {
                            if !s.compute_aabb(&id).intersects(&poly.aabb) {
                                continue;
                            }
                            count.shape_pairs += 1;
                            let inner = s.compute_local_aabb().center();
                            if parry2d_f64::utils::point_in_poly2d(inner, &poly.vertices) {
                                return Ok(true);
                            }
                            let hit = parry2d_f64::query::intersection_test(
                                &id,
                                s.as_ref(),
                                &id,
                                &poly.boundary,
                            )
                            .map_err(|_| unsupported("this 2D shape pair"))?
                            .intersecting;
                            if hit {
                                return Ok(true);
                            }
                        }
                    }
                }
            }
            Ok(false)
        } else {
            let ball = self.ball3();
            let id = Pose3::IDENTITY;
            for (pose, shape, inner) in self.placed_3d(w, pos, &ball) {
                let aabb = shape.compute_aabb(&pose);
                for m in &env.meshes {
                    if !aabb.intersects(&m.aabb) {
                        continue;
                    }
                    count.shape_pairs += 1;
                    if m.mesh.contains_point(&id, inner) {
                        return Ok(true);
                    }
                    let hit = parry3d_f64::query::intersection_test(&pose, shape, &id, &m.mesh)
                        .map_err(|_| unsupported("this 3D shape pair"))?
                        .intersecting;
                    if hit {
                        return Ok(true);
                    }
                }
            }
            Ok(false)
        }
    }

    /// Whether two non-adjacent parts of the robot at `q` meet.
    ///
    /// # Errors
    /// A bad configuration.
    pub fn self_collision(&self, q: &[f64], count: &mut QueryCount) -> Result<bool> {
        count.configurations += 1;
        self.with_state(q, |w, pos| self.self_collision_at(w, pos, count))?
    }

    fn self_collision_at(
        &self,
        w: &[Isometry3<f64>],
        pos: &[[f64; 3]],
        count: &mut QueryCount,
    ) -> Result<bool> {
        match &self.body {
            Body::Capsules2 {
                segments,
                radius,
                self_pairs,
            } => {
                let id = Pose2::IDENTITY;
                let v = |i: usize| V2::new(pos[i][0], pos[i][1]);
                for &(i, j) in self_pairs {
                    let (a, b) = (segments[i], segments[j]);
                    let c1 = Capsule2::new(v(a[0]), v(a[1]), *radius);
                    let c2 = Capsule2::new(v(b[0]), v(b[1]), *radius);
                    count.shape_pairs += 1;
                    let hit = parry2d_f64::query::intersection_test(&id, &c1, &id, &c2)
                        .map_err(|_| unsupported("capsule pairs"))?
                        .intersecting;
                    if hit {
                        return Ok(true);
                    }
                }
                Ok(false)
            }
            Body::Shapes3(sh) => {
                let poses: Vec<Pose3> = sh
                    .shapes
                    .iter()
                    .map(|s| to_pose(&(w[s.frame] * s.local)))
                    .collect();
                for &(g1, g2) in &sh.self_pairs {
                    for &i in &sh.group_shapes[g1] {
                        for &j in &sh.group_shapes[g2] {
                            count.shape_pairs += 1;
                            let hit = parry3d_f64::query::intersection_test(
                                &poses[i],
                                sh.shapes[i].shape.as_ref(),
                                &poses[j],
                                sh.shapes[j].shape.as_ref(),
                            )
                            .map_err(|_| unsupported("this 3D shape pair"))?
                            .intersecting;
                            if hit {
                                return Ok(true);
                            }
                        }
                    }
                }
                Ok(false)
            }
            Body::Point | Body::Ball { .. } => Ok(false),
        }
    }

    /// Whether the robot at `q` collides with `env` or with itself.
    ///
    /// # Errors
    /// A bad configuration or an environment of another dimension.
    pub fn in_collision(
        &self,
        q: &[f64],
        env: &Environment,
        count: &mut QueryCount,
    ) -> Result<bool> {
        self.check_env(env)?;
        count.configurations += 1;
        self.with_state(q, |w, pos| {
            Ok(self.env_collision_at(w, pos, env, count)?
                || self.self_collision_at(w, pos, count)?)
        })?
    }

    /// Smallest distance between the robot's body at `q` and any obstacle: 0 when touching or
    /// penetrating, infinity without obstacles.
    ///
    /// # Errors
    /// A bad configuration or an environment of another dimension.
    pub fn clearance(&self, q: &[f64], env: &Environment, count: &mut QueryCount) -> Result<f64> {
        self.check_env(env)?;
        count.configurations += 1;
        self.with_state(q, |w, pos| -> Result<f64> {
            let mut best = f64::INFINITY;
            if self.dim == 2 {
                let id = Pose2::IDENTITY;
                for part in self.placed_2d(pos) {
                    for poly in &env.polygons {
                        count.shape_pairs += 1;
                        let d = match &part {
                            Placed2::Point(p) => {
                                if parry2d_f64::utils::point_in_poly2d(*p, &poly.vertices) {
                                    0.0
                                } else {
                                    poly.boundary.distance_to_point(&id, *p, false)
                                }
                            }
                            Placed2::Shape(s) => {
                                let inner = s.compute_local_aabb().center();
                                if parry2d_f64::utils::point_in_poly2d(inner, &poly.vertices) {
                                    0.0
                                } else {
                                    parry2d_f64::query::distance(
                                        &id,
                                        s.as_ref(),
                                        &id,
                                        &poly.boundary,
                                    )
                                    .map_err(|_| unsupported("this 2D distance"))?
                                    .distance
                                }
                            }
                        };
                        best = best.min(d);
                    }
                }
            } else {
                let ball = self.ball3();
                let id = Pose3::IDENTITY;
                for (pose, shape, inner) in self.placed_3d(w, pos, &ball) {
                    for m in &env.meshes {
                        count.shape_pairs += 1;
                        let d = if m.mesh.contains_point(&id, inner) {
                            0.0
                        } else {
                            parry3d_f64::query::distance(&pose, shape, &id, &m.mesh)
                                .map_err(|_| unsupported("this 3D distance"))?
                                .distance
                        };
                        best = best.min(d);
                    }
                }
            }
            Ok(best.max(0.0))
        })?
    }
}
