//! The long kick's step fitted to where the ball lies.
//!
//! The rising-step long kicks (`tools/kick_long_gen.py --kind stepin`)
//! begin with a step: the support foot lifts and plants ahead ("plant"
//! frame), the body moves on over it, the kicking leg swings through. Their
//! travel turns on a few millimetres of the ball's place along the kick:
//! type 1's goes 12.2-12.4 m with the ball 0.2105-0.2135 m ahead of the
//! kicking toe at the start, 11.3 m at 0.209 m (lofted) and 10.7-11.0 m at
//! 0.220 m (flat) (docs/BENCHMARKS.md, issue 7, session 21), while the walk
//! leaves the ball where it stops, a standard deviation of about 2 mm. The
//! approach re-places a ball that lies too far off, but a re-placement
//! lands no nearer (narrowing the window to ±2.5 mm made type 1's kicks
//! shorter, 11.5 m). Since the ball's place is known to about 1 mm once the
//! vision's calibration offset is out (`world::vision_offset`), the kick
//! takes the rest in its step instead: a ball `d` farther than the motion
//! was searched for plants the support foot `d` farther, and the whole kick
//! moves with it.
//!
//! The plant frame's support sole (the right one in the file's left-foot
//! motion; mirrored with the motion for a right-foot kick) is moved along
//! its own forward axis by forward kinematics and inverse kinematics of the
//! type's leg ([`crate::skills::leg_kinematics`]), its height and
//! orientation kept.

use crate::protocol::RobotType;
use crate::skills::keyframe::Motion;
use crate::skills::leg_geometry::{LegGeometry, Side};
use crate::skills::leg_kinematics::{foot_pose, solve_leg_with_hip_yaw_pitch, FootPose, LegAngles};

/// The frame whose support sole the fit moves.
pub const PLANT_FRAME: &str = "plant";

/// `long_step_fit` of `params/kick.toml`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFit {
    /// The ball's offset along the kick from the window's place (m, +
    /// farther) at which the motion plays as written.
    pub along: f64,
    /// Metres of step per metre of the ball's offset beyond `along`.
    pub gain: f64,
    /// The largest change either way, m.
    pub max: f64,
}

impl StepFit {
    /// How much longer (m, - shorter) the step is for a ball `along` m
    /// beyond the window's place.
    pub fn lengthening(&self, along: f64) -> f64 {
        if !along.is_finite() {
            return 0.0;
        }
        (self.gain * (along - self.along)).clamp(-self.max, self.max)
    }
}

/// `motion` with its plant frame's support (right) sole `delta` m farther
/// forward along the sole, for `robot_type`'s legs; unchanged when the
/// frame is missing, does not name all six right-leg joints, or the moved
/// sole is out of the leg's reach or range.
pub fn with_step_lengthened(motion: &Motion, robot_type: RobotType, delta: f64) -> Motion {
    if delta == 0.0 || !delta.is_finite() {
        return motion.clone();
    }
    let geometry = LegGeometry::for_type(robot_type);
    let side = Side::Right;
    motion.with_frame_edited(PLANT_FRAME, |joints| {
        let Some(a) = side
            .leg_joints()
            .map(|j| joints[j])
            .into_iter()
            .collect::<Option<Vec<f64>>>()
        else {
            return false;
        };
        let angles = LegAngles::from_array([a[0], a[1], a[2], a[3], a[4], a[5]]);
        let sole = foot_pose(&geometry, side, &angles);
        let moved = FootPose {
            position: sole.position + sole.rotation * nalgebra::Vector3::new(delta, 0.0, 0.0),
            rotation: sole.rotation,
        };
        match solve_leg_with_hip_yaw_pitch(&geometry, side, &moved, angles.hip_yaw_pitch) {
            Ok(s) if s.angles.worst_violation(side).is_none() => {
                s.angles.write_to(side, joints);
                true
            }
            _ => false,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{JointId, Joints};
    use std::path::Path;

    fn type1_motion() -> Motion {
        Motion::load(Path::new("motions/kick_long.type1.toml")).expect("type 1's long kick")
    }

    fn plant(m: &Motion) -> Joints<Option<f64>> {
        m.frames
            .iter()
            .find(|f| f.name.as_deref() == Some(PLANT_FRAME))
            .expect("plant frame")
            .joints
    }

    fn right_sole(j: &Joints<Option<f64>>, t: RobotType) -> FootPose {
        let a = Side::Right.leg_joints().map(|k| j[k].expect("named"));
        foot_pose(
            &LegGeometry::for_type(t),
            Side::Right,
            &LegAngles::from_array(a),
        )
    }

    #[test]
    fn the_plant_moves_the_support_sole_along_itself_and_nothing_else() {
        let m = type1_motion();
        for t in RobotType::ALL {
            for delta in [0.006, -0.004] {
                let fitted = with_step_lengthened(&m, t, delta);
                let (before, after) = (plant(&m), plant(&fitted));
                let (s0, s1) = (right_sole(&before, t), right_sole(&after, t));
                let moved = s0.rotation.inverse() * (s1.position - s0.position);
                assert!((moved.x - delta).abs() < 1e-6, "type {}: {moved:?}", t.id());
                assert!(moved.y.abs() < 1e-6 && moved.z.abs() < 1e-6, "{moved:?}");
                let turn = ((s1.rotation.inverse() * s0.rotation).matrix()
                    - nalgebra::Matrix3::identity())
                .norm();
                assert!(turn < 1e-6, "type {} {delta}: turned {turn}", t.id());
                // a longer step: the hip flexes more
                let hip = |j: &Joints<Option<f64>>| j[JointId::RightHipPitch].unwrap_or(0.0);
                assert_eq!(hip(&after) > hip(&before), delta > 0.0);
                for k in Side::Left.leg_joints() {
                    assert_eq!(before[k], after[k]);
                }
                for (f0, f1) in m.frames.iter().zip(&fitted.frames) {
                    if f0.name.as_deref() != Some(PLANT_FRAME) {
                        assert_eq!(f0, f1);
                    }
                }
            }
            assert_eq!(with_step_lengthened(&m, t, 0.0), m);
        }
    }

    #[test]
    fn out_of_reach_or_without_a_plant_the_motion_stays() {
        let m = type1_motion();
        let t = RobotType::ALL[1];
        // half a metre: out of the leg's reach
        assert_eq!(with_step_lengthened(&m, t, 0.5), m);
        assert_eq!(with_step_lengthened(&m, t, f64::NAN), m);
        let shared = Motion::load(Path::new("motions/kick_long.toml")).expect("shared long kick");
        if shared
            .frames
            .iter()
            .all(|f| f.name.as_deref() != Some(PLANT_FRAME))
        {
            assert_eq!(with_step_lengthened(&shared, t, 0.005), shared);
        }
    }

    #[test]
    fn the_lengthening_follows_the_ball_with_gain_and_bound() {
        let fit = StepFit {
            along: -0.005,
            gain: 0.8,
            max: 0.006,
        };
        assert!((fit.lengthening(-0.005)).abs() < 1e-15);
        assert!((fit.lengthening(-0.002) - 0.0024).abs() < 1e-12);
        assert!((fit.lengthening(-0.009) + 0.0032).abs() < 1e-12);
        assert_eq!(fit.lengthening(0.05), 0.006);
        assert_eq!(fit.lengthening(-0.05), -0.006);
        assert_eq!(fit.lengthening(f64::NAN), 0.0);
    }
}
