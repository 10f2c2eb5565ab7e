//! The monitor/trainer port of rcssserver3d (TCP 3200 by default,
//! protocol.md §9): trainer commands out, ground truth in.
//!
//! Every message is `(header predicates)(RSG 0 1)(scene)` (full) or
//! `(header)(RDS 0 1)(scene)` (difference). The header carries the game
//! time every update and, on change only, the half, scores, play mode (an
//! index into the `play_modes` list of the full header), team names and
//! fouls `(foul index type team unum)`. [`MonitorState`] folds messages into
//! a [`Snapshot`]: the time, play mode, score, new fouls, the ball, and every
//! torso with its side, unum, position and heading, all in global
//! coordinates.
//!
//! [`Monitor`] is the client. A task of its own reads the socket all the
//! time, whatever the caller is doing: a monitor that stops reading fills
//! the server's socket buffer and stalls a single-threaded server
//! (protocol.md §9). Snapshots queue in an unbounded channel, so none is
//! lost, and a caller that only wants the newest can [`Monitor::latest`].
//! Bad messages are counted and skipped; after one the client asks for a
//! full state (`(reqfullstate)`) so the scene is whole again.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use futures_util::{SinkExt, StreamExt};
use nalgebra::Vector3;
use tokio::net::TcpStream;
use tokio::sync::mpsc;
use tokio_util::codec::Framed;
use tracing::{debug, warn};

use super::scene::{self, Cursor, SceneError, SceneGraph};
use crate::agent::connection::codec;
use crate::protocol::number::{parse_f64, parse_u32};
use crate::protocol::Side;

/// The server's play modes by absolute side (`protocol::ServerPlayMode`,
/// named as the trainer speaks them).
pub use crate::protocol::ServerPlayMode as PlayMode;

/// The trainer's view of a mode.
impl PlayMode {
    /// A set piece or stop after which a kick-off attempt is over: the ball
    /// left the field, a foul was called, or the game stopped.
    pub fn ends_attempt(self) -> bool {
        !matches!(
            self,
            PlayMode::BeforeKickOff
                | PlayMode::KickOffLeft
                | PlayMode::KickOffRight
                | PlayMode::PlayOn
                | PlayMode::PassLeft
                | PlayMode::PassRight
        )
    }
}

/// Foul types of the `(foul index type team unum)` predicate (protocol.md §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum FoulKind {
    Crowding,
    Touching,
    IllegalDefence,
    IllegalAttack,
    Incapable,
    KickOff,
    Charging,
    SelfCollision,
    Other(u32),
}

impl FoulKind {
    fn from_index(i: u32) -> FoulKind {
        match i {
            0 => FoulKind::Crowding,
            1 => FoulKind::Touching,
            2 => FoulKind::IllegalDefence,
            3 => FoulKind::IllegalAttack,
            4 => FoulKind::Incapable,
            5 => FoulKind::KickOff,
            6 => FoulKind::Charging,
            7 => FoulKind::SelfCollision,
            n => FoulKind::Other(n),
        }
    }
}

/// One foul called by the server. The server repeats a foul while it holds
/// the player; [`MonitorState`] reports each index once.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Foul {
    pub index: u32,
    pub kind: FoulKind,
    pub side: Option<Side>,
    pub unum: u8,
    /// Game time of the update that reported it.
    pub time: f64,
}

/// One robot's torso as the monitor shows it (global frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentPose {
    /// From the `matLeft`/`matRight` material; `None` before its init.
    pub side: Option<Side>,
    pub unum: Option<u8>,
    pub robot_type: Option<u8>,
    /// Torso centre, m.
    pub position: Vector3<f64>,
    /// Heading of the torso's forward axis (its local +y, protocol.md §7)
    /// in the ground plane: rad, 0 = facing +x, counter-clockwise positive.
    pub yaw: f64,
    /// The torso's up axis (local +z) in the global frame; `up.z` is the
    /// cosine of the torso's tilt from upright.
    pub up: Vector3<f64>,
    /// The torso's forward axis (local +y) in the global frame; `forward.z`
    /// tells face down (-1) from face up (+1) while lying.
    pub forward: Vector3<f64>,
}

