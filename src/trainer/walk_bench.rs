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

use clap::{Args, ValueEnum};
use tracing::error;

use super::bench::{load_player_data, run_robot_bench, BenchRow, BenchRun, RobotBench, RobotTrack};
use super::cli::CommonArgs;
use super::monitor::{AgentPose, Snapshot};
use super::players::{BrainFactory, PlayerSpec};
use crate::protocol::RobotType;
use crate::skills::walk::{Pose2, WalkCommand};
use crate::strategy::Order;
use crate::world::angle::wrap_angle as wrap;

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
    /// Draw the fitness histogram into this PNG.
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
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
    run_walk_with(a, Some(set), "trial walk", t.plot)
}

/// The walk bench's columns (the runner appends `wall_s`).
pub const WALK_COLUMNS: [&str; 6] = [
    "fell",
    "speed",
    "along_m",
    "lateral_m",
    "turn_deg_s",
    "time_s",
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

/// Position (m) and heading (deg) error of a torso from a target pose.
fn pose_errors(p: &AgentPose, target: Pose2) -> (f64, f64) {
    let pos_err = ((p.position.x - target.x).powi(2) + (p.position.y - target.y).powi(2)).sqrt();
    let yaw_err = wrap(p.yaw - target.heading).abs().to_degrees();
    (pos_err, yaw_err)
}

/// One walk-to-pose trial: a fall, the time limit, or a second settled
/// within 5 cm / 5 deg of the target ends it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseTrack {
    target: Pose2,
    seconds: f64,
    t0: Option<f64>,
    arrived: Option<f64>,
    fell: bool,
    pos_err: f64,
    yaw_err: f64,
    elapsed: f64,
}

impl PoseTrack {
    pub fn new(target: Pose2, seconds: f64) -> PoseTrack {
        PoseTrack {
            target,
            seconds,
            t0: None,
            arrived: None,
            fell: false,
            pos_err: f64::NAN,
            yaw_err: f64::NAN,
            elapsed: 0.0,
        }
    }
}

impl RobotTrack for PoseTrack {
    fn add(&mut self, s: &Snapshot, p: &AgentPose) -> bool {
        let start = *self.t0.get_or_insert(s.time);
        let elapsed = s.time - start;
        let (pos_err, yaw_err) = pose_errors(p, self.target);
        (self.pos_err, self.yaw_err, self.elapsed) = (pos_err, yaw_err, elapsed);
        self.fell |= p.is_fallen();
        let inside = pos_err <= 0.05 && yaw_err <= 5.0;
        match (inside, self.arrived) {
            (true, None) => self.arrived = Some(elapsed),
            (false, Some(t)) if elapsed - t < 1.0 => self.arrived = None,
            _ => {}
        }
        // done: a fall, the limit, or settled inside for a second
        self.fell || elapsed >= self.seconds || self.arrived.is_some_and(|t| elapsed - t >= 1.0)
    }

    fn values(&self) -> Vec<f64> {
        vec![
            f64::from(u8::from(self.fell)),
            self.pos_err,
            self.yaw_err,
            self.arrived.unwrap_or(self.elapsed),
            self.elapsed,
        ]
    }
}

/// The pose bench's columns (the runner appends `wall_s`).
pub const POSE_COLUMNS: [&str; 5] = ["fell", "pos_err_m", "yaw_err_deg", "arrive_s", "time_s"];

/// One walk trial: a [`WalkTrack`] until a fall, the time limit or the
/// distance; with the trial walk's fitness first when `fitness`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkTrial {
    pub track: WalkTrack,
    dir: [f64; 2],
    seconds: f64,
    distance: f64,
    fitness: bool,
}

impl RobotTrack for WalkTrial {
    fn add(&mut self, s: &Snapshot, p: &AgentPose) -> bool {
        let t = &mut self.track;
        t.add(
            s.time,
            p.position.x,
            p.position.y,
            p.yaw,
            p.is_fallen(),
            self.dir,
        );
        t.fell || t.time >= self.seconds || (self.dir != [0.0, 0.0] && t.along >= self.distance)
    }

