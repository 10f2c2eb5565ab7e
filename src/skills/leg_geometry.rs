//! Leg geometry of the five heterogeneous NAO bodies, derived from the
//! server's scene files (rcssserver3d `data/rsg/agent/nao/naoleg.rsg`,
//! `naolegtoe.rsg`, and the `NaoType` table in `naorobottypes.rb`).
//!
//! # Frames
//!
//! The scene files use a body frame with **x right, y forward, z up**. This
//! crate's torso frame is **x forward, y left, z up** with its origin at the
//! torso box centre; a scene-file vector `(a, b, c)` is `(b, -a, c)` here.
//! Consequences for the hinge axes (all joints turn the child body by `+angle`
//! about the axis, right-handed, as ODE's hinge does; the knee range
//! -130..1 deg with axis scene +x only lets the shank fold backwards under
//! this convention, which pins the sign):
//!
//! | joint | scene axis | torso-frame axis |
//! |---|---|---|
//! | hip yaw-pitch (lj1) | (-0.7071, 0, ∓0.7071) | (0, 0.7071, ∓0.7071) (left -, right +) |
//! | hip roll (lj2), ankle roll (lj6) | (0, 1, 0) | (1, 0, 0) |
//! | hip pitch (lj3), knee (lj4), ankle pitch (lj5) | (1, 0, 0) | (0, -1, 0) |
//!
//! So a positive pitch angle swings the child forward (hip flexion, knee
//! hyperextension, toes up) and a positive roll angle swings it to the left.
//!
//! # Points of the chain (left leg; the right leg mirrors y)
//!
//! - hip: all three hip axes meet at `Hip1RelTorso` = scene (±X, -0.01, -0.115)
//!   (lj1 and lj2 anchored at the hip bodies' centres, lj3 at `-ThighRelHip2`
//!   from the thigh, which is the same point).
//! - knee: the lj4 anchor, shank + (0, -0.01, 0.045), so hip + scene
//!   (0, 0.005, ThighRelHip2_Z - 0.08): 5 mm ahead of the hip.
//! - ankle pitch axis (lj5): knee + (0, 0, AnkleRelShank_Z - 0.045).
//! - ankle roll axis (lj6): anchored at foot + (0, -0.03, 0.035) = ankle +
//!   (0, ·, -0.005): the roll axis runs 5 mm *below* the pitch axis (its
//!   offset along the roll axis itself does not matter).
//! - sole: the foot box (0.02 high) centre is 0.04 below the ankle, so the sole
//!   is 0.05 below the pitch axis. The toe box of type 4 has its bottom in the
//!   same plane.
//!
//! The **foot frame** of this crate: origin on the sole, straight below the
//! ankle pitch axis; axes parallel to the torso frame when all leg joints are
//! zero. In the zero pose the sole lies 0.385 m below the torso centre for
//! type 0 (protocol.md §3), which a test checks.

use nalgebra::Vector3;

use crate::protocol::{JointId, RobotType};

/// Which leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 for the left side (torso +y), -1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// The six leg joints of this side, hip to ankle.
    pub fn leg_joints(self) -> [JointId; 6] {
        match self {
            Side::Left => [
                JointId::LeftHipYawPitch,
                JointId::LeftHipRoll,
                JointId::LeftHipPitch,
                JointId::LeftKneePitch,
                JointId::LeftAnklePitch,
                JointId::LeftAnkleRoll,
            ],
            Side::Right => [
                JointId::RightHipYawPitch,
                JointId::RightHipRoll,
                JointId::RightHipPitch,
                JointId::RightKneePitch,
                JointId::RightAnklePitch,
                JointId::RightAnkleRoll,
            ],
        }
    }
}

