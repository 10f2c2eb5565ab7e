//! `nao3d bench kick`: how far, how straight and how fast the player kicks
//! (issue 7: for every type, 20 kicks from a standing start 0.5 m behind
//! the ball; long kick mean travel >= 12 m, pass of 5 m median distance
//! error <= 0.75 m, direction median <= 5 deg, at most 1 fall in 20).
//!
//! A bench on the shared single-robot runner ([`run_robot_bench`]): each
//! trial fields a fresh player with [`Order::Kick`]; once it has settled
//! the trainer moves it `--behind` metres behind the ball, facing +x (the
//! walking direction), lets it stand `--stand` seconds
//! ([`STAND_AFTER_MOVE`]), places the ball and sets PlayOn; the player
//! approaches and kicks. The ball starts 9 m back from the
//! field centre along the kick direction, so a 20 m kick in any direction
//! stays on the field. Everything is measured from the monitor's ground
//! truth ([`KickTrack`]): contact is the first ball motion over
//! [`CONTACT_MOVE`] from its start; the ball rests once it moved less than
//! [`REST_SPEED`] for [`REST_HOLD`] (a ball nudged less than
//! [`DIRECTION_MIN_TRAVEL`] in the approach is waited on until the
//! timeout: the kick may still come); travel is rest point to start; the
//! direction error is its bearing against the order's (counted only past
//! [`DIRECTION_MIN_TRAVEL`]); a fall is the torso under
//! [`AgentPose::FALLEN_HEIGHT`] at any time of the trial; the launch speed
//! is the ball's fastest (3D) speed between two monitor samples in the
//! trial: what the kick gave it (drag, bounces and the roll only slow it;
//! the contact time can be an approach's nudge before the kick). The foot
//! speed is the fastest foot centre's speed between two samples in the
//! interval where the ball first moves faster than [`KICK_SPEED`] and the
//! three before it (the monitor shows the foot bodies,
//! [`super::scene::FOOT_MESHES`]): with the launch speed it says how much
//! of the kick is the foot's speed and how much the contact's bounce.

use std::process::ExitCode;

use clap::Args;
use tracing::error;

use super::bench::{
    load_player_data, run_robot_bench, BenchReport, BenchRow, BenchRun, RobotBench, RobotTrack,
};
use super::cli::CommonArgs;
use super::monitor::{AgentPose, PlayMode, Snapshot, TrainerCommand};
use super::players::BrainFactory;
use crate::protocol::{RobotType, Side};
use crate::skills::kick::{KickKind, KickOrder};
use crate::strategy::Order;

/// Ball motion from its start that counts as the contact, m.
pub const CONTACT_MOVE: f64 = 0.02;
/// Ball speed under which it counts as still, m/s.
pub const REST_SPEED: f64 = 0.02;
/// The ball must stay still this long to be at rest, s.
pub const REST_HOLD: f64 = 0.6;
/// Travel under which no direction is counted, m (a dribble's wobble).
pub const DIRECTION_MIN_TRAVEL: f64 = 0.3;
/// After the contact the ball has this long to come to rest, game s.
pub const ROLL_LIMIT: f64 = 20.0;
/// Ball centre height at rest, m (its radius).
pub const BALL_Z: f64 = 0.042;
/// Game seconds the robot stands after the trainer moved it behind the
/// ball, before the ball is placed and play goes on. The move sets the
/// torso upright, off the stance's forward lean (7.5 deg on type 1): the
/// robot tips forward onto its toes and rocks back for about 1.2 s (live,
/// 2026-12-14, type 1: the torso's tilt 0.006 -> 0.19 -> 0.04 rad). A kick
/// approach begun at once walked into that rocking: type 1's farther kick
/// place fell backward in 7 of 64 starts, before its kick began.
pub const STAND_AFTER_MOVE: f64 = 1.5;
/// How far back from the field centre the ball starts, along the kick
/// direction, m.
const START_BACK: f64 = 9.0;

