//! Fielding players against a local server from inside the bench process:
//! our own as tokio tasks running [`crate::agent::player::run`], a peer
//! team's as child processes.
//!
//! They join one after another, each once the monitor shows the previous
//! one on the field with its side and unum (protocol.md §1): robots that
//! connect at the very same moment pile up at the spawn point, and agents
//! connecting together can stall a sync-mode server. A fresh agent must
//! answer its first messages with `(syn)` in sync mode; ours do
//! (`PlayerConfig::sync`).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use tracing::{debug, warn};

use super::monitor::{Monitor, MonitorError};
use crate::agent::brain::Brain;
use crate::agent::player::{self, PlayerConfig};
use crate::protocol::{RobotType, Side};

/// One player to field.
#[derive(Debug, Clone, PartialEq)]
pub struct PlayerSpec {
    pub team: String,
    pub unum: u8,
    pub robot_type: RobotType,
    /// The side it must end up on (the first team to join is left).
    pub side: Side,
    /// Ours (a task) or a peer's (a child process).
    pub kind: PlayerKind,
    /// Ours: cycles its actions are held back (`--action-delay`; 0 in play).
    pub action_delay: usize,
}

/// Who plays a [`PlayerSpec`].
#[derive(Debug, Clone, PartialEq)]
pub enum PlayerKind {
    /// A task running our player.
    Ours,
    /// A command line run through `sh -c`, with `{host}`, `{port}`,
    /// `{team}`, `{unum}` and `{type}` replaced (`--opponent`).
    External(String),
}

/// Makes the brain of one of our players.
pub type BrainFactory = Arc<dyn Fn(&PlayerSpec) -> Brain + Send + Sync>;

pub use crate::agent::data::PlayerData;

/// Fielded players' brains from the data files.
impl PlayerData {
    /// A factory of [`Self::brain`] for fielded players.
    pub fn brains(self) -> BrainFactory {
        Arc::new(move |spec: &PlayerSpec| self.brain(spec.robot_type, spec.unum, &spec.team))
    }
}

/// Why fielding failed.
#[derive(Debug, thiserror::Error)]
pub enum FieldError {
    #[error("{team} unum {unum} on the {side:?} side: {source}")]
    NotJoined {
        team: String,
        unum: u8,
        side: Side,
        source: MonitorError,
    },
    #[error("cannot start the opponent command {command:?}: {source}")]
    Spawn {
        command: String,
        source: std::io::Error,
    },
}

/// One player on the field: our task or a peer's process. Dropping it
/// disconnects the player (task aborted, process killed).
pub enum PlayerHandle {
    Task(tokio::task::JoinHandle<()>),
    Process(tokio::process::Child),
}

impl PlayerHandle {
    /// Disconnects the player now.
    pub fn stop(&mut self) {
        match self {
            PlayerHandle::Task(t) => t.abort(),
            PlayerHandle::Process(c) => {
                if let Err(e) = c.start_kill() {
                    debug!("opponent process: {e}");
                }
            }
        }
    }

    /// Whether it ended by itself (a lost connection, a crashed process).
    pub fn has_ended(&mut self) -> bool {
        match self {
            PlayerHandle::Task(t) => t.is_finished(),
            PlayerHandle::Process(c) => !matches!(c.try_wait(), Ok(None)),
        }
    }
}

impl Drop for PlayerHandle {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The players of a [`field`] call, in the order of their specs.
#[derive(Default)]
pub struct Fielded {
    pub specs: Vec<PlayerSpec>,
    pub handles: Vec<PlayerHandle>,
}

impl Fielded {
    pub fn len(&self) -> usize {
        self.handles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.handles.is_empty()
    }

    /// Disconnects every player now.
    pub fn stop(&mut self) {
        for h in &mut self.handles {
            h.stop();
        }
    }

    /// Whether one of the players has ended by itself.
    pub fn any_ended(&mut self) -> bool {
        self.handles.iter_mut().any(PlayerHandle::has_ended)
    }

