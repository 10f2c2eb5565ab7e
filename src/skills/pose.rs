//! Poses given by where the feet are, not by joint angles: the stand (the
//! base of walk and kicks) and the low, wide crouch of the blocking wall
//! (thesis §4.7), solved with the leg IK for every robot type.
//!
//! Why by geometry: the same numbers — torso height as a fraction of the
//! type's leg, feet width, torso lean — give the same posture on the long-
//! legged types 1 and 3 as on type 0, and an optimizer tunes quantities that
//! mean something (how low, how wide) instead of three coupled leg angles.
//! The parameters live in `params/stand_pose.toml` and `params/crouch.toml`.
//!
//! World frame here: the feet flat on level ground; the torso pitched
//! forward by `torso_lean_deg` (about its y axis), so a foot at world offset
//! `p` from the torso centre sits at `Ry(-lean) · p` in the torso frame,
//! turned by the same rotation.

use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use serde::Deserialize;

use super::keyframe::{Frame, Interpolation, Motion};
use super::leg_geometry::{LegGeometry, Side};
use super::leg_kinematics::{solve_legs, FootPose, IkError, YawPriority};
use crate::protocol::{JointId, Joints, RobotType};

/// A symmetric pose: legs by foot placement, arms and head by angle
/// (degrees, left arm; the right one mirrors it).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegPoseParams {
    /// Torso centre over the soles as a fraction of the type's zero-pose
    /// height (all leg joints at zero: 0.385 m for type 0).
    pub height_fraction: f64,
    /// Each foot's centre line this far outside the hip, m (0: under the
    /// hips).
    pub extra_width: f64,
    /// Foot frame origins (below the ankles) ahead of the torso centre, m;
    /// negative puts the soles' centres under the torso.
    pub foot_forward: f64,
    /// Torso pitched forward, deg.
    pub torso_lean_deg: f64,
    /// Toes turned outward, deg (both feet; uses the shared hip yaw-pitch).
    pub toe_out_deg: f64,
    pub head_pitch_deg: f64,
    pub shoulder_pitch_deg: f64,
    pub shoulder_roll_deg: f64,
    pub elbow_yaw_deg: f64,
    pub elbow_roll_deg: f64,
    /// Time to move into the pose from wherever the body is, s.
    pub transition: f64,
}

/// The built-in copies of the pose files.
pub const DEFAULT_STAND_POSE_TOML: &str = include_str!("../../params/stand_pose.toml");
pub const DEFAULT_CROUCH_TOML: &str = include_str!("../../params/crouch.toml");

impl LegPoseParams {
    pub fn load(path: &Path) -> Result<Self, crate::data_file::ConfigError> {
        crate::data_file::load_toml(path)
    }

    /// The stand of `params/stand_pose.toml`.
    pub fn builtin_stand() -> Result<Self, crate::data_file::ConfigError> {
        crate::data_file::parse_toml(Path::new("params/stand_pose.toml"), DEFAULT_STAND_POSE_TOML)
    }

    /// The blocking crouch of `params/crouch.toml`.
    pub fn builtin_crouch() -> Result<Self, crate::data_file::ConfigError> {
        crate::data_file::parse_toml(Path::new("params/crouch.toml"), DEFAULT_CROUCH_TOML)
    }

    /// Where the feet go, in the torso frame.
    pub fn foot_poses(&self, geometry: &LegGeometry) -> (FootPose, FootPose) {
        let lean = Rotation3::from_axis_angle(&Vector3::y_axis(), self.torso_lean_deg.to_radians());
        let to_torso = lean.inverse();
        let z = -self.height_fraction * geometry.zero_pose_height();
        let foot = |side: Side| {
            let y = side.sign() * (geometry.hip_offset.y + self.extra_width);
            let yaw = side.sign() * self.toe_out_deg.to_radians();
            FootPose {
                position: to_torso * Vector3::new(self.foot_forward, y, z),
                rotation: to_torso * Rotation3::from_axis_angle(&Vector3::z_axis(), yaw),
            }
        };
        (foot(Side::Left), foot(Side::Right))
    }

