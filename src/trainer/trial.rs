//! Trials: one parameter set scored by N attempts on local servers, the
//! worker that an optimizer calls (seed/thesis.txt §3.2: "workers ... run
//! simulations in order to determine the fitness function for a given
//! trial").
//!
//! A [`Worker`] owns one local server and its monitor, and runs attempts on
//! it one after another: reset the game (`BeforeKickOff`, time 0, score 0:0),
//! field fresh players (one after another; those of the last attempt leave
//! one at a time, so the server is never empty), let them beam and settle,
//! send the declaration's command (`(kickOff Left)`), then watch the monitor
//! until a goal (the score changes), the ball leaves play or a foul stops it
//! (any set-piece play mode), or `MaxTime` game seconds pass; then
//! disconnect the players. Fresh players make attempts independent, as the
//! thesis's were, and a server is started once per worker, not per attempt.
//! K workers run in parallel (`--servers K`), taking attempts from a shared
//! counter.

use std::cell::{Cell, RefCell};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use futures_util::future::LocalBoxFuture;
use serde::Serialize;
use tracing::{debug, info, warn};

use std::path::Path;

use super::declaration::{
    check_definition, load_declaration, load_definition, parse_declaration, reward_parameters,
    Declaration, Definition, Optimization,
};
use super::fitness::{kickoff_fitness, Goal, KickOffOutcome, RewardParameters};
use super::monitor::{Foul, Monitor, MonitorError, PlayMode, Snapshot, TrainerCommand};
use super::players::{
    field, BrainFactory, FieldError, Fielded, PlayerData, PlayerKind, PlayerSpec,
};
use super::server::{LocalServer, ServerError, ServerSettings};
use crate::protocol::{RobotType, Side};
use crate::setplay::bind::{bind, BoundSetplay, Options};
use crate::setplay::check::find_setplay_in;
use crate::setplay::validate::{validate_bound, validate_declaration};

/// Everything one kick-off trial needs, whatever file it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    pub name: String,
    pub reward: RewardParameters,
    /// In joining order: ours first (they get the left side).
    pub players: Vec<PlayerSpec>,
    /// Trainer command(s) that start an attempt.
    pub command: String,
    /// Game seconds an attempt may last after the command.
    pub max_time: f64,
    pub server: ServerSettings,
    pub our_side: Side,
    /// Game seconds to wait after the last player joined, before the
    /// command: the robots beam and settle into their stance.
    pub settle_seconds: f64,
    /// Wall time one player may take to appear on the field.
    pub join_timeout: Duration,
    /// The declared setplay bound with the definition's values: the only
    /// setplay our players run ([`TrialSpec::brains`]). `None` only for a
    /// declaration without parameters and without a setplay of its name (a
    /// measurement check such as a thrown ball).
    pub setplay: Option<TrialSetplay>,
}

/// The formation place given to the unums a trial does not field: farther
/// from every role's place than any place on the field.
pub const ABSENT_PLACE: [f64; 3] = [-1000.0, 0.0, 0.0];

/// The setplay a trial plays, and the file it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSetplay {
    pub path: PathBuf,
    pub bound: BoundSetplay,
}

/// Finds the setplay named as the declaration in the first of `dirs` that
/// has one, checks the declaration against it and binds the definition's
/// values to it (deltas on its bases, the options its file enables). A
/// declaration with parameters needs a setplay: without one its values
/// would reach no player.
pub fn trial_setplay(
    decl: &Declaration,
    decl_path: &Path,
    def: &Definition,
    def_path: &Path,
    dirs: &[PathBuf],
) -> Result<Option<TrialSetplay>, String> {
    let mut found = None;
    for dir in dirs {
        found = find_setplay_in(dir, &decl.name).map_err(|d| d.to_string())?;
        if found.is_some() {
            break;
        }
    }
    let Some((path, sp)) = found else {
        if decl.parameters.is_empty() {
            return Ok(None);
        }
        let looked: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        return Err(format!(
            "{}:{}: no setplay named {:?} in {}: the definition's values would reach no player",
            decl_path.display(),
            decl.line,
            decl.name,
            looked.join(", ")
        ));
    };
    validate_declaration(decl, decl_path, &sp, &path).map_err(|d| d.to_string())?;
    let bound =
        bind(&sp, &path, Some((def, def_path)), Options::FromFile).map_err(|d| d.to_string())?;
    validate_bound(&bound, &path, Some((def, def_path))).map_err(|d| d.to_string())?;
    Ok(Some(TrialSetplay { path, bound }))
}