    fn values(&self) -> Vec<f64> {
        let track = &self.track;
        let t = track.time.max(1e-9);
        let speed = if self.dir == [0.0, 0.0] {
            track.turned.to_degrees() / t
        } else {
            track.along / t
        };
        let mut v = vec![
            f64::from(u8::from(track.fell)),
            speed,
            track.along,
            track.lateral,
            track.turned.to_degrees() / t,
            track.time,
        ];
        if self.fitness {
            v.insert(0, walk_fitness(&v));
        }
        v
    }
}

/// A walk bench trial's measurement: a straight walk or turn, or a walk to
/// a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkBenchTrack {
    Walk(WalkTrial),
    Pose(PoseTrack),
}

impl RobotTrack for WalkBenchTrack {
    fn add(&mut self, s: &Snapshot, p: &AgentPose) -> bool {
        match self {
            WalkBenchTrack::Walk(t) => t.add(s, p),
            WalkBenchTrack::Pose(t) => t.add(s, p),
        }
    }

    fn values(&self) -> Vec<f64> {
        match self {
            WalkBenchTrack::Walk(t) => t.values(),
            WalkBenchTrack::Pose(t) => t.values(),
        }
    }
}

/// `nao3d bench walk` and `nao3d trial walk` (`fitness`: the trial's
/// fitness column first).
pub struct WalkBench {
    pub name: String,
    pub args: WalkArgs,
    /// The unit direction (robot frame) measured; zero for a turn.
    pub dir: [f64; 2],
    /// The bench player's kick-off pose (x, y, heading), where pose targets
    /// are measured from.
    pub start: [f64; 3],
    pub fitness: bool,
}

impl WalkBench {
    fn pose_mode(&self) -> bool {
        self.args.direction == WalkDirection::Pose
    }
}

impl RobotBench for WalkBench {
    type Track = WalkBenchTrack;

    fn name(&self) -> &str {
        &self.name
    }

    fn columns(&self) -> Vec<&'static str> {
        let mut c = if self.pose_mode() {
            POSE_COLUMNS.to_vec()
        } else {
            WALK_COLUMNS.to_vec()
        };
        if self.fitness {
            c.insert(0, "fitness");
        }
        c
    }

    fn settings(&self, _rows: &[BenchRow]) -> serde_json::Value {
        let a = &self.args;
        // JSON has no infinity (serde_json writes null): no limit is "none"
        let distance = if a.distance.is_finite() {
            serde_json::json!(a.distance)
        } else {
            serde_json::json!("none")
        };
        serde_json::json!({
            "type": a.robot_type, "direction": format!("{:?}", a.direction).to_lowercase(),
            "speed": a.speed, "distance": distance, "seconds": a.seconds, "trials": a.trials,
        })
    }

    fn histogram_column(&self) -> Option<usize> {
        self.fitness.then_some(0)
    }

    fn track(&self, index: usize) -> WalkBenchTrack {
        if self.pose_mode() {
            WalkBenchTrack::Pose(PoseTrack::new(
                pose_target(self.start, index),
                self.args.seconds,
            ))
        } else {
            WalkBenchTrack::Walk(WalkTrial {
                track: WalkTrack::default(),
                dir: self.dir,
                seconds: self.args.seconds,
                distance: self.args.distance,
                fitness: self.fitness,
            })
        }
    }
}

pub fn run_walk(a: WalkArgs) -> ExitCode {
    run_walk_with(a, None, "walk", None)
}