    /// Joint targets (radians) for every joint of the type.
    pub fn targets(&self, robot_type: RobotType) -> Result<Joints<Option<f64>>, IkError> {
        let g = LegGeometry::for_type(robot_type);
        let (left, right) = self.foot_poses(&g);
        let legs = solve_legs(&g, &left, &right, YawPriority::Mean)?;
        let mut left_arm = Joints::<f64>::default();
        left_arm[JointId::LeftShoulderPitch] = self.shoulder_pitch_deg;
        left_arm[JointId::LeftShoulderRoll] = self.shoulder_roll_deg;
        left_arm[JointId::LeftElbowYaw] = self.elbow_yaw_deg;
        left_arm[JointId::LeftElbowRoll] = self.elbow_roll_deg;
        let arms = left_arm.mirrored();
        let mut t = legs.targets();
        for j in [
            JointId::LeftShoulderPitch,
            JointId::LeftShoulderRoll,
            JointId::LeftElbowYaw,
            JointId::LeftElbowRoll,
        ] {
            t[j] = Some(left_arm[j].to_radians());
            t[j.mirrored()] = Some(arms[j.mirrored()].to_radians());
        }
        t[JointId::HeadYaw] = Some(0.0);
        t[JointId::HeadPitch] = Some(self.head_pitch_deg.to_radians());
        if robot_type.has_toes() {
            t[JointId::LeftToePitch] = Some(0.0);
            t[JointId::RightToePitch] = Some(0.0);
        }
        Ok(t)
    }

