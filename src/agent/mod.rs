//! The agent: connection, handshake, the per-cycle loop, the data files a
//! player reads and their checker, and replay. Everything below it is a
//! plain library.

pub mod brain;
pub mod check;
pub mod connection;
pub mod data;
pub mod player;
pub mod replay;