#[derive(Debug, Args)]
pub struct KickArgs {
    /// Robot type, 0..=4.
    #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
    pub robot_type: u8,
    /// The kick: long or pass:DIST, then optionally @DEG (direction off
    /// the robot's starting heading, +x).
    #[arg(long, value_name = "long|pass:DIST[@DEG]", value_parser = KickOrder::parse, default_value = "long")]
    pub kick: KickOrder,
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    /// Torso centre this far behind the ball at the start, m.
    #[arg(long, default_value_t = 0.5)]
    pub behind: f64,
    /// A trial without contact ends this many game seconds after PlayOn.
    #[arg(long, default_value_t = 20.0)]
    pub timeout: f64,
    /// Game seconds the moved robot stands before PlayOn (0: play on at
    /// once, as before 2026-12-14; see [`STAND_AFTER_MOVE`]).
    #[arg(long, default_value_t = STAND_AFTER_MOVE)]
    pub stand: f64,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The kick bench's columns (the runner appends `wall_s`).
pub const KICK_COLUMNS: [&str; 10] = [
    "travel_m",
    "dir_err_deg",
    "dist_err_m",
    "contact_s",
    "fell",
    "max_ball_z_m",
    "roll_s",
    "launch_mps",
    "foot_mps",
    "launch_elevation_deg",
];

/// The ball's speed between two samples from which on it counts as kicked
/// (for the foot speed at the kick), m/s.
pub const KICK_SPEED: f64 = 1.0;
/// Sample intervals before the kick's first one searched for the foot's
/// peak speed (the monitor samples every 0.04 s: 0.12 s).
const FOOT_WINDOW: usize = 3;
/// Foot bodies a sample may hold (type 4: two feet and two toes).
const MAX_FEET: usize = 4;

/// One kick trial, measured from monitor samples (global frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickTrack {
    start: [f64; 2],
    /// The order's direction (rad, global), a pass's distance, and how
    /// long to wait for the contact (game s): for the trial's row.
    direction: f64,
    wanted: Option<f64>,
    timeout: f64,
    t0: Option<f64>,
    last: Option<(f64, [f64; 2])>,
    still_since: Option<f64>,
    /// Game seconds from PlayOn to the contact.
    pub contact: Option<f64>,
    /// Where the ball came to rest (or the last place seen in play).
    pub rest: Option<[f64; 2]>,
    /// Game seconds from the contact to the rest.
    pub roll: Option<f64>,
    pub fell: bool,
    pub max_ball_z: f64,
    /// The ball's peak speed in the trial, m/s.
    pub launch_speed: f64,
    /// The elevation over the ground of the ball's motion in that peak
    /// interval, degrees: with the speed it sets the travel (`nao3d bench
    /// ball`: the same launch goes about a quarter farther at 25-35 deg
    /// than at 5-10 deg).
    pub launch_elevation: f64,
    /// The previous sample's time and ball centre (for the launch speed).
    previous: Option<(f64, [f64; 3])>,
    /// The fastest foot's speed, m/s, in the sample interval in which the
    /// ball first moved faster than [`KICK_SPEED`] and the
    /// `FOOT_WINDOW` before it (the kicking foot at its contact; 0 before
    /// a kick or without foot samples).
    pub foot_speed: f64,
    /// The previous foot sample: time, the feet's centres and their count.
    previous_feet: Option<(f64, [[f64; 3]; MAX_FEET], usize)>,
    /// The fastest foot's speed in the latest intervals, newest last.
    recent_foot: [f64; FOOT_WINDOW + 1],
    kicked: bool,
}

impl KickTrack {
    pub fn new(start: [f64; 2], direction: f64, wanted: Option<f64>, timeout: f64) -> KickTrack {
        KickTrack {
            start,
            direction,
            wanted,
            timeout,
            t0: None,
            last: None,
            still_since: None,
            contact: None,
            rest: None,
            roll: None,
            fell: false,
            max_ball_z: 0.0,
            launch_speed: 0.0,
            launch_elevation: f64::NAN,
            previous: None,
            foot_speed: 0.0,
            previous_feet: None,
            recent_foot: [0.0; FOOT_WINDOW + 1],
            kicked: false,
        }
    }

