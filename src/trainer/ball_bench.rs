//! `nao3d bench ball`: the field's ball physics without a kick. The
//! trainer throws the ball from rest with a set velocity (a speed and an
//! elevation over the ground, along +x) and the monitor follows it to rest:
//! its launch speed and elevation as the kick bench samples them, how far
//! it carries before it first comes down, and how far it travels in all.
//!
//! Why (issue 7): a kick's travel is not its launch speed alone. The
//! server's ball (rcssserver3d 0.7.2, `data/rsg/agent/ball.rsg`) has a
//! linear drag of 0.01 N s/m on 26 g, about 0.38/s of its speed in the air,
//! while on the grass it bounces (restitution 0.8) and rolls with several
//! times that loss; so the same launch goes much farther lofted than along
//! the ground, and the table this bench prints says what launch a wanted
//! travel needs at each elevation. One standing robot is fielded only
//! because a sync-mode server advances with its agents.

use std::process::ExitCode;

use clap::Args;
use tracing::error;

use super::bench::{
    load_player_data, run_robot_bench, BenchReport, BenchRow, BenchRun, RobotBench, RobotTrack,
};
use super::cli::CommonArgs;
use super::kick_bench::{KickTrack, BALL_Z};
use super::monitor::{AgentPose, PlayMode, Snapshot, TrainerCommand};
use crate::protocol::RobotType;
use crate::strategy::Order;

/// Where the ball is thrown from (global, m): near our goal line and off
/// the middle, so that 28 m of field lie ahead of it along +x and it passes
/// clear of the bench robot's kick-off place and of the goal.
pub const THROW_FROM: [f64; 2] = [-13.0, -7.0];
/// Height over the resting centre above which the ball counts as in the
/// air, and under which, after that, it has come down, m.
/// The 0.04 s samples can miss the touch-down of a bounce: a ball that
/// came down and then rises landed at the lower sample.
const AIRBORNE: f64 = 0.02;
const LANDED: f64 = 0.005;
/// A throw must come to rest within this, game s.
const TIMEOUT: f64 = 30.0;

#[derive(Debug, Args)]
pub struct BallArgs {
    /// Set speeds to throw the ball at, m/s (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "6,8,10,12")]
    pub speeds: Vec<f64>,
    /// Elevations over the ground, degrees (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "0,10,20,30,40")]
    pub elevations: Vec<f64>,
    /// Throws of each speed and elevation.
    #[arg(long, default_value_t = 1)]
    pub repeats: usize,
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The ball bench's columns (the runner appends `wall_s`).
pub const BALL_COLUMNS: [&str; 8] = [
    "set_speed_mps",
    "set_elevation_deg",
    "launch_mps",
    "launch_elevation_deg",
    "max_rise_m",
    "carry_m",
    "travel_m",
    "roll_s",
];

/// The set velocity of a throw: `speed` m/s at `elevation_deg` over the
/// ground, along +x.
pub fn throw_velocity(speed: f64, elevation_deg: f64) -> [f64; 3] {
    let e = elevation_deg.to_radians();
    [speed * e.cos(), 0.0, speed * e.sin()]
}

/// One throw, followed from the monitor: the kick bench's track for the
/// travel, rest and launch (speed and elevation), and what only a throw
/// asks: the carry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallTrack {
    set_speed: f64,
    set_elevation: f64,
    kick: KickTrack,
    /// The previous sample's ball centre.
    previous: Option<[f64; 3]>,
    airborne: bool,
    /// The centre went down between the last two samples.
    descending: bool,
    /// Ground distance from the start where the ball first came down.
    pub carry: Option<f64>,
    start: [f64; 2],
}

impl BallTrack {
    pub fn new(start: [f64; 2], set_speed: f64, set_elevation: f64) -> BallTrack {
        BallTrack {
            set_speed,
            set_elevation,
            kick: KickTrack::new(start, 0.0, None, TIMEOUT),
            previous: None,
            airborne: false,
            descending: false,
            carry: None,
            start,
        }
    }

    /// Takes one sample: game time and ball centre. Returns whether the
    /// throw is over (the ball at rest, or the time limit).
    pub fn sample(&mut self, time: f64, ball: [f64; 3]) -> bool {
        let up = ball[2] - BALL_Z;
        if self.carry.is_none() {
            let ground = |b: [f64; 3]| (b[0] - self.start[0]).hypot(b[1] - self.start[1]);
            if up > AIRBORNE {
                self.airborne = true;
            }
            if self.airborne {
                if up < LANDED {
                    self.carry = Some(ground(ball));
                } else if let Some(p) = self.previous.filter(|_| self.descending) {
                    // a bounce between two samples: the ball was coming
                    // down and now rises; it landed about where it was
                    if ball[2] > p[2] {
                        self.carry = Some(ground(p));
                    }
                }
            }
        }
        self.descending = self.previous.is_some_and(|p| ball[2] < p[2]);
        self.previous = Some(ball);
        // the torso is not the bench's business here: never "fallen"
        self.kick.sample(time, ball, 1.0)
    }
}

