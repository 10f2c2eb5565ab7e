//! The five heterogeneous NAO bodies of rcssserver3d 0.7.2 as data: link
//! offsets, joint anchors and axes, body sizes, joint ranges and speeds.
//!
//! Source: `rcssserver3d/data/rsg/agent/nao/` of the server —
//! `nao_hetero.rsg` (torso), `naoneckhead.rsg` (neck, head, camera),
//! `naoarm.rsg` (arms), `naoleg.rsg` (legs of types 0-3), `naolegtoe.rsg`
//! (type 4 legs with toes) — with the per-type values of
//! `rcssserver3d/naorobottypes.rb` (`NaoType`; protocol.md §3).
//!
//! # Frames
//!
//! The rsg files use a body frame with +x right, +y forward, +z up. This crate
//! uses the conventional **torso frame: x forward, y left, z up**, origin at
//! the torso box centre. Every vector here is already converted:
//! `ours = (model.y, -model.x, model.z)` ([`from_rsg`]).
//!
//! In the zero pose no body is rotated against the torso, so each body's
//! place is just an offset from its parent's centre, and every hinge joint
//! is given (as in the rsg files) by an anchor relative to the child body's
//! centre and an axis. The joint angle is the child's right-handed rotation
//! about the axis relative to the parent (ODE hinge convention; e.g. head
//! pitch about +right is positive when looking up, protocol.md §7).

use nalgebra::Vector3;

use crate::protocol::{JointId, RobotType};

/// A vector from the rsg body frame (+x right, +y forward, +z up) into the
/// torso frame of this crate (+x forward, +y left, +z up).
pub const fn from_rsg(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(y, -x, z)
}

/// Every rigid body of the heterogeneous NAO. The discriminant indexes
/// [`RobotModel::links`]. Parents come before their children.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Body {
    Torso,
    Neck,
    Head,
    LeftShoulder,
    LeftUpperArm,
    LeftElbow,
    LeftLowerArm,
    RightShoulder,
    RightUpperArm,
    RightElbow,
    RightLowerArm,
    LeftHip1,
    LeftHip2,
    LeftThigh,
    LeftShank,
    LeftAnkle,
    LeftFoot,
    LeftToe,
    RightHip1,
    RightHip2,
    RightThigh,
    RightShank,
    RightAnkle,
    RightFoot,
    RightToe,
}

/// Number of bodies of the largest (type 4) robot.
pub const BODY_COUNT: usize = 25;

impl Body {
    pub const ALL: [Body; BODY_COUNT] = [
        Body::Torso,
        Body::Neck,
        Body::Head,
        Body::LeftShoulder,
        Body::LeftUpperArm,
        Body::LeftElbow,
        Body::LeftLowerArm,
        Body::RightShoulder,
        Body::RightUpperArm,
        Body::RightElbow,
        Body::RightLowerArm,
        Body::LeftHip1,
        Body::LeftHip2,
        Body::LeftThigh,
        Body::LeftShank,
        Body::LeftAnkle,
        Body::LeftFoot,
        Body::LeftToe,
        Body::RightHip1,
        Body::RightHip2,
        Body::RightThigh,
        Body::RightShank,
        Body::RightAnkle,
        Body::RightFoot,
        Body::RightToe,
    ];

    pub const fn index(self) -> usize {
        self as usize
    }
}

/// The shape of a body's collider, for contact and height reasoning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Full box lengths along the torso-frame axes (x forward, y left, z up).
    Box(Vector3<f64>),
    Sphere(f64),
    /// Bodies without a collider (the small joint spheres and the neck).
    None,
}

/// How a body hangs on its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    pub body: Body,
    /// `None` only for the torso.
    pub parent: Option<Body>,
    /// The hinge between parent and this body; `None` for the torso and for
    /// the toes of types 0-3 (absent bodies, see [`Link::present`]).
    pub joint: Option<JointId>,
    /// Body centre minus parent centre in the zero pose, torso frame, m.
    pub offset: Vector3<f64>,
    /// Joint anchor relative to this body's centre, torso frame, m.
    pub anchor: Vector3<f64>,
    /// Joint axis (unit), torso frame.
    pub axis: Vector3<f64>,
    pub shape: Shape,
    /// Whether this body exists on this robot type (toes: type 4 only).
    pub present: bool,
    pub mass: f64,
}