/// A team name the server accepts (at most 15 letters, digits, `_`, `-`).
fn team_name(s: &str) -> String {
    let mut t: String = s
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-')
        .take(15)
        .collect();
    if t.is_empty() {
        t.push_str("opponent");
    }
    t
}

impl TrialSpec {
    /// Builds a kick-off trial from a declaration and a definition. The
    /// first team of the `Players` list is ours (played as `our_team`, left);
    /// the others are opponents, played by our own player, or by `opponent`
    /// (a command template, see [`PlayerKind::External`]) when given.
    ///
    /// `setplay_dirs`: where to look for the declared setplay
    /// ([`trial_setplay`]).
    pub fn kickoff(
        decl: &Declaration,
        decl_path: &Path,
        def: &Definition,
        def_path: &Path,
        setplay_dirs: &[PathBuf],
        our_team: &str,
        opponent: Option<&str>,
    ) -> Result<TrialSpec, String> {
        check_definition(def, def_path, decl, decl_path)?;
        let reward = reward_parameters(decl, decl_path)?;
        let first = decl
            .players
            .first()
            .ok_or("the declaration names no player")?
            .team
            .clone();
        let mut ours = Vec::new();
        let mut theirs = Vec::new();
        for p in &decl.players {
            let robot_type = RobotType::new(p.robot_type.unwrap_or(0))
                .ok_or_else(|| format!("robot type {:?}", p.robot_type))?;
            if p.team == first {
                ours.push(PlayerSpec {
                    team: team_name(our_team),
                    unum: p.number,
                    robot_type,
                    side: Side::Left,
                    kind: PlayerKind::Ours,
                    action_delay: 0,
                });
            } else {
                theirs.push(PlayerSpec {
                    team: team_name(&p.team),
                    unum: p.number,
                    robot_type,
                    side: Side::Right,
                    kind: opponent.map_or(PlayerKind::Ours, |c| PlayerKind::External(c.to_owned())),
                    action_delay: 0,
                });
            }
        }
        let mut teams: Vec<&str> = theirs.iter().map(|p| p.team.as_str()).collect();
        teams.dedup();
        if teams.len() > 1 {
            return Err(format!(
                "more than two teams in <Players>: {first}, {}",
                teams.join(", ")
            ));
        }
        if theirs
            .first()
            .is_some_and(|p| p.team == team_name(our_team))
        {
            return Err("the opponents' team name is ours".into());
        }
        for (i, a) in ours.iter().chain(&theirs).enumerate() {
            if ours
                .iter()
                .chain(&theirs)
                .skip(i + 1)
                .any(|b| b.side == a.side && b.unum == a.unum)
            {
                return Err(format!("unum {} twice on one team", a.unum));
            }
        }
        let o = decl.optimization.clone().unwrap_or(Optimization {
            sync_mode: true,
            real_time: false,
            soccer_rules: true,
            command: None,
            max_time: 30.0,
            line: 0,
        });
        if !o.soccer_rules {
            warn!("SoccerRules=\"false\": rcssserver3d always applies its rules; trials run with them");
        }
        if !o.sync_mode {
            warn!("SyncMode=\"false\": trials run in sync mode anyway (they need it to be repeatable)");
        }
        ours.extend(theirs);
        let setplay = trial_setplay(decl, decl_path, def, def_path, setplay_dirs)?;
        Ok(TrialSpec {
            name: decl.name.clone(),
            reward,
            players: ours,
            command: o.command.unwrap_or_else(|| "(kickOff Left)".to_owned()),
            max_time: o.max_time,
            server: ServerSettings {
                sync: true,
                real_time: o.real_time,
                ..ServerSettings::default()
            },
            our_side: Side::Left,
            settle_seconds: 1.0,
            join_timeout: Duration::from_secs(20),
            setplay,
        })
    }