    /// A one-frame motion into the pose for the type, to play with the
    /// keyframe player and then hold.
    pub fn motion(&self, name: &str, robot_type: RobotType) -> Result<Motion, IkError> {
        let joints = self.targets(robot_type)?;
        Ok(Motion {
            name: name.to_owned(),
            description: String::new(),
            time_scale: 1.0,
            mirror: false,
            frames: vec![Frame::new(
                Some(name.to_owned()),
                self.transition.max(super::joint_control::CYCLE),
                Interpolation::Smooth,
                joints,
            )],
            aborts: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skills::leg_kinematics::{leg_points, LegAngles, LegPoints};

    /// Centre of mass in the torso frame from the scene files' masses
    /// (naoleg.rsg, naoarm.rsg, naoneckhead.rsg, nao_hetero.rsg), each body
    /// at the middle of its segment: good to a centimetre, enough to judge
    /// a static margin.
    fn centre_of_mass(t: RobotType, targets: &Joints<Option<f64>>) -> Vector3<f64> {
        let g = LegGeometry::for_type(t);
        let a = |j: JointId| targets[j].unwrap_or(0.0);
        let mut sum = Vector3::zeros();
        let mut mass = 0.0;
        let mut add = |m: f64, p: Vector3<f64>| {
            sum += m * p;
            mass += m;
        };
        add(1.2171, Vector3::zeros());
        add(0.4, Vector3::new(0.0, 0.0, 0.14));
        let joints = Joints::from_fn(a);
        for side in [Side::Left, Side::Right] {
            let legs = LegAngles::from_joints(side, &joints);
            let LegPoints {
                hip,
                knee,
                ankle,
                foot,
            } = leg_points(&g, side, &legs);
            add(0.215, hip);
            add(0.275, 0.5 * (hip + knee));
            add(0.225, 0.5 * (knee + ankle));
            add(
                0.325,
                ankle + foot.rotation * Vector3::new(0.03, 0.0, -0.03),
            );
            let (p, r) = match side {
                Side::Left => (a(JointId::LeftShoulderPitch), a(JointId::LeftShoulderRoll)),
                Side::Right => (
                    a(JointId::RightShoulderPitch),
                    a(JointId::RightShoulderRoll),
                ),
            };
            let dir = Vector3::new(p.cos() * r.cos(), r.sin(), p.sin() * r.cos());
            add(
                0.455,
                Vector3::new(0.0, side.sign() * 0.098, 0.075) + 0.1 * dir,
            );
        }
        sum / mass
    }

    /// Distance of the CoM's ground projection inside the feet's support
    /// rectangle (negative: outside), for a pose with flat feet.
    fn static_margin(params: &LegPoseParams, t: RobotType) -> f64 {
        let targets = params.targets(t).unwrap();
        let lean =
            Rotation3::from_axis_angle(&Vector3::y_axis(), params.torso_lean_deg.to_radians());
        let com = lean * centre_of_mass(t, &targets);
        let g = LegGeometry::for_type(t);
        let x0 = params.foot_forward - 0.05;
        let x1 = params.foot_forward + 0.11;
        let y1 = g.hip_offset.y + params.extra_width + 0.04;
        (com.x - x0).min(x1 - com.x).min(y1 - com.y.abs())
    }

    #[test]
    fn pose_files_parse_and_reject_unknown_fields() {
        LegPoseParams::builtin_stand().unwrap();
        LegPoseParams::builtin_crouch().unwrap();
        let bad = format!("{DEFAULT_CROUCH_TOML}\nwidth = 1.0\n");
        let e =
            crate::data_file::parse_toml::<LegPoseParams>(Path::new("c.toml"), &bad).unwrap_err();
        assert!(e.to_string().contains("unknown field"), "{e}");
    }

    #[test]
    fn stand_and_crouch_solve_for_every_type_within_ranges() {
        for params in [
            LegPoseParams::builtin_stand().unwrap(),
            LegPoseParams::builtin_crouch().unwrap(),
        ] {
            for t in RobotType::ALL {
                let targets = params.targets(t).unwrap();
                for j in JointId::ALL {
                    if let Some(v) = targets[j] {
                        let (lo, hi) = j.range();
                        assert!(v >= lo - 1e-9 && v <= hi + 1e-9, "{j:?} {v}");
                    }
                    assert_eq!(targets[j].is_some(), t.has_joint(j), "{j:?}");
                }
                // both hips share the yaw-pitch, and the pose is symmetric
                assert_eq!(
                    targets[JointId::LeftHipYawPitch],
                    targets[JointId::RightHipYawPitch]
                );
                let l = targets[JointId::LeftHipRoll].unwrap();
                let r = targets[JointId::RightHipRoll].unwrap();
                assert!((l + r).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn the_crouch_is_lower_and_wider_than_the_stand_and_stable() {
        let stand = LegPoseParams::builtin_stand().unwrap();
        let crouch = LegPoseParams::builtin_crouch().unwrap();
        assert!(crouch.height_fraction < stand.height_fraction - 0.1);
        assert!(crouch.extra_width > stand.extra_width + 0.03);
        for t in RobotType::ALL {
            // a static margin of 1.5 cm: the pose holds without help (the
            // 10 s of the wall) against the controller's small errors
            let m = static_margin(&crouch, t);
            assert!(m > 0.015, "crouch type {}: margin {m}", t.id());
            let m = static_margin(&stand, t);
            assert!(m > 0.015, "stand type {}: margin {m}", t.id());
            // the crouch's knees really bend more
            let c = crouch.targets(t).unwrap()[JointId::LeftKneePitch].unwrap();
            let s = stand.targets(t).unwrap()[JointId::LeftKneePitch].unwrap();
            assert!(c < s - 0.3, "{c} vs {s}");
        }
        // the margin test can fail: feet far ahead put the centre of mass
        // behind the heels
        let mut bad = crouch;
        bad.foot_forward = 0.1;
        assert!(static_margin(&bad, RobotType::ALL[0]) < 0.0);
    }

    #[test]
    fn a_pose_out_of_reach_is_an_error() {
        let mut p = LegPoseParams::builtin_stand().unwrap();
        p.height_fraction = 1.2;
        assert!(matches!(
            p.targets(RobotType::ALL[0]),
            Err(IkError::OutOfReach { .. })
        ));
    }

    #[test]
    fn the_pose_motion_ends_in_the_pose() {
        use crate::skills::keyframe::{BodyState, KeyframePlayer, Progress};
        let crouch = LegPoseParams::builtin_crouch().unwrap();
        let t = RobotType::ALL[3];
        let m = crouch.motion("crouch", t).unwrap();
        let mut player = KeyframePlayer::start(&m, t, false);
        let body = BodyState {
            angles: Joints::from_fn(|_| Some(0.0)),
            torso_tilt: 0.0,
            angular_speed: 0.0,
        };
        let mut last = None;
        for _ in 0..200 {
            let s = player.step(crate::skills::joint_control::CYCLE, &body);
            if s.progress == Progress::Finished {
                last = Some(s);
                break;
            }
        }
        let last = last.unwrap();
        assert_eq!(last.targets, crouch.targets(t).unwrap());
    }
}
