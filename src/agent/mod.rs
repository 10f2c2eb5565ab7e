//! The agent: connection, handshake, the per-cycle loop, configuration
//! files and replay. Everything below it is a plain library.

pub mod brain;
pub mod config;
pub mod connection;
pub mod player;
pub mod replay;