    /// The brains of the trial's players: ours run the trial's setplay and
    /// no other; the opponents (our player standing in for a peer team) run
    /// none, they defend from their formation places.
    ///
    /// The setplay gives its roles to the teammates closest to each role's
    /// place, taking every unum at its formation place (all agents agree
    /// without talking, `strategy::setplay_adapter`). In a trial only the
    /// declared players are on the field, so for ours the places of the
    /// other unums are moved [`ABSENT_PLACE`], far off the field: the roles
    /// go to the declared players, as `nao3d check` assumes when it fills
    /// them from the declaration (`setplay::validate`).
    pub fn brains(&self, data: PlayerData) -> BrainFactory {
        let our_side = self.our_side;
        let present: Vec<u8> = self
            .players
            .iter()
            .filter(|p| p.side == our_side)
            .map(|p| p.unum)
            .collect();
        let mut formation = data.formation.clone();
        for (k, place) in formation.positions.iter_mut().enumerate() {
            if !present.iter().any(|&u| usize::from(u) == k + 1) {
                *place = ABSENT_PLACE;
            }
        }
        let ours = PlayerData {
            setplays: self.setplay.iter().map(|s| s.bound.clone()).collect(),
            formation,
            ..data.clone()
        };
        let theirs = PlayerData {
            setplays: Vec::new(),
            ..data
        };
        Arc::new(move |spec: &PlayerSpec| {
            let data = if spec.side == our_side {
                &ours
            } else {
                &theirs
            };
            data.brain(spec.robot_type, spec.unum, &spec.team)
        })
    }
}

impl TrialSpec {
    /// [`TrialSpec::kickoff`] from files; without a declaration file, the
    /// thesis's listing 3.1 (`default_declaration`). The setplay is looked
    /// for beside the definition, beside the declaration, then in
    /// `DATA/setplays` (`data`: the players' data folder).
    pub fn kickoff_files(
        decl_path: Option<&Path>,
        default_declaration: &str,
        def_path: &Path,
        data: &Path,
        our_team: &str,
        opponent: Option<&str>,
    ) -> Result<TrialSpec, String> {
        let builtin = Path::new("<built-in listing 3.1>");
        let (decl, decl_path) = match decl_path {
            Some(p) => (load_declaration(p)?, p),
            None => (parse_declaration(builtin, default_declaration)?, builtin),
        };
        let def = load_definition(def_path)?;
        let dirs = setplay_dirs(def_path, decl_path, data);
        TrialSpec::kickoff(&decl, decl_path, &def, def_path, &dirs, our_team, opponent)
    }
}

/// The folders of the definition and of the declaration, then
/// `DATA/setplays`, each once.
fn setplay_dirs(def_path: &Path, decl_path: &Path, data: &Path) -> Vec<PathBuf> {
    let parent = |p: &Path| match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut dirs = vec![parent(def_path)];
    if decl_path.exists() {
        dirs.push(parent(decl_path));
    }
    dirs.push(data.join("setplays"));
    let mut out: Vec<PathBuf> = Vec::new();
    for d in dirs {
        if !out.iter().any(|o| same_dir(o, &d)) {
            out.push(d);
        }
    }
    out
}

fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// Where a robot stood when the trial's command went out (monitor ground
/// truth): the check that a definition's positions reached the players.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StartPose {
    pub side: Option<Side>,
    pub unum: Option<u8>,
    pub x: f64,
    pub y: f64,
    /// Heading, deg.
    pub yaw_deg: f64,
}

/// How an attempt ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    Goal,
    OwnGoal,
    MaxTime,
    /// Play stopped: the ball left the field, a foul, a disallowed goal
    /// (goal kick), the game ended.
    Stopped(PlayMode),
}

