//! Full-body forward kinematics: joint angles to the pose of every body and
//! of the camera, in the torso frame (x forward, y left, z up, origin at the
//! torso centre; see [`super::robot_model`]).
//!
//! A child body's pose is `parent * T(offset + anchor) * R(axis, q) *
//! T(-anchor)`: the rsg files place every body unrotated in the zero pose
//! and hinge it about an anchor given relative to the child's centre.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::robot_model::{Body, RobotModel, Shape, BODY_COUNT};
use crate::protocol::{JointId, Joints};

/// A rigid transform: `p_parent = rot * p_local + pos`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub rot: Matrix3<f64>,
    pub pos: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        pos: Vector3::new(0.0, 0.0, 0.0),
    };

    pub fn new(rot: Matrix3<f64>, pos: Vector3<f64>) -> Pose {
        Pose { rot, pos }
    }

    /// `self * other`.
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            rot: self.rot * other.rot,
            pos: self.pos + self.rot * other.pos,
        }
    }

    pub fn inverse(&self) -> Pose {
        let rt = self.rot.transpose();
        Pose {
            rot: rt,
            pos: -(rt * self.pos),
        }
    }

    pub fn transform(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rot * p + self.pos
    }
}

fn hinge(axis: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), q).matrix()
}

/// The pose of every body in the torso frame, indexed by [`Body::index`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPoses {
    pub poses: [Pose; BODY_COUNT],
}

impl Default for BodyPoses {
    fn default() -> Self {
        BodyPoses {
            poses: [Pose::IDENTITY; BODY_COUNT],
        }
    }
}

impl BodyPoses {
    pub fn get(&self, b: Body) -> &Pose {
        &self.poses[b.index()]
    }

    /// The camera (head centre, axes x forward / y left / z up like
    /// [`crate::protocol::Polar::to_camera_cartesian`]) in the torso frame.
    pub fn camera(&self) -> &Pose {
        self.get(Body::Head)
    }
}

/// Forward kinematics of the whole body for the joint angles `q` (radians;
/// joints a type lacks are ignored).
pub fn forward_kinematics(model: &RobotModel, q: &Joints<f64>) -> BodyPoses {
    let mut out = BodyPoses::default();
    for link in model.links.iter().skip(1) {
        let parent = link.parent.map_or(Pose::IDENTITY, |p| out.poses[p.index()]);
        let angle = link.joint.map_or(0.0, |j| q[j]);
        let r = hinge(&link.axis, angle);
        let local = Pose {
            rot: r,
            pos: link.offset + link.anchor - r * link.anchor,
        };
        out.poses[link.body.index()] = parent.compose(&local);
    }
    out
}

/// Only the camera chain (neck yaw, head pitch): the camera pose in the torso
/// frame. Cheaper than [`forward_kinematics`] and the same numbers.
pub fn camera_in_torso(model: &RobotModel, head_yaw: f64, head_pitch: f64) -> Pose {
    let neck = model.link(Body::Neck);
    let head = model.link(Body::Head);
    let r1 = hinge(&neck.axis, head_yaw);
    let p1 = neck.offset + neck.anchor - r1 * neck.anchor;
    let r2 = hinge(&head.axis, head_pitch);
    let p2 = head.offset + head.anchor - r2 * head.anchor;
    Pose {
        rot: r1 * r2,
        pos: p1 + r1 * p2,
    }
}

/// The collider corners (boxes) and lowest/highest points (spheres) of all
/// bodies present, in the torso frame, handed to `f` one at a time; used to
/// find which point of the body touches the ground.
pub fn for_each_hull_point(
    model: &RobotModel,
    poses: &BodyPoses,
    mut f: impl FnMut(Body, Vector3<f64>),
) {
    for link in model.links.iter() {
        if !link.present {
            continue;
        }
        let pose = poses.get(link.body);
        match link.shape {
            Shape::Box(size) => {
                let h = size * 0.5;
                for sx in [-1.0, 1.0] {
                    for sy in [-1.0, 1.0] {
                        for sz in [-1.0, 1.0] {
                            let c = Vector3::new(sx * h.x, sy * h.y, sz * h.z);
                            f(link.body, pose.transform(&c));
                        }
                    }
                }
            }
            Shape::Sphere(_) | Shape::None => f(link.body, pose.pos),
        }
    }
}