impl RobotTrack for BallTrack {
    fn add(&mut self, s: &Snapshot, _robot: &AgentPose) -> bool {
        let Some(ball) = s.ball else {
            return false;
        };
        self.sample(s.time, [ball.x, ball.y, ball.z])
    }

    fn play_stopped(&mut self, _s: &Snapshot) -> bool {
        self.kick.play_ended();
        true
    }

    fn values(&self) -> Vec<f64> {
        vec![
            self.set_speed,
            self.set_elevation,
            self.kick.launch_speed,
            self.kick.launch_elevation,
            self.kick.max_ball_z,
            // a ball that never left the ground carries nothing
            self.carry.unwrap_or(0.0),
            self.kick.travel(),
            self.kick.roll.unwrap_or(f64::NAN),
        ]
    }
}

/// `nao3d bench ball`: every (speed, elevation) of the grid, `repeats`
/// times; trial `i` throws grid entry `i % grid.len()`.
pub struct BallBench {
    pub grid: Vec<(f64, f64)>,
    pub trials: usize,
}

impl BallBench {
    /// The speeds by the elevations, speed-major.
    pub fn new(speeds: &[f64], elevations: &[f64], repeats: usize) -> BallBench {
        let grid: Vec<(f64, f64)> = speeds
            .iter()
            .flat_map(|&s| elevations.iter().map(move |&e| (s, e)))
            .collect();
        let trials = grid.len() * repeats;
        BallBench { grid, trials }
    }

    fn throw(&self, index: usize) -> (f64, f64) {
        self.grid[index % self.grid.len()]
    }
}

impl RobotBench for BallBench {
    type Track = BallTrack;

    fn name(&self) -> &str {
        "ball"
    }

    fn columns(&self) -> Vec<&'static str> {
        BALL_COLUMNS.to_vec()
    }

    fn settings(&self, _rows: &[BenchRow]) -> serde_json::Value {
        serde_json::json!({ "throws": self.grid, "trials": self.trials, "from": THROW_FROM })
    }

    fn settle_seconds(&self) -> f64 {
        0.4
    }

    fn start(&self, index: usize, _last: Option<&Snapshot>) -> Vec<TrainerCommand> {
        let (speed, elevation) = self.throw(index);
        vec![
            TrainerCommand::Ball {
                pos: [THROW_FROM[0], THROW_FROM[1], BALL_Z],
                vel: Some(throw_velocity(speed, elevation)),
            },
            TrainerCommand::PlayMode(PlayMode::PlayOn),
        ]
    }

    fn track(&self, index: usize) -> BallTrack {
        let (speed, elevation) = self.throw(index);
        BallTrack::new(THROW_FROM, speed, elevation)
    }

    /// Travel per m/s of launch, by throw: what a kick's launch is worth.
    fn footer(&self, report: &BenchReport) -> Option<String> {
        let mut lines = vec![
            "set m/s  set deg  launch m/s  launch deg  carry m  travel m  travel per launch m/s"
                .to_owned(),
        ];
        for &(speed, elevation) in &self.grid {
            let rows: Vec<&BenchRow> = report
                .rows
                .iter()
                .filter(|r| r.values[0] == speed && r.values[1] == elevation)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let mean = |c: usize| rows.iter().map(|r| r.values[c]).sum::<f64>() / rows.len() as f64;
            let (launch, travel) = (mean(2), mean(6));
            lines.push(format!(
                "{speed:7.2}  {elevation:7.1}  {launch:10.2}  {:10.1}  {:7.2}  {travel:8.2}  {:21.3}",
                mean(3),
                mean(5),
                travel / launch
            ));
        }
        Some(lines.join("\n"))
    }
}

