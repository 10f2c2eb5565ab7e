//! `nao3d bench`: skill benches on local sync-mode servers, on one shared
//! runner. A single-robot bench is only its trial logic: a [`RobotBench`]
//! (name, columns, settings, how a trial starts) and a [`RobotTrack`] (what
//! one trial measures from the monitor's samples). [`run_robot_bench`] does
//! the rest: the runtime, the servers (`--servers K` workers over
//! [`super::trial::run_attempts`]), fielding a fresh robot per trial
//! ([`Worker::prepare`]), PlayOn, feeding the samples, the progress bar on
//! stderr, one row a trial with its wall seconds, a summary (mean, sd, min,
//! max) per column, and the table or `--json` on stdout.
//!
//! The benches on it: `stand` (here), `walk` and `trial walk`
//! ([`super::walk_bench`]), `getup` ([`super::getup_bench`]).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};
use futures_util::future::LocalBoxFuture;
use serde::Serialize;
use tracing::error;

use super::cli::{progress, runtime, CommonArgs};
use super::monitor::{AgentPose, PlayMode, Snapshot, TrainerCommand};
use super::players::{BrainFactory, PlayerData, PlayerKind, PlayerSpec};
use super::report::Summary;
use super::server::ServerSettings;
use super::trial::{run_attempts, Attempt, TrialError, Worker};
use crate::protocol::{RobotType, Side};

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchKind,
}

#[derive(Debug, Subcommand)]
pub enum BenchKind {
    /// Stand still for S seconds: falls and torso height, from the monitor.
    Stand(StandArgs),
    /// Walk from standing: speed along the commanded direction, drift,
    /// turn rate, falls.
    Walk(super::walk_bench::WalkArgs),
    /// Fall forward or backward on purpose, then get up: success, time
    /// from lying to stable standing.
    Getup(super::getup_bench::GetUpArgs),
    /// Approach the ball from 0.5 m behind it and kick: ball travel,
    /// direction error, time to contact, falls.
    Kick(super::kick_bench::KickArgs),
    /// Throw the ball from rest at set speeds and elevations (no kick):
    /// launch, carry and travel, what a kick's launch is worth.
    Ball(super::ball_bench::BallArgs),
}

#[derive(Debug, Args)]
pub struct StandArgs {
    /// Robot type, 0..=4.
    #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
    pub robot_type: u8,
    /// Game seconds to stand.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Trials.
    #[arg(long, default_value_t = 5)]
    pub trials: usize,
    /// Local servers.
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    /// The pose to hold: the stand, or the blocking wall's crouch
    /// (`Order::Crouch`, params/crouch.toml; issue 5: held 10 s, no fall).
    #[arg(long, value_enum, default_value_t = HoldPose::Stand)]
    pub pose: HoldPose,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// What `nao3d bench stand` holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum HoldPose {
    Stand,
    Crouch,
}

impl HoldPose {
    /// The player's fixed order: never strategy's, whose normal play sends
    /// a lone player to the ball (and shoots).
    pub fn order(self) -> crate::strategy::Order {
        match self {
            HoldPose::Stand => crate::strategy::Order::Stand,
            HoldPose::Crouch => crate::strategy::Order::Crouch,
        }
    }
}

/// One trial's measurements, by column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchRow {
    pub trial: usize,
    pub server: usize,
    pub values: Vec<f64>,
}