impl AgentPose {
    /// Torso height under which a robot counts as fallen. The torso centre
    /// is about 0.385 m over the soles standing (protocol.md §3); lying it is
    /// under 0.15 m. The server's "incapable" rule uses 0.25 (§8).
    pub const FALLEN_HEIGHT: f64 = 0.25;

    pub fn is_fallen(&self) -> bool {
        self.position.z < Self::FALLEN_HEIGHT
    }

    pub fn is(&self, side: Side, unum: u8) -> bool {
        self.side == Some(side) && self.unum == Some(unum)
    }
}

/// The score, left and right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Score {
    pub left: u32,
    pub right: u32,
}

/// The ground truth after one monitor message.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Messages applied so far, this one included.
    pub sequence: u64,
    /// Whether this message was a full update.
    pub full: bool,
    /// Game time, s (paused outside play, reset by `(time T)`).
    pub time: f64,
    pub half: Option<u8>,
    pub play_mode: Option<PlayMode>,
    pub score: Score,
    pub team_left: Option<String>,
    pub team_right: Option<String>,
    /// Ball centre, global, m.
    pub ball: Option<Vector3<f64>>,
    pub agents: Vec<AgentPose>,
    /// Every robot's foot body centres, global, m, and whether each is a
    /// left foot (for skill benches with one robot: the kick's foot speed).
    pub feet: Vec<(bool, Vector3<f64>)>,
    /// The same feet's toe edges ([`scene::TOE_EDGE`]), global, m: what a
    /// kick meets the ball with, as the server moves it.
    pub toes: Vec<(bool, Vector3<f64>)>,
    /// Fouls first reported by this message.
    pub new_fouls: Vec<Foul>,
}

impl Snapshot {
    pub fn agent(&self, side: Side, unum: u8) -> Option<&AgentPose> {
        self.agents.iter().find(|a| a.is(side, unum))
    }
}

/// Why a monitor message was not applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    #[error("header: {0}")]
    Header(SceneError),
    #[error("no (RSG ..) or (RDS ..) marker")]
    NoMarker,
    #[error("scene: {0}")]
    Scene(SceneError),
}

/// Folds monitor messages into ground truth. Plain data, no socket: the
/// tests feed it a recorded stream.
#[derive(Debug, Clone, Default)]
pub struct MonitorState {
    scene: SceneGraph,
    play_modes: Vec<Option<PlayMode>>,
    time: f64,
    half: Option<u8>,
    play_mode_index: Option<u32>,
    score: Score,
    team_left: Option<String>,
    team_right: Option<String>,
    last_foul: Option<u32>,
    sequence: u64,
    /// Messages that could not be applied.
    pub bad_messages: u64,
}

impl MonitorState {
    pub fn new() -> MonitorState {
        MonitorState::default()
    }

    pub fn play_mode(&self) -> Option<PlayMode> {
        let i = usize::try_from(self.play_mode_index?).ok()?;
        match self.play_modes.get(i) {
            Some(m) => *m,
            // before the first full header: the documented order
            None if self.play_modes.is_empty() => PlayMode::ALL.get(i).copied(),
            None => None,
        }
    }

    /// Applies one message (length prefix removed) and returns the ground
    /// truth after it. A bad message is counted and leaves the game state
    /// as far as it was read; its scene is dropped until the next full
    /// update.
    pub fn apply(&mut self, msg: &[u8]) -> Result<Snapshot, FrameError> {
        let r = self.apply_inner(msg);
        if r.is_err() {
            self.bad_messages += 1;
            self.scene.invalidate();
        }
        r
    }

    fn apply_inner(&mut self, msg: &[u8]) -> Result<Snapshot, FrameError> {
        self.sequence += 1;
        let mut c = Cursor::new(msg);
        let mut new_fouls = Vec::new();
        self.header(&mut c, &mut new_fouls)
            .map_err(FrameError::Header)?;
        // the marker: (RSG 0 1) or (RDS 0 1)
        c.expect(b'(').map_err(|_| FrameError::NoMarker)?;
        let full = match c.atom() {
            b"RSG" => true,
            b"RDS" => false,
            _ => return Err(FrameError::NoMarker),
        };
        c.skip_rest_of_list().map_err(FrameError::Scene)?;
        if full {
            self.scene.apply_full(&mut c).map_err(FrameError::Scene)?;
        } else {
            self.scene.apply_diff(&mut c).map_err(FrameError::Scene)?;
        }
        Ok(self.snapshot(full, new_fouls))
    }