    /// Takes the foot bodies' centres at `time` (call before
    /// [`Self::sample`] of the same time): two feet, or four on type 4
    /// (whose foot and toe load the same mesh); more than `MAX_FEET` are
    /// ignored, and a count unlike the previous sample's gives no speed.
    pub fn sample_feet(&mut self, time: f64, feet: &[[f64; 3]]) {
        let n = feet.len().min(MAX_FEET);
        let mut now = [[0.0; 3]; MAX_FEET];
        now[..n].copy_from_slice(&feet[..n]);
        let mut speed = 0.0f64;
        if let Some((tp, p, m)) = self.previous_feet {
            if time > tp && m == n {
                for (f, q) in now[..n].iter().zip(p.iter()) {
                    let d = (f[0] - q[0]).hypot(f[1] - q[1]).hypot(f[2] - q[2]);
                    speed = speed.max(d / (time - tp));
                }
            }
        }
        self.previous_feet = Some((time, now, n));
        self.recent_foot.rotate_left(1);
        self.recent_foot[FOOT_WINDOW] = speed;
    }

    /// Takes one sample: game time, ball centre, torso height. Returns
    /// whether the trial is over (the ball at rest, or a time limit).
    pub fn sample(&mut self, time: f64, ball: [f64; 3], torso_z: f64) -> bool {
        let timeout = self.timeout;
        let t0 = *self.t0.get_or_insert(time);
        self.fell |= torso_z < AgentPose::FALLEN_HEIGHT;
        let xy = [ball[0], ball[1]];
        let moved = dist(xy, self.start);
        if self.contact.is_none() && moved > CONTACT_MOVE {
            self.contact = Some(time - t0);
        }
        if let Some((tp, p)) = self.previous {
            if time > tp {
                let ground = (ball[0] - p[0]).hypot(ball[1] - p[1]);
                let rise = ball[2] - p[2];
                let v = ground.hypot(rise) / (time - tp);
                if v > self.launch_speed {
                    self.launch_speed = v;
                    self.launch_elevation = rise.atan2(ground).to_degrees();
                }
                if !self.kicked && v > KICK_SPEED {
                    self.kicked = true;
                    self.foot_speed = self.recent_foot.iter().copied().fold(0.0, f64::max);
                }
            }
        }
        self.previous = Some((time, ball));
        let Some(contact) = self.contact else {
            self.last = Some((time, xy));
            if time - t0 > timeout {
                self.rest = Some(xy);
                return true;
            }
            return false;
        };
        self.max_ball_z = self.max_ball_z.max(ball[2] - BALL_Z);
        let speed = match self.last {
            Some((t, p)) if time > t => dist(xy, p) / (time - t),
            _ => f64::INFINITY,
        };
        self.last = Some((time, xy));
        // a ball nudged in the approach (under DIRECTION_MIN_TRAVEL) is
        // not the kick: wait for the kick until the timeout
        let kicked = moved >= DIRECTION_MIN_TRAVEL || time - t0 > timeout;
        if speed < REST_SPEED {
            let since = *self.still_since.get_or_insert(time);
            if kicked && time - since >= REST_HOLD - 1e-9 {
                self.rest = Some(xy);
                self.roll = Some(since - t0 - contact);
                return true;
            }
        } else {
            self.still_since = None;
        }
        if time - t0 - contact > ROLL_LIMIT {
            self.rest = Some(xy);
            self.roll = Some(time - t0 - contact);
            return true;
        }
        false
    }

    /// The play left PlayOn (out, goal): the ball's last place in play
    /// counts as its rest.
    pub fn play_ended(&mut self) {
        if self.rest.is_none() {
            self.rest = self.last.map(|(_, p)| p);
        }
    }