/// The per-type numbers of `naorobottypes.rb` (protocol.md §3 table).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TypeParams {
    /// `Hip1RelTorso_X`: half the hip width, m.
    pub hip1_rel_torso_x: f64,
    /// `Hip1RelTorso_Z`, m.
    pub hip1_rel_torso_z: f64,
    /// `ThighRelHip2_Z`, m.
    pub thigh_rel_hip2_z: f64,
    /// `AnkleRelShank_Z`, m.
    pub ankle_rel_shank_z: f64,
    /// `ElbowRelUpperArm_Y`, m.
    pub elbow_rel_upper_arm_y: f64,
    /// `lj5_max_abs_speed`, rad/s.
    pub ankle_pitch_max_speed: f64,
    /// `lj6_max_abs_speed`, rad/s.
    pub ankle_roll_max_speed: f64,
    /// `ToeLength` (type 4 only), m.
    pub toe_length: Option<f64>,
}

/// `$MaxAbsJointSpeed` of the rsg files: pi * 351.77 / 180 rad/s, with the
/// files' own 8-digit pi.
#[allow(clippy::approx_constant)]
pub const DEFAULT_MAX_SPEED: f64 = 3.14159265 * (351.77 / 180.0);

impl TypeParams {
    /// The `NaoType` table of `rcssserver3d/naorobottypes.rb`.
    pub const fn of(t: u8) -> TypeParams {
        let base = TypeParams {
            hip1_rel_torso_x: 0.055,
            hip1_rel_torso_z: -0.115,
            thigh_rel_hip2_z: -0.04,
            ankle_rel_shank_z: -0.055,
            elbow_rel_upper_arm_y: 0.07,
            ankle_pitch_max_speed: 6.1395,
            ankle_roll_max_speed: 6.1395,
            toe_length: None,
        };
        match t {
            1 => TypeParams {
                thigh_rel_hip2_z: -0.05832,
                ankle_rel_shank_z: -0.07332,
                elbow_rel_upper_arm_y: 0.10664,
                ..base
            },
            2 => TypeParams {
                ankle_pitch_max_speed: 8.80667,
                ankle_roll_max_speed: 3.47234,
                ..base
            },
            3 => TypeParams {
                hip1_rel_torso_x: 0.072954143,
                thigh_rel_hip2_z: -0.067868424,
                ankle_rel_shank_z: -0.082868424,
                elbow_rel_upper_arm_y: 0.125736848,
                ..base
            },
            4 => TypeParams {
                toe_length: Some(0.035517656),
                ..base
            },
            _ => base,
        }
    }
}

/// One robot type's body as data.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotModel {
    pub robot_type: RobotType,
    /// The rsg files the numbers come from.
    pub source: &'static str,
    pub params: TypeParams,
    /// Indexed by [`Body::index`]; parents before children.
    pub links: [Link; BODY_COUNT],
    /// Head pitch anchor below the head centre, m (`naoneckhead.rsg`:
    /// anchor 0 0 -0.005); the camera is the head centre.
    pub head_radius: f64,
}