    fn header(&mut self, c: &mut Cursor<'_>, fouls: &mut Vec<Foul>) -> Result<(), SceneError> {
        c.expect(b'(')?;
        loop {
            match c.peek() {
                Some(b')') => {
                    c.i += 1;
                    return Ok(());
                }
                Some(b'(') => c.i += 1,
                _ => return Err(SceneError::Syntax(c.i)),
            }
            let at = c.i;
            let name = c.atom();
            let int = |c: &mut Cursor<'_>| parse_u32(c.atom()).ok_or(SceneError::Number(at));
            match name {
                b"time" => {
                    self.time = parse_f64(c.atom()).ok_or(SceneError::Number(at))?;
                }
                b"half" => self.half = u8::try_from(int(c)?).ok(),
                b"score_left" => self.score.left = int(c)?,
                b"score_right" => self.score.right = int(c)?,
                b"play_mode" => self.play_mode_index = Some(int(c)?),
                b"team_left" => {
                    self.team_left = Some(String::from_utf8_lossy(c.atom()).into_owned())
                }
                b"team_right" => {
                    self.team_right = Some(String::from_utf8_lossy(c.atom()).into_owned())
                }
                b"play_modes" => {
                    self.play_modes.clear();
                    loop {
                        let m = c.atom();
                        if m.is_empty() {
                            break;
                        }
                        self.play_modes.push(PlayMode::from_name(m));
                    }
                }
                b"foul" => {
                    let index = int(c)?;
                    let kind = FoulKind::from_index(int(c)?);
                    let side = match int(c)? {
                        1 => Some(Side::Left),
                        2 => Some(Side::Right),
                        _ => None,
                    };
                    let unum = u8::try_from(int(c)?).unwrap_or(0);
                    if !matches!(self.last_foul, Some(last) if index <= last) {
                        self.last_foul = Some(index);
                        fouls.push(Foul {
                            index,
                            kind,
                            side,
                            unum,
                            time: self.time,
                        });
                    }
                }
                _ => {}
            }
            c.skip_rest_of_list()?;
        }
    }

    fn snapshot(&self, full: bool, new_fouls: Vec<Foul>) -> Snapshot {
        let agents = self
            .scene
            .torsos()
            .iter()
            .filter_map(|t| {
                let m = self.scene.world(t.node)?;
                Some(AgentPose {
                    side: t.tag.side,
                    unum: t.tag.unum,
                    robot_type: t.tag.robot_type,
                    position: Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
                    yaw: m[(1, 1)].atan2(m[(0, 1)]),
                    up: Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
                    forward: Vector3::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
                })
            })
            .collect();
        Snapshot {
            sequence: self.sequence,
            full,
            time: self.time,
            half: self.half,
            play_mode: self.play_mode(),
            score: self.score,
            team_left: self.team_left.clone(),
            team_right: self.team_right.clone(),
            ball: self.scene.ball(),
            agents,
            feet: self.scene.feet(),
            toes: self.scene.foot_points(Vector3::from(scene::TOE_EDGE)),
            new_fouls,
        }
    }
}

/// A team in trainer commands.
fn team(side: Side) -> &'static str {
    match side {
        Side::Left => "Left",
        Side::Right => "Right",
    }
}

/// Trainer commands (protocol.md §9; the server's TrainerCommandParser).
/// Several may go in one message; the server applies them in order.
#[derive(Debug, Clone, PartialEq)]
pub enum TrainerCommand {
    PlayMode(PlayMode),
    /// `(kickOff Left|Right|None)`; `None` lets the server choose.
    KickOff(Option<Side>),
    /// Places the ball; `vel` also sets its velocity (and zeroes its spin).
    Ball {
        pos: [f64; 3],
        vel: Option<[f64; 3]>,
    },
    /// Moves a robot, all of its bodies together. `yaw_deg` rotates it too:
    /// the server's angle, 0 = facing +y, -90 = facing +x.
    MoveAgent {
        side: Side,
        unum: u8,
        pos: [f64; 3],
        yaw_deg: Option<f64>,
    },
    DropBall,
    /// Disconnects a robot.
    Kill {
        side: Side,
        unum: u8,
    },
    /// Sets the game time, s (>= 0).
    Time(f64),
    Score {
        left: u32,
        right: u32,
    },
    ReqFullState,
    /// Ends the server.
    KillSim,
}

