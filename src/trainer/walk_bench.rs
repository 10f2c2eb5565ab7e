//! `nao3d bench walk`: walk speed and stability from standing, measured by
//! the monitor's ground truth (issue 6: forward over 10 m, backward,
//! sideways, turning on the spot; falls).
//!
//! Each trial fields a fresh player that beams to its kick-off place and
//! settles; at PlayOn it starts walking with a fixed order (straight walks
//! hold their heading with the world model's localization). The trial ends
//! when the torso has covered `--distance` along the commanded direction,
//! after `--seconds` of game time, or at a fall.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use futures_util::future::LocalBoxFuture;
use tracing::error;

use super::bench::{bench_player, bench_servers, run_bench_attempts, BenchReport};
use super::cli::{progress, runtime, CommonArgs};
use super::monitor::{PlayMode, TrainerCommand};
use super::players::{BrainFactory, PlayerData, PlayerSpec};
use super::trial::{TrialError, Worker};
use crate::protocol::RobotType;
use crate::skills::walk::{Pose2, WalkCommand};
use crate::strategy::Order;

/// Which way to walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum WalkDirection {
    Forward,
    Backward,
    Sideways,
    Turn,
    /// Walk to a pose 3 m away at a random heading (one server only).
    Pose,
}

#[derive(Debug, Args)]
pub struct WalkArgs {
    /// Robot type, 0..=4.
    #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
    pub robot_type: u8,
    #[arg(long, value_enum, default_value_t = WalkDirection::Forward)]
    pub direction: WalkDirection,
    /// Commanded speed, m/s (deg/s for turn); the walk's limits in
    /// params/walk.toml clip it.
    #[arg(long, default_value_t = 10.0)]
    pub speed: f64,
    /// Stop once this far along the commanded direction, m.
    #[arg(long, default_value_t = 10.0)]
    pub distance: f64,
    /// Stop after this many game seconds at the latest.
    #[arg(long, default_value_t = 30.0)]
    pub seconds: f64,
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `nao3d trial walk`: scores a walk parameter set (a file in the format of
/// `params/walk.toml`) by the distance walked forward in `--seconds` from
/// standing, minus `FALL_PENALTY` metres for a fall (issue 6's fitness).
#[derive(Debug, Args)]
pub struct WalkTrialArgs {
    /// The walk parameter set to score (the format of params/walk.toml).
    #[arg(long)]
    pub definition: std::path::PathBuf,
    /// Robot type, 0..=4.
    #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
    pub robot_type: u8,
    /// Game seconds a trial walks.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    #[arg(long, default_value_t = 5)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Metres taken off the fitness of a trial that ends in a fall.
pub const FALL_PENALTY: f64 = 5.0;

/// The walk trial's fitness from one bench row (`WALK_COLUMNS` order).
pub fn walk_fitness(row: &[f64]) -> f64 {
    let (fell, along) = (row[0] > 0.5, row[2]);
    along - if fell { FALL_PENALTY } else { 0.0 }
}

/// Runs `nao3d trial walk`.
pub fn run_walk_trial(t: WalkTrialArgs) -> ExitCode {
    let set = match crate::skills::walk::WalkParameterSet::load(&t.definition) {
        Ok(s) => s,
        Err(e) => {
            error!("{e}");
            return ExitCode::from(2);
        }
    };
    let a = WalkArgs {
        robot_type: t.robot_type,
        direction: WalkDirection::Forward,
        speed: 10.0,
        distance: f64::INFINITY,
        seconds: t.seconds,
        trials: t.trials,
        servers: t.servers,
        common: t.common,
    };
    run_walk_with(a, Some(set), "trial walk")
}

/// The walk bench's columns.
pub const WALK_COLUMNS: [&str; 7] = [
    "fell",
    "speed",
    "along_m",
    "lateral_m",
    "turn_deg_s",
    "time_s",
    "wall_s",
];

/// The order and the unit direction (robot frame) a bench walk measures.
pub fn walk_order(direction: WalkDirection, speed: f64) -> (Order, [f64; 2]) {
    let c = |forward, left, turn| WalkCommand {
        forward,
        left,
        turn,
    };
    match direction {
        WalkDirection::Forward => (Order::WalkStraight(c(speed, 0.0, 0.0)), [1.0, 0.0]),
        WalkDirection::Backward => (Order::WalkStraight(c(-speed, 0.0, 0.0)), [-1.0, 0.0]),
        WalkDirection::Sideways => (Order::WalkStraight(c(0.0, speed, 0.0)), [0.0, 1.0]),
        WalkDirection::Turn => (Order::Walk(c(0.0, 0.0, speed.to_radians())), [0.0, 0.0]),
        WalkDirection::Pose => (Order::Stand, [0.0, 0.0]),
    }
}

/// The kick-off place of the bench player (unum 2 in formations/beam.toml
/// is read at run time; this is only the fallback).
const POSE_DISTANCE: f64 = 3.0;

/// The walk-to target of trial `index`: `POSE_DISTANCE` from `start` in a
/// pseudo-random direction, at a pseudo-random heading (a fixed sequence, so
/// runs compare).
pub fn pose_target(start: [f64; 3], index: usize) -> Pose2 {
    let mut x = (index as u64)
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        x ^= x >> 33;
        x = x.wrapping_mul(0xff51afd7ed558ccd);
        x ^= x >> 33;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let dir = next() * std::f64::consts::TAU;
    let heading = next() * std::f64::consts::TAU - std::f64::consts::PI;
    Pose2::new(
        start[0] + POSE_DISTANCE * dir.cos(),
        start[1] + POSE_DISTANCE * dir.sin(),
        heading,
    )
}

/// Wraps an angle to (-pi, pi].
fn wrap(a: f64) -> f64 {
    let r = a.rem_euclid(std::f64::consts::TAU);
    if r > std::f64::consts::PI {
        r - std::f64::consts::TAU
    } else {
        r
    }
}

/// Measures one walk from the monitor: along/lateral displacement in the
/// start heading's frame, summed heading change, time, and a fall.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WalkTrack {
    start: Option<(f64, [f64; 2], f64)>,
    last_yaw: f64,
    pub turned: f64,
    pub along: f64,
    pub lateral: f64,
    pub time: f64,
    pub fell: bool,
}

impl WalkTrack {
    /// Takes one monitor sample (game time, torso x, y, yaw, fallen).
    pub fn add(&mut self, time: f64, x: f64, y: f64, yaw: f64, fallen: bool, dir: [f64; 2]) {
        let (t0, p0, yaw0) = *self.start.get_or_insert((time, [x, y], yaw));
        if self.time == 0.0 && self.turned == 0.0 {
            self.last_yaw = yaw0;
        }
        self.turned += wrap(yaw - self.last_yaw);
        self.last_yaw = yaw;
        let (dx, dy) = (x - p0[0], y - p0[1]);
        // displacement in the start heading's frame
        let (s, c) = yaw0.sin_cos();
        let (fx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        if dir == [0.0, 0.0] {
            self.along = 0.0;
            self.lateral = (fx * fx + ly * ly).sqrt();
        } else {
            self.along = fx * dir[0] + ly * dir[1];
            self.lateral = -fx * dir[1] + ly * dir[0];
        }
        self.time = time - t0;
        self.fell |= fallen;
    }
}

/// One walk-to-pose trial: columns fell, position error m, heading error
/// deg, time to arrive within 5 cm / 5 deg (or the limit), wall seconds.
async fn pose_attempt(
    w: &mut Worker,
    spec: &PlayerSpec,
    brains: &BrainFactory,
    a: &WalkArgs,
    target: Pose2,
) -> Result<Vec<f64>, TrialError> {
    let started = Instant::now();
    let players = w
        .prepare(
            std::slice::from_ref(spec),
            brains,
            Duration::from_secs(20),
            50,
        )
        .await?;
    w.monitor()
        .send(&[TrainerCommand::PlayMode(PlayMode::PlayOn)])?;
    let (mut t0, mut arrived, mut fell) = (None, None, false);
    let (pos_err, yaw_err, elapsed) = loop {
        let s = w.monitor().next().await?;
        if s.play_mode != Some(PlayMode::PlayOn) {
            continue;
        }
        let Some(p) = s.agent(spec.side, spec.unum) else {
            return Err(TrialError::Failed {
                server: w.id,
                message: "the robot left the field".into(),
            });
        };
        let start = *t0.get_or_insert(s.time);
        let elapsed = s.time - start;
        let pos_err =
            ((p.position.x - target.x).powi(2) + (p.position.y - target.y).powi(2)).sqrt();
        let yaw_err = wrap(p.yaw - target.heading).abs().to_degrees();
        fell |= p.is_fallen();
        let inside = pos_err <= 0.05 && yaw_err <= 5.0;
        match (inside, arrived) {
            (true, None) => arrived = Some(elapsed),
            (false, Some(_)) if elapsed - arrived.unwrap_or(elapsed) < 1.0 => arrived = None,
            _ => {}
        }
        // done: a fall, the limit, or settled inside for a second
        if fell || elapsed >= a.seconds || arrived.is_some_and(|t| elapsed - t >= 1.0) {
            break (pos_err, yaw_err, elapsed);
        }
    };
    w.keep(players);
    Ok(vec![
        f64::from(u8::from(fell)),
        pos_err,
        yaw_err,
        arrived.unwrap_or(elapsed),
        elapsed,
        started.elapsed().as_secs_f64(),
    ])
}

/// The pose bench's columns.
pub const POSE_COLUMNS: [&str; 6] = [
    "fell",
    "pos_err_m",
    "yaw_err_deg",
    "arrive_s",
    "time_s",
    "wall_s",
];

async fn walk_attempt(
    w: &mut Worker,
    spec: &PlayerSpec,
    brains: &BrainFactory,
    a: &WalkArgs,
    dir: [f64; 2],
) -> Result<Vec<f64>, TrialError> {
    let started = Instant::now();
    let players = w
        .prepare(
            std::slice::from_ref(spec),
            brains,
            Duration::from_secs(20),
            50,
        )
        .await?;
    w.monitor()
        .send(&[TrainerCommand::PlayMode(PlayMode::PlayOn)])?;
    let mut track = WalkTrack::default();
    loop {
        let s = w.monitor().next().await?;
        if s.play_mode != Some(PlayMode::PlayOn) {
            continue;
        }
        let Some(p) = s.agent(spec.side, spec.unum) else {
            return Err(TrialError::Failed {
                server: w.id,
                message: "the robot left the field".into(),
            });
        };
        track.add(
            s.time,
            p.position.x,
            p.position.y,
            p.yaw,
            p.is_fallen(),
            dir,
        );
        if track.fell || track.time >= a.seconds || (dir != [0.0, 0.0] && track.along >= a.distance)
        {
            break;
        }
    }
    w.keep(players);
    let t = track.time.max(1e-9);
    let speed = if dir == [0.0, 0.0] {
        track.turned.to_degrees() / t
    } else {
        track.along / t
    };
    Ok(vec![
        f64::from(u8::from(track.fell)),
        speed,
        track.along,
        track.lateral,
        track.turned.to_degrees() / t,
        track.time,
        started.elapsed().as_secs_f64(),
    ])
}

pub fn run_walk(a: WalkArgs) -> ExitCode {
    run_walk_with(a, None, "walk")
}

fn run_walk_with(
    a: WalkArgs,
    walk: Option<crate::skills::walk::WalkParameterSet>,
    name: &str,
) -> ExitCode {
    let Some(robot_type) = RobotType::new(a.robot_type) else {
        return ExitCode::from(2);
    };
    if !(a.speed.is_finite() && a.distance > 0.0 && a.seconds > 0.0 && a.seconds.is_finite()) {
        error!("--speed, --distance and --seconds must be positive numbers");
        return ExitCode::from(2);
    }
    let mut data = match PlayerData::load(&a.common.data) {
        Ok(d) => d,
        Err(e) => {
            error!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Some(w) = walk {
        data.walk = w;
    }
    let (order, dir) = walk_order(a.direction, a.speed);
    let pose_mode = a.direction == WalkDirection::Pose;
    let start = data.formation.position(2).map_or([-9.0, -3.0, 0.0], |b| {
        [b.x, b.y, b.rotation_deg.to_radians()]
    });
    let next_target = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    if pose_mode {
        if a.servers != 1 {
            error!("--direction pose runs on one server (targets follow the trial order)");
            return ExitCode::from(2);
        }
        data.order = None;
    } else {
        data.order = Some(order);
    }
    let Some(rt) = runtime() else {
        return ExitCode::FAILURE;
    };
    let brains: BrainFactory = if pose_mode {
        // each fielding gets the next trial's target
        let inner = data.brains();
        let counter = next_target.clone();
        std::sync::Arc::new(move |spec: &PlayerSpec| {
            let k = counter.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            let mut b = inner(spec);
            b.set_order(Order::WalkTo {
                target: pose_target(start, k),
                avoid_ball: None,
            });
            b
        })
    } else {
        data.brains()
    };
    let spec = bench_player(robot_type);
    let settings = bench_servers(&a.common);
    let bar = progress(a.trials, "walk");
    let attempt = |mut w: Worker,
                   _index: usize|
     -> LocalBoxFuture<'_, (Worker, Result<Vec<f64>, TrialError>)> {
        let (spec, brains, a) = (&spec, &brains, &a);
        Box::pin(async move {
            let r = if pose_mode {
                pose_attempt(&mut w, spec, brains, a, pose_target(start, _index)).await
            } else {
                walk_attempt(&mut w, spec, brains, a, dir).await
            };
            (w, r)
        })
    };
    let run = rt.block_on(run_bench_attempts(
        &settings, a.trials, a.servers, &bar, &attempt,
    ));
    bar.finish_and_clear();
    let (mut rows, servers, wall) = match run {
        Ok(r) => r,
        Err(e) => {
            error!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let trial = name != "walk";
    if trial {
        for r in &mut rows {
            let f = walk_fitness(&r.values);
            r.values.insert(0, f);
        }
    }
    let mut columns: Vec<&str> = if pose_mode {
        POSE_COLUMNS.to_vec()
    } else {
        WALK_COLUMNS.to_vec()
    };
    if trial {
        columns.insert(0, "fitness");
    }
    let report = BenchReport::new(
        name,
        serde_json::json!({
            "type": a.robot_type, "direction": format!("{:?}", a.direction).to_lowercase(),
            "speed": a.speed, "distance": a.distance, "seconds": a.seconds, "trials": a.trials,
        }),
        if pose_mode {
            &POSE_COLUMNS[..]
        } else {
            &WALK_COLUMNS[..]
        },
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
    fn track_measures_in_the_start_heading_frame() {
        // facing +y, walking 2 m along +y with 0.1 m drift to the right (+x)
        let mut t = WalkTrack::default();
        let yaw = std::f64::consts::FRAC_PI_2;
        t.add(10.0, 1.0, 1.0, yaw, false, [1.0, 0.0]);
        t.add(14.0, 1.1, 3.0, yaw, false, [1.0, 0.0]);
        assert!((t.along - 2.0).abs() < 1e-9, "{t:?}");
        assert!((t.lateral + 0.1).abs() < 1e-9, "{t:?}");
        assert!((t.time - 4.0).abs() < 1e-12);
        assert!(!t.fell);
        t.add(15.0, 1.1, 3.0, yaw, true, [1.0, 0.0]);
        assert!(t.fell);
    }

    #[test]
    fn turning_is_summed_across_the_wrap() {
        let mut t = WalkTrack::default();
        let mut yaw = 3.0;
        for k in 0..20 {
            t.add(f64::from(k) * 0.1, 0.0, 0.0, wrap(yaw), false, [0.0, 0.0]);
            yaw += 0.2;
        }
        assert!((t.turned - 3.8).abs() < 1e-9, "{}", t.turned);
    }

    #[test]
    fn pose_targets_are_three_metres_away_and_differ() {
        let a = pose_target([-9.0, -3.0, 0.0], 0);
        let b = pose_target([-9.0, -3.0, 0.0], 1);
        for t in [a, b] {
            let d = ((t.x + 9.0).powi(2) + (t.y + 3.0).powi(2)).sqrt();
            assert!((d - POSE_DISTANCE).abs() < 1e-9);
            assert!(t.heading.abs() <= std::f64::consts::PI);
        }
        assert!((a.x - b.x).abs() + (a.heading - b.heading).abs() > 1e-3);
        assert_eq!(
            pose_target([0.0, 0.0, 0.0], 5),
            pose_target([0.0, 0.0, 0.0], 5)
        );
    }

    #[test]
    fn walk_fitness_is_distance_less_the_fall_penalty() {
        assert_eq!(walk_fitness(&[0.0, 0.5, 4.0, 0.1, 0.0, 10.0, 1.0]), 4.0);
        assert_eq!(
            walk_fitness(&[1.0, 0.5, 4.0, 0.1, 0.0, 6.0, 1.0]),
            4.0 - FALL_PENALTY
        );
    }

    #[test]
    fn sideways_and_backward_directions() {
        let (o, d) = walk_order(WalkDirection::Sideways, 0.4);
        assert_eq!(d, [0.0, 1.0]);
        assert!(matches!(o, Order::WalkStraight(c) if c.left == 0.4));
        let mut t = WalkTrack::default();
        t.add(0.0, 0.0, 0.0, 0.0, false, d);
        t.add(2.0, 0.0, 0.8, 0.0, false, d);
        assert!((t.along - 0.8).abs() < 1e-9);
        let (_, d) = walk_order(WalkDirection::Backward, 0.4);
        let mut t = WalkTrack::default();
        t.add(0.0, 0.0, 0.0, 0.0, false, d);
        t.add(2.0, -0.8, 0.0, 0.0, false, d);
        assert!((t.along - 0.8).abs() < 1e-9);
    }
}
