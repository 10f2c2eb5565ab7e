//! The long kick as a keyframe motion (`motions/kick_long.toml`, played by
//! [`crate::skills::keyframe::KeyframePlayer`]); the IK kick stays the
//! omnidirectional and short-pass kick.
//!
//! Why a keyframe motion for the long shot: the IK kick plans a foot path
//! and the leg IK follows it, so the swing is as fast as the slowest joint
//! the path needs, and the joints' speed limit (6.14 rad/s) capped it at
//! 2-2.6 m of ball travel live (docs/BENCHMARKS.md, issue 7). The long
//! kicks of this league (magmaOffenburg's Kick11m, UT Austin Villa's
//! optimized kicks, FCP's kick motion) take their power from the whole leg
//! instead: the weight shifted onto the support foot, the kicking thigh
//! raised with the knee folded (the chamber), then hip, knee and ankle
//! driven at full speed together while the support leg extends; the foot
//! path is whatever that gives, and an optimizer (CMA-ES over the file's
//! values, scored by `nao3d bench kick`) finds where it meets the ball.
//! Live, the found strike lofts the ball (its centre up to 0.45 m on type
//! 0) and goes about 5 m, where session 2's draw-back-and-swing motion
//! rolled it 3.2-3.9 m (docs/BENCHMARKS.md, issue 7).
//! The motion is written for the left foot and played mirrored for the
//! right one.
//!
//! Longer passes (beyond the IK kick's reach) use the same motion with a
//! slower strike: the frames named [`STRIKE_FRAME`] are stretched by a
//! factor fitted live against ball travel (`keyframe_pass_table` in
//! `params/kick.toml`).

use std::path::Path;

use crate::protocol::RobotType;
use crate::skills::keyframe::{KeyframePlayer, Motion};
use crate::skills::leg_geometry::Side;

/// The motion's file name under `motions/`.
pub const FILE: &str = "kick_long.toml";
/// Frames with this name carry the strike; their duration sets the power.
pub const STRIKE_FRAME: &str = "strike";
/// The built-in copy of `motions/kick_long.toml`.
pub const DEFAULT_KICK_LONG_TOML: &str = include_str!("../../../motions/kick_long.toml");

/// The long kick's motion.
#[derive(Debug, Clone, PartialEq)]
pub struct LongKickMotion {
    motion: Motion,
}

impl LongKickMotion {
    /// Reads `dir/kick_long.toml` (`dir`: the data folder's `motions/`);
    /// every problem as `file:line: message`.
    pub fn load(dir: &Path) -> Result<LongKickMotion, Vec<String>> {
        Motion::load(&dir.join(FILE)).map(|motion| LongKickMotion { motion })
    }

    pub fn builtin() -> LongKickMotion {
        // covered by a test; an unreadable built-in copy is a build error
        let motion = Motion::parse(Path::new("motions/kick_long.toml"), DEFAULT_KICK_LONG_TOML)
            .unwrap_or_else(|e| panic!("built-in motions/kick_long.toml: {e:?}"));
        LongKickMotion { motion }
    }

    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// A player for one kick with the foot of `side`; `strike_scale`
    /// stretches the strike (1 = the file's full power, more = softer).
    pub fn player(&self, robot_type: RobotType, side: Side, strike_scale: f64) -> KeyframePlayer {
        let motion = if (strike_scale - 1.0).abs() > 1e-9 {
            self.motion.with_frames_scaled(STRIKE_FRAME, strike_scale)
        } else {
            self.motion.clone()
        };
        KeyframePlayer::start(&motion, robot_type, side == Side::Right)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{JointId, Joints};
    use crate::skills::joint_control::CYCLE;
    use crate::skills::keyframe::{BodyState, Progress};

    fn play(p: &mut KeyframePlayer) -> (usize, Joints<Option<f64>>) {
        let body = BodyState {
            angles: Joints::from_fn(|_| Some(0.0)),
            torso_tilt: 0.0,
            angular_speed: 0.0,
        };
        let mut max = Joints::<Option<f64>>::default();
        for n in 1..1000 {
            let s = p.step(CYCLE, &body);
            for (j, v) in s.targets.iter() {
                if let Some(v) = v {
                    max[j] = Some(max[j].map_or(*v, |m: f64| m.max(*v)));
                }
            }
            if s.progress == Progress::Finished {
                return (n, max);
            }
        }
        panic!("the kick never ends");
    }

    /// The built-in file loads; the left kick swings the left leg forward
    /// (its hip pitch peaks above the support leg's), the mirrored one the
    /// right leg; a softer strike takes longer.
    #[test]
    fn builtin_kick_swings_the_named_leg_and_scales() {
        let m = LongKickMotion::builtin();
        let t = RobotType::ALL[0];
        let (n_left, left) = play(&mut m.player(t, Side::Left, 1.0));
        let (_, right) = play(&mut m.player(t, Side::Right, 1.0));
        let peak = |j: &Joints<Option<f64>>, id| j[id].unwrap_or(0.0);
        assert!(peak(&left, JointId::LeftHipPitch) > peak(&left, JointId::RightHipPitch));
        assert!(peak(&right, JointId::RightHipPitch) > peak(&right, JointId::LeftHipPitch));
        let (n_soft, _) = play(&mut m.player(t, Side::Left, 3.0));
        assert!(n_soft > n_left, "{n_soft} vs {n_left}");
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("motions");
        assert_eq!(LongKickMotion::load(&dir).unwrap(), m);
    }
}
