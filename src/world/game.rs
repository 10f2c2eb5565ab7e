//! The game: play mode in the team's own terms (our kick-off, their kick-in,
//! ...), side, game time, score, and heard messages.
//!
//! The server names play modes by absolute side (`KickOff_Left`,
//! `corner_kick_right`, ...; protocol.md §8) and never flips them for the
//! right team; [`PlayMode::from_server`] turns them into "ours"/"theirs".

use smallvec::SmallVec;

use crate::protocol::{GameStateInfo, Heard, HeardFrom, ServerPlayMode, Side};

/// Which team a set piece or goal belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Team {
    Us,
    Them,
}

/// Play modes in the team's own terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PlayMode {
    BeforeKickOff,
    PlayOn,
    GameOver,
    KickOff(Team),
    KickIn(Team),
    CornerKick(Team),
    GoalKick(Team),
    Offside(Team),
    /// `Goal(Us)`: we scored.
    Goal(Team),
    FreeKick(Team),
    DirectFreeKick(Team),
    Pass(Team),
    /// A name this table does not know.
    Unknown,
}

impl PlayMode {
    /// The server's absolute name seen by a team playing on `side`.
    pub fn from_server(name: &str, side: Side) -> PlayMode {
        ServerPlayMode::from_name(name).map_or(PlayMode::Unknown, |m| PlayMode::of(m, side))
    }

    /// The server's absolute mode seen by a team playing on `side`.
    pub fn of(mode: ServerPlayMode, side: Side) -> PlayMode {
        use ServerPlayMode as S;
        let team = match mode.owner() {
            Some(owner) if owner == side => Team::Us,
            _ => Team::Them,
        };
        match mode {
            S::BeforeKickOff => PlayMode::BeforeKickOff,
            S::PlayOn => PlayMode::PlayOn,
            S::GameOver => PlayMode::GameOver,
            S::KickOffLeft | S::KickOffRight => PlayMode::KickOff(team),
            S::KickInLeft | S::KickInRight => PlayMode::KickIn(team),
            S::CornerKickLeft | S::CornerKickRight => PlayMode::CornerKick(team),
            S::GoalKickLeft | S::GoalKickRight => PlayMode::GoalKick(team),
            S::OffsideLeft | S::OffsideRight => PlayMode::Offside(team),
            S::GoalLeft | S::GoalRight => PlayMode::Goal(team),
            S::FreeKickLeft | S::FreeKickRight => PlayMode::FreeKick(team),
            S::DirectFreeKickLeft | S::DirectFreeKickRight => PlayMode::DirectFreeKick(team),
            S::PassLeft | S::PassRight => PlayMode::Pass(team),
        }
    }

    /// Whether the ball is at the centre spot by the rules (before and at
    /// a kick-off).
    pub fn is_kick_off(self) -> bool {
        matches!(self, PlayMode::BeforeKickOff | PlayMode::KickOff(_))
    }

    /// A short name: `our_kick_off`, `their_kick_in`, `play_on`, ...
    pub fn name(self) -> &'static str {
        use PlayMode::*;
        use Team::*;
        match self {
            BeforeKickOff => "before_kick_off",
            PlayOn => "play_on",
            GameOver => "game_over",
            KickOff(Us) => "our_kick_off",
            KickOff(Them) => "their_kick_off",
            KickIn(Us) => "our_kick_in",
            KickIn(Them) => "their_kick_in",
            CornerKick(Us) => "our_corner_kick",
            CornerKick(Them) => "their_corner_kick",
            GoalKick(Us) => "our_goal_kick",
            GoalKick(Them) => "their_goal_kick",
            Offside(Us) => "our_offside",
            Offside(Them) => "their_offside",
            Goal(Us) => "our_goal",
            Goal(Them) => "their_goal",
            FreeKick(Us) => "our_free_kick",
            FreeKick(Them) => "their_free_kick",
            DirectFreeKick(Us) => "our_direct_free_kick",
            DirectFreeKick(Them) => "their_direct_free_kick",
            Pass(Us) => "our_pass",
            Pass(Them) => "their_pass",
            Unknown => "unknown",
        }
    }

    /// Whether beaming is allowed (protocol.md §7).
    pub fn allows_beam(self) -> bool {
        matches!(self, PlayMode::BeforeKickOff | PlayMode::Goal(_))
    }
}

/// A short string kept inline (team names are at most 15 characters and
/// `say` messages at most 20, protocol.md §7), so hearing allocates nothing
/// in the usual case; longer text spills to the heap.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ShortText(SmallVec<[u8; 24]>);

impl ShortText {
    pub fn new(s: &str) -> ShortText {
        ShortText(SmallVec::from_slice(s.as_bytes()))
    }

    pub fn as_str(&self) -> &str {
        // Built from a &str only, so always UTF-8.
        std::str::from_utf8(&self.0).unwrap_or("")
    }
}

/// A heard message, owned (the perception's strings borrow the message).
#[derive(Debug, Clone, PartialEq)]
pub struct HeardMessage {
    pub team: ShortText,
    /// Game time of the message, s.
    pub time: f64,
    /// `None` when this agent said it; else the bearing to the speaker in
    /// the team frame, radians.
    pub direction: Option<f64>,
    pub message: ShortText,
    /// Whether the speaker is on our team (when our name is known).
    pub ours: Option<bool>,
}

trait NoneOrZero {
    fn is_none_or_zero(&self) -> bool;
}

impl NoneOrZero for Option<f64> {
    fn is_none_or_zero(&self) -> bool {
        self.is_none_or(|t| t == 0.0)
    }
}