/// The raw numbers of the scene files for one type, scene frame (x right,
/// y forward, z up), metres. Kept apart from [`LegGeometry`] so that the
/// derivation itself is visible and tested.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneLegParams {
    /// `NaoType[t]['Hip1RelTorso_X']` (the left leg uses `-X`).
    pub hip1_rel_torso_x: f64,
    /// `Hip1RelTorso_Y`, fixed in naoleg.rsg.
    pub hip1_rel_torso_y: f64,
    /// `NaoType[t]['Hip1RelTorso_Z']`.
    pub hip1_rel_torso_z: f64,
    /// `ThighRelHip2_Y` and `NaoType[t]['ThighRelHip2_Z']`.
    pub thigh_rel_hip2: (f64, f64),
    /// `ShankRelThigh_Y`, `ShankRelThigh_Z`.
    pub shank_rel_thigh: (f64, f64),
    /// lj4 anchor relative to the shank (y, z).
    pub knee_anchor_rel_shank: (f64, f64),
    /// `AnkleRelShank_Y` and `NaoType[t]['AnkleRelShank_Z']`.
    pub ankle_rel_shank: (f64, f64),
    /// `FootRelAnkle_Z`.
    pub foot_rel_ankle_z: f64,
    /// lj6 anchor relative to the foot, z.
    pub ankle_roll_anchor_rel_foot_z: f64,
    /// Half the foot box height (`FootSizeZ / 2`).
    pub foot_half_height: f64,
}

impl SceneLegParams {
    /// The values for one robot type, copied from the scene files.
    pub fn for_type(robot_type: RobotType) -> SceneLegParams {
        // (Hip1RelTorso_X, ThighRelHip2_Z, AnkleRelShank_Z) per type,
        // naorobottypes.rb; everything else is shared (naoleg.rsg).
        let (hip_x, thigh_z, ankle_z) = match robot_type.id() {
            1 => (0.055, -0.05832, -0.07332),
            3 => (0.072954143, -0.067868424, -0.082868424),
            _ => (0.055, -0.04, -0.055),
        };
        SceneLegParams {
            hip1_rel_torso_x: hip_x,
            hip1_rel_torso_y: -0.01,
            hip1_rel_torso_z: -0.115,
            thigh_rel_hip2: (0.01, thigh_z),
            shank_rel_thigh: (0.005, -0.125),
            knee_anchor_rel_shank: (-0.01, 0.045),
            ankle_rel_shank: (-0.01, ankle_z),
            foot_rel_ankle_z: -0.04,
            ankle_roll_anchor_rel_foot_z: 0.035,
            foot_half_height: 0.01,
        }
    }
}

/// The leg chain of one type in the torso frame (x forward, y left, z up),
/// for the **left** leg; the right leg is its mirror image in y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegGeometry {
    /// Hip joint centre relative to the torso centre (left leg).
    pub hip_offset: Vector3<f64>,
    /// Hip centre to knee axis, in the thigh frame (x forward, z up).
    pub hip_to_knee: Vector3<f64>,
    /// Knee axis to ankle pitch axis, straight down the shank, m.
    pub shank_length: f64,
    /// Ankle pitch axis to ankle roll axis, straight down, m.
    pub ankle_roll_drop: f64,
    /// Ankle roll axis to the sole, straight down in the foot frame, m.
    pub sole_drop: f64,
    /// Centre of the sole (whole foot incl. toe) ahead of the foot frame's
    /// origin, m: where a walk wants its centre of pressure.
    pub sole_centre_x: f64,
}

