//! What the executor sees and what it answers: a small view of the world
//! that the world model fills in, and per-agent orders that strategy turns
//! into skills. Own-team field frame (own goal at -x), metres, seconds,
//! radians.

use nalgebra::{Point2, Vector2};

use super::sync_message::SyncMessage;

/// The play mode in our terms (protocol.md §8 names them by side).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlayMode {
    BeforeKickOff,
    OurKickOff,
    TheirKickOff,
    PlayOn,
    OurKickIn,
    TheirKickIn,
    OurCornerKick,
    TheirCornerKick,
    OurGoalKick,
    TheirGoalKick,
    /// We were caught offside (a free kick for them).
    OurOffside,
    TheirOffside,
    GameOver,
    /// We scored.
    OurGoal,
    TheirGoal,
    OurFreeKick,
    TheirFreeKick,
    OurDirectFreeKick,
    TheirDirectFreeKick,
    OurPass,
    TheirPass,
}

/// Every play mode with its name in setplay files.
pub const PLAY_MODES: [(PlayMode, &str); 21] = [
    (PlayMode::BeforeKickOff, "BeforeKickOff"),
    (PlayMode::OurKickOff, "OurKickOff"),
    (PlayMode::TheirKickOff, "TheirKickOff"),
    (PlayMode::PlayOn, "PlayOn"),
    (PlayMode::OurKickIn, "OurKickIn"),
    (PlayMode::TheirKickIn, "TheirKickIn"),
    (PlayMode::OurCornerKick, "OurCornerKick"),
    (PlayMode::TheirCornerKick, "TheirCornerKick"),
    (PlayMode::OurGoalKick, "OurGoalKick"),
    (PlayMode::TheirGoalKick, "TheirGoalKick"),
    (PlayMode::OurOffside, "OurOffside"),
    (PlayMode::TheirOffside, "TheirOffside"),
    (PlayMode::GameOver, "GameOver"),
    (PlayMode::OurGoal, "OurGoal"),
    (PlayMode::TheirGoal, "TheirGoal"),
    (PlayMode::OurFreeKick, "OurFreeKick"),
    (PlayMode::TheirFreeKick, "TheirFreeKick"),
    (PlayMode::OurDirectFreeKick, "OurDirectFreeKick"),
    (PlayMode::TheirDirectFreeKick, "TheirDirectFreeKick"),
    (PlayMode::OurPass, "OurPass"),
    (PlayMode::TheirPass, "TheirPass"),
];

/// The server's play mode names, in the monitor's index order; `true` where
/// the mode names the left team.
const SERVER_MODES: [(&str, Option<bool>); 21] = [
    ("BeforeKickOff", None),
    ("KickOff_Left", Some(true)),
    ("KickOff_Right", Some(false)),
    ("PlayOn", None),
    ("KickIn_Left", Some(true)),
    ("KickIn_Right", Some(false)),
    ("corner_kick_left", Some(true)),
    ("corner_kick_right", Some(false)),
    ("goal_kick_left", Some(true)),
    ("goal_kick_right", Some(false)),
    ("offside_left", Some(true)),
    ("offside_right", Some(false)),
    ("GameOver", None),
    ("Goal_Left", Some(true)),
    ("Goal_Right", Some(false)),
    ("free_kick_left", Some(true)),
    ("free_kick_right", Some(false)),
    ("direct_free_kick_left", Some(true)),
    ("direct_free_kick_right", Some(false)),
    ("pass_left", Some(true)),
    ("pass_right", Some(false)),
];

impl PlayMode {
    /// The mode named `name` in a setplay file (`OurKickOff`).
    pub fn from_name(name: &str) -> Option<PlayMode> {
        PLAY_MODES.iter().find(|(_, n)| *n == name).map(|(m, _)| *m)
    }

    pub fn name(self) -> &'static str {
        PLAY_MODES
            .iter()
            .find(|(m, _)| *m == self)
            .map_or("?", |(_, n)| n)
    }

    /// The server's mode name (`KickOff_Left`) seen by a player of the left
    /// (`we_are_left`) or right team.
    pub fn from_server(name: &str, we_are_left: bool) -> Option<PlayMode> {
        let k = SERVER_MODES.iter().position(|(n, _)| *n == name)?;
        let ours = match SERVER_MODES[k].1 {
            None => return Some(PLAY_MODES[k].0),
            Some(left) => left == we_are_left,
        };
        // PLAY_MODES lists "Our" before "Their" exactly where SERVER_MODES
        // lists Left before Right.
        let left_index = if SERVER_MODES[k].1 == Some(true) {
            k
        } else {
            k - 1
        };
        Some(PLAY_MODES[if ours { left_index } else { left_index + 1 }].0)
    }

    /// Whether the ball is at the centre spot by the rules.
    pub fn is_kick_off(self) -> bool {
        matches!(
            self,
            PlayMode::BeforeKickOff | PlayMode::OurKickOff | PlayMode::TheirKickOff
        )
    }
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
    fn server_modes_map_by_side() {
        assert_eq!(
            PlayMode::from_server("KickOff_Left", true),
            Some(PlayMode::OurKickOff)
        );
        assert_eq!(
            PlayMode::from_server("KickOff_Left", false),
            Some(PlayMode::TheirKickOff)
        );
        assert_eq!(
            PlayMode::from_server("Goal_Right", true),
            Some(PlayMode::TheirGoal)
        );
        assert_eq!(
            PlayMode::from_server("Goal_Right", false),
            Some(PlayMode::OurGoal)
        );
        assert_eq!(
            PlayMode::from_server("pass_right", false),
            Some(PlayMode::OurPass)
        );
        assert_eq!(
            PlayMode::from_server("PlayOn", false),
            Some(PlayMode::PlayOn)
        );
        assert_eq!(
            PlayMode::from_server("GameOver", true),
            Some(PlayMode::GameOver)
        );
        assert_eq!(PlayMode::from_server("Nonsense", true), None);
        for (m, n) in PLAY_MODES {
            assert_eq!(PlayMode::from_name(n), Some(m));
            assert_eq!(m.name(), n);
        }
    }
}