fn run_walk_with(
    a: WalkArgs,
    walk: Option<crate::skills::walk::WalkParameterSet>,
    name: &str,
    plot: Option<std::path::PathBuf>,
) -> ExitCode {
    let Some(robot_type) = RobotType::new(a.robot_type) else {
        return ExitCode::from(2);
    };
    if !(a.speed.is_finite() && a.distance > 0.0 && a.seconds > 0.0 && a.seconds.is_finite()) {
        error!("--speed, --distance and --seconds must be positive numbers");
        return ExitCode::from(2);
    }
    let mut data = match load_player_data(&a.common) {
        Ok(d) => d,
        Err(code) => return code,
    };
    if let Some(w) = walk {
        data.walk = w;
    }
    let (order, dir) = walk_order(a.direction, a.speed);
    let pose_mode = a.direction == WalkDirection::Pose;
    let start = data.formation.position(2).map_or([-9.0, -3.0, 0.0], |b| {
        [b.x, b.y, b.rotation_deg.to_radians()]
    });
    let brains: BrainFactory = if pose_mode {
        if a.servers != 1 {
            error!("--direction pose runs on one server (targets follow the trial order)");
            return ExitCode::from(2);
        }
        data.order = None;
        // each fielding gets the next trial's target
        let inner = data.brains();
        let counter = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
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
        data.order = Some(order);
        data.brains()
    };
    let common = a.common.clone();
    let run = BenchRun {
        robot_type,
        trials: a.trials,
        servers: a.servers,
        common: &common,
        plot,
    };
    let bench = WalkBench {
        name: name.to_owned(),
        fitness: name != "walk",
        dir,
        start,
        args: a,
    };
    run_robot_bench(&bench, &run, &brains)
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

    fn trial_walk_bench() -> WalkBench {
        WalkBench {
            name: "trial walk".into(),
            args: WalkArgs {
                robot_type: 0,
                direction: WalkDirection::Forward,
                speed: 10.0,
                distance: f64::INFINITY,
                seconds: 10.0,
                trials: 3,
                servers: 1,
                common: CommonArgs {
                    json: false,
                    data: ".".into(),
                    server_binary: None,
                    monitor_step: None,
                    action_delay: 0,
                },
            },
            dir: [1.0, 0.0],
            start: [-9.0, -3.0, 0.0],
            fitness: true,
        }
    }

    #[test]
    fn the_trial_walk_prints_rows_a_summary_and_the_fitness_histogram() {
        let b = trial_walk_bench();
        let mut columns = b.columns();
        assert_eq!(columns[0], "fitness");
        columns.push(crate::trainer::bench::WALL_COLUMN);
        // a trial's values come from its track: fitness first
        let mut track = b.track(0);
        let (s, a) = (0..=50)
            .map(|k| {
                let x = -9.0 + 0.02 * f64::from(k);
                crate::trainer::bench::tests::sample_at(f64::from(k) * 0.2, x, 0.36)
            })
            .inspect(|(s, a)| {
                track.add(s, a);
            })
            .last()
            .unwrap();
        assert!(track.add(&s, &a), "10 s walked");
        let v = track.values();
        assert!(
            (v[0] - 1.0).abs() < 1e-9 && (v[3] - 1.0).abs() < 1e-9,
            "{v:?}"
        );
        let row = |trial, f: f64| BenchRow {
            trial,
            server: 0,
            values: vec![f, 0.0, 0.1, f, 0.0, 0.0, 10.0, 2.0],
        };
        let report = crate::trainer::bench::BenchReport::new(
            b.name(),
            b.settings(&[]),
            &columns,
            vec![row(0, 1.0), row(1, 2.0), row(2, -3.0)],
            1,
            6.0,
        );
        let mut out = Vec::new();
        crate::trainer::bench::write_bench(&b, &report, false, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("bench trial walk: "), "{text}");
        assert!(text.contains("fitness histogram:"), "{text}");
        for w in ["mean", "sd", "min", "max", "[  -3.000,"] {
            assert!(text.contains(w), "{w}: {text}");
        }
        assert_eq!(report.summary[0].min, -3.0);
        let mut out = Vec::new();
        crate::trainer::bench::write_bench(&b, &report, true, &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(v["columns"][0], "fitness");
        assert_eq!(
            v["summary"][0]["histogram"].as_array().map(Vec::len),
            Some(10)
        );
    }

    #[test]
    fn an_unlimited_distance_is_none_in_the_settings_not_null() {
        let mut b = trial_walk_bench();
        assert_eq!(b.settings(&[])["distance"], "none");
        b.args.distance = 5.0;
        assert_eq!(b.settings(&[])["distance"], 5.0);
    }
}
