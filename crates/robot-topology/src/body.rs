//! The robot's collision body: what each model checks against obstacles and itself.

use nalgebra::Isometry3;
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::SharedShape;

/// One 3D collision shape, rigidly attached to a frame.
#[derive(Clone)]
pub(crate) struct BodyShape {
    /// The link (shape group) it belongs to.
    pub group: usize,
    /// The moving frame it is attached to.
    pub frame: usize,
    /// Pose of the shape in the frame.
    pub local: Isometry3<f64>,
    /// The shape.
    pub shape: SharedShape,
    /// A point inside the shape (its centre of mass), in the shape's coordinates: the
    /// containment test for "entirely inside an obstacle".
    pub inner: Vector,
}

impl BodyShape {
    /// A shape with its inside point computed once.
    pub fn new(group: usize, frame: usize, local: Isometry3<f64>, shape: SharedShape) -> Self {
        let com = shape.mass_properties(1.0).local_com;
        let inner = if com.is_finite() {
            com
        } else {
            shape.compute_local_aabb().center()
        };
        BodyShape {
            group,
            frame,
            local,
            shape,
            inner,
        }
    }
}

impl std::fmt::Debug for BodyShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BodyShape")
            .field("group", &self.group)
            .field("frame", &self.frame)
            .field("shape", &self.shape.shape_type())
            .finish()
    }
}

/// 3D shapes grouped by link, with the link pairs that self-collision checks.
#[derive(Debug, Clone, Default)]
pub(crate) struct Shapes3 {
    /// All shapes.
    pub shapes: Vec<BodyShape>,
    /// Name of each group (URDF link name).
    pub group_names: Vec<String>,
    /// Shape indices of each group.
    pub group_shapes: Vec<Vec<usize>>,
    /// Group pairs checked for self-collision (not adjacent, not touching at the reference).
    pub self_pairs: Vec<(usize, usize)>,
}

/// The collision body of a robot.
#[derive(Debug, Clone)]
pub(crate) enum Body {
    /// A point robot: its one key point.
    Point,
    /// A disc / ball of this radius around key point 0.
    Ball { radius: f64 },
    /// Planar chain: one capsule per link between two key points.
    Capsules2 {
        /// Key-point index pairs (link start, link end).
        segments: Vec<[usize; 2]>,
        /// Capsule radius.
        radius: f64,
        /// Link pairs checked for self-collision (non-adjacent links).
        self_pairs: Vec<(usize, usize)>,
    },
    /// Shapes attached to frames (URDF robots).
    Shapes3(Shapes3),
}

/// nalgebra isometry → parry pose.
pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let t = iso.translation.vector;
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

impl Body {
    /// Depth of world point `s` inside the shapes of `groups` (0 if outside all of them):
    /// the radius of a ball around `s` inside the body. Only meaningful for `Shapes3`.
    pub fn depth(&self, world: &[Isometry3<f64>], groups: &[usize], s: [f64; 3]) -> f64 {
        let Body::Shapes3(sh) = self else {
            return 0.0;
        };
        let p = Vector::new(s[0], s[1], s[2]);
        let mut best = 0.0f64;
        for &g in groups {
            let Some(ids) = sh.group_shapes.get(g) else {
                continue;
            };
            for &i in ids {
                let bs = &sh.shapes[i];
                let pose = to_pose(&(world[bs.frame] * bs.local));
                let proj = bs.shape.project_point(&pose, p, false);
                if proj.is_inside {
                    best = best.max((proj.point - p).length());
                }
            }
        }
        best
    }
}