/// A float for the server: finite, short, never `NaN` or `inf` (those are
/// written as 0, which the server would otherwise refuse silently).
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = if self.0.is_finite() { self.0 } else { 0.0 };
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        f.write_str(if s.is_empty() || s == "-" { "0" } else { s })
    }
}

impl fmt::Display for TrainerCommand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrainerCommand::PlayMode(m) => write!(f, "(playMode {m})"),
            TrainerCommand::KickOff(side) => {
                write!(f, "(kickOff {})", side.map_or("None", team))
            }
            TrainerCommand::Ball { pos, vel } => {
                write!(
                    f,
                    "(ball (pos {} {} {})",
                    Num(pos[0]),
                    Num(pos[1]),
                    Num(pos[2])
                )?;
                if let Some(v) = vel {
                    write!(f, " (vel {} {} {})", Num(v[0]), Num(v[1]), Num(v[2]))?;
                }
                f.write_str(")")
            }
            TrainerCommand::MoveAgent {
                side,
                unum,
                pos,
                yaw_deg,
            } => {
                write!(f, "(agent (unum {unum}) (team {}) ", team(*side))?;
                match yaw_deg {
                    Some(a) => write!(
                        f,
                        "(move {} {} {} {}))",
                        Num(pos[0]),
                        Num(pos[1]),
                        Num(pos[2]),
                        Num(*a)
                    ),
                    None => write!(f, "(pos {} {} {}))", Num(pos[0]), Num(pos[1]), Num(pos[2])),
                }
            }
            TrainerCommand::DropBall => f.write_str("(dropBall)"),
            TrainerCommand::Kill { side, unum } => {
                write!(f, "(kill (unum {unum}) (team {}))", team(*side))
            }
            TrainerCommand::Time(t) => write!(f, "(time {})", Num(t.max(0.0))),
            TrainerCommand::Score { left, right } => {
                write!(f, "(score (left {left}) (right {right}))")
            }
            TrainerCommand::ReqFullState => f.write_str("(reqfullstate)"),
            TrainerCommand::KillSim => f.write_str("(killsim)"),
        }
    }
}

/// Writes commands as one message.
pub fn encode_commands(commands: &[TrainerCommand]) -> String {
    let mut s = String::new();
    for c in commands {
        use fmt::Write;
        let _ = write!(s, "{c}");
    }
    s
}

/// Why the monitor client stopped or failed.
#[derive(Debug, thiserror::Error)]
pub enum MonitorError {
    #[error("cannot connect to the monitor port {addr}: {source}")]
    Connect {
        addr: String,
        source: std::io::Error,
    },
    #[error("the monitor connection closed")]
    Closed,
    #[error("timed out after {0:?} waiting for {1}")]
    Timeout(Duration, String),
}

/// Counters shared with the reader task.
#[derive(Debug, Default)]
pub struct MonitorCounters {
    pub messages: AtomicU64,
    pub bad_messages: AtomicU64,
    pub bytes: AtomicU64,
    /// Nanoseconds spent parsing, summed.
    pub parse_nanos: AtomicU64,
}

/// Sends trainer commands on a [`Monitor`]'s connection.
#[derive(Debug, Clone)]
pub struct CommandSender(mpsc::UnboundedSender<String>);

impl CommandSender {
    /// Queues commands to go out as one message, in order.
    pub fn send(&self, commands: &[TrainerCommand]) -> Result<(), MonitorError> {
        self.send_raw(encode_commands(commands))
    }

    /// Queues a message as written.
    pub fn send_raw(&self, text: impl Into<String>) -> Result<(), MonitorError> {
        self.0.send(text.into()).map_err(|_| MonitorError::Closed)
    }
}

