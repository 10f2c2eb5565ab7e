//! What the executor sees and what it answers: a small view of the world
//! that the world model fills in, and per-agent orders that strategy turns
//! into skills. Own-team field frame (own goal at -x), metres, seconds,
//! radians.

use nalgebra::{Point2, Vector2};

use super::sync_message::SyncMessage;

/// The play mode in our terms: the world's (`world::game::PlayMode`).
pub use crate::world::game::{PlayMode, Team};
use Team::{Them, Us};

/// Every play mode with its name in setplay files (`OurKickOff`:
/// `KickOff(Us)`; "Our" is the team running the setplay).
pub const PLAY_MODES: [(PlayMode, &str); 21] = [
    (PlayMode::BeforeKickOff, "BeforeKickOff"),
    (PlayMode::KickOff(Us), "OurKickOff"),
    (PlayMode::KickOff(Them), "TheirKickOff"),
    (PlayMode::PlayOn, "PlayOn"),
    (PlayMode::KickIn(Us), "OurKickIn"),
    (PlayMode::KickIn(Them), "TheirKickIn"),
    (PlayMode::CornerKick(Us), "OurCornerKick"),
    (PlayMode::CornerKick(Them), "TheirCornerKick"),
    (PlayMode::GoalKick(Us), "OurGoalKick"),
    (PlayMode::GoalKick(Them), "TheirGoalKick"),
    (PlayMode::Offside(Us), "OurOffside"),
    (PlayMode::Offside(Them), "TheirOffside"),
    (PlayMode::GameOver, "GameOver"),
    (PlayMode::Goal(Us), "OurGoal"),
    (PlayMode::Goal(Them), "TheirGoal"),
    (PlayMode::FreeKick(Us), "OurFreeKick"),
    (PlayMode::FreeKick(Them), "TheirFreeKick"),
    (PlayMode::DirectFreeKick(Us), "OurDirectFreeKick"),
    (PlayMode::DirectFreeKick(Them), "TheirDirectFreeKick"),
    (PlayMode::Pass(Us), "OurPass"),
    (PlayMode::Pass(Them), "TheirPass"),
];

/// The mode named `name` in a setplay file (`OurKickOff`).
pub fn play_mode_from_name(name: &str) -> Option<PlayMode> {
    PLAY_MODES.iter().find(|(_, n)| *n == name).map(|(m, _)| *m)
}

/// The name of `mode` in setplay files (`?` for a mode the server may add
/// that setplays cannot name).
pub fn play_mode_name(mode: PlayMode) -> &'static str {
    PLAY_MODES
        .iter()
        .find(|(m, _)| *m == mode)
        .map_or("?", |(_, n)| n)
}

/// The ball as the agent believes it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallView {
    pub pos: Point2<f64>,
    pub vel: Vector2<f64>,
}

/// One of our players. The positions are the ones every agent shares (last
/// heard in team messages, or the formation's place before a kick-off), so
/// that all agents assign roles alike (see [`super::roles`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Teammate {
    pub unum: u8,
    pub pos: Point2<f64>,
    /// Fallen or getting up.
    pub down: bool,
}

/// An opponent; `unum` when it was seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Opponent {
    pub unum: Option<u8>,
    pub pos: Point2<f64>,
}

/// One agent's view of the world for one cycle.
#[derive(Debug, Clone, Copy)]
pub struct WorldView<'a> {
    /// Game time, seconds (stands still before kick-off).
    pub time: f64,
    pub play_mode: PlayMode,
    pub ball: BallView,
    /// All our players on the field, this agent included.
    pub teammates: &'a [Teammate],
    pub opponents: &'a [Opponent],
    /// Setplay messages heard this cycle from teammates (already parsed with
    /// [`SyncMessage::parse`]; the agent's own are not included).
    pub heard: &'a [SyncMessage],
}

impl WorldView<'_> {
    pub fn teammate(&self, unum: u8) -> Option<&Teammate> {
        self.teammates.iter().find(|t| t.unum == unum)
    }
}

/// The 8 kick-approach deltas of thesis §4.4, added by the kick skill to its
/// own hand-picked tolerances, in this order.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ApproachDeltas {
    pub dist_to_ball: f64,
    pub dist_to_ball_min_x: f64,
    pub dist_to_ball_max_x: f64,
    pub dist_to_ball_min_y: f64,
    pub dist_to_ball_max_y: f64,
    pub rel_desired_pos_y: f64,
    pub kick_ang_error: f64,
    pub kick_ang_region_error: f64,
}

impl ApproachDeltas {
    /// The deltas in §4.4 order (what the kick skill takes).
    pub fn to_array(&self) -> [f64; 8] {
        [
            self.dist_to_ball,
            self.dist_to_ball_min_x,
            self.dist_to_ball_max_x,
            self.dist_to_ball_min_y,
            self.dist_to_ball_max_y,
            self.rel_desired_pos_y,
            self.kick_ang_error,
            self.kick_ang_region_error,
        ]
    }

    pub fn from_slice(v: &[f64]) -> Option<ApproachDeltas> {
        let a: [f64; 8] = v.try_into().ok()?;
        Some(ApproachDeltas {
            dist_to_ball: a[0],
            dist_to_ball_min_x: a[1],
            dist_to_ball_max_x: a[2],
            dist_to_ball_min_y: a[3],
            dist_to_ball_max_y: a[4],
            rel_desired_pos_y: a[5],
            kick_ang_error: a[6],
            kick_ang_region_error: a[7],
        })
    }
}

/// What one agent is told to do this cycle by the running setplay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Order {
    /// Go to `target` and face `heading` (radians, 0 = towards the
    /// opponent goal); `beam` where the play mode allows beaming.
    MoveTo {
        target: Point2<f64>,
        heading: f64,
        beam: bool,
    },
    /// Kick the ball to `target`, `distance` metres from the ball.
    PassTo {
        target: Point2<f64>,
        distance: f64,
        approach: ApproachDeltas,
    },
    /// Shoot at `target` (a point in the goal mouth).
    KickAtGoal {
        target: Point2<f64>,
        approach: ApproachDeltas,
    },
    /// Walk the ball to `target`.
    Dribble { target: Point2<f64> },
    /// Stand and face `face` (the ball).
    Wait { face: Point2<f64> },
    /// Go down into the blocking crouch where you stand (thesis §4.7).
    Crouch,
    /// Stand at `stand_at`, between opponent and ball, facing the opponent
    /// (thesis §4.7, the shadowing wall); `opponent` is its unum if known.
    Mark {
        opponent: Option<u8>,
        opponent_pos: Point2<f64>,
        stand_at: Point2<f64>,
        heading: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_has_one_setplay_name() {
        use crate::protocol::{ServerPlayMode, Side};
        for (m, n) in PLAY_MODES {
            assert_eq!(play_mode_from_name(n), Some(m));
            assert_eq!(play_mode_name(m), n);
        }
        // each of the server's modes, seen from either side, is a mode a
        // setplay can name; "Our" is the side's own
        for server in ServerPlayMode::ALL {
            for side in [Side::Left, Side::Right] {
                let n = play_mode_name(PlayMode::of(server, side));
                assert_ne!(n, "?", "{server} {side:?}");
                if server.owner() == Some(side) {
                    assert!(n.starts_with("Our"), "{server} {side:?}: {n}");
                }
            }
        }
        assert_eq!(
            play_mode_name(PlayMode::from_server("pass_right", Side::Right)),
            "OurPass"
        );
        assert_eq!(play_mode_from_name("FreeKickUs"), None);
        assert_eq!(play_mode_name(PlayMode::Unknown), "?");
    }
}
