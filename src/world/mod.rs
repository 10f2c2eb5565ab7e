//! What the team knows: body state, self-localization, ball, other players
//! and the game, built from [`crate::protocol::Perception`]s. Never sees
//! bytes or sockets.

pub mod field;
