//! One player: handshake, then one reply per server message until the
//! connection ends (protocol.md §3).
//!
//! The loop owns the socket and nothing else: each message is parsed
//! ([`crate::protocol::parse()`]), folded into the player's state and answered
//! with the action the layers below compute. A malformed message is counted,
//! logged and answered from the last good state, so a sync-mode server never
//! waits on us.

use std::time::Instant;

use tracing::{debug, error, info, warn};

use super::brain::Brain;
use super::connection::{Connection, ConnectionError};
use crate::protocol::action::{encode_init, encode_scene, encode_syn};
use crate::protocol::{parse, RobotType};

/// What a player is told on its command line.
#[derive(Debug, Clone)]
pub struct PlayerConfig {
    pub host: String,
    pub port: u16,
    pub team: String,
    pub unum: u8,
    pub robot_type: RobotType,
    /// Sync mode: `(syn)` ends every reply.
    pub sync: bool,
    /// Cycles each action is held back before it goes out (0 in play):
    /// a test of how a skill copes with the server applying commands late
    /// ([`ActionDelay`]).
    pub action_delay: usize,
}

/// A delay line for the encoded actions: each comes out `cycles` replies
/// after it was made; until the line is full the replies carry none. A
/// test knob (`--action-delay` of the benches): live (2026-12-14) a single
/// kick that began a cycle late fell, so how much latency the skills stand
/// is worth measuring.
#[derive(Debug, Clone, Default)]
pub struct ActionDelay {
    cycles: usize,
    held: std::collections::VecDeque<String>,
}

impl ActionDelay {
    pub fn new(cycles: usize) -> ActionDelay {
        ActionDelay {
            cycles,
            held: std::collections::VecDeque::with_capacity(cycles + 1),
        }
    }

    /// Takes this cycle's action; returns the one made `cycles` ago, if any.
    pub fn pass(&mut self, action: String) -> Option<String> {
        self.held.push_back(action);
        if self.held.len() > self.cycles {
            self.held.pop_front()
        } else {
            None
        }
    }
}

/// Counters of one connection, logged when it ends.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PlayerStats {
    pub messages: u64,
    pub parse_errors: u64,
    pub unknown_predicates: u64,
    /// Body-sensor predicates dropped for a non-finite value (the rest of
    /// their messages was used).
    pub non_finite_predicates: u64,
    /// Microseconds of think time (parse to encoded reply), summed.
    pub think_micros: u64,
    pub max_think_micros: u64,
}

/// Runs a player until the server goes away. Returns the stats on a clean
/// close by the server; every other end is an error.
pub async fn run(config: PlayerConfig, mut brain: Brain) -> Result<PlayerStats, ConnectionError> {
    brain.set_team_name(&config.team);
    let mut conn = Connection::connect(&config.host, config.port).await?;
    info!(
        host = %config.host, port = config.port, team = %config.team,
        unum = config.unum, robot_type = config.robot_type.id(), sync = config.sync,
        "connected"
    );
    let mut out = String::with_capacity(1024);
    encode_scene(&mut out, config.robot_type);
    conn.send(&out).await?;
    if config.sync {
        out.clear();
        encode_syn(&mut out);
        conn.send(&out).await?;
    }
    let mut stats = PlayerStats::default();
    let mut joined = false;
    let mut delay = ActionDelay::new(config.action_delay);
    loop {
        let frame = match conn.receive().await {
            Ok(f) => f,
            Err(ConnectionError::Closed) => {
                info!(?stats, "server closed the connection");
                return Ok(stats);
            }
            Err(e) => {
                error!(?stats, "{e}");
                return Err(e);
            }
        };
        let started = Instant::now();
        stats.messages += 1;
        out.clear();
        if stats.messages == 1 {
            // The init effector exists only once the body does: after the
            // first server message (protocol.md §3).
            encode_init(&mut out, config.unum, &config.team);
        }
        match parse(&frame) {
            Ok(perception) => {
                stats.unknown_predicates += u64::from(perception.unknown_predicates);
                if perception.non_finite_predicates > 0 {
                    let before = stats.non_finite_predicates;
                    let after = before + u64::from(perception.non_finite_predicates);
                    stats.non_finite_predicates = after;
                    // A robot whose physics blew up can send them every cycle:
                    // log the first and then at each doubling of the count.
                    if before == 0 || after.ilog2() > before.ilog2() {
                        warn!(
                            non_finite_predicates = stats.non_finite_predicates,
                            "dropped a sensor with a non-finite value; kept the rest of the message"
                        );
                    }
                }
                brain.perceive(&perception);
            }
            Err(e) => {
                stats.parse_errors += 1;
                let head = String::from_utf8_lossy(&frame[..frame.len().min(80)]);
                warn!(
                    parse_errors = stats.parse_errors,
                    "skipped a malformed server message at {e}: {head:?}"
                );
            }
        }
        if !joined {
            if let Some((unum, side)) = brain.identity() {
                joined = true;
                info!(unum, ?side, "joined as unum {unum} on the {side:?} side");
            }
        }
        if config.action_delay == 0 {
            brain.act(&mut out);
        } else {
            // a test knob: a fresh buffer a cycle is fine
            let mut action = String::new();
            brain.act(&mut action);
            if let Some(old) = delay.pass(action) {
                out.push_str(&old);
            }
        }
        if config.sync {
            encode_syn(&mut out);
        }
        let micros = started.elapsed().as_micros() as u64;
        stats.think_micros += micros;
        stats.max_think_micros = stats.max_think_micros.max(micros);
        if stats.messages % 500 == 0 {
            debug!(
                messages = stats.messages,
                parse_errors = stats.parse_errors,
                mean_think_us = stats.think_micros / stats.messages,
                max_think_us = stats.max_think_micros,
                "cycle stats"
            );
        }
        conn.send(&out).await?;
    }
}

#[cfg(test)]
mod tests {
    use super::ActionDelay;

    #[test]
    fn the_delay_line_gives_each_action_back_its_cycles_later() {
        let mut none = ActionDelay::new(0);
        assert_eq!(none.pass("a".into()).as_deref(), Some("a"));
        let mut two = ActionDelay::new(2);
        let out: Vec<Option<String>> = ["a", "b", "c", "d"]
            .iter()
            .map(|a| two.pass((*a).to_owned()))
            .collect();
        assert_eq!(
            out,
            [None, None, Some("a".to_owned()), Some("b".to_owned())]
        );
    }
}