pub fn run_ball(a: BallArgs) -> ExitCode {
    let finite = |v: &[f64]| !v.is_empty() && v.iter().all(|x| x.is_finite());
    if !(finite(&a.speeds)
        && finite(&a.elevations)
        && a.speeds.iter().all(|&s| s > 0.0)
        && a.elevations.iter().all(|&e| (0.0..=80.0).contains(&e))
        && a.repeats > 0)
    {
        error!("--speeds > 0, --elevations within 0..=80 deg and --repeats >= 1, please");
        return ExitCode::from(2);
    }
    let mut data = match load_player_data(&a.common) {
        Ok(d) => d,
        Err(code) => return code,
    };
    data.order = Some(Order::Stand);
    let bench = BallBench::new(&a.speeds, &a.elevations, a.repeats);
    let Some(robot_type) = RobotType::new(0) else {
        return ExitCode::FAILURE;
    };
    let run = BenchRun {
        robot_type,
        trials: bench.trials,
        servers: a.servers,
        common: &a.common,
        plot: None,
    };
    run_robot_bench(&bench, &run, &data.brains())
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    /// A drag-free ballistic throw sampled every 0.04 s from `start`, then
    /// a roll that stops `roll` m after the landing.
    fn throw_path(v: [f64; 3], roll: f64) -> Vec<(f64, [f64; 3])> {
        bounced_path(v, roll, 0.0)
    }

    /// [`throw_path`] whose landing bounces back up at `bounce` times the
    /// vertical speed once, the samples missing the touch-down.
    fn bounced_path(v: [f64; 3], roll: f64, bounce: f64) -> Vec<(f64, [f64; 3])> {
        let mut out = vec![(0.0, [THROW_FROM[0], THROW_FROM[1], BALL_Z])];
        let flight = 2.0 * v[2] / G;
        let mut t = 0.04;
        while t < flight {
            out.push((
                t,
                [
                    THROW_FROM[0] + v[0] * t,
                    THROW_FROM[1],
                    BALL_Z + v[2] * t - G * t * t / 2.0,
                ],
            ));
            t += 0.04;
        }
        let land = THROW_FROM[0] + v[0] * flight;
        let hop = 2.0 * bounce * v[2] / G;
        let mut h = t - flight;
        while h < hop {
            out.push((
                t,
                [
                    land + v[0] * h,
                    THROW_FROM[1],
                    BALL_Z + bounce * v[2] * h - G * h * h / 2.0,
                ],
            ));
            t += 0.04;
            h += 0.04;
        }
        let land = land + v[0] * hop;
        for k in 1..=10 {
            out.push((
                t,
                [land + roll * f64::from(k) / 10.0, THROW_FROM[1], BALL_Z],
            ));
            t += 0.04;
        }
        for _ in 0..30 {
            out.push((t, [land + roll, THROW_FROM[1], BALL_Z]));
            t += 0.04;
        }
        out
    }

    #[test]
    fn a_throw_measures_launch_elevation_carry_and_travel() {
        let v = throw_velocity(8.0, 30.0);
        let mut t = BallTrack::new(THROW_FROM, 8.0, 30.0);
        let done = throw_path(v, 2.0)
            .into_iter()
            .any(|(time, b)| t.sample(time, b));
        assert!(done, "the ball came to rest");
        let row = t.values();
        // the first interval is the fastest: about the set speed and 30 deg
        // less gravity's share over 0.04 s
        assert!((row[2] - 8.0).abs() < 0.15, "launch {}", row[2]);
        assert!((row[3] - 30.0).abs() < 2.0, "elevation {}", row[3]);
        let flight = 2.0 * v[2] / G;
        let carry = v[0] * flight;
        // the carry is seen at the first sample back on the ground
        assert!(
            t.carry.is_some_and(|c| (c - carry).abs() < 0.35),
            "{:?} vs {carry}",
            t.carry
        );
        assert!((row[6] - (carry + 2.0)).abs() < 0.35, "travel {}", row[6]);
        // the peak over the resting centre
        assert!(
            (row[4] - v[2] * v[2] / (2.0 * G)).abs() < 0.02,
            "{}",
            row[4]
        );
    }

    #[test]
    fn a_bounce_between_samples_is_the_carry() {
        let v = throw_velocity(8.0, 30.0);
        let carry = v[0] * 2.0 * v[2] / G;
        let path = bounced_path(v, 1.0, 0.6);
        // the samples never see the ball within LANDED of the ground
        // before the bounce's top
        let low = path
            .iter()
            .filter(|(t, _)| (0.1..2.0 * v[2] / G + 0.2).contains(t))
            .map(|(_, b)| b[2] - BALL_Z)
            .fold(f64::INFINITY, f64::min);
        assert!(low > LANDED, "{low}");
        let mut t = BallTrack::new(THROW_FROM, 8.0, 30.0);
        assert!(path.into_iter().any(|(time, b)| t.sample(time, b)));
        assert!(
            t.carry.is_some_and(|c| (c - carry).abs() < 0.35),
            "{:?} vs {carry}",
            t.carry
        );
        assert!(t.values()[6] > carry + 1.0);
    }

    #[test]
    fn a_ground_throw_carries_nothing() {
        let mut t = BallTrack::new(THROW_FROM, 6.0, 0.0);
        let mut done = false;
        for k in 0..200 {
            let time = f64::from(k) * 0.04;
            let x = THROW_FROM[0] + 5.0 * (1.0 - (-time).exp());
            done |= t.sample(time, [x, THROW_FROM[1], BALL_Z]);
            if done {
                break;
            }
        }
        assert!(done);
        let row = t.values();
        assert_eq!(row[5], 0.0);
        assert!(row[3].abs() < 1e-9);
        assert!((row[6] - 5.0).abs() < 0.1, "travel {}", row[6]);
    }

    #[test]
    fn the_grid_is_thrown_in_order_and_repeated() {
        let b = BallBench::new(&[6.0, 8.0], &[0.0, 20.0, 40.0], 2);
        assert_eq!(b.trials, 12);
        assert_eq!(b.throw(0), (6.0, 0.0));
        assert_eq!(b.throw(2), (6.0, 40.0));
        assert_eq!(b.throw(3), (8.0, 0.0));
        assert_eq!(b.throw(7), (6.0, 20.0));
        let v = throw_velocity(10.0, 90.0);
        assert!(v[0].abs() < 1e-12 && (v[2] - 10.0).abs() < 1e-12);
    }
}