    /// Replaces every player by a fresh one, one at a time: each leaves,
    /// the monitor sees it gone, its successor joins. The server is never
    /// empty (with two or more players), which matters: an empty sync-mode
    /// server blocks up to a second per cycle waiting for agents
    /// (SimSpark's NetControl `BlockOnReadMessages`), so a first join takes
    /// 1-2 s against 0.1 s for a join beside others.
    pub async fn refresh(
        &mut self,
        monitor: &mut Monitor,
        host: &str,
        port: u16,
        brains: &BrainFactory,
        timeout: Duration,
    ) -> Result<(), FieldError> {
        for k in 0..self.handles.len() {
            let spec = self.specs[k].clone();
            self.handles[k].stop();
            wait_presence(monitor, &spec, false, timeout).await?;
            self.handles[k] = field_one(monitor, host, port, &spec, brains, timeout, None).await?;
        }
        Ok(())
    }
}

fn expand(template: &str, host: &str, port: u16, spec: &PlayerSpec) -> String {
    template
        .replace("{host}", host)
        .replace("{port}", &port.to_string())
        .replace("{team}", &spec.team)
        .replace("{unum}", &spec.unum.to_string())
        .replace("{type}", &spec.robot_type.id().to_string())
}

/// Fields `specs` in order on the server at `host:port`, each once the
/// monitor shows the previous one; `join_timeout` bounds each join (wall
/// time).
pub async fn field(
    monitor: &mut Monitor,
    host: &str,
    port: u16,
    specs: &[PlayerSpec],
    brains: &BrainFactory,
    join_timeout: Duration,
    log_dir: Option<&PathBuf>,
) -> Result<Fielded, FieldError> {
    let mut fielded = Fielded::default();
    for spec in specs {
        let h = field_one(monitor, host, port, spec, brains, join_timeout, log_dir).await?;
        fielded.specs.push(spec.clone());
        fielded.handles.push(h);
    }
    Ok(fielded)
}

/// Starts one player and waits until the monitor shows it on its side with
/// its unum.
pub async fn field_one(
    monitor: &mut Monitor,
    host: &str,
    port: u16,
    spec: &PlayerSpec,
    brains: &BrainFactory,
    join_timeout: Duration,
    log_dir: Option<&PathBuf>,
) -> Result<PlayerHandle, FieldError> {
    let handle = match &spec.kind {
        PlayerKind::Ours => {
            let config = PlayerConfig {
                host: host.to_owned(),
                port,
                team: spec.team.clone(),
                unum: spec.unum,
                robot_type: spec.robot_type,
                sync: true,
                action_delay: spec.action_delay,
            };
            let brain = brains(spec);
            let (team, unum) = (spec.team.clone(), spec.unum);
            PlayerHandle::Task(tokio::spawn(async move {
                match player::run(config, brain).await {
                    Ok(stats) => debug!(%team, unum, ?stats, "player disconnected"),
                    Err(e) => warn!(%team, unum, "player stopped: {e}"),
                }
            }))
        }
        PlayerKind::External(template) => {
            let command = expand(template, host, port, spec);
            let spawn_err = |source| FieldError::Spawn {
                command: command.clone(),
                source,
            };
            let mut cmd = tokio::process::Command::new("sh");
            cmd.arg("-c").arg(&command).kill_on_drop(true);
            cmd.stdin(std::process::Stdio::null());
            match log_dir {
                Some(dir) => {
                    let path = dir.join(format!("{}-{}.log", spec.team, spec.unum));
                    let f = std::fs::File::create(&path).map_err(spawn_err)?;
                    let f2 = f.try_clone().map_err(spawn_err)?;
                    cmd.stdout(f).stderr(f2);
                }
                None => {
                    cmd.stdout(std::process::Stdio::null())
                        .stderr(std::process::Stdio::null());
                }
            }
            PlayerHandle::Process(cmd.spawn().map_err(spawn_err)?)
        }
    };
    wait_presence(monitor, spec, true, join_timeout).await?;
    debug!(team = %spec.team, unum = spec.unum, side = ?spec.side, "joined");
    Ok(handle)
}

/// Waits until the monitor shows the player on the field (`present`) or
/// no longer.
async fn wait_presence(
    monitor: &mut Monitor,
    spec: &PlayerSpec,
    present: bool,
    timeout: Duration,
) -> Result<(), FieldError> {
    let (side, unum) = (spec.side, spec.unum);
    let what = if present {
        "a player to join"
    } else {
        "a player to leave"
    };
    monitor
        .wait_for(what, timeout, |s| s.agent(side, unum).is_some() == present)
        .await
        .map(|_| ())
        .map_err(|source| FieldError::NotJoined {
            team: spec.team.clone(),
            unum,
            side,
            source,
        })
}