    /// Ball travel, m.
    pub fn travel(&self) -> f64 {
        self.rest.map_or(0.0, |r| dist(r, self.start))
    }

    /// Bearing of the travel against `direction` (rad, global), degrees,
    /// counter-clockwise positive; `None` for short travel.
    pub fn direction_error(&self, direction: f64) -> Option<f64> {
        let r = self.rest?;
        if self.travel() < DIRECTION_MIN_TRAVEL {
            return None;
        }
        let bearing = (r[1] - self.start[1]).atan2(r[0] - self.start[0]);
        let e = (bearing - direction + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        Some(e.to_degrees())
    }
}

impl RobotTrack for KickTrack {
    fn add(&mut self, s: &Snapshot, robot: &AgentPose) -> bool {
        let Some(ball) = s.ball else {
            return false;
        };
        tracing::debug!(
            time = s.time,
            torso = ?[robot.position.x, robot.position.y, robot.position.z],
            up = ?[robot.up.x, robot.up.y],
            ball = ?[ball.x, ball.y, ball.z],
            feet = ?s
                .feet
                .iter()
                .map(|(left, f)| (*left, [f.x, f.y, f.z]))
                .collect::<Vec<_>>(),
            toes = ?s.toes.iter().map(|(_, f)| [f.x, f.y, f.z]).collect::<Vec<_>>(),
            "kick bench"
        );
        let feet: Vec<[f64; 3]> = s.feet.iter().map(|(_, f)| [f.x, f.y, f.z]).collect();
        self.sample_feet(s.time, &feet);
        self.sample(s.time, [ball.x, ball.y, ball.z], robot.position.z)
    }

    fn play_stopped(&mut self, _s: &Snapshot) -> bool {
        self.play_ended();
        true
    }

    /// The row of [`KICK_COLUMNS`].
    fn values(&self) -> Vec<f64> {
        vec![
            self.travel(),
            self.direction_error(self.direction).unwrap_or(f64::NAN),
            self.wanted.map_or(f64::NAN, |w| self.travel() - w),
            self.contact.unwrap_or(f64::NAN),
            f64::from(u8::from(self.fell)),
            self.max_ball_z,
            self.roll.unwrap_or(f64::NAN),
            self.launch_speed,
            self.foot_speed,
            self.launch_elevation,
        ]
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// The ball's start for a kick toward `direction` (rad, global).
pub fn ball_start(direction: f64) -> [f64; 2] {
    [-START_BACK * direction.cos(), -START_BACK * direction.sin()]
}

/// Median of the finite values, `None` without any.
pub fn median(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    })
}

/// `nao3d bench kick` on the shared runner.
pub struct KickBench {
    pub robot_type: u8,
    pub order: KickOrder,
    pub behind: f64,
    pub timeout: f64,
    pub trials: usize,
    /// See [`KickArgs::stand`].
    pub stand: f64,
}

impl KickBench {
    /// The trainer's move of the robot behind the ball facing +x (the
    /// server's yaw -90), a hair above its settled height.
    fn move_robot(&self, last: Option<&Snapshot>) -> TrainerCommand {
        let start = ball_start(self.order.direction);
        let z = last
            .and_then(|s| s.agent(Side::Left, BENCH_UNUM))
            .map_or(0.37, |p| p.position.z + 0.005);
        TrainerCommand::MoveAgent {
            side: Side::Left,
            unum: BENCH_UNUM,
            pos: [start[0] - self.behind, start[1], z],
            yaw_deg: Some(-90.0),
        }
    }

    fn wanted(&self) -> Option<f64> {
        match self.order.kind {
            KickKind::Pass { distance } => Some(distance),
            KickKind::Long => None,
        }
    }
}

impl RobotBench for KickBench {
    type Track = KickTrack;

    fn name(&self) -> &str {
        "kick"
    }