/// The game as the team sees it.
#[derive(Debug, Clone, Default)]
pub struct Game {
    /// Known from the first GS after init (or configuration).
    pub side: Option<Side>,
    /// Whether a GS has named our side or unum: the agent is in the game.
    pub joined: bool,
    pub unum: Option<u8>,
    pub team_name: Option<String>,
    /// The server's absolute play-mode name.
    pub server_play_mode: String,
    pub game_time: Option<f64>,
    pub score_left: u32,
    pub score_right: u32,
    /// Messages heard in the last update.
    pub heard: SmallVec<[HeardMessage; 4]>,
}

impl Game {
    pub fn update(&mut self, gs: Option<&GameStateInfo>, heard: &[Heard]) {
        if let Some(gs) = gs {
            self.joined |= gs.side.is_some() || gs.unum.is_some();
            self.side = gs.side.or(self.side);
            self.unum = gs.unum.or(self.unum);
            if let Some(pm) = gs.play_mode {
                if pm != self.server_play_mode {
                    self.server_play_mode.clear();
                    self.server_play_mode.push_str(pm);
                }
            }
            self.game_time = gs.game_time.or(self.game_time);
            self.score_left = gs.score_left.unwrap_or(self.score_left);
            self.score_right = gs.score_right.unwrap_or(self.score_right);
        }
        self.heard.clear();
        for h in heard {
            // Our own words name our team: learn it when not configured.
            if h.from == HeardFrom::Myself && self.team_name.is_none() {
                self.team_name = Some(h.team.to_string());
            }
            self.heard.push(HeardMessage {
                team: ShortText::new(h.team),
                time: h.time,
                direction: match h.from {
                    HeardFrom::Myself => None,
                    HeardFrom::Direction(d) => Some(d),
                },
                message: ShortText::new(h.message),
                ours: self.team_name.as_deref().map(|t| t == h.team),
            });
        }
    }

    /// The side, left until the server says otherwise.
    pub fn side_or_left(&self) -> Side {
        self.side.unwrap_or(Side::Left)
    }

    /// The frame the server's vision and training truth use now: before
    /// the init has taken (game not started, no GS with our side or unum
    /// yet) the agent belongs to no team and sees the global (left) frame,
    /// whatever side it is configured for.
    pub fn frame_side(&self) -> Side {
        let before_init = !self.joined
            && self.game_time.is_none_or_zero()
            && matches!(self.server_play_mode.as_str(), "" | "BeforeKickOff");
        if before_init {
            Side::Left
        } else {
            self.side_or_left()
        }
    }

    pub fn play_mode(&self) -> Option<PlayMode> {
        (!self.server_play_mode.is_empty())
            .then(|| PlayMode::from_server(&self.server_play_mode, self.side_or_left()))
    }

    /// (ours, theirs).
    pub fn score(&self) -> (u32, u32) {
        match self.side_or_left() {
            Side::Left => (self.score_left, self.score_right),
            Side::Right => (self.score_right, self.score_left),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn play_modes_in_our_terms() {
        assert_eq!(
            PlayMode::from_server("KickOff_Left", Side::Left),
            PlayMode::KickOff(Team::Us)
        );
        assert_eq!(
            PlayMode::from_server("KickOff_Left", Side::Right),
            PlayMode::KickOff(Team::Them)
        );
        assert_eq!(
            PlayMode::from_server("corner_kick_right", Side::Right).name(),
            "our_corner_kick"
        );
        assert_eq!(
            PlayMode::from_server("Goal_Right", Side::Left),
            PlayMode::Goal(Team::Them)
        );
        assert_eq!(
            PlayMode::from_server("PlayOn", Side::Right),
            PlayMode::PlayOn
        );
        assert_eq!(
            PlayMode::from_server("KickOff", Side::Right),
            PlayMode::Unknown
        );
        assert_eq!(
            PlayMode::from_server("bogus_left", Side::Right),
            PlayMode::Unknown
        );
    }

    #[test]
    fn global_frame_until_the_init_takes() {
        let mut g = Game {
            side: Some(Side::Right),
            ..Game::default()
        };
        let before = GameStateInfo {
            game_time: Some(0.0),
            play_mode: Some("BeforeKickOff"),
            ..Default::default()
        };
        g.update(Some(&before), &[]);
        assert_eq!(g.frame_side(), Side::Left);
        let joined = GameStateInfo {
            unum: Some(1),
            side: Some(Side::Right),
            ..before
        };
        g.update(Some(&joined), &[]);
        assert_eq!(g.frame_side(), Side::Right);
        // Mid-game (a tapped recording), the configured side holds.
        let mut tap = Game {
            side: Some(Side::Right),
            ..Game::default()
        };
        let play = GameStateInfo {
            game_time: Some(250.0),
            play_mode: Some("PlayOn"),
            ..Default::default()
        };
        tap.update(Some(&play), &[]);
        assert_eq!(tap.frame_side(), Side::Right);
    }

    #[test]
    fn score_and_heard() {
        let mut g = Game::default();
        let gs = GameStateInfo {
            side: Some(Side::Right),
            score_left: Some(2),
            score_right: Some(1),
            play_mode: Some("KickIn_Left"),
            ..Default::default()
        };
        let heard = [Heard {
            team: "Away",
            time: 3.0,
            from: HeardFrom::Myself,
            message: "hi",
        }];
        g.update(Some(&gs), &heard);
        assert_eq!(g.score(), (1, 2));
        assert_eq!(g.play_mode(), Some(PlayMode::KickIn(Team::Them)));
        assert_eq!(g.team_name.as_deref(), Some("Away"));
        assert_eq!(g.heard[0].direction, None);
        assert_eq!(g.heard[0].ours, Some(true));
        assert_eq!(g.heard[0].message.as_str(), "hi");
        assert_eq!(g.heard[0].team.as_str(), "Away");
    }
}
