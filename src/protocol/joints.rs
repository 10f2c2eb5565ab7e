//! The NAO's hinge joints and a container generic over the value held per
//! joint (angle, speed, stiffness, ...), with left/right mirroring.
//!
//! Names and ranges: protocol.md §4 (perceptors `hj1`, `laj1` ...) and §7
//! (effectors `he1`, `lae1` ...). Type 4 adds the toes (`llj7`/`rlj7`).

use serde::{Deserialize, Serialize};

/// Every hinge joint of the heterogeneous NAO, in the order the container
/// stores them. The discriminant is the index into [`Joints::as_array`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum JointId {
    HeadYaw,
    HeadPitch,
    LeftShoulderPitch,
    LeftShoulderRoll,
    LeftElbowYaw,
    LeftElbowRoll,
    RightShoulderPitch,
    RightShoulderRoll,
    RightElbowYaw,
    RightElbowRoll,
    LeftHipYawPitch,
    LeftHipRoll,
    LeftHipPitch,
    LeftKneePitch,
    LeftAnklePitch,
    LeftAnkleRoll,
    LeftToePitch,
    RightHipYawPitch,
    RightHipRoll,
    RightHipPitch,
    RightKneePitch,
    RightAnklePitch,
    RightAnkleRoll,
    RightToePitch,
}

/// Number of joints of the largest body (type 4, with toes).
pub const JOINT_COUNT: usize = 24;

impl JointId {
    /// All joints in container order.
    pub const ALL: [JointId; JOINT_COUNT] = [
        JointId::HeadYaw,
        JointId::HeadPitch,
        JointId::LeftShoulderPitch,
        JointId::LeftShoulderRoll,
        JointId::LeftElbowYaw,
        JointId::LeftElbowRoll,
        JointId::RightShoulderPitch,
        JointId::RightShoulderRoll,
        JointId::RightElbowYaw,
        JointId::RightElbowRoll,
        JointId::LeftHipYawPitch,
        JointId::LeftHipRoll,
        JointId::LeftHipPitch,
        JointId::LeftKneePitch,
        JointId::LeftAnklePitch,
        JointId::LeftAnkleRoll,
        JointId::LeftToePitch,
        JointId::RightHipYawPitch,
        JointId::RightHipRoll,
        JointId::RightHipPitch,
        JointId::RightKneePitch,
        JointId::RightAnklePitch,
        JointId::RightAnkleRoll,
        JointId::RightToePitch,
    ];

    /// Index into the container's array.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Perceptor name in `(HJ (n NAME) (ax deg))`.
    pub const fn perceptor_name(self) -> &'static str {
        PERCEPTOR_NAMES[self as usize]
    }

    /// Effector name in `(NAME rad_per_s)`.
    pub const fn effector_name(self) -> &'static str {
        EFFECTOR_NAMES[self as usize]
    }

    /// The joint named `name` by the `HJ` perceptor.
    pub fn from_perceptor_name(name: &[u8]) -> Option<JointId> {
        // hj1 hj2 | [lr]aj1-4 | [lr]lj1-7, decoded without a table search
        let index = match name {
            [b'h', b'j', d @ b'1'..=b'2'] => usize::from(d - b'1'),
            [side @ (b'l' | b'r'), b'a', b'j', d @ b'1'..=b'4'] => {
                2 + usize::from(*side == b'r') * 4 + usize::from(d - b'1')
            }
            [side @ (b'l' | b'r'), b'l', b'j', d @ b'1'..=b'7'] => {
                10 + usize::from(*side == b'r') * 7 + usize::from(d - b'1')
            }
            _ => return None,
        };
        Some(JointId::ALL[index])
    }

    /// The joint named `name` as an effector.
    pub fn from_effector_name(name: &[u8]) -> Option<JointId> {
        EFFECTOR_NAMES
            .iter()
            .position(|n| n.as_bytes() == name)
            .map(|i| JointId::ALL[i])
    }

    /// The same joint on the other side of the body (head joints map to
    /// themselves).
    pub const fn mirrored(self) -> JointId {
        let i = self as usize;
        let m = match i {
            0 | 1 => i,
            2..=5 => i + 4,
            6..=9 => i - 4,
            10..=16 => i + 7,
            _ => i - 7,
        };
        JointId::ALL[m]
    }

    /// Whether the joint's angle changes sign when a motion is mirrored to
    /// the other side: the roll and yaw joints do, pitch joints do not. The
    /// hip yaw-pitch joints share one motor-like axis per side that is itself
    /// mirrored in the model, so their angles keep their sign.
    pub const fn mirror_flips_sign(self) -> bool {
        matches!(
            self,
            JointId::HeadYaw
                | JointId::LeftShoulderRoll
                | JointId::LeftElbowYaw
                | JointId::LeftElbowRoll
                | JointId::RightShoulderRoll
                | JointId::RightElbowYaw
                | JointId::RightElbowRoll
                | JointId::LeftHipRoll
                | JointId::LeftAnkleRoll
                | JointId::RightHipRoll
                | JointId::RightAnkleRoll
        )
    }

    /// Whether this joint exists only on the type-4 body.
    pub const fn is_toe(self) -> bool {
        matches!(self, JointId::LeftToePitch | JointId::RightToePitch)
    }

    /// Range of the joint in radians, (min, max), from protocol.md §7.
    pub fn range(self) -> (f64, f64) {
        let (lo, hi) = RANGES_DEG[self as usize];
        (lo.to_radians(), hi.to_radians())
    }
}