/// A bench's table: columns, rows, a summary per column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    pub bench: String,
    /// What it was run with (shown in the table's title, kept in the JSON).
    pub settings: serde_json::Value,
    pub columns: Vec<String>,
    pub rows: Vec<BenchRow>,
    pub summary: Vec<Summary>,
    pub servers: usize,
    pub wall_seconds: f64,
}
impl BenchReport {
    pub fn new(
        bench: &str,
        settings: serde_json::Value,
        columns: &[&str],
        rows: Vec<BenchRow>,
        servers: usize,
        wall_seconds: f64,
    ) -> BenchReport {
        let summary = (0..columns.len())
            .map(|c| {
                let v: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.values.get(c).copied())
                    .collect();
                Summary::of(&v, 10)
            })
            .collect();
        BenchReport {
            bench: bench.to_owned(),
            settings,
            columns: columns.iter().map(|c| (*c).to_owned()).collect(),
            rows,
            summary,
            servers,
            wall_seconds,
        }
    }

    pub fn write_table(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "bench {}: {}", self.bench, self.settings)?;
        write!(out, "{:>5} {:>3}", "trial", "srv")?;
        for c in &self.columns {
            write!(out, " {c:>12}")?;
        }
        writeln!(out)?;
        for r in &self.rows {
            write!(out, "{:>5} {:>3}", r.trial, r.server)?;
            for v in &r.values {
                write!(out, " {v:>12.4}")?;
            }
            writeln!(out)?;
        }
        for (name, pick) in [
            ("mean", (|s: &Summary| s.mean) as fn(&Summary) -> f64),
            ("sd", |s| s.sd),
            ("min", |s| s.min),
            ("max", |s| s.max),
        ] {
            write!(out, "{name:>9}")?;
            for s in &self.summary {
                write!(out, " {:>12.4}", pick(s))?;
            }
            writeln!(out)?;
        }
        writeln!(
            out,
            "{} trials on {} server(s), {:.1} s wall",
            self.rows.len(),
            self.servers,
            self.wall_seconds
        )
    }

    pub fn write(&self, out: &mut impl Write, json: bool) -> std::io::Result<()> {
        if json {
            serde_json::to_writer(&mut *out, self).map_err(std::io::Error::other)?;
            writeln!(out)
        } else {
            self.write_table(out)
        }
    }
}

/// What one trial of a single-robot bench measures: it sees the monitor's
/// samples while play is on and the robot is on the field, and says when the
/// trial is over.
pub trait RobotTrack {
    /// Takes one sample (`robot`: the bench robot's torso in `s`); `true`
    /// once the trial is over.
    fn add(&mut self, s: &Snapshot, robot: &AgentPose) -> bool;
    /// The trial's row, in the order of [`RobotBench::columns`] (the runner
    /// appends `wall_s`).
    fn values(&self) -> Vec<f64>;
    /// Play left PlayOn after it had begun (a ball out, a goal); `true`
    /// ends the trial. Default: wait for play to go on again.
    fn play_stopped(&mut self, _s: &Snapshot) -> bool {
        false
    }
}

/// A single-robot bench: its trial logic, for [`run_robot_bench`].
pub trait RobotBench {
    type Track: RobotTrack;
    /// The report's `bench` and the progress bar's prefix.
    fn name(&self) -> &str;
    /// The row's columns, without the `wall_s` the runner appends.
    fn columns(&self) -> Vec<&'static str>;
    /// What it ran with, for the table's title and the JSON; it sees the
    /// rows, for figures over all trials (a success rate, a median).
    fn settings(&self, rows: &[BenchRow]) -> serde_json::Value;
    /// Game seconds to wait after the robot joined, for it to beam and
    /// settle.
    fn settle_seconds(&self) -> f64 {
        2.0
    }
    /// Trainer commands sent once the robot has settled, before
    /// [`RobotBench::start`], and the game seconds it then stands before
    /// the start (`last`: the newest monitor sample then). Default: none.
    fn place(&self, _index: usize, _last: Option<&Snapshot>) -> (Vec<TrainerCommand>, f64) {
        (Vec::new(), 0.0)
    }
    /// The trainer commands that start trial `index`, sent once the robot
    /// has settled and stood the [`RobotBench::place`] wait (`last`: the
    /// newest monitor sample then). Default: play on, nothing else moves
    /// the robot.
    fn start(&self, _index: usize, _last: Option<&Snapshot>) -> Vec<TrainerCommand> {
        vec![TrainerCommand::PlayMode(PlayMode::PlayOn)]
    }
    /// A fresh track for trial `index`.
    fn track(&self, index: usize) -> Self::Track;
    /// Lines printed after the table (not with `--json`).
    fn footer(&self, _report: &BenchReport) -> Option<String> {
        None
    }
    /// The column whose histogram follows the table and goes into
    /// `--plot` (a trial's fitness); none by default.
    fn histogram_column(&self) -> Option<usize> {
        None
    }
}

