//! Forward kinematics of a kinematic tree of frames, and the Jacobian of a point.
//!
//! Every robot model (point, disc, planar chain, URDF) compiles to the same structure: a list of
//! *moving frames* in topological order (parents first). Frame 0 is the robot's base, placed by the
//! base pose. Each other frame sits at a constant `origin` in its parent frame followed by one
//! joint motion (a rotation about, or a translation along, a unit axis) driven by one
//! configuration variable (`value = multiplier * q[var] + offset`, which also covers URDF
//! `<mimic>` joints). URDF fixed joints never make frames: they are folded into the parent frame
//! when the model is built, so the per-call cost is one rigid-transform product per movable joint.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

/// How a frame moves relative to its parent (after its constant origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Motion {
    /// Rotation about a unit axis by the joint value (radians).
    Revolute(Unit<Vector3<f64>>),
    /// Translation along a unit axis by the joint value (metres).
    Prismatic(Unit<Vector3<f64>>),
}

/// One moving frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Frame {
    /// Index of the parent frame (smaller than this frame's index).
    pub parent: usize,
    /// Pose of the joint in the parent frame, before the motion.
    pub origin: Isometry3<f64>,
    /// The joint motion.
    pub motion: Motion,
    /// Configuration variable driving the motion.
    pub var: usize,
    /// `value = multiplier * q[var] + offset`.
    pub multiplier: f64,
    /// See `multiplier`.
    pub offset: f64,
}

/// The frame tree: base pose plus moving frames 1.. (frame 0 is the base).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Kinematics {
    /// Pose of frame 0 in the world.
    pub base: Isometry3<f64>,
    /// Frames 1..; `frames[i - 1]` is frame `i`.
    pub frames: Vec<Frame>,
}

/// Frames up to this count are computed in a stack buffer: no allocation per call.
pub(crate) const STACK_FRAMES: usize = 48;
/// The smaller stack buffer (most arms).
const SMALL_FRAMES: usize = 16;

impl Kinematics {
    /// Number of frames including the base.
    pub fn frame_count(&self) -> usize {
        self.frames.len() + 1
    }

    /// Writes the world pose of every frame into `out` (length `frame_count()`).
    /// `q` must already be checked (length and finiteness).
    #[inline]
    pub fn world_frames(&self, q: &[f64], out: &mut [Isometry3<f64>]) {
        out[0] = self.base;
        for (i, f) in self.frames.iter().enumerate() {
            let value = f.multiplier * q[f.var] + f.offset;
            let local = match f.motion {
                Motion::Revolute(axis) => f.origin * UnitQuaternion::from_axis_angle(&axis, value),
                Motion::Prismatic(axis) => f.origin * Translation3::from(axis.into_inner() * value),
            };
            out[i + 1] = out[f.parent] * local;
        }
    }

    /// Calls `body` with the world frames for `q`, computed in a stack buffer when the robot has
    /// at most [`STACK_FRAMES`] frames (else in one temporary allocation).
    pub fn with_world_frames<R>(&self, q: &[f64], body: impl FnOnce(&[Isometry3<f64>]) -> R) -> R {
        let n = self.frame_count();
        // Two stack sizes so small arms do not pay for initialising a large buffer.
        if n <= SMALL_FRAMES {
            let mut buf = [Isometry3::identity(); SMALL_FRAMES];
            self.world_frames(q, &mut buf[..n]);
            body(&buf[..n])
        } else if n <= STACK_FRAMES {
            let mut buf = [Isometry3::identity(); STACK_FRAMES];
            self.world_frames(q, &mut buf[..n]);
            body(&buf[..n])
        } else {
            let mut buf = vec![Isometry3::identity(); n];
            self.world_frames(q, &mut buf);
            body(&buf)
        }
    }

    /// Adds `weight` times the Jacobian of the world point `p`, rigidly attached to `frame`, to
    /// `out` (one column `[dx, dy, dz]` per configuration variable).
    pub fn add_point_jacobian(
        &self,
        world: &[Isometry3<f64>],
        frame: usize,
        p: &Point3<f64>,
        weight: f64,
        out: &mut [[f64; 3]],
    ) {
        let mut f = frame;
        while f > 0 {
            let spec = &self.frames[f - 1];
            let pose = &world[f];
            let col = match spec.motion {
                Motion::Revolute(axis) => {
                    let axis_w = pose.rotation * axis.into_inner();
                    axis_w.cross(&(p.coords - pose.translation.vector))
                }
                Motion::Prismatic(axis) => pose.rotation * axis.into_inner(),
            };
            let scale = weight * spec.multiplier;
            let dst = &mut out[spec.var];
            dst[0] += scale * col.x;
            dst[1] += scale * col.y;
            dst[2] += scale * col.z;
            f = spec.parent;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_revolute_frames_compose() {
        let z = Vector3::z_axis();
        let kin = Kinematics {
            base: Isometry3::identity(),
            frames: vec![
                Frame {
                    parent: 0,
                    origin: Isometry3::identity(),
                    motion: Motion::Revolute(z),
                    var: 0,
                    multiplier: 1.0,
                    offset: 0.0,
                },
                Frame {
                    parent: 1,
                    origin: Isometry3::translation(1.0, 0.0, 0.0),
                    motion: Motion::Revolute(z),
                    var: 1,
                    multiplier: 1.0,
                    offset: 0.0,
                },
            ],
        };
        let q = [std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2];
        kin.with_world_frames(&q, |w| {
            // Tip of a second unit link: up 1 (first link), then left 1.
            let tip = w[2] * Point3::new(1.0, 0.0, 0.0);
            assert!((tip - Point3::new(-1.0, 1.0, 0.0)).norm() < 1e-12);
            let mut jac = [[0.0; 3]; 2];
            kin.add_point_jacobian(w, 2, &tip, 1.0, &mut jac);
            // d tip / d q0 = z x tip = (-1, -1, 0); d tip / d q1 = z x (tip - (0,1,0)) = (0, -1, 0).
            assert!((jac[0][0] + 1.0).abs() < 1e-12 && (jac[0][1] + 1.0).abs() < 1e-12);
            assert!(jac[1][0].abs() < 1e-12 && (jac[1][1] + 1.0).abs() < 1e-12);
        });
    }
}