/// A connected monitor client (see the module doc).
pub struct Monitor {
    commands: mpsc::UnboundedSender<String>,
    snapshots: mpsc::UnboundedReceiver<Snapshot>,
    counters: Arc<MonitorCounters>,
    task: tokio::task::JoinHandle<()>,
    last: Option<Snapshot>,
}

impl Drop for Monitor {
    fn drop(&mut self) {
        self.task.abort();
    }
}

impl Monitor {
    /// Connects and starts draining. Must run inside a tokio runtime.
    pub async fn connect(host: &str, port: u16) -> Result<Monitor, MonitorError> {
        let addr = format!("{host}:{port}");
        let stream = TcpStream::connect(&addr)
            .await
            .map_err(|source| MonitorError::Connect {
                addr: addr.clone(),
                source,
            })?;
        let _ = stream.set_nodelay(true);
        let (cmd_tx, cmd_rx) = mpsc::unbounded_channel();
        let (snap_tx, snap_rx) = mpsc::unbounded_channel();
        let counters = Arc::new(MonitorCounters::default());
        let task = tokio::spawn(reader(
            Framed::new(stream, codec()),
            cmd_rx,
            snap_tx,
            counters.clone(),
        ));
        Ok(Monitor {
            commands: cmd_tx,
            snapshots: snap_rx,
            counters,
            task,
            last: None,
        })
    }

    /// Queues commands to go out as one message, in order.
    pub fn send(&self, commands: &[TrainerCommand]) -> Result<(), MonitorError> {
        self.commander().send(commands)
    }

    /// Queues a message as written (e.g. a declaration's `Command`).
    pub fn send_raw(&self, text: impl Into<String>) -> Result<(), MonitorError> {
        self.commander().send_raw(text)
    }

    /// A handle that sends commands on this connection from elsewhere
    /// (another task) while the owner reads.
    pub fn commander(&self) -> CommandSender {
        CommandSender(self.commands.clone())
    }

    /// The next snapshot, in order.
    pub async fn next(&mut self) -> Result<Snapshot, MonitorError> {
        match self.snapshots.recv().await {
            Some(s) => {
                self.last = Some(s.clone());
                Ok(s)
            }
            None => Err(MonitorError::Closed),
        }
    }

    /// Drops queued snapshots and returns the newest (waiting for one if
    /// none has come since the last call).
    pub async fn latest(&mut self) -> Result<Snapshot, MonitorError> {
        let mut s = self.next().await?;
        while let Ok(n) = self.snapshots.try_recv() {
            s = n;
        }
        self.last = Some(s.clone());
        Ok(s)
    }

    /// The last snapshot handed out.
    pub fn last(&self) -> Option<&Snapshot> {
        self.last.as_ref()
    }

    /// Reads snapshots until `pred` holds for one, for at most `timeout` of
    /// wall time.
    pub async fn wait_for(
        &mut self,
        what: &str,
        timeout: Duration,
        mut pred: impl FnMut(&Snapshot) -> bool,
    ) -> Result<Snapshot, MonitorError> {
        let deadline = tokio::time::Instant::now() + timeout;
        loop {
            match tokio::time::timeout_at(deadline, self.next()).await {
                Ok(Ok(s)) if pred(&s) => return Ok(s),
                Ok(Ok(_)) => {}
                Ok(Err(e)) => return Err(e),
                Err(_) => return Err(MonitorError::Timeout(timeout, what.to_owned())),
            }
        }
    }

    pub fn counters(&self) -> &MonitorCounters {
        &self.counters
    }
}

