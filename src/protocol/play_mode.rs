//! The server's play modes by absolute side (protocol.md §8): the names of
//! the GS perceptor's `pm` and of the monitor's `play_modes` list. The
//! server never flips them for the right team; `world::game::PlayMode` is
//! the same mode in a team's own terms (ours / theirs).

use std::fmt;

use super::Side;

/// The server's play modes, in the order of its `play_modes` list (the
/// monitor's index, protocol.md §8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum ServerPlayMode {
    BeforeKickOff,
    KickOffLeft,
    KickOffRight,
    PlayOn,
    KickInLeft,
    KickInRight,
    CornerKickLeft,
    CornerKickRight,
    GoalKickLeft,
    GoalKickRight,
    OffsideLeft,
    OffsideRight,
    GameOver,
    GoalLeft,
    GoalRight,
    FreeKickLeft,
    FreeKickRight,
    DirectFreeKickLeft,
    DirectFreeKickRight,
    PassLeft,
    PassRight,
}

impl ServerPlayMode {
    pub const ALL: [ServerPlayMode; 21] = [
        ServerPlayMode::BeforeKickOff,
        ServerPlayMode::KickOffLeft,
        ServerPlayMode::KickOffRight,
        ServerPlayMode::PlayOn,
        ServerPlayMode::KickInLeft,
        ServerPlayMode::KickInRight,
        ServerPlayMode::CornerKickLeft,
        ServerPlayMode::CornerKickRight,
        ServerPlayMode::GoalKickLeft,
        ServerPlayMode::GoalKickRight,
        ServerPlayMode::OffsideLeft,
        ServerPlayMode::OffsideRight,
        ServerPlayMode::GameOver,
        ServerPlayMode::GoalLeft,
        ServerPlayMode::GoalRight,
        ServerPlayMode::FreeKickLeft,
        ServerPlayMode::FreeKickRight,
        ServerPlayMode::DirectFreeKickLeft,
        ServerPlayMode::DirectFreeKickRight,
        ServerPlayMode::PassLeft,
        ServerPlayMode::PassRight,
    ];

    /// The server's name, as in `(playMode NAME)` and the GS perceptor.
    pub fn name(self) -> &'static str {
        match self {
            ServerPlayMode::BeforeKickOff => "BeforeKickOff",
            ServerPlayMode::KickOffLeft => "KickOff_Left",
            ServerPlayMode::KickOffRight => "KickOff_Right",
            ServerPlayMode::PlayOn => "PlayOn",
            ServerPlayMode::KickInLeft => "KickIn_Left",
            ServerPlayMode::KickInRight => "KickIn_Right",
            ServerPlayMode::CornerKickLeft => "corner_kick_left",
            ServerPlayMode::CornerKickRight => "corner_kick_right",
            ServerPlayMode::GoalKickLeft => "goal_kick_left",
            ServerPlayMode::GoalKickRight => "goal_kick_right",
            ServerPlayMode::OffsideLeft => "offside_left",
            ServerPlayMode::OffsideRight => "offside_right",
            ServerPlayMode::GameOver => "GameOver",
            ServerPlayMode::GoalLeft => "Goal_Left",
            ServerPlayMode::GoalRight => "Goal_Right",
            ServerPlayMode::FreeKickLeft => "free_kick_left",
            ServerPlayMode::FreeKickRight => "free_kick_right",
            ServerPlayMode::DirectFreeKickLeft => "direct_free_kick_left",
            ServerPlayMode::DirectFreeKickRight => "direct_free_kick_right",
            ServerPlayMode::PassLeft => "pass_left",
            ServerPlayMode::PassRight => "pass_right",
        }
    }

    /// The mode named `name` exactly as the server writes it.
    pub fn from_name<N: AsRef<[u8]> + ?Sized>(name: &N) -> Option<ServerPlayMode> {
        let name = name.as_ref();
        ServerPlayMode::ALL
            .into_iter()
            .find(|m| m.name().as_bytes() == name)
    }

    /// The team a set piece or goal belongs to (`KickOff_Left`: left);
    /// `None` for BeforeKickOff, PlayOn and GameOver.
    pub fn owner(self) -> Option<Side> {
        let name = self.name();
        if name.ends_with("_Left") || name.ends_with("_left") {
            Some(Side::Left)
        } else if name.ends_with("_Right") || name.ends_with("_right") {
            Some(Side::Right)
        } else {
            None
        }
    }
}

impl fmt::Display for ServerPlayMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_pair_left_before_right() {
        for (i, m) in ServerPlayMode::ALL.iter().enumerate() {
            assert_eq!(ServerPlayMode::from_name(m.name()), Some(*m));
            // every mode with an owner has its twin of the other side next
            // to it, left first (the monitor's order)
            match m.owner() {
                Some(Side::Left) => assert_eq!(
                    ServerPlayMode::ALL[i + 1].name().to_lowercase(),
                    m.name().to_lowercase().replace("_left", "_right")
                ),
                Some(Side::Right) => {
                    assert_eq!(ServerPlayMode::ALL[i - 1].owner(), Some(Side::Left))
                }
                None => assert!(matches!(
                    m,
                    ServerPlayMode::BeforeKickOff
                        | ServerPlayMode::PlayOn
                        | ServerPlayMode::GameOver
                )),
            }
        }
        assert_eq!(ServerPlayMode::from_name("Kickoff"), None);
        assert_eq!(ServerPlayMode::from_name("kickoff_left"), None);
        assert_eq!(ServerPlayMode::GoalRight.owner(), Some(Side::Right));
    }
}