    fn columns(&self) -> Vec<&'static str> {
        KICK_COLUMNS.to_vec()
    }

    fn settings(&self, rows: &[BenchRow]) -> serde_json::Value {
        let col = |c: usize| rows.iter().filter_map(move |r| r.values.get(c).copied());
        let kick = match self.order.kind {
            KickKind::Long => "long".to_owned(),
            KickKind::Pass { distance } => format!("pass:{distance}"),
        };
        let n = rows.len().max(1) as f64;
        serde_json::json!({
            "type": self.robot_type,
            "kick": kick,
            "direction_deg": self.order.direction.to_degrees(),
            "behind_m": self.behind,
            "stand_s": self.stand,
            "trials": self.trials,
            "mean_travel_m": col(0).sum::<f64>() / n,
            "median_travel_m": median(col(0)),
            "median_abs_dir_err_deg": median(col(1).map(f64::abs)),
            "median_abs_dist_err_m": median(col(2).map(f64::abs)),
            "median_contact_s": median(col(3)),
            "falls": col(4).sum::<f64>(),
            "median_launch_mps": median(col(7)),
            "median_launch_elevation_deg": median(col(9)),
            "median_foot_mps": median(col(8)),
        })
    }

    fn settle_seconds(&self) -> f64 {
        1.0
    }

    /// The robot behind the ball facing +x (the server's yaw -90), a hair
    /// above its settled height, then [`KickBench::stand`] seconds to
    /// stand (the ball is placed at the start: before the kick-off the
    /// server keeps it at the centre).
    fn place(&self, _index: usize, last: Option<&Snapshot>) -> (Vec<TrainerCommand>, f64) {
        if self.stand <= 0.0 {
            return (Vec::new(), 0.0);
        }
        (vec![self.move_robot(last)], self.stand)
    }

    /// The ball still at its start, play on (and the move, without a
    /// stand).
    fn start(&self, _index: usize, last: Option<&Snapshot>) -> Vec<TrainerCommand> {
        let start = ball_start(self.order.direction);
        let mut commands = Vec::with_capacity(3);
        if self.stand <= 0.0 {
            commands.push(self.move_robot(last));
        }
        commands.push(TrainerCommand::Ball {
            pos: [start[0], start[1], BALL_Z],
            vel: Some([0.0; 3]),
        });
        commands.push(TrainerCommand::PlayMode(PlayMode::PlayOn));
        commands
    }

    fn track(&self, _index: usize) -> KickTrack {
        KickTrack::new(
            ball_start(self.order.direction),
            self.order.direction,
            self.wanted(),
            self.timeout,
        )
    }

    /// Ball travel.
    fn histogram_column(&self) -> Option<usize> {
        Some(0)
    }

    fn footer(&self, report: &BenchReport) -> Option<String> {
        let s = &report.settings;
        let f = |k: &str| s[k].as_f64().map_or("-".to_owned(), |v| format!("{v:.2}"));
        Some(format!(
            "type {} {}: mean travel {} m, median {} m, median |direction error| {} deg, \
             median |distance error| {} m, median contact {} s, falls {}, median launch {} m/s \
             at {} deg, \
             median foot speed at the kick {} m/s",
            self.robot_type,
            s["kick"].as_str().unwrap_or("?"),
            f("mean_travel_m"),
            f("median_travel_m"),
            f("median_abs_dir_err_deg"),
            f("median_abs_dist_err_m"),
            f("median_contact_s"),
            f("falls"),
            f("median_launch_mps"),
            f("median_launch_elevation_deg"),
            f("median_foot_mps"),
        ))
    }
}

/// The bench robot's unum ([`super::bench::bench_player`]).
const BENCH_UNUM: u8 = 2;

/// The brains of a kick bench: the data folder's players (with its kick
/// parameters and long-kick motion, [`super::players::PlayerData`]),
/// ordered to kick.
fn kick_brains(a: &KickArgs) -> Result<BrainFactory, ExitCode> {
    let mut data = load_player_data(&a.common)?;
    data.order = Some(Order::Kick(a.kick));
    Ok(data.brains())
}

