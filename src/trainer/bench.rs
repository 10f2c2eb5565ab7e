//! `nao3d bench`: skill benches on local sync-mode servers, on one shared
//! harness: attempts spread over `--servers K` workers
//! ([`super::trial::run_attempts`]), one row a trial, a summary (mean, sd,
//! min, max) per column, a table or `--json`, a progress bar on stderr.
//!
//! Today's bench is `stand` (the pose every skill starts from). The walk,
//! get-up and kick benches come with their skills, written against
//! [`BenchReport`] and [`run_bench_attempts`].

use std::io::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};
use futures_util::future::LocalBoxFuture;
use serde::Serialize;
use tracing::error;

use super::cli::{progress, runtime, CommonArgs};
use super::monitor::{PlayMode, TrainerCommand};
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
    #[command(flatten)]
    pub common: CommonArgs,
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

/// Runs a bench's attempts with a progress bar; `attempt` measures one
/// trial on a worker and returns its row's values.
pub async fn run_bench_attempts<'a>(
    settings: &ServerSettings,
    trials: usize,
    servers: usize,
    bar: &indicatif::ProgressBar,
    attempt: &'a Attempt<'a, Vec<f64>>,
) -> Result<(Vec<BenchRow>, usize, f64), TrialError> {
    // the worker id travels with the row: wrap each attempt
    let wrapped =
        |w: Worker, index: usize| -> LocalBoxFuture<'a, (Worker, Result<BenchRow, TrialError>)> {
            let server = w.id;
            let fut = attempt(w, index);
            Box::pin(async move {
                let (w, r) = fut.await;
                (
                    w,
                    r.map(|values| BenchRow {
                        trial: index,
                        server,
                        values,
                    }),
                )
            })
        };
    let on = |_: &BenchRow| bar.inc(1);
    let run = run_attempts(settings, trials, servers, &wrapped, &on).await?;
    Ok((run.results, run.servers, run.wall_seconds))
}

/// The one robot a single-player bench fields: our unum 2 on the left,
/// beaming to its kick-off place.
pub fn bench_player(robot_type: RobotType) -> PlayerSpec {
    PlayerSpec {
        team: "nao3d".into(),
        unum: 2,
        robot_type,
        side: Side::Left,
        kind: PlayerKind::Ours,
    }
}

/// The local servers a bench starts (the default job settings, with the
/// binary the command line names).
pub fn bench_servers(common: &CommonArgs) -> ServerSettings {
    ServerSettings {
        binary: common.server_binary.clone(),
        ..ServerSettings::default()
    }
}

/// The stand bench's columns.
pub const STAND_COLUMNS: [&str; 6] = [
    "fell",
    "min_z_m",
    "mean_z_m",
    "final_z_m",
    "max_tilt_deg",
    "wall_s",
];

/// One stand trial: a fresh player beams, settles, then play goes on for
/// `seconds` of game time while the monitor records the torso.
pub async fn stand_attempt(
    w: &mut Worker,
    spec: &PlayerSpec,
    brains: &BrainFactory,
    seconds: f64,
) -> Result<Vec<f64>, TrialError> {
    let started = Instant::now();
    let players = w
        .prepare(
            std::slice::from_ref(spec),
            brains,
            Duration::from_secs(20),
            25,
        )
        .await?;
    // PlayOn lets the game clock run; nothing else moves the robot
    w.monitor()
        .send(&[TrainerCommand::PlayMode(PlayMode::PlayOn)])?;
    let (mut fell, mut min_z, mut sum_z, mut n, mut max_tilt) =
        (false, f64::INFINITY, 0.0, 0u32, 0.0f64);
    let last_z;
    let mut t0 = None;
    loop {
        let s = w.monitor().next().await?;
        if s.play_mode != Some(PlayMode::PlayOn) {
            continue;
        }
        let start = *t0.get_or_insert(s.time);
        let Some(a) = s.agent(spec.side, spec.unum) else {
            return Err(TrialError::Failed {
                server: w.id,
                message: "the robot left the field".into(),
            });
        };
        fell |= a.is_fallen();
        min_z = min_z.min(a.position.z);
        sum_z += a.position.z;
        n += 1;
        max_tilt = max_tilt.max(a.up.z.clamp(-1.0, 1.0).acos().to_degrees());
        if s.time - start >= seconds {
            last_z = a.position.z;
            break;
        }
    }
    w.keep(players);
    Ok(vec![
        f64::from(u8::from(fell)),
        min_z,
        sum_z / f64::from(n.max(1)),
        last_z,
        max_tilt,
        started.elapsed().as_secs_f64(),
    ])
}

pub fn run_bench(a: BenchArgs) -> ExitCode {
    match a.what {
        BenchKind::Stand(s) => run_stand(s),
        BenchKind::Walk(w) => super::walk_bench::run_walk(w),
        BenchKind::Getup(g) => super::getup_bench::run_getup(g),
        BenchKind::Kick(k) => super::kick_bench::run_kick(k),
    }
}

fn run_stand(a: StandArgs) -> ExitCode {
    let (Some(robot_type), true) = (RobotType::new(a.robot_type), a.seconds > 0.0) else {
        error!("--type 0..4 and a positive --seconds, please");
        return ExitCode::from(2);
    };
    let data = match PlayerData::load(&a.common.data) {
        Ok(d) => d,
        Err(e) => {
            error!("{e}");
            return ExitCode::from(2);
        }
    };
    let Some(rt) = runtime() else {
        return ExitCode::FAILURE;
    };
    let brains = data.brains();
    let spec = bench_player(robot_type);
    let settings = bench_servers(&a.common);
    let bar = progress(a.trials, "stand");
    let seconds = a.seconds;
    let attempt = |mut w: Worker,
                   _index: usize|
     -> LocalBoxFuture<'_, (Worker, Result<Vec<f64>, TrialError>)> {
        let (spec, brains) = (&spec, &brains);
        Box::pin(async move {
            let r = stand_attempt(&mut w, spec, brains, seconds).await;
            (w, r)
        })
    };
    let run = rt.block_on(run_bench_attempts(
        &settings, a.trials, a.servers, &bar, &attempt,
    ));
    bar.finish_and_clear();
    let (rows, servers, wall) = match run {
        Ok(r) => r,
        Err(e) => {
            error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let report = BenchReport::new(
        "stand",
        serde_json::json!({"type": a.robot_type, "seconds": a.seconds, "trials": a.trials}),
        &STAND_COLUMNS,
        rows,
        servers,
        wall,
    );
    let out = std::io::stdout();
    if report.write(&mut out.lock(), a.common.json).is_err() {
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