/// How many trials of which robot a bench runs, and where.
#[derive(Debug, Clone)]
pub struct BenchRun<'a> {
    pub robot_type: RobotType,
    pub trials: usize,
    pub servers: usize,
    pub common: &'a CommonArgs,
    /// Draw the histogram of [`RobotBench::histogram_column`] into this PNG.
    pub plot: Option<PathBuf>,
}

/// The column the runner appends to every row: wall seconds of the trial,
/// fielding and settling included.
pub const WALL_COLUMN: &str = "wall_s";

/// Reads the players' data files of `--data`, or logs why not (exit code
/// 2). Without the setplays: a lone bench robot in BeforeKickOff would take
/// a kick-off role and beam beside the ball, not to its formation place.
pub fn load_player_data(common: &CommonArgs) -> Result<PlayerData, ExitCode> {
    let mut data = PlayerData::load(&common.data).map_err(|e| {
        error!("{e}");
        ExitCode::from(2)
    })?;
    data.setplays.clear();
    Ok(data)
}

/// One trial: a fresh robot beams and settles, the bench's start commands
/// go out, then every sample in PlayOn goes to the track until it is done.
async fn robot_attempt<B: RobotBench>(
    w: &mut Worker,
    bench: &B,
    spec: &PlayerSpec,
    brains: &BrainFactory,
    index: usize,
) -> Result<Vec<f64>, TrialError> {
    let started = Instant::now();
    let players = w
        .prepare(
            std::slice::from_ref(spec),
            brains,
            Duration::from_secs(20),
            bench.settle_seconds(),
        )
        .await?;
    let (place, stand) = bench.place(index, w.monitor().last());
    if !place.is_empty() {
        w.monitor().send(&place)?;
        w.wait(stand).await?;
    }
    let start = bench.start(index, w.monitor().last());
    w.monitor().send(&start)?;
    let mut track = bench.track(index);
    let mut playing = false;
    loop {
        let s = w.monitor().next().await?;
        if s.play_mode != Some(PlayMode::PlayOn) {
            if playing && track.play_stopped(&s) {
                break;
            }
            continue;
        }
        playing = true;
        let Some(robot) = s.agent(spec.side, spec.unum) else {
            return Err(TrialError::Failed {
                server: w.id,
                message: "the robot left the field".into(),
            });
        };
        if track.add(&s, robot) {
            break;
        }
    }
    w.keep(players);
    let mut values = track.values();
    values.push(started.elapsed().as_secs_f64());
    Ok(values)
}

/// Measures the rows of `bench` (no output).
pub async fn measure_robot_bench<B: RobotBench>(
    bench: &B,
    run: &BenchRun<'_>,
    brains: &BrainFactory,
    bar: &indicatif::ProgressBar,
) -> Result<BenchReport, TrialError> {
    let spec = bench_player(run.robot_type, usize::from(run.common.action_delay));
    let settings = bench_servers(run.common);
    let attempt = |mut w: Worker,
                   index: usize|
     -> LocalBoxFuture<'_, (Worker, Result<BenchRow, TrialError>)> {
        let spec = &spec;
        Box::pin(async move {
            let r = robot_attempt(&mut w, bench, spec, brains, index).await;
            let server = w.id;
            let row = r.map(|values| BenchRow {
                trial: index,
                server,
                values,
            });
            (w, row)
        })
    };
    let attempt: &Attempt<'_, BenchRow> = &attempt;
    let on = |_: &BenchRow| bar.inc(1);
    let done = run_attempts(&settings, run.trials, run.servers, attempt, &on).await?;
    let mut columns = bench.columns();
    columns.push(WALL_COLUMN);
    Ok(BenchReport::new(
        bench.name(),
        bench.settings(&done.results),
        &columns,
        done.results,
        done.servers,
        done.wall_seconds,
    ))
}