/// One attempt's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrialResult {
    pub index: usize,
    pub server: usize,
    pub fitness: f64,
    #[serde(flatten)]
    pub outcome: KickOffOutcome,
    pub end: EndReason,
    /// Wall seconds of the whole attempt, setup included.
    pub wall_seconds: f64,
    /// Wall seconds from the reset to the command (joining, settling).
    pub setup_seconds: f64,
    pub fouls: Vec<Foul>,
    /// Every robot's place when the command went out.
    pub start: Vec<StartPose>,
}

/// Why trials could not run.
#[derive(Debug, thiserror::Error)]
pub enum TrialError {
    #[error(transparent)]
    Server(#[from] ServerError),
    #[error(transparent)]
    Monitor(#[from] MonitorError),
    #[error(transparent)]
    Field(#[from] FieldError),
    #[error("server {server}: {message}")]
    Failed { server: usize, message: String },
}

/// One local server and its monitor.
pub struct Worker {
    pub id: usize,
    server: LocalServer,
    /// The server's settings (its monitor step counts the settle wait).
    settings: ServerSettings,
    monitor: Monitor,
    /// The players of the last attempt, replaced one by one before the next.
    players: Option<Fielded>,
}

impl Worker {
    /// Starts a server and connects the monitor.
    pub async fn start(id: usize, settings: &ServerSettings) -> Result<Worker, TrialError> {
        let server = LocalServer::start(settings).await?;
        let monitor = Monitor::connect("127.0.0.1", server.monitor_port()).await?;
        let mut w = Worker {
            id,
            server,
            settings: settings.clone(),
            monitor,
            players: None,
        };
        w.monitor
            .wait_for("the first monitor update", Duration::from_secs(20), |_| {
                true
            })
            .await?;
        Ok(w)
    }

    pub fn server(&self) -> &LocalServer {
        &self.server
    }

    pub fn monitor(&mut self) -> &mut Monitor {
        &mut self.monitor
    }

    /// Brings the game back to its start: BeforeKickOff, 0:0 at time 0.
    async fn reset(&mut self) -> Result<Snapshot, TrialError> {
        self.monitor.send(&[
            TrainerCommand::PlayMode(PlayMode::BeforeKickOff),
            TrainerCommand::Time(0.0),
            TrainerCommand::Score { left: 0, right: 0 },
        ])?;
        Ok(self
            .monitor
            .wait_for("the reset", Duration::from_secs(20), |s| {
                s.play_mode == Some(PlayMode::BeforeKickOff)
                    && s.time == 0.0
                    && s.score.left == 0
                    && s.score.right == 0
            })
            .await?)
    }

    /// Prepares an attempt: resets the game, fields fresh players (the
    /// last attempt's are replaced one by one, see [`Fielded::refresh`]) and
    /// lets them settle for `settle_seconds` of game time (counted in
    /// monitor updates: the game clock stands still before the kick-off).
    pub async fn prepare(
        &mut self,
        players: &[PlayerSpec],
        brains: &BrainFactory,
        join_timeout: Duration,
        settle_seconds: f64,
    ) -> Result<Fielded, TrialError> {
        self.reset().await?;
        let port = self.server.agent_port();
        let fielded = match self.players.take() {
            Some(mut p) if p.specs == players => {
                p.refresh(&mut self.monitor, "127.0.0.1", port, brains, join_timeout)
                    .await?;
                p
            }
            _ => {
                field(
                    &mut self.monitor,
                    "127.0.0.1",
                    port,
                    players,
                    brains,
                    join_timeout,
                    None,
                )
                .await?
            }
        };
        self.wait(settle_seconds).await?;
        Ok(fielded)
    }

    /// Lets `seconds` of game time pass (counted in monitor updates, as in
    /// [`Worker::prepare`]): the robots stand meanwhile.
    pub async fn wait(&mut self, seconds: f64) -> Result<(), TrialError> {
        for _ in 0..self.settings.updates_in(seconds) {
            self.monitor.next().await?;
        }
        Ok(())
    }

    /// Keeps the players for the next attempt.
    pub fn keep(&mut self, players: Fielded) {
        self.players = Some(players);
    }

    /// Runs one kick-off attempt (see the module doc).
    pub async fn kickoff_attempt(
        &mut self,
        spec: &TrialSpec,
        brains: &BrainFactory,
        index: usize,
    ) -> Result<TrialResult, TrialError> {
        let started = Instant::now();
        let mut players = self
            .prepare(
                &spec.players,
                brains,
                spec.join_timeout,
                spec.settle_seconds,
            )
            .await?;
        let setup_seconds = started.elapsed().as_secs_f64();
        let start = self.monitor.last().map_or_else(Vec::new, |s| {
            s.agents
                .iter()
                .map(|a| StartPose {
                    side: a.side,
                    unum: a.unum,
                    x: a.position.x,
                    y: a.position.y,
                    yaw_deg: a.yaw.to_degrees(),
                })
                .collect()
        });
        self.monitor.send_raw(spec.command.clone())?;
        let wall_limit = Duration::from_secs_f64(60.0 + 10.0 * spec.max_time);
        let mut t0: Option<f64> = None;
        let mut max_height = 0.0f64;
        let mut fouls = Vec::new();
        let (goal, end, time) = loop {
            if started.elapsed() > wall_limit {
                return Err(TrialError::Failed {
                    server: self.id,
                    message: format!("attempt {index} took more than {wall_limit:?} of wall time"),
                });
            }
            if players.any_ended() {
                return Err(TrialError::Failed {
                    server: self.id,
                    message: format!("a player lost its connection in attempt {index}"),
                });
            }
            let s = self.monitor.next().await?;
            fouls.extend(s.new_fouls.iter().copied());
            let Some(pm) = s.play_mode else { continue };
            let start = match t0 {
                Some(t) => t,
                None if pm != PlayMode::BeforeKickOff => {
                    t0 = Some(s.time);
                    s.time
                }
                None => continue,
            };
            if let Some(b) = s.ball {
                max_height = max_height.max(b.z);
            }
            let t = s.time - start;
            let (ours, theirs) = match spec.our_side {
                Side::Left => (s.score.left, s.score.right),
                Side::Right => (s.score.right, s.score.left),
            };
            if ours > 0 {
                break (Goal::Scored, EndReason::Goal, t);
            }
            if theirs > 0 {
                break (Goal::Conceded, EndReason::OwnGoal, t);
            }
            if pm.ends_attempt() {
                break (Goal::None, EndReason::Stopped(pm), t);
            }
            if t >= spec.max_time {
                break (Goal::None, EndReason::MaxTime, t);
            }
        };
        self.keep(players);
        let outcome = KickOffOutcome {
            goal,
            time,
            max_height,
        };
        let result = TrialResult {
            index,
            server: self.id,
            fitness: kickoff_fitness(&outcome, &spec.reward),
            outcome,
            end,
            wall_seconds: started.elapsed().as_secs_f64(),
            setup_seconds,
            fouls,
            start,
        };
        debug!(?result, "attempt done");
        Ok(result)
    }
}

/// Everything a run of trials measured.
#[derive(Debug, Clone, Serialize)]
pub struct TrialRun {
    pub name: String,
    /// The setplay our players ran, with the values they ran it with.
    pub setplay: Option<PlayedSetplay>,
    pub trials: Vec<TrialResult>,
    pub servers: usize,
    pub wall_seconds: f64,
    /// Wall seconds to start the servers (not part of any attempt).
    pub startup_seconds: f64,
}

/// What a run reports of its setplay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlayedSetplay {
    pub path: String,
    /// Effective values (base + the definition's delta), by parameter.
    pub values: Vec<(String, Vec<f64>)>,
    pub options: Vec<String>,
}

/// Runs `n` attempts over `servers` local servers. `on_result` sees every
/// result as it comes (for a progress bar). An attempt that fails (server
/// crash, a player that never joins) is retried on a restarted server, at
/// most twice.
pub async fn run_kickoff_trials(
    spec: &TrialSpec,
    brains: &BrainFactory,
    n: usize,
    servers: usize,
    on_result: &dyn Fn(&TrialResult),
) -> Result<TrialRun, TrialError> {
    let attempt = |mut w: Worker,
                   index: usize|
     -> LocalBoxFuture<'_, (Worker, Result<TrialResult, TrialError>)> {
        Box::pin(async move {
            let r = w.kickoff_attempt(spec, brains, index).await;
            (w, r)
        })
    };
    let run = run_attempts(&spec.server, n, servers, &attempt, on_result).await?;
    Ok(TrialRun {
        name: spec.name.clone(),
        setplay: spec.setplay.as_ref().map(|s| PlayedSetplay {
            path: s.path.display().to_string(),
            values: s.bound.values.clone(),
            options: s.bound.options.clone(),
        }),
        trials: run.results,
        servers: run.servers,
        wall_seconds: run.wall_seconds,
        startup_seconds: run.startup_seconds,
    })
}

/// Results of [`run_attempts`], in attempt order.
#[derive(Debug, Clone)]
pub struct Attempts<R> {
    pub results: Vec<R>,
    pub servers: usize,
    pub wall_seconds: f64,
    pub startup_seconds: f64,
}

/// One attempt: takes the worker and the attempt's index, gives the worker
/// back with the result.
pub type Attempt<'a, R> =
    dyn Fn(Worker, usize) -> LocalBoxFuture<'a, (Worker, Result<R, TrialError>)> + 'a;

/// The shared harness of trials and benches: starts `servers` workers and
/// lets each take attempts `0..n` from a shared counter until none is left.
/// A failed attempt restarts its worker's server and is tried again, twice
/// at most.
pub async fn run_attempts<'a, R>(
    settings: &ServerSettings,
    n: usize,
    servers: usize,
    attempt: &Attempt<'a, R>,
    on_result: &dyn Fn(&R),
) -> Result<Attempts<R>, TrialError> {
    let servers = servers.clamp(1, n.max(1));
    let started = Instant::now();
    let mut workers = Vec::with_capacity(servers);
    for id in 0..servers {
        workers.push(Worker::start(id, settings).await?);
    }
    let startup_seconds = started.elapsed().as_secs_f64();
    info!(servers, startup_seconds, "servers up");
    let next = Cell::new(0usize);
    let results = RefCell::new(Vec::with_capacity(n));
    let run_worker = |mut w: Worker| {
        let next = &next;
        let results = &results;
        async move {
            loop {
                let index = next.get();
                if index >= n {
                    return Ok::<(), TrialError>(());
                }
                next.set(index + 1);
                let mut tries = 0;
                loop {
                    let (back, r) = attempt(w, index).await;
                    w = back;
                    match r {
                        Ok(r) => {
                            on_result(&r);
                            results.borrow_mut().push((index, r));
                            break;
                        }
                        Err(e) if tries < 2 => {
                            tries += 1;
                            warn!(
                                server = w.id,
                                index, "attempt failed ({e}); restarting the server"
                            );
                            let id = w.id;
                            drop(w);
                            w = Worker::start(id, settings).await?;
                        }
                        Err(e) => return Err(e),
                    }
                }
            }
        }
    };
    let outcomes = futures_util::future::join_all(workers.into_iter().map(run_worker)).await;
    for o in outcomes {
        o?;
    }
    let mut results = results.into_inner();
    results.sort_by_key(|(i, _)| *i);
    Ok(Attempts {
        results: results.into_iter().map(|(_, r)| r).collect(),
        servers,
        wall_seconds: started.elapsed().as_secs_f64(),
        startup_seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trainer::declaration::parse_definition;

    fn seed() -> (Declaration, Definition) {
        (
            parse_declaration(Path::new("d.xml"), DECL).unwrap(),
            parse_definition(Path::new("f.xml"), DEF).unwrap(),
        )
    }

    fn kick(
        d: &Declaration,
        f: &Definition,
        team: &str,
        opponent: Option<&str>,
    ) -> Result<TrialSpec, String> {
        let dirs = [crate_dir().join("setplays")];
        TrialSpec::kickoff(
            d,
            Path::new("d.xml"),
            f,
            Path::new("f.xml"),
            &dirs,
            team,
            opponent,
        )
    }

    fn crate_dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    /// Where a trial's brain for `spec` beams in BeforeKickOff (x, y).
    fn beam_of(brains: &BrainFactory, spec: &PlayerSpec) -> Option<(f64, f64)> {
        let mut b = brains(spec);
        let side = if spec.side == Side::Left {
            "left"
        } else {
            "right"
        };
        let msg = format!(
            "(GS (unum {}) (team {side}) (t 0.00) (pm BeforeKickOff))",
            spec.unum
        );
        b.perceive(&crate::protocol::parse(msg.as_bytes()).unwrap());
        let mut out = String::new();
        b.act(&mut out);
        let rest = &out[out.find("(beam ")? + 6..];
        let mut it = rest[..rest.find(')')?].split_whitespace();
        let x = it.next()?.parse().ok()?;
        let y = it.next()?.parse().ok()?;
        Some((x, y))
    }

    const DECL: &str = include_str!("../../tests/fixtures/trainer/listing-3.1-declaration.xml");
    const DEF: &str = include_str!("../../tests/fixtures/trainer/listing-3.2-definition.xml");

    #[test]
    fn the_thesis_declaration_makes_a_two_against_two_kickoff() {
        let (d, f) = seed();
        let s = kick(&d, &f, "nao3d", None).unwrap();
        assert_eq!(s.players.len(), 4);
        assert_eq!((s.players[0].unum, s.players[0].robot_type.id()), (11, 4));
        assert_eq!(s.players[0].side, Side::Left);
        assert_eq!(s.players[0].team, "nao3d");
        assert_eq!(s.players[2].team, "MagmaOffenburg");
        assert_eq!(s.players[2].side, Side::Right);
        assert_eq!(s.players[2].kind, PlayerKind::Ours);
        assert_eq!(s.command, "(kickOff Left)");
        assert!(s.server.sync && !s.server.real_time);
        let s = kick(&d, &f, "nao3d", Some("peer {port} {unum}")).unwrap();
        assert_eq!(
            s.players[3].kind,
            PlayerKind::External("peer {port} {unum}".into())
        );
        assert_eq!(s.players[1].kind, PlayerKind::Ours);
    }

    #[test]
    fn bad_player_lists_are_refused() {
        let (d, f) = seed();
        let mut d2 = d.clone();
        d2.players[1].number = 11;
        assert!(kick(&d2, &f, "nao3d", None).unwrap_err().contains("twice"));
        let mut d3 = d.clone();
        d3.players[3].team = "Third".into();
        assert!(kick(&d3, &f, "nao3d", None).is_err());
        assert!(kick(&d, &f, "MagmaOffenburg", None).is_err());
    }

    #[test]
    fn the_players_play_the_definition_they_are_scored_for() {
        let (d, _) = seed();
        let hand = parse_definition(
            Path::new("k.xml"),
            include_str!("../../tests/fixtures/trainer/kickoff-definition.xml"),
        )
        .unwrap();
        let mut zero = hand.clone();
        for p in &mut zero.parameters {
            p.values.iter_mut().for_each(|v| *v = 0.0);
        }
        let data = PlayerData::load(&crate_dir()).unwrap();
        let beams = |f: &Definition| {
            let s = kick(&d, f, "nao3d", None).unwrap();
            let sp = s.setplay.as_ref().expect("the declared setplay");
            assert_eq!(sp.bound.setplay.name, "Pass and Kick");
            let brains = s.brains(data.clone());
            let b: Vec<Option<(f64, f64)>> =
                s.players.iter().map(|p| beam_of(&brains, p)).collect();
            (s, b)
        };
        let (s0, b0) = beams(&zero);
        let (s1, b1) = beams(&hand);
        // of the declared players, unum 11 is the passer: beside the ball at
        // its base (-0.3, 0), then with the hand-written delta (-0.3, -0.3);
        // unum 6 the kicker (in a match it would be unum 10, whose place is
        // nearer), at (-2.6, -1.6), then + (-0.5, 0.25)
        assert_eq!((s0.players[0].unum, s0.players[1].unum), (11, 6));
        let near = |b: Option<(f64, f64)>, x: f64, y: f64| {
            b.is_some_and(|(bx, by)| (bx - x).abs() < 1e-6 && (by - y).abs() < 1e-6)
        };
        assert!(near(b0[0], -0.3, 0.0), "{b0:?}");
        assert!(near(b1[0], -0.6, -0.3), "{b1:?}");
        assert!(near(b0[1], -2.6, -1.6), "{b0:?}");
        assert!(near(b1[1], -3.1, -1.35), "{b1:?}");
        // the opponents run no setplay: the same beam whatever the values
        assert_eq!(b0[2..], b1[2..]);
        // and the pass target the players are given moved with the values
        let pass = |s: &TrialSpec| {
            s.setplay.as_ref().and_then(|sp| {
                sp.bound
                    .values
                    .iter()
                    .find(|(n, _)| n == "PositionBallPass")
                    .map(|(_, v)| v.clone())
            })
        };
        for (s, want) in [(&s0, [-2.3, -1.45]), (&s1, [-1.3, -1.45])] {
            let got = pass(s).unwrap();
            assert!(
                got.len() == 2
                    && (got[0] - want[0]).abs() < 1e-9
                    && (got[1] - want[1]).abs() < 1e-9,
                "{got:?}"
            );
        }
    }

    #[test]
    fn a_declaration_with_parameters_needs_its_setplay() {
        let (d, f) = seed();
        let e = TrialSpec::kickoff(
            &d,
            Path::new("d.xml"),
            &f,
            Path::new("f.xml"),
            &[crate_dir().join("tests/fixtures/trainer")],
            "nao3d",
            None,
        )
        .unwrap_err();
        assert!(
            e.starts_with("d.xml:2: no setplay named \"Pass and Kick\""),
            "{e}"
        );
        // a declaration without parameters plays without one
        let dir = crate_dir().join("tests/fixtures/trainer");
        let s = TrialSpec::kickoff_files(
            Some(&dir.join("thrown-ball-declaration.xml")),
            "",
            &dir.join("empty-definition.xml"),
            &crate_dir(),
            "nao3d",
            None,
        )
        .unwrap();
        assert!(s.setplay.is_none());
    }

    #[test]
    fn the_repository_kickoff_definitions_make_trials() {
        let dir = crate_dir().join("setplays");
        for (decl, def, name) in [
            (
                "kickoff-high.declaration.xml",
                "kickoff-high.definition.xml",
                "High-Level Kick-Off",
            ),
            (
                "kickoff-mixed.declaration.xml",
                "kickoff-mixed.definition.xml",
                "Pass and Kick",
            ),
        ] {
            for decl in [Some(dir.join(decl)), None] {
                let s = TrialSpec::kickoff_files(
                    decl.as_deref(),
                    crate::trainer::cli::DEFAULT_DECLARATION,
                    &dir.join(def),
                    Path::new("/nonexistent"),
                    "nao3d",
                    None,
                );
                if decl.is_none() && name != "Pass and Kick" {
                    // listing 3.1 declares the mixed-level parameters
                    assert!(s.is_err());
                    continue;
                }
                let s = s.unwrap_or_else(|e| panic!("{def}: {e}"));
                let sp = s.setplay.unwrap();
                assert_eq!(sp.bound.setplay.name, name);
                assert!(sp.path.starts_with(&dir), "{:?}", sp.path);
                assert_eq!(s.players.len(), 4);
            }
        }
    }
}
