//! Tools that measure skills on a live rcssserver3d (architecture.md,
//! `trainer/`): the monitor client and its scene-graph parse, local server
//! launcher, in-process players, kick-off trials and fitness (thesis eq.
//! 4.2), benches, the referee, and their command line.

pub mod ball_bench;
pub mod bench;
pub mod cli;
pub mod declaration;
pub mod fitness;
pub mod getup_bench;
pub mod kick_bench;
pub mod monitor;
pub mod monitor_cmd;
pub mod players;
pub mod plot;
pub mod referee;
pub mod report;
pub mod scene;
pub mod server;
pub mod trial;
pub mod walk_bench;