impl RobotModel {
    /// The model of robot type `t`.
    pub fn new(t: RobotType) -> RobotModel {
        let p = TypeParams::of(t.id());
        let mut links = [Link {
            body: Body::Torso,
            parent: None,
            joint: None,
            offset: Vector3::zeros(),
            anchor: Vector3::zeros(),
            axis: Vector3::z(),
            // nao_hetero.rsg: box 0.1 x 0.1 x 0.18 (model x, y, z).
            shape: Shape::Box(from_rsg(0.1, 0.1, 0.18).abs()),
            present: true,
            mass: 1.2171,
        }; BODY_COUNT];
        let mut set = |body: Body,
                       parent: Body,
                       joint: Option<JointId>,
                       offset: Vector3<f64>,
                       anchor: Vector3<f64>,
                       axis: Vector3<f64>,
                       shape: Shape,
                       present: bool,
                       mass: f64| {
            links[body.index()] = Link {
                body,
                parent: Some(parent),
                joint,
                offset,
                anchor,
                axis: axis.normalize(),
                shape,
                present,
                mass,
            };
        };
        let boxed = |x: f64, y: f64, z: f64| Shape::Box(from_rsg(x, y, z).abs());

        // naoneckhead.rsg
        set(
            Body::Neck,
            Body::Torso,
            Some(JointId::HeadYaw),
            from_rsg(0.0, 0.0, 0.09),
            Vector3::zeros(),
            from_rsg(0.0, 0.0, 1.0),
            Shape::None,
            true,
            0.05,
        );
        set(
            Body::Head,
            Body::Neck,
            Some(JointId::HeadPitch),
            from_rsg(0.0, 0.0, 0.065),
            from_rsg(0.0, 0.0, -0.005),
            from_rsg(1.0, 0.0, 0.0),
            Shape::Sphere(0.065),
            true,
            0.35,
        );

        // naoarm.rsg; LRFactor = -1 for the left side, +1 for the right.
        // Body::ALL and JointId::ALL list each limb's bodies and joints in
        // chain order: left arm 3..7 / 2..6, right arm 7..11 / 6..10.
        for (lr, bodies, joints) in [
            (-1.0, &Body::ALL[3..7], &JointId::ALL[2..6]),
            (1.0, &Body::ALL[7..11], &JointId::ALL[6..10]),
        ] {
            set(
                bodies[0],
                Body::Torso,
                Some(joints[0]),
                from_rsg(lr * 0.098, 0.0, 0.075),
                Vector3::zeros(),
                from_rsg(1.0, 0.0, 0.0),
                Shape::None,
                true,
                0.07,
            );
            set(
                bodies[1],
                bodies[0],
                Some(joints[1]),
                from_rsg(lr * 0.01, 0.02, 0.0),
                from_rsg(-lr * 0.01, -0.02, 0.0),
                from_rsg(0.0, 0.0, 1.0),
                boxed(0.07, 0.08, 0.06),
                true,
                0.15,
            );
            set(
                bodies[2],
                bodies[1],
                Some(joints[2]),
                from_rsg(-lr * 0.01, p.elbow_rel_upper_arm_y, 0.009),
                Vector3::zeros(),
                from_rsg(0.0, 1.0, 0.0),
                Shape::None,
                true,
                0.035,
            );
            set(
                bodies[3],
                bodies[2],
                Some(joints[3]),
                from_rsg(0.0, 0.05, 0.0),
                from_rsg(0.0, -0.05, 0.0),
                from_rsg(0.0, 0.0, 1.0),
                boxed(0.05, 0.11, 0.05),
                true,
                0.2,
            );
        }

        // naoleg.rsg / naolegtoe.rsg.
        let toe = p.toe_length;
        let foot_len = 0.16 - toe.unwrap_or(0.0);
        let foot_rel_ankle_y = match toe {
            Some(_) => foot_len * 0.5 - 0.05,
            None => 0.03,
        };
        // Legs: left 11..18 / 10..17, right 18..25 / 17..24.
        for (lr, b, j) in [
            (-1.0, &Body::ALL[11..18], &JointId::ALL[10..17]),
            (1.0, &Body::ALL[18..25], &JointId::ALL[17..24]),
        ] {
            // The files' axis literally; `set` normalizes it.
            #[allow(clippy::approx_constant)]
            let yaw_pitch_axis = from_rsg(-0.7071, 0.0, lr * 0.7071);
            set(
                b[0],
                Body::Torso,
                Some(j[0]),
                from_rsg(lr * p.hip1_rel_torso_x, -0.01, p.hip1_rel_torso_z),
                Vector3::zeros(),
                yaw_pitch_axis,
                Shape::None,
                true,
                0.09,
            );
            set(
                b[1],
                b[0],
                Some(j[1]),
                Vector3::zeros(),
                Vector3::zeros(),
                from_rsg(0.0, 1.0, 0.0),
                Shape::None,
                true,
                0.125,
            );
            set(
                b[2],
                b[1],
                Some(j[2]),
                from_rsg(0.0, 0.01, p.thigh_rel_hip2_z),
                from_rsg(0.0, -0.01, -p.thigh_rel_hip2_z),
                from_rsg(1.0, 0.0, 0.0),
                boxed(0.07, 0.07, 0.14),
                true,
                0.275,
            );
            set(
                b[3],
                b[2],
                Some(j[3]),
                from_rsg(0.0, 0.005, -0.125),
                from_rsg(0.0, -0.01, 0.045),
                from_rsg(1.0, 0.0, 0.0),
                boxed(0.08, 0.07, 0.11),
                true,
                0.225,
            );
            set(
                b[4],
                b[3],
                Some(j[4]),
                from_rsg(0.0, -0.01, p.ankle_rel_shank_z),
                Vector3::zeros(),
                from_rsg(1.0, 0.0, 0.0),
                Shape::None,
                true,
                0.125,
            );
            let toe_ratio = toe.map_or(0.0, |t| t / 0.16 * 0.5);
            set(
                b[5],
                b[4],
                Some(j[5]),
                from_rsg(0.0, foot_rel_ankle_y, -0.04),
                from_rsg(0.0, -0.03, 0.035),
                from_rsg(0.0, 1.0, 0.0),
                boxed(0.08, foot_len, 0.02),
                true,
                (1.0 - toe_ratio) * 0.2,
            );
            let tl = toe.unwrap_or(0.0);
            set(
                b[6],
                b[5],
                toe.map(|_| j[6]),
                from_rsg(0.0, 0.16 * 0.5, -0.005),
                from_rsg(0.0, -0.5 * tl, -0.005),
                from_rsg(1.0, 0.0, 0.0),
                if toe.is_some() {
                    boxed(0.08, tl, 0.01)
                } else {
                    Shape::None
                },
                toe.is_some(),
                toe_ratio * 0.2,
            );
        }
        RobotModel {
            robot_type: t,
            source: if t.has_toes() {
                "rcssserver3d/data/rsg/agent/nao/{nao_hetero,naoneckhead,naoarm,naolegtoe}.rsg + naorobottypes.rb"
            } else {
                "rcssserver3d/data/rsg/agent/nao/{nao_hetero,naoneckhead,naoarm,naoleg}.rsg + naorobottypes.rb"
            },
            params: p,
            links,
            head_radius: 0.065,
        }
    }