async fn reader(
    mut framed: Framed<TcpStream, tokio_util::codec::LengthDelimitedCodec>,
    mut commands: mpsc::UnboundedReceiver<String>,
    snapshots: mpsc::UnboundedSender<Snapshot>,
    counters: Arc<MonitorCounters>,
) {
    let mut state = MonitorState::new();
    let mut commands_open = true;
    loop {
        tokio::select! {
            frame = framed.next() => {
                let frame = match frame {
                    Some(Ok(f)) => f,
                    Some(Err(e)) => {
                        warn!("monitor connection failed: {e}");
                        return;
                    }
                    None => {
                        debug!("monitor connection closed by the server");
                        return;
                    }
                };
                let started = std::time::Instant::now();
                let result = state.apply(&frame);
                counters.parse_nanos.fetch_add(started.elapsed().as_nanos() as u64, Ordering::Relaxed);
                counters.messages.fetch_add(1, Ordering::Relaxed);
                counters.bytes.fetch_add(frame.len() as u64, Ordering::Relaxed);
                match result {
                    Ok(s) => {
                        // a receiver that went away is not our problem: keep draining
                        let _ = snapshots.send(s);
                    }
                    Err(e) => {
                        let bad = counters.bad_messages.fetch_add(1, Ordering::Relaxed) + 1;
                        let head = String::from_utf8_lossy(&frame[..frame.len().min(80)]);
                        warn!(bad_messages = bad, "skipped a monitor message: {e}: {head:?}");
                        let msg = TrainerCommand::ReqFullState.to_string();
                        if framed.send(bytes::Bytes::from(msg)).await.is_err() {
                            return;
                        }
                    }
                }
            }
            cmd = commands.recv(), if commands_open => {
                match cmd {
                    Some(text) => {
                        debug!(%text, "trainer command");
                        if let Err(e) = framed.send(bytes::Bytes::from(text)).await {
                            warn!("cannot send a trainer command: {e}");
                            return;
                        }
                    }
                    None => commands_open = false,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_encode_as_the_server_reads_them() {
        let s = encode_commands(&[
            TrainerCommand::PlayMode(PlayMode::KickOffLeft),
            TrainerCommand::KickOff(Some(Side::Right)),
            TrainerCommand::Ball {
                pos: [1.5, -2.25, 0.042],
                vel: Some([0.0, f64::NAN, -1.0]),
            },
            TrainerCommand::MoveAgent {
                side: Side::Left,
                unum: 9,
                pos: [-3.0, 1.0, 0.4],
                yaw_deg: Some(-90.0),
            },
            TrainerCommand::Time(0.0),
            TrainerCommand::Score { left: 0, right: 2 },
        ]);
        assert_eq!(
            s,
            "(playMode KickOff_Left)(kickOff Right)(ball (pos 1.5 -2.25 0.042) (vel 0 0 -1))\
(agent (unum 9) (team Left) (move -3 1 0.4 -90))(time 0)(score (left 0) (right 2))"
        );
    }

    #[test]
    fn play_modes_by_name_and_index() {
        for (i, m) in PlayMode::ALL.iter().enumerate() {
            assert_eq!(PlayMode::from_name(m.name().as_bytes()), Some(*m));
            let mut st = MonitorState::new();
            st.play_mode_index = Some(i as u32);
            assert_eq!(st.play_mode(), Some(*m));
        }
        assert_eq!(PlayMode::from_name(b"Kickoff"), None);
        assert!(PlayMode::GoalKickRight.ends_attempt());
        assert!(!PlayMode::PlayOn.ends_attempt());
    }

    #[test]
    fn header_fouls_are_reported_once() {
        let mut st = MonitorState::new();
        let scene = b"(RSG 0 1)((nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)))";
        let msg = |h: &str| [h.as_bytes(), scene].concat();
        let s = st
            .apply(&msg(
                "((time 3.5)(play_mode 3)(score_left 1)(foul 4 1 2 7))",
            ))
            .unwrap();
        assert_eq!(s.time, 3.5);
        assert_eq!(s.play_mode, Some(PlayMode::PlayOn));
        assert_eq!(s.score, Score { left: 1, right: 0 });
        assert_eq!(s.new_fouls.len(), 1);
        assert_eq!(s.new_fouls[0].kind, FoulKind::Touching);
        assert_eq!(s.new_fouls[0].side, Some(Side::Right));
        assert_eq!(s.new_fouls[0].unum, 7);
        let s = st.apply(&msg("((time 3.6)(foul 4 1 2 7))")).unwrap();
        assert!(s.new_fouls.is_empty());
        assert!(st.apply(b"((time x))(RDS 0 1)(())").is_err());
        assert!(st.apply(b"((time 1))(XYZ 0 1)(())").is_err());
        assert_eq!(st.bad_messages, 2);
    }
}