/// Lowest point of the body along the world up direction `up_torso` (unit,
/// torso frame): its height below the torso centre, as a positive number,
/// and the body it belongs to. Spheres count with their radius.
pub fn lowest_point(model: &RobotModel, poses: &BodyPoses, up_torso: &Vector3<f64>) -> (f64, Body) {
    let mut best = (f64::INFINITY, Body::Torso);
    for_each_hull_point(model, poses, |b, p| {
        let r = match model.link(b).shape {
            Shape::Sphere(r) => r,
            _ => 0.0,
        };
        let h = p.dot(up_torso) - r;
        if h < best.0 {
            best = (h, b);
        }
    });
    (-best.0, best.1)
}

/// The joint angles of a perception as a full container (missing = 0).
pub fn angles_or_zero(q: &Joints<Option<f64>>) -> Joints<f64> {
    Joints::from_fn(|j: JointId| q[j].unwrap_or(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use approx::assert_abs_diff_eq;

    fn model(t: u8) -> RobotModel {
        RobotModel::new(RobotType::new(t).unwrap())
    }

    #[test]
    fn zero_pose_camera_is_0155_above_torso() {
        // protocol.md §5: head centre 0.155 m above the torso centre.
        let m = model(0);
        let poses = forward_kinematics(&m, &Joints::default());
        assert_abs_diff_eq!(
            poses.camera().pos,
            Vector3::new(0.0, 0.0, 0.155),
            epsilon = 1e-12
        );
        let c = camera_in_torso(&m, 0.0, 0.0);
        assert_abs_diff_eq!(c.pos, poses.camera().pos, epsilon = 1e-12);
    }

    #[test]
    fn zero_pose_soles_are_0385_below_torso() {
        // protocol.md §3: with all joints at zero the torso centre is
        // 0.385 m over the soles (type 0).
        let m = model(0);
        let poses = forward_kinematics(&m, &Joints::default());
        let (h, b) = lowest_point(&m, &poses, &Vector3::z());
        assert_abs_diff_eq!(h, 0.385, epsilon = 1e-9);
        assert!(matches!(b, Body::LeftFoot | Body::RightFoot));
    }

    #[test]
    fn head_pitch_up_looks_up_and_yaw_left_looks_left() {
        let m = model(0);
        let up = camera_in_torso(&m, 0.0, 0.5);
        // Forward axis tilts up.
        assert!(up.rot.column(0).z > 0.4);
        let left = camera_in_torso(&m, 0.5, 0.0);
        assert!(left.rot.column(0).y > 0.4);
        // Camera chain matches the full FK for any angles.
        let mut q = Joints::default();
        q[JointId::HeadYaw] = 0.7;
        q[JointId::HeadPitch] = -0.3;
        let full = forward_kinematics(&m, &q);
        let c = camera_in_torso(&m, 0.7, -0.3);
        assert_abs_diff_eq!(c.pos, full.camera().pos, epsilon = 1e-12);
        assert_abs_diff_eq!(c.rot, full.camera().rot, epsilon = 1e-12);
    }

    #[test]
    fn knee_bend_moves_foot_back_and_up() {
        let m = model(1);
        let mut q = Joints::default();
        q[JointId::LeftKneePitch] = -1.0;
        let p = forward_kinematics(&m, &q);
        let zero = forward_kinematics(&m, &Joints::default());
        let f = p.get(Body::LeftFoot).pos;
        let f0 = zero.get(Body::LeftFoot).pos;
        assert!(f.x < f0.x - 0.05, "{f:?} {f0:?}");
        assert!(f.z > f0.z + 0.03);
        // Right foot untouched; left foot is on the left (+y).
        assert_abs_diff_eq!(
            p.get(Body::RightFoot).pos,
            zero.get(Body::RightFoot).pos,
            epsilon = 1e-12
        );
        assert!(f0.y > 0.0);
    }

    #[test]
    fn arm_pitch_down_hangs_the_arm() {
        // Zero pose: arms point forward; shoulder pitch -90 deg hangs them down.
        let m = model(0);
        let mut q = Joints::default();
        q[JointId::RightShoulderPitch] = -std::f64::consts::FRAC_PI_2;
        let p = forward_kinematics(&m, &q);
        let hand = p.get(Body::RightLowerArm).pos;
        let shoulder = p.get(Body::RightShoulder).pos;
        assert!(hand.z < shoulder.z - 0.1);
        assert!(hand.y < 0.0);
    }
}