impl LegGeometry {
    /// Derives the chain from the scene-file numbers (see the module docs).
    pub fn from_scene(p: &SceneLegParams) -> LegGeometry {
        let knee_y = p.thigh_rel_hip2.0 + p.shank_rel_thigh.0 + p.knee_anchor_rel_shank.0;
        let knee_z = p.thigh_rel_hip2.1 + p.shank_rel_thigh.1 + p.knee_anchor_rel_shank.1;
        // ankle relative to the knee: (shank - knee anchor) + ankle offset
        let ankle_y = -p.knee_anchor_rel_shank.0 + p.ankle_rel_shank.0;
        let ankle_z = -p.knee_anchor_rel_shank.1 + p.ankle_rel_shank.1;
        debug_assert!(ankle_y.abs() < 1e-12, "the shank is straight in every type");
        let roll_axis_z = p.foot_rel_ankle_z + p.ankle_roll_anchor_rel_foot_z;
        let sole_z = p.foot_rel_ankle_z - p.foot_half_height;
        // The sole (foot box, plus the toe box of type 4) is 0.16 long and
        // starts 0.05 behind the ankle in every type: naoleg.rsg puts the
        // 0.16 box centre 0.03 ahead; naolegtoe.rsg a 0.1245 box centre at
        // 0.01224 and the 0.0355 toe in front of it.
        let sole_centre_x = 0.16 * 0.5 - 0.05;
        LegGeometry {
            // scene (a, b, c) -> torso (b, -a, c); the left hip is at scene -X
            hip_offset: Vector3::new(p.hip1_rel_torso_y, p.hip1_rel_torso_x, p.hip1_rel_torso_z),
            hip_to_knee: Vector3::new(knee_y, 0.0, knee_z),
            shank_length: -ankle_z,
            ankle_roll_drop: -roll_axis_z,
            sole_drop: roll_axis_z - sole_z,
            sole_centre_x,
        }
    }

    pub fn for_type(robot_type: RobotType) -> LegGeometry {
        LegGeometry::from_scene(&SceneLegParams::for_type(robot_type))
    }

    /// Hip centre of one side in the torso frame.
    pub fn hip(&self, side: Side) -> Vector3<f64> {
        Vector3::new(
            self.hip_offset.x,
            side.sign() * self.hip_offset.y,
            self.hip_offset.z,
        )
    }

    /// Hip-to-knee distance (the thigh's effective length), m.
    pub fn thigh_length(&self) -> f64 {
        self.hip_to_knee.norm()
    }

    /// Height of the torso centre over the sole with all leg joints at zero.
    pub fn zero_pose_height(&self) -> f64 {
        -self.hip_offset.z - self.hip_to_knee.z
            + self.shank_length
            + self.ankle_roll_drop
            + self.sole_drop
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn segment_lengths_match_the_type_table() {
        // protocol.md §3: thigh (hip to knee) and shank (knee to ankle), read
        // off the server's scene files independently of this derivation.
        let table = [
            (0.12, 0.10, 0.055),
            (0.13832, 0.11832, 0.055),
            (0.12, 0.10, 0.055),
            (0.14787, 0.12787, 0.072954143),
            (0.12, 0.10, 0.055),
        ];
        for (t, &(thigh, shank, half_hip)) in RobotType::ALL.iter().zip(&table) {
            let g = LegGeometry::for_type(*t);
            // the table rounds to five digits
            assert_abs_diff_eq!(-g.hip_to_knee.z, thigh, epsilon = 5e-6);
            assert_abs_diff_eq!(g.hip_to_knee.x, 0.005, epsilon = 1e-12);
            assert_abs_diff_eq!(g.shank_length, shank, epsilon = 5e-6);
            assert_abs_diff_eq!(g.hip(Side::Left).y, half_hip, epsilon = 1e-12);
            assert_abs_diff_eq!(g.hip(Side::Right).y, -half_hip, epsilon = 1e-12);
            assert_abs_diff_eq!(g.ankle_roll_drop, 0.005, epsilon = 1e-12);
            assert_abs_diff_eq!(g.sole_drop, 0.045, epsilon = 1e-12);
        }
    }

    #[test]
    fn zero_pose_height_of_type_0() {
        // protocol.md §3: 0.385 m from the torso centre to the soles.
        let g = LegGeometry::for_type(RobotType::ALL[0]);
        assert_abs_diff_eq!(g.zero_pose_height(), 0.385, epsilon = 1e-9);
        // longer legs stand taller by the extra thigh and shank length
        let g1 = LegGeometry::for_type(RobotType::ALL[1]);
        assert_abs_diff_eq!(
            g1.zero_pose_height() - g.zero_pose_height(),
            0.01832 * 2.0,
            epsilon = 1e-9
        );
    }

    #[test]
    fn leg_joints_mirror() {
        for (l, r) in Side::Left
            .leg_joints()
            .iter()
            .zip(Side::Right.leg_joints().iter())
        {
            assert_eq!(l.mirrored(), *r);
        }
    }
}
