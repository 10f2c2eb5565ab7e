//! The standing pose: the base posture of the walk and the kicks, and what
//! a player holds before any other skill runs. Angles live in
//! `params/stand.toml`, never in code.

use std::path::Path;

use serde::Deserialize;

use crate::protocol::{JointId, Joints};

/// A posture given for the left side and the head; the right side is its
/// mirror image. Degrees in the file, radians in [`StandPose::targets`].
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StandPose {
    pub head_yaw_deg: f64,
    pub head_pitch_deg: f64,
    pub shoulder_pitch_deg: f64,
    pub shoulder_roll_deg: f64,
    pub elbow_yaw_deg: f64,
    pub elbow_roll_deg: f64,
    pub hip_yaw_pitch_deg: f64,
    pub hip_roll_deg: f64,
    pub hip_pitch_deg: f64,
    pub knee_pitch_deg: f64,
    pub ankle_pitch_deg: f64,
    pub ankle_roll_deg: f64,
    pub toe_pitch_deg: f64,
}

/// The built-in copy of `params/stand.toml`, for tools that run without the
/// data folder (replay). The agent reads the file.
pub const DEFAULT_STAND_TOML: &str = include_str!("../../params/stand.toml");

impl StandPose {
    /// Reads a pose file; errors name the file, line and field.
    pub fn load(path: &Path) -> Result<StandPose, crate::data_file::ConfigError> {
        crate::data_file::load_toml(path)
    }

    pub fn builtin() -> StandPose {
        // The built-in file is part of the crate and covered by a test.
        toml::from_str(DEFAULT_STAND_TOML).unwrap_or_else(|_| StandPose::zero())
    }

    fn zero() -> StandPose {
        StandPose {
            head_yaw_deg: 0.0,
            head_pitch_deg: 0.0,
            shoulder_pitch_deg: 0.0,
            shoulder_roll_deg: 0.0,
            elbow_yaw_deg: 0.0,
            elbow_roll_deg: 0.0,
            hip_yaw_pitch_deg: 0.0,
            hip_roll_deg: 0.0,
            hip_pitch_deg: 0.0,
            knee_pitch_deg: 0.0,
            ankle_pitch_deg: 0.0,
            ankle_roll_deg: 0.0,
            toe_pitch_deg: 0.0,
        }
    }

    /// Joint targets in radians for every joint.
    pub fn targets(&self) -> Joints<Option<f64>> {
        let mut left = Joints::<f64>::default();
        left[JointId::HeadYaw] = self.head_yaw_deg;
        left[JointId::HeadPitch] = self.head_pitch_deg;
        left[JointId::LeftShoulderPitch] = self.shoulder_pitch_deg;
        left[JointId::LeftShoulderRoll] = self.shoulder_roll_deg;
        left[JointId::LeftElbowYaw] = self.elbow_yaw_deg;
        left[JointId::LeftElbowRoll] = self.elbow_roll_deg;
        left[JointId::LeftHipYawPitch] = self.hip_yaw_pitch_deg;
        left[JointId::LeftHipRoll] = self.hip_roll_deg;
        left[JointId::LeftHipPitch] = self.hip_pitch_deg;
        left[JointId::LeftKneePitch] = self.knee_pitch_deg;
        left[JointId::LeftAnklePitch] = self.ankle_pitch_deg;
        left[JointId::LeftAnkleRoll] = self.ankle_roll_deg;
        left[JointId::LeftToePitch] = self.toe_pitch_deg;
        let right = left.mirrored();
        Joints::from_fn(|j| {
            let name = j.effector_name();
            let deg = if name.starts_with('r') {
                right[j]
            } else {
                left[j]
            };
            Some(deg.to_radians())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_file_parses_and_is_symmetric() {
        let pose: StandPose = toml::from_str(DEFAULT_STAND_TOML).unwrap();
        let t = pose.targets();
        let values = Joints::from_fn(|j| t[j].unwrap());
        let mirrored = values.mirrored();
        for j in JointId::ALL {
            approx::assert_abs_diff_eq!(mirrored[j], values[j], epsilon = 1e-12);
        }
        for j in JointId::ALL {
            let (lo, hi) = j.range();
            let v = t[j].unwrap();
            assert!(v >= lo && v <= hi, "{j:?} {v} outside its range");
        }
    }

    #[test]
    fn unknown_field_is_an_error() {
        let bad = format!("{DEFAULT_STAND_TOML}\nwobble = 1.0\n");
        assert!(toml::from_str::<StandPose>(&bad).is_err());
    }
}