const PERCEPTOR_NAMES: [&str; JOINT_COUNT] = [
    "hj1", "hj2", "laj1", "laj2", "laj3", "laj4", "raj1", "raj2", "raj3", "raj4", "llj1", "llj2",
    "llj3", "llj4", "llj5", "llj6", "llj7", "rlj1", "rlj2", "rlj3", "rlj4", "rlj5", "rlj6", "rlj7",
];

const EFFECTOR_NAMES: [&str; JOINT_COUNT] = [
    "he1", "he2", "lae1", "lae2", "lae3", "lae4", "rae1", "rae2", "rae3", "rae4", "lle1", "lle2",
    "lle3", "lle4", "lle5", "lle6", "lle7", "rle1", "rle2", "rle3", "rle4", "rle5", "rle6", "rle7",
];

/// Joint ranges in degrees (protocol.md §7, from RSG/naoleg.rsg, naoarm.rsg).
const RANGES_DEG: [(f64, f64); JOINT_COUNT] = [
    (-120.0, 120.0),
    (-45.0, 45.0),
    (-120.0, 120.0),
    (-1.0, 95.0),
    (-120.0, 120.0),
    (-90.0, 1.0),
    (-120.0, 120.0),
    (-95.0, 1.0),
    (-120.0, 120.0),
    (-1.0, 90.0),
    (-90.0, 1.0),
    (-25.0, 45.0),
    (-25.0, 100.0),
    (-130.0, 1.0),
    (-45.0, 75.0),
    (-45.0, 25.0),
    (-1.0, 70.0),
    (-90.0, 1.0),
    (-45.0, 25.0),
    (-25.0, 100.0),
    (-130.0, 1.0),
    (-45.0, 75.0),
    (-25.0, 45.0),
    (-1.0, 70.0),
];

/// One value per joint. Generic so that the same container carries angles,
/// speeds, gains or flags; `Joints<Option<f64>>` is what a perception holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Joints<T> {
    values: [T; JOINT_COUNT],
}

impl<T: Default + Copy> Default for Joints<T> {
    fn default() -> Self {
        Joints {
            values: [T::default(); JOINT_COUNT],
        }
    }
}

impl<T> Joints<T> {
    /// A container with `f(joint)` for every joint.
    pub fn from_fn(mut f: impl FnMut(JointId) -> T) -> Self {
        Joints {
            values: JointId::ALL.map(&mut f),
        }
    }

    /// The values in [`JointId::ALL`] order.
    pub fn as_array(&self) -> &[T; JOINT_COUNT] {
        &self.values
    }

    /// Every joint with its value.
    pub fn iter(&self) -> impl Iterator<Item = (JointId, &T)> {
        JointId::ALL.iter().copied().zip(self.values.iter())
    }

    /// A container of `f(joint, value)`.
    pub fn map<U>(&self, mut f: impl FnMut(JointId, &T) -> U) -> Joints<U> {
        Joints::from_fn(|j| f(j, &self.values[j.index()]))
    }
}

impl<T: Copy + std::ops::Neg<Output = T>> Joints<T> {
    /// The same posture for the mirrored body: left and right swap, and roll
    /// and yaw angles change sign (see [`JointId::mirror_flips_sign`]).
    pub fn mirrored(&self) -> Self {
        Joints::from_fn(|j| {
            let v = self.values[j.mirrored().index()];
            if j.mirror_flips_sign() {
                -v
            } else {
                v
            }
        })
    }
}

impl<T> std::ops::Index<JointId> for Joints<T> {
    type Output = T;
    fn index(&self, joint: JointId) -> &T {
        &self.values[joint.index()]
    }
}

impl<T> std::ops::IndexMut<JointId> for Joints<T> {
    fn index_mut(&mut self, joint: JointId) -> &mut T {
        &mut self.values[joint.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for j in JointId::ALL {
            assert_eq!(
                JointId::from_perceptor_name(j.perceptor_name().as_bytes()),
                Some(j)
            );
            assert_eq!(
                JointId::from_effector_name(j.effector_name().as_bytes()),
                Some(j)
            );
        }
        assert_eq!(JointId::from_perceptor_name(b"llj8"), None);
    }

    #[test]
    fn mirroring_is_an_involution_and_swaps_sides() {
        for j in JointId::ALL {
            assert_eq!(j.mirrored().mirrored(), j);
            let name = j.effector_name();
            let m = j.mirrored().effector_name();
            if name.starts_with('h') {
                assert_eq!(name, m);
            } else {
                assert_ne!(&name[..1], &m[..1]);
                assert_eq!(&name[1..], &m[1..]);
            }
        }
    }

    #[test]
    fn mirrored_ranges_are_consistent() {
        // A mirrored range of a sign-flipping joint is the negated range of
        // its partner; pitch joints share their range.
        for j in JointId::ALL {
            let (lo, hi) = j.range();
            let (mlo, mhi) = j.mirrored().range();
            if j.mirror_flips_sign() {
                approx::assert_abs_diff_eq!(lo, -mhi, epsilon = 1e-12);
                approx::assert_abs_diff_eq!(hi, -mlo, epsilon = 1e-12);
            } else {
                approx::assert_abs_diff_eq!(lo, mlo, epsilon = 1e-12);
                approx::assert_abs_diff_eq!(hi, mhi, epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn mirrored_posture() {
        let mut p = Joints::<f64>::default();
        p[JointId::LeftHipRoll] = 0.2;
        p[JointId::LeftKneePitch] = -1.0;
        let m = p.mirrored();
        assert_eq!(m[JointId::RightHipRoll], -0.2);
        assert_eq!(m[JointId::RightKneePitch], -1.0);
        assert_eq!(m[JointId::LeftHipRoll], 0.0);
        assert_eq!(m.mirrored(), p);
    }
}
