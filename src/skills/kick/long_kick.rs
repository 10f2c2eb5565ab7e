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

/// The file name of a type's own long-kick motion under `motions/`
/// (`kick_long.type0.toml`, ...): when it exists, that type's long kick
/// plays it in place of [`FILE`], and its keyframe passes keep playing
/// [`FILE`] (with `keyframe_pass_place` in params/kick.toml for their ball
/// place). Why: one motion file holds one frame list, with per-type
/// overrides of those frames only; a kick of another structure (session
/// 7's step-in, which begins with two step frames) cannot be an override,
/// and a pass that stretches its strike mis-hits (docs/BENCHMARKS.md,
/// issue 7, session 7).
pub fn type_file(robot_type: RobotType) -> String {
    format!("kick_long.type{}.toml", robot_type.id())
}

/// The long kick's motion: the shared file, and the types' own ones.
#[derive(Debug, Clone, PartialEq)]
pub struct LongKickMotion {
    motion: Motion,
    /// By type id: the type's own long-kick motion ([`type_file`]).
    own: [Option<Motion>; RobotType::ALL.len()],
}

impl LongKickMotion {
    /// Reads `dir/kick_long.toml` and every `dir/kick_long.typeN.toml` there
    /// is (`dir`: the data folder's `motions/`); every problem as
    /// `file:line: message`.
    pub fn load(dir: &Path) -> Result<LongKickMotion, Vec<String>> {
        let mut errors = Vec::new();
        let motion = Motion::load(&dir.join(FILE))
            .map_err(|e| errors.extend(e))
            .ok();
        let mut own: [Option<Motion>; RobotType::ALL.len()] = Default::default();
        for t in RobotType::ALL {
            let path = dir.join(type_file(t));
            if path.exists() {
                own[usize::from(t.id())] = Motion::load(&path).map_err(|e| errors.extend(e)).ok();
            }
        }
        match motion {
            Some(motion) if errors.is_empty() => Ok(LongKickMotion { motion, own }),
            _ => Err(errors),
        }
    }

    /// The crate's copy of `motions/kick_long.toml`, without per-type files
    /// (a fielded player reads its data folder, [`LongKickMotion::load`]).
    pub fn builtin() -> LongKickMotion {
        // covered by a test; an unreadable built-in copy is a build error
        let motion = Motion::parse(Path::new("motions/kick_long.toml"), DEFAULT_KICK_LONG_TOML)
            .unwrap_or_else(|e| panic!("built-in motions/kick_long.toml: {e:?}"));
        LongKickMotion {
            motion,
            own: Default::default(),
        }
    }

    /// The shared motion (`kick_long.toml`).
    pub fn motion(&self) -> &Motion {
        &self.motion
    }

    /// The type's own long-kick motion, if its data folder has one.
    pub fn own_motion(&self, robot_type: RobotType) -> Option<&Motion> {
        self.own[usize::from(robot_type.id())].as_ref()
    }

    /// A player for one keyframe pass with the foot of `side`: the shared
    /// motion with its strike stretched by `strike_scale` (1 = the file's
    /// full power, more = softer).
    pub fn player(&self, robot_type: RobotType, side: Side, strike_scale: f64) -> KeyframePlayer {
        let motion = if (strike_scale - 1.0).abs() > 1e-9 {
            self.motion.with_frames_scaled(STRIKE_FRAME, strike_scale)
        } else {
            self.motion.clone()
        };
        KeyframePlayer::start(&motion, robot_type, side == Side::Right)
    }

    /// A player for one long kick with the foot of `side`: the type's own
    /// motion if it has one, else the shared one at full power.
    pub fn long_player(&self, robot_type: RobotType, side: Side) -> KeyframePlayer {
        self.long_player_fitted(robot_type, side, 0.0)
    }

    /// [`LongKickMotion::long_player`] with the step `lengthening` m longer
    /// ([`super::step_fit`]; the type's own motion only, the shared one has
    /// no step).
    pub fn long_player_fitted(
        &self,
        robot_type: RobotType,
        side: Side,
        lengthening: f64,
    ) -> KeyframePlayer {
        match self.own_motion(robot_type) {
            Some(m) if lengthening != 0.0 => {
                let fitted = super::step_fit::with_step_lengthened(m, robot_type, lengthening);
                KeyframePlayer::start(&fitted, robot_type, side == Side::Right)
            }
            Some(m) => KeyframePlayer::start(m, robot_type, side == Side::Right),
            None => self.player(robot_type, side, 1.0),
        }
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
        assert_eq!(LongKickMotion::load(&dir).unwrap().motion(), m.motion());
    }

    /// A type's own file plays that type's long kick; the other types and
    /// every pass play the shared file; a bad type file stops the load with
    /// its own name.
    #[test]
    fn a_types_own_file_replaces_its_long_kick_only() {
        let dir = std::env::temp_dir().join(format!("nao3d-long-kick-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(FILE), DEFAULT_KICK_LONG_TOML).unwrap();
        let own = "name = \"own\"\n[[frame]]\nduration = 0.5\nsaturate = true\n\
                   joints = { left_hip_pitch = -20.0 }\n\n[[frame]]\nduration = 3.0\n\
                   joints = { left_hip_pitch = -20.0 }\n";
        std::fs::write(dir.join(type_file(RobotType::ALL[2])), own).unwrap();
        let m = LongKickMotion::load(&dir).unwrap();
        assert_eq!(m.motion(), LongKickMotion::builtin().motion());
        assert!(m.own_motion(RobotType::ALL[0]).is_none());
        let own_type = RobotType::ALL[2];
        assert_eq!(m.own_motion(own_type).map(|o| o.name.as_str()), Some("own"));
        // the own motion: 3.5 s, its hip pitch never forward; the shared
        // one's long kick and every pass swing the kicking thigh forward
        let (n_own, own_peak) = play(&mut m.long_player(own_type, Side::Left));
        assert!((170..=180).contains(&n_own), "{n_own}");
        assert!(own_peak[JointId::LeftHipPitch].unwrap_or(0.0) <= 0.0);
        for p in [
            m.long_player(RobotType::ALL[0], Side::Left),
            m.player(own_type, Side::Left, 1.0),
            m.player(own_type, Side::Left, 2.0),
        ] {
            let mut p = p;
            let (_, peak) = play(&mut p);
            assert!(peak[JointId::LeftHipPitch].unwrap_or(0.0) > 0.5);
        }
        std::fs::write(
            dir.join(type_file(RobotType::ALL[4])),
            "name = \"x\"\n[[frame]]\n",
        )
        .unwrap();
        let e = LongKickMotion::load(&dir).unwrap_err();
        assert!(
            e.iter().any(|l| l.contains("kick_long.type4.toml")),
            "{e:?}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