    pub fn link(&self, b: Body) -> &Link {
        &self.links[b.index()]
    }

    /// Joint range (min, max) in radians (protocol.md §7).
    pub fn joint_range(&self, j: JointId) -> (f64, f64) {
        j.range()
    }

    /// Largest joint speed the server allows, rad/s.
    pub fn max_joint_speed(&self, j: JointId) -> f64 {
        match j {
            JointId::LeftAnklePitch | JointId::RightAnklePitch => self.params.ankle_pitch_max_speed,
            JointId::LeftAnkleRoll | JointId::RightAnkleRoll => self.params.ankle_roll_max_speed,
            _ => DEFAULT_MAX_SPEED,
        }
    }

    /// Total mass of the bodies present, kg.
    pub fn mass(&self) -> f64 {
        self.links
            .iter()
            .filter(|l| l.present)
            .map(|l| l.mass)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parents_precede_children() {
        for t in RobotType::ALL {
            let m = RobotModel::new(t);
            for (i, l) in m.links.iter().enumerate() {
                assert_eq!(l.body.index(), i);
                if let Some(p) = l.parent {
                    assert!(p.index() < i, "{:?}", l.body);
                }
            }
        }
    }

    #[test]
    fn limb_slices_name_the_right_bodies_and_joints() {
        let m = RobotModel::new(RobotType::new(4).unwrap());
        assert_eq!(
            m.link(Body::LeftLowerArm).joint,
            Some(JointId::LeftElbowRoll)
        );
        assert_eq!(
            m.link(Body::RightShoulder).joint,
            Some(JointId::RightShoulderPitch)
        );
        assert_eq!(m.link(Body::LeftHip1).joint, Some(JointId::LeftHipYawPitch));
        assert_eq!(m.link(Body::RightToe).joint, Some(JointId::RightToePitch));
        assert_eq!(m.link(Body::RightFoot).joint, Some(JointId::RightAnkleRoll));
        // Right limbs sit on the right (-y).
        assert!(m.link(Body::RightShoulder).offset.y < 0.0);
        assert!(m.link(Body::LeftHip1).offset.y > 0.0);
    }

    #[test]
    fn type_table_matches_protocol() {
        let m3 = RobotModel::new(RobotType::new(3).unwrap());
        assert_eq!(m3.params.hip1_rel_torso_x, 0.072954143);
        let m2 = RobotModel::new(RobotType::new(2).unwrap());
        assert_eq!(m2.max_joint_speed(JointId::LeftAnklePitch), 8.80667);
        assert!((m2.max_joint_speed(JointId::HeadYaw) - 6.1395).abs() < 1e-3);
        let m4 = RobotModel::new(RobotType::new(4).unwrap());
        assert!(m4.link(Body::LeftToe).present);
        assert!(!m2.link(Body::LeftToe).present);
        // protocol.md §3: type 0 weighs about 4.61 kg (torso + limbs + head).
        let m0 = RobotModel::new(RobotType::new(0).unwrap());
        assert!((m0.mass() - 4.61).abs() < 0.1, "{}", m0.mass());
    }
}