pub fn run_kick(a: KickArgs) -> ExitCode {
    let Some(robot_type) = RobotType::new(a.robot_type) else {
        return ExitCode::from(2);
    };
    if !(a.behind.is_finite() && a.behind > 0.0 && a.timeout.is_finite() && a.timeout > 0.0) {
        error!("--behind and --timeout must be positive");
        return ExitCode::from(2);
    }
    if !(a.stand.is_finite() && a.stand >= 0.0) {
        error!("--stand must be 0 or more");
        return ExitCode::from(2);
    }
    let brains = match kick_brains(&a) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let bench = KickBench {
        robot_type: a.robot_type,
        order: a.kick,
        behind: a.behind,
        timeout: a.timeout,
        trials: a.trials,
        stand: a.stand,
    };
    let run = BenchRun {
        robot_type,
        trials: a.trials,
        servers: a.servers,
        common: &a.common,
        plot: None,
    };
    run_robot_bench(&bench, &run, &brains)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feeds the ball along `path` (time, x, y, z) with the torso at `z`.
    fn feed(t: &mut KickTrack, path: &[(f64, f64, f64, f64)], torso_z: f64) -> bool {
        path.iter()
            .any(|&(time, x, y, z)| t.sample(time, [x, y, z], torso_z))
    }

    #[test]
    fn measures_contact_travel_direction_and_rest() {
        let mut t = KickTrack::new([-9.0, 0.0], 0.0, Some(4.0), 20.0);
        let mut path = vec![];
        // 2 s still, then 5 m along +x with a small drift left, then still
        for k in 0..50 {
            path.push((0.04 * f64::from(k), -9.0, 0.0, BALL_Z));
        }
        for k in 0..50 {
            let f = f64::from(k + 1) / 50.0;
            path.push((
                2.0 + 0.04 * f64::from(k),
                -9.0 + 5.0 * f,
                0.35 * f,
                0.3 * (1.0 - f),
            ));
        }
        for k in 0..40 {
            path.push((4.0 + 0.04 * f64::from(k), -4.0, 0.35, BALL_Z));
        }
        assert!(feed(&mut t, &path, 0.36));
        assert!((t.contact.unwrap() - 2.0).abs() < 1e-9, "{:?}", t.contact);
        assert!((t.travel() - 5.0f64.hypot(0.35)).abs() < 1e-9);
        let e = t.direction_error(0.0).unwrap();
        assert!((e - 0.35f64.atan2(5.0).to_degrees()).abs() < 1e-9, "{e}");
        assert!(t.max_ball_z > 0.2);
        assert!(!t.fell);
        // the roll ends where the ball first stood still
        assert!(
            (t.roll.unwrap() - (3.96 - 2.0)).abs() < 0.05,
            "{:?}",
            t.roll
        );
        let row = t.values();
        assert_eq!(row.len(), KICK_COLUMNS.len());
        assert!((row[2] - (t.travel() - 4.0)).abs() < 1e-12);
        // the path's launch: from rest to 0.294 m high, 0.1 m along x and
        // 0.007 m along y in the 0.04 s step that crosses the contact
        let step = 0.1f64.hypot(0.007).hypot(0.294 - BALL_Z) / 0.04;
        assert!((t.launch_speed - step).abs() < 1e-6, "{}", t.launch_speed);
        // that step rose 0.252 m over 0.1 m of ground
        let up = (0.294 - BALL_Z).atan2(0.1f64.hypot(0.007)).to_degrees();
        assert!(
            (t.launch_elevation - up).abs() < 1e-6,
            "{}",
            t.launch_elevation
        );
        assert_eq!(row[9], t.launch_elevation);
    }

    #[test]
    fn no_contact_times_out_and_a_fall_counts() {
        let mut t = KickTrack::new([0.0, 0.0], 0.0, None, 5.0);
        let mut done = false;
        let mut time = 0.0;
        while !done && time < 30.0 {
            done = t.sample(time, [0.0, 0.0, BALL_Z], 0.1);
            time += 0.04;
        }
        assert!(done && time < 5.2);
        assert!(t.fell);
        assert_eq!(t.contact, None);
        assert_eq!(t.travel(), 0.0);
        assert_eq!(t.direction_error(0.0), None);
        assert!(t.values()[3].is_nan());
        assert_eq!(t.launch_speed, 0.0);
        assert!(t.launch_elevation.is_nan());
    }

    /// The launch speed is the kick's, not an approach's nudge before it.
    #[test]
    fn launch_speed_is_the_kicks_peak() {
        let mut t = KickTrack::new([0.0, 0.0], 0.0, None, 20.0);
        let mut x = 0.0;
        let mut time = 0.0;
        for k in 0..80 {
            // a 4 cm nudge at 1 m/s (the contact), still, then the kick
            // at 3 m/s (t = 0.84), slowing by 2 % a sample
            let v = match k {
                0 => 0.0,
                1 => 1.0,
                2..=20 => 0.0,
                _ => 3.0 * 0.98f64.powi(k - 21),
            };
            x += v * 0.04;
            time += 0.04;
            t.sample(time, [x, 0.0, BALL_Z], 0.36);
        }
        assert!((t.contact.unwrap() - 0.04).abs() < 1e-9, "{:?}", t.contact);
        assert!((t.launch_speed - 3.0).abs() < 1e-9, "{}", t.launch_speed);
        // along the ground
        assert!(t.launch_elevation.abs() < 1e-9, "{}", t.launch_elevation);
    }

    /// The foot speed is the kicking foot's in the kick's interval and the
    /// few before it: not its later swing, not the approach's steps long
    /// before, and 0 with no kick or without feet.
    #[test]
    fn foot_speed_is_the_kicking_foots_at_the_kick() {
        // two feet, and type 4's four (foot and toe bodies)
        for four in [false, true] {
            let mut t = KickTrack::new([0.0, 0.0], 0.0, None, 20.0);
            let (mut ball, mut foot, mut time) = (0.0, -0.2, 0.0);
            for k in 0..60 {
                // a step at 1.5 m/s early (k 2..4), the strike at 2.5 m/s
                // (k 20..23) into the ball (kicked at 5 m/s from k 23), then
                // the foot swings on faster (4 m/s, k 24..26) after the contact
                let vf = match k {
                    2..=4 => 1.5,
                    20..=23 => 2.5,
                    24..=26 => 4.0,
                    _ => 0.0,
                };
                let vb = if k >= 23 {
                    5.0 * 0.97f64.powi(k - 23)
                } else {
                    0.0
                };
                foot += vf * 0.04;
                ball += vb * 0.04;
                time += 0.04;
                let feet = [
                    [foot, 0.05, 0.02],
                    [-0.2, -0.05, 0.02],
                    [foot + 0.1, 0.05, 0.02],
                    [-0.1, -0.05, 0.02],
                ];
                t.sample_feet(time, &feet[..if four { 4 } else { 2 }]);
                t.sample(time, [ball, 0.0, BALL_Z], 0.36);
            }
            assert!(
                (t.foot_speed - 2.5).abs() < 1e-9,
                "{four}: {}",
                t.foot_speed
            );
        }
        let mut none = KickTrack::new([0.0, 0.0], 0.0, None, 20.0);
        for k in 1..30 {
            let time = f64::from(k) * 0.04;
            // the feet's count changes every sample: no speed is taken
            let feet = [[time, 0.05, 0.02], [0.0; 3], [0.0; 3]];
            none.sample_feet(time, &feet[..1 + (k as usize % 2)]);
            none.sample(time, [f64::from(k) * 0.1, 0.0, BALL_Z], 0.36);
        }
        assert_eq!(none.foot_speed, 0.0);
    }

    #[test]
    fn a_nudge_in_the_approach_waits_for_the_kick() {
        let mut t = KickTrack::new([0.0, 0.0], 0.0, None, 10.0);
        let mut time = 0.0;
        let mut step = |t: &mut KickTrack, x: f64| {
            time += 0.04;
            t.sample(time, [x, 0.0, BALL_Z], 0.36)
        };
        assert!(!step(&mut t, 0.0));
        assert!(!step(&mut t, 0.05)); // nudged 5 cm
        for _ in 0..50 {
            assert!(!step(&mut t, 0.05), "a nudge is not the kick");
        }
        for k in 1..=20 {
            assert!(!step(&mut t, 0.05 + 0.1 * f64::from(k)));
        }
        let mut done = false;
        for _ in 0..30 {
            done |= step(&mut t, 2.05);
        }
        assert!(done);
        assert!((t.travel() - 2.05).abs() < 1e-9);
        assert!((t.contact.unwrap() - 0.04).abs() < 1e-9);
    }

    #[test]
    fn a_ball_out_of_play_rests_where_it_was_last_seen() {
        let mut t = KickTrack::new([0.0, 0.0], 0.0, None, 20.0);
        t.sample(0.0, [0.0, 0.0, BALL_Z], 0.36);
        t.sample(0.04, [0.5, 0.0, BALL_Z], 0.36);
        t.sample(0.08, [1.0, 1.0, BALL_Z], 0.36);
        t.play_ended();
        assert!((t.travel() - 2f64.sqrt()).abs() < 1e-12);
        assert!((t.direction_error(0.0).unwrap() - 45.0).abs() < 1e-9);
    }

    #[test]
    fn ball_starts_leave_room_along_the_kick_and_medians() {
        for deg in [0.0f64, 45.0, 90.0, -90.0] {
            let s = ball_start(deg.to_radians());
            let far = [
                s[0] + 18.0 * deg.to_radians().cos(),
                s[1] + 18.0 * deg.to_radians().sin(),
            ];
            assert!(far[0].abs() < 15.0 && far[1].abs() < 10.0, "{deg}: {far:?}");
        }
        assert_eq!(median([3.0, 1.0, f64::NAN, 2.0]), Some(2.0));
        assert_eq!(median([4.0, 1.0]), Some(2.5));
        assert_eq!(median([f64::NAN]), None);
    }

    /// With a stand the robot is moved first and the ball placed at the
    /// start (before the kick-off the server keeps it at the centre);
    /// without one both go out with PlayOn, as before.
    #[test]
    fn the_robot_stands_after_its_move_before_play_goes_on() {
        let bench = |stand| KickBench {
            robot_type: 1,
            order: KickOrder::parse("long").expect("long parses"),
            behind: 0.5,
            timeout: 20.0,
            trials: 1,
            stand,
        };
        let moves = |c: &[TrainerCommand]| {
            c.iter()
                .filter(|c| matches!(c, TrainerCommand::MoveAgent { .. }))
                .count()
        };
        let standing = bench(1.5);
        let (place, seconds) = standing.place(0, None);
        assert_eq!((moves(&place), seconds), (1, 1.5));
        let start = standing.start(0, None);
        assert_eq!(moves(&start), 0);
        assert!(matches!(start.first(), Some(TrainerCommand::Ball { .. })));
        assert!(matches!(
            start.last(),
            Some(TrainerCommand::PlayMode(PlayMode::PlayOn))
        ));
        let at_once = bench(0.0);
        assert!(at_once.place(0, None).0.is_empty());
        let start = at_once.start(0, None);
        assert_eq!((moves(&start), start.len()), (1, 3));
        let Some(TrainerCommand::MoveAgent { pos, .. }) = start.first() else {
            panic!("the move comes first: {start:?}");
        };
        assert!((pos[0] - (ball_start(0.0)[0] - 0.5)).abs() < 1e-12);
    }
}