/// Runs a single-robot bench as a command: `run.trials` trials of
/// `bench`'s robot, played by `brains`, with a progress bar; prints the
/// table (and the bench's footer) or `--json`.
pub fn run_robot_bench<B: RobotBench>(
    bench: &B,
    run: &BenchRun<'_>,
    brains: &BrainFactory,
) -> ExitCode {
    let Some(rt) = runtime() else {
        return ExitCode::FAILURE;
    };
    let bar = progress(run.trials, bench.name());
    let measured = rt.block_on(measure_robot_bench(bench, run, brains, &bar));
    bar.finish_and_clear();
    let report = match measured {
        Ok(r) => r,
        Err(e) => {
            error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    if let (Some(path), Some((name, summary))) = (&run.plot, histogram(bench, &report)) {
        let title = format!("{} {name} ({} trials)", report.bench, report.rows.len());
        if let Err(e) = super::plot::histogram_png(path, summary, &title) {
            error!("{}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    let out = std::io::stdout();
    if write_bench(bench, &report, run.common.json, &mut out.lock()).is_err() {
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

/// The name and summary of the bench's histogram column, if it has one.
fn histogram<'r, B: RobotBench>(
    bench: &B,
    report: &'r BenchReport,
) -> Option<(&'r str, &'r Summary)> {
    let c = bench.histogram_column()?;
    Some((report.columns.get(c)?.as_str(), report.summary.get(c)?))
}

/// A bench's output: `--json`, or the table, the histogram of its
/// histogram column and its footer.
pub fn write_bench<B: RobotBench>(
    bench: &B,
    report: &BenchReport,
    json: bool,
    out: &mut impl Write,
) -> std::io::Result<()> {
    report.write(out, json)?;
    if json {
        return Ok(());
    }
    if let Some((name, summary)) = histogram(bench, report) {
        write!(out, "{name} histogram:\n{}", summary.histogram_text(40))?;
    }
    if let Some(text) = bench.footer(report) {
        writeln!(out, "{text}")?;
    }
    Ok(())
}

/// The one robot a single-player bench fields: our unum 2 on the left,
/// beaming to its kick-off place.
pub fn bench_player(robot_type: RobotType, action_delay: usize) -> PlayerSpec {
    PlayerSpec {
        team: "nao3d".into(),
        unum: 2,
        robot_type,
        side: Side::Left,
        kind: PlayerKind::Ours,
        action_delay,
    }
}

/// The local servers a bench starts (the default job settings, with the
/// binary and the monitor step the command line names).
pub fn bench_servers(common: &CommonArgs) -> ServerSettings {
    ServerSettings {
        binary: common.server_binary.clone(),
        monitor_step: common.monitor_step,
        ..ServerSettings::default()
    }
}

/// `nao3d bench stand`: a fresh robot beams, settles, then play goes on for
/// `seconds` of game time while the monitor records the torso.
pub struct StandBench {
    pub robot_type: u8,
    pub seconds: f64,
    pub trials: usize,
    pub pose: HoldPose,
}

/// The stand bench's columns (the runner appends `wall_s`).
pub const STAND_COLUMNS: [&str; 5] = ["fell", "min_z_m", "mean_z_m", "final_z_m", "max_tilt_deg"];

/// One stand trial: falls, torso height and tilt over `seconds` of play.
#[derive(Debug, Clone, PartialEq)]
pub struct StandTrack {
    seconds: f64,
    t0: Option<f64>,
    fell: bool,
    min_z: f64,
    sum_z: f64,
    n: u32,
    last_z: f64,
    max_tilt: f64,
}

impl StandTrack {
    pub fn new(seconds: f64) -> StandTrack {
        StandTrack {
            seconds,
            t0: None,
            fell: false,
            min_z: f64::INFINITY,
            sum_z: 0.0,
            n: 0,
            last_z: f64::NAN,
            max_tilt: 0.0,
        }
    }
}

impl RobotTrack for StandTrack {
    fn add(&mut self, s: &Snapshot, a: &AgentPose) -> bool {
        let start = *self.t0.get_or_insert(s.time);
        self.fell |= a.is_fallen();
        self.min_z = self.min_z.min(a.position.z);
        self.sum_z += a.position.z;
        self.n += 1;
        self.last_z = a.position.z;
        self.max_tilt = self
            .max_tilt
            .max(a.up.z.clamp(-1.0, 1.0).acos().to_degrees());
        s.time - start >= self.seconds
    }

    fn values(&self) -> Vec<f64> {
        vec![
            f64::from(u8::from(self.fell)),
            self.min_z,
            self.sum_z / f64::from(self.n.max(1)),
            self.last_z,
            self.max_tilt,
        ]
    }
}

impl RobotBench for StandBench {
    type Track = StandTrack;

    fn name(&self) -> &str {
        "stand"
    }

    fn columns(&self) -> Vec<&'static str> {
        STAND_COLUMNS.to_vec()
    }

    fn settings(&self, _rows: &[BenchRow]) -> serde_json::Value {
        serde_json::json!({
            "type": self.robot_type, "seconds": self.seconds, "trials": self.trials,
            "pose": self.pose,
        })
    }

    fn settle_seconds(&self) -> f64 {
        1.0
    }

    fn track(&self, _index: usize) -> StandTrack {
        StandTrack::new(self.seconds)
    }
}

pub fn run_bench(a: BenchArgs) -> ExitCode {
    match a.what {
        BenchKind::Stand(s) => run_stand(s),
        BenchKind::Walk(w) => super::walk_bench::run_walk(w),
        BenchKind::Getup(g) => super::getup_bench::run_getup(g),
        BenchKind::Kick(k) => super::kick_bench::run_kick(k),
        BenchKind::Ball(b) => super::ball_bench::run_ball(b),
    }
}

fn run_stand(a: StandArgs) -> ExitCode {
    let (Some(robot_type), true) = (RobotType::new(a.robot_type), a.seconds > 0.0) else {
        error!("--type 0..4 and a positive --seconds, please");
        return ExitCode::from(2);
    };
    let bench = StandBench {
        robot_type: a.robot_type,
        seconds: a.seconds,
        trials: a.trials,
        pose: a.pose,
    };
    let run = BenchRun {
        robot_type,
        trials: a.trials,
        servers: a.servers,
        common: &a.common,
        plot: None,
    };
    run_ordered_bench(&bench, &run, a.pose.order())
}

/// [`run_robot_bench`] with the players' data of `--data`, each player
/// held to `order` (the stand and get-up benches: one order for the whole
/// run).
pub fn run_ordered_bench<B: RobotBench>(
    bench: &B,
    run: &BenchRun<'_>,
    order: crate::strategy::Order,
) -> ExitCode {
    let mut data = match load_player_data(run.common) {
        Ok(d) => d,
        Err(code) => return code,
    };
    data.order = Some(order);
    run_robot_bench(bench, run, &data.brains())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[derive(clap::Parser)]
    struct Cli {
        #[command(subcommand)]
        what: BenchKind,
    }

    fn stand_args(args: &[&str]) -> Result<StandArgs, clap::Error> {
        use clap::Parser;
        let all = ["bench", "stand"].iter().chain(args).copied();
        match Cli::try_parse_from(all)?.what {
            BenchKind::Stand(a) => Ok(a),
            _ => unreachable!("parsed the stand subcommand"),
        }
    }

    #[test]
    fn stand_bench_holds_the_stand_or_the_crouch() {
        assert_eq!(stand_args(&[]).unwrap().pose, HoldPose::Stand);
        let a = stand_args(&["--pose", "crouch", "--seconds", "10"]).unwrap();
        assert_eq!((a.pose, a.seconds), (HoldPose::Crouch, 10.0));
        assert!(stand_args(&["--pose", "lying"]).is_err());
        let b = StandBench {
            robot_type: 1,
            seconds: 10.0,
            trials: 2,
            pose: a.pose,
        };
        assert_eq!(b.settings(&[])["pose"], "crouch");
        // both poses are fixed orders, the stand too
        assert_eq!(HoldPose::Stand.order(), crate::strategy::Order::Stand);
        assert_eq!(HoldPose::Crouch.order(), crate::strategy::Order::Crouch);
    }

    #[test]
    fn report_summarises_each_column() {
        let rows = vec![
            BenchRow {
                trial: 0,
                server: 0,
                values: vec![0.0, 0.35],
            },
            BenchRow {
                trial: 1,
                server: 0,
                values: vec![1.0, 0.10],
            },
        ];
        let r = BenchReport::new("t", serde_json::json!({}), &["fell", "z"], rows, 1, 2.0);
        assert_eq!(r.summary.len(), 2);
        assert_eq!(r.summary[0].mean, 0.5);
        assert_eq!((r.summary[1].min, r.summary[1].max), (0.10, 0.35));
        let mut out = Vec::new();
        r.write_table(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("fell") && text.contains("mean"), "{text}");
        let mut out = Vec::new();
        r.write(&mut out, true).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(v["rows"][1]["values"][0], 1.0);
    }

    fn sample(time: f64, z: f64, up_z: f64) -> (Snapshot, AgentPose) {
        let (mut s, mut a) = sample_at(time, 0.0, z);
        a.up = nalgebra::Vector3::new((1.0 - up_z * up_z).sqrt(), 0.0, up_z);
        s.agents = vec![a];
        (s, a)
    }

    /// A PlayOn sample of the bench robot upright at (x, 0, z), facing +x.
    pub(crate) fn sample_at(time: f64, x: f64, z: f64) -> (Snapshot, AgentPose) {
        let up_z: f64 = 1.0;
        let a = AgentPose {
            side: Some(Side::Left),
            unum: Some(2),
            robot_type: Some(0),
            position: nalgebra::Vector3::new(x, 0.0, z),
            yaw: 0.0,
            up: nalgebra::Vector3::new((1.0 - up_z * up_z).sqrt(), 0.0, up_z),
            forward: nalgebra::Vector3::new(0.0, 1.0, 0.0),
        };
        let s = Snapshot {
            sequence: 0,
            full: true,
            time,
            half: Some(1),
            play_mode: Some(PlayMode::PlayOn),
            score: Default::default(),
            team_left: None,
            team_right: None,
            ball: None,
            agents: vec![a],
            feet: Vec::new(),
            toes: Vec::new(),
            new_fouls: Vec::new(),
        };
        (s, a)
    }

    #[test]
    fn stand_track_ends_after_its_seconds_and_sees_a_fall() {
        let mut t = StandTrack::new(1.0);
        let mut done = false;
        for k in 0..10 {
            let z = if k == 5 { 0.2 } else { 0.36 };
            let (s, a) = sample(3.0 + f64::from(k) * 0.04, z, 0.5);
            done = t.add(&s, &a);
        }
        assert!(!done, "0.36 s of 1 s");
        let (s, a) = sample(4.0, 0.34, 1.0);
        assert!(t.add(&s, &a));
        let v = t.values();
        assert_eq!(v.len(), STAND_COLUMNS.len());
        assert_eq!(v[0], 1.0);
        assert!(
            (v[1] - 0.2).abs() < 1e-12 && (v[3] - 0.34).abs() < 1e-12,
            "{v:?}"
        );
        assert!((v[4] - 60.0).abs() < 1e-9, "{v:?}");
    }
}
