//! `nao3d bench getup`: how reliably and how fast the player gets up after
//! a fall (issue 5: >= 95 % success on each side, median from lying to
//! standing <= 1.2 s; the best peers take 0.8-1.0 s).
//!
//! Each trial fields a fresh player that beams and settles; at PlayOn it
//! gets [`Order::Fall`], which drives the joints into a fall forward (face
//! down), backward (face up) or onto a side once; the player's own fall handling
//! (`skills::getup`, wired in `Brain::act`) then gets it up. The monitor's
//! ground truth measures: lying is the first moment the torso centre is
//! under [`AgentPose::FALLEN_HEIGHT`] (0.25 m, the incapable rule's height,
//! protocol.md §8); stable standing is the torso centre over
//! [`STAND_HEIGHT`] and upright within [`STAND_TILT_DEG`] for
//! [`STAND_HOLD`] without a break, timed from the start of that stretch.

use std::process::ExitCode;

use clap::{Args, ValueEnum};
use tracing::error;

use super::bench::{run_ordered_bench, BenchReport, BenchRow, BenchRun, RobotBench, RobotTrack};
use super::cli::CommonArgs;
use super::monitor::{AgentPose, Snapshot};
use crate::protocol::RobotType;
use crate::strategy::{FallDirection, Order};

/// Torso centre height over which the robot may count as standing, m (the
/// stand pose's is 0.33-0.38 m by type; kneeling and squatting are lower).
pub const STAND_HEIGHT: f64 = 0.3;
/// Largest tilt from upright that counts as standing, deg.
pub const STAND_TILT_DEG: f64 = 15.0;
/// Standing must last this long without a break, s.
pub const STAND_HOLD: f64 = 0.5;

/// Which way the robot falls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FallSide {
    /// Forward, onto the face.
    Front,
    /// Backward, onto the back.
    Back,
    /// Onto the left side (fall handling rolls onto the face first).
    Left,
    /// Onto the right side.
    Right,
}

impl FallSide {
    /// The order that makes the robot fall this way.
    pub fn order(self) -> Order {
        let direction = match self {
            FallSide::Front => FallDirection::Forward,
            FallSide::Back => FallDirection::Backward,
            FallSide::Left => FallDirection::Left,
            FallSide::Right => FallDirection::Right,
        };
        Order::Fall { direction }
    }
}

#[derive(Debug, Args)]
pub struct GetUpArgs {
    /// Robot type, 0..=4.
    #[arg(long = "type", value_parser = clap::value_parser!(u8).range(0..=4), default_value_t = 0)]
    pub robot_type: u8,
    #[arg(long, value_enum, default_value_t = FallSide::Front)]
    pub side: FallSide,
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    #[arg(long, default_value_t = 1)]
    pub servers: usize,
    /// A trial fails when the robot is not standing this many game
    /// seconds after it came to lie, s.
    #[arg(long, default_value_t = 10.0)]
    pub limit: f64,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The get-up bench's columns (the runner appends `wall_s`).
pub const GETUP_COLUMNS: [&str; 8] = [
    "success",
    "time_s",
    "lying_episodes",
    "fall_s",
    "max_z_m",
    "min_forward_z",
    "max_forward_z",
    "max_up_z",
];

/// One get-up trial, measured from monitor samples.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GetUpTrack {
    start: Option<f64>,
    /// Game time when the torso first came under the fallen height.
    pub lying_at: Option<f64>,
    /// Start of the current standing stretch.
    standing_since: Option<f64>,
    /// Whether the torso is under the fallen height now.
    lying: bool,
    /// Whether the torso is under the standing height now (where a rise
    /// can go over the head; a body that is up and leans back cannot).
    low: bool,
    /// Times the torso came under the fallen height (1 = one fall, no
    /// failed rise that got the torso over it and back down).
    pub lying_episodes: u32,
    /// From lying to the start of stable standing, s.
    pub time: Option<f64>,
    /// Highest torso centre after lying, m.
    pub max_z: f64,
    /// Lowest z of the torso's forward axis after lying: -1 = it has been
    /// face down (a roll from the back worked), +1 face up all along.
    pub min_forward_z: f64,
    /// Highest z of the torso's forward axis after lying, while the torso
    /// is under the standing height: from face down, over 0 means the rise
    /// went over the head onto the back (a risen body that leans back a few
    /// degrees before it holds still does not count: it read as over the
    /// head and made `tools/getup_cma.py --direct` score type 4's best rise
    /// worst).
    pub max_forward_z: f64,
    /// Most upright after lying, until standing: the cosine of the
    /// smallest tilt (a failed rise that came near upright scores near 1).
    pub max_up_z: f64,
}

impl GetUpTrack {
    /// Takes one sample: game time, torso centre height and the cosine of
    /// the tilt (the up axis' z).
    pub fn add(&mut self, time: f64, z: f64, up_z: f64) {
        if self.start.is_none() {
            self.min_forward_z = 1.0;
            self.max_forward_z = -1.0;
            self.max_up_z = -1.0;
        }
        self.start.get_or_insert(time);
        let lying = z < AgentPose::FALLEN_HEIGHT;
        self.low = z < STAND_HEIGHT;
        if lying && !self.lying {
            self.lying_episodes += 1;
        }
        self.lying = lying;
        let Some(lying_at) = self.lying_at else {
            if lying {
                self.lying_at = Some(time);
            }
            return;
        };
        if self.time.is_some() {
            return;
        }
        self.max_z = self.max_z.max(z);
        self.max_up_z = self.max_up_z.max(up_z);
        let standing = z > STAND_HEIGHT && up_z >= STAND_TILT_DEG.to_radians().cos();
        if !standing {
            self.standing_since = None;
            return;
        }
        let since = *self.standing_since.get_or_insert(time);
        if time - since >= STAND_HOLD - 1e-9 {
            self.time = Some(since - lying_at);
        }
    }

    /// Takes the z of the torso's forward axis of the sample just added:
    /// its range from lying until standing, over the samples with the torso
    /// under the standing height.
    pub fn add_forward(&mut self, forward_z: f64) {
        if self.lying_at.is_some() && self.time.is_none() && self.low {
            self.min_forward_z = self.min_forward_z.min(forward_z);
            self.max_forward_z = self.max_forward_z.max(forward_z);
        }
    }

    /// Seconds since the first sample.
    pub fn elapsed(&self, time: f64) -> f64 {
        self.start.map_or(0.0, |s| time - s)
    }

    /// Seconds lying without having stood up yet.
    pub fn lying_for(&self, time: f64) -> Option<f64> {
        self.lying_at.map(|t| time - t)
    }
}

/// How long the deliberate fall may take before the trial gives up on it,
/// game s.
const FALL_TIMEOUT: f64 = 5.0;

/// One get-up trial: the [`GetUpTrack`] until the robot stood, lay longer
/// than `limit`, or did not fall within `FALL_TIMEOUT`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GetUpTrial {
    pub track: GetUpTrack,
    pub limit: f64,
}

impl RobotTrack for GetUpTrial {
    fn add(&mut self, s: &Snapshot, p: &AgentPose) -> bool {
        let track = &mut self.track;
        // RUST_LOG=nao3d::trainer::getup_bench=trace: the torso each
        // sample, to see where a failing rise goes
        tracing::trace!(
            t = s.time,
            z = p.position.z,
            up_z = p.up.z,
            forward_z = p.forward.z,
            "torso"
        );
        track.add(s.time, p.position.z, p.up.z);
        track.add_forward(p.forward.z);
        if track.time.is_some() {
            return true;
        }
        match track.lying_for(s.time) {
            Some(t) => t > self.limit,
            None => track.elapsed(s.time) > FALL_TIMEOUT,
        }
    }

    fn values(&self) -> Vec<f64> {
        let track = &self.track;
        let fall_s = match (track.lying_at, track.start) {
            (Some(l), Some(s)) => l - s,
            _ => f64::NAN,
        };
        vec![
            f64::from(u8::from(track.time.is_some())),
            track.time.unwrap_or(f64::NAN),
            f64::from(track.lying_episodes),
            fall_s,
            track.max_z,
            track.min_forward_z,
            track.max_forward_z,
            track.max_up_z,
        ]
    }
}

/// `nao3d bench getup`.
pub struct GetUpBench {
    pub robot_type: u8,
    pub side: FallSide,
    pub trials: usize,
    pub limit: f64,
}

impl GetUpBench {
    fn side_name(&self) -> String {
        format!("{:?}", self.side).to_lowercase()
    }
}

impl RobotBench for GetUpBench {
    type Track = GetUpTrial;

    fn name(&self) -> &str {
        "getup"
    }

    fn columns(&self) -> Vec<&'static str> {
        GETUP_COLUMNS.to_vec()
    }

    fn settings(&self, rows: &[BenchRow]) -> serde_json::Value {
        let values: Vec<Vec<f64>> = rows.iter().map(|r| r.values.clone()).collect();
        let (rate, median, worst) = outcome(&values);
        serde_json::json!({
            "type": self.robot_type, "side": self.side_name(), "trials": self.trials,
            "limit": self.limit, "success_rate": rate, "median_s": median, "worst_s": worst,
        })
    }

    fn track(&self, _index: usize) -> GetUpTrial {
        GetUpTrial {
            track: GetUpTrack::default(),
            limit: self.limit,
        }
    }

    fn footer(&self, report: &BenchReport) -> Option<String> {
        let values: Vec<Vec<f64>> = report.rows.iter().map(|r| r.values.clone()).collect();
        let (rate, median, worst) = outcome(&values);
        let s = |v: Option<f64>| v.map_or("-".to_owned(), |v| format!("{v:.2} s"));
        Some(format!(
            "type {} {}: success {:.0} %, median {}, worst {} (successful trials)",
            self.robot_type,
            self.side_name(),
            rate * 100.0,
            s(median),
            s(worst)
        ))
    }
}

/// Success rate, median and worst time of the successful trials (`rows`:
/// [`GETUP_COLUMNS`] values).
pub fn outcome(rows: &[Vec<f64>]) -> (f64, Option<f64>, Option<f64>) {
    let n = rows.len().max(1) as f64;
    let mut times: Vec<f64> = rows
        .iter()
        .filter(|r| r.first() == Some(&1.0))
        .filter_map(|r| r.get(1).copied())
        .filter(|t| t.is_finite())
        .collect();
    times.sort_by(f64::total_cmp);
    let median = (!times.is_empty()).then(|| {
        let m = times.len() / 2;
        if times.len() % 2 == 1 {
            times[m]
        } else {
            0.5 * (times[m - 1] + times[m])
        }
    });
    (times.len() as f64 / n, median, times.last().copied())
}

pub fn run_getup(a: GetUpArgs) -> ExitCode {
    let Some(robot_type) = RobotType::new(a.robot_type) else {
        return ExitCode::from(2);
    };
    if !(a.limit.is_finite() && a.limit > 0.0) {
        error!("--limit must be a positive number of seconds");
        return ExitCode::from(2);
    }
    let bench = GetUpBench {
        robot_type: a.robot_type,
        side: a.side,
        trials: a.trials,
        limit: a.limit,
    };
    let run = BenchRun {
        robot_type,
        trials: a.trials,
        servers: a.servers,
        common: &a.common,
        plot: None,
    };
    run_ordered_bench(&bench, &run, a.side.order())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feed(t: &mut GetUpTrack, from: f64, to: f64, z: f64, up_z: f64) -> f64 {
        let mut time = from;
        while time < to - 1e-9 {
            t.add(time, z, up_z);
            time += 0.04;
        }
        time
    }

    #[test]
    fn times_from_lying_to_the_start_of_stable_standing() {
        let mut t = GetUpTrack::default();
        let time = feed(&mut t, 0.0, 1.0, 0.36, 1.0); // standing, then
        let time = feed(&mut t, time, 2.0, 0.08, 0.0); // lying from 1.0
        assert!(t.lying_at.is_some_and(|l| (l - 1.0).abs() < 1e-9), "{t:?}");
        let time = feed(&mut t, time, 2.6, 0.28, 0.9); // squatting: not yet
        assert!(t.time.is_none());
        let stood = time;
        feed(&mut t, time, 3.5, 0.35, 0.99);
        let got = t.time.unwrap();
        assert!((got - (stood - 1.0)).abs() < 1e-9, "{got}");
        assert_eq!(t.lying_episodes, 1);
        assert!((t.max_z - 0.35).abs() < 1e-12);
        assert!((t.max_up_z - 0.99).abs() < 1e-12, "{}", t.max_up_z);
    }

    #[test]
    fn a_fall_back_during_the_rise_counts_and_restarts_the_hold() {
        let mut t = GetUpTrack::default();
        let time = feed(&mut t, 0.0, 0.5, 0.1, 0.0);
        let time = feed(&mut t, time, 0.8, 0.34, 0.99); // up 0.3 s only
        let time = feed(&mut t, time, 1.5, 0.1, 0.0); // down again
        assert!(t.time.is_none());
        assert_eq!(t.lying_episodes, 2);
        // tilted too far: not standing even if high enough
        let time = feed(&mut t, time, 2.5, 0.34, 0.8);
        assert!(t.time.is_none());
        feed(&mut t, time, 3.2, 0.34, 0.99);
        assert!(t.time.is_some());
    }

    /// One sample with the forward axis' z too.
    fn sample(t: &mut GetUpTrack, time: f64, z: f64, up_z: f64, fwd: f64) {
        t.add(time, z, up_z);
        t.add_forward(fwd);
    }

    #[test]
    fn a_rise_over_the_head_shows_in_the_forward_axis_range() {
        let mut t = GetUpTrack::default();
        sample(&mut t, 0.0, 0.36, 1.0, 0.5); // standing: not counted
        sample(&mut t, 0.04, 0.1, 0.0, -1.0); // face down
        assert_eq!((t.min_forward_z, t.max_forward_z), (-1.0, -1.0));
        sample(&mut t, 0.08, 0.2, -1.0, 0.0); // head down
        sample(&mut t, 0.12, 0.1, 0.0, 0.9); // onto the back
        assert_eq!((t.min_forward_z, t.max_forward_z), (-1.0, 0.9));
        let mut time = 0.16;
        while t.time.is_none() && time < 2.0 {
            sample(&mut t, time, 0.36, 1.0, 0.1);
            time += 0.04;
        }
        assert!(t.time.is_some());
        // after standing: no longer counted
        sample(&mut t, time, 0.1, 0.0, 1.0);
        assert_eq!(t.max_forward_z, 0.9);
    }

    #[test]
    fn a_risen_body_that_leans_back_is_not_over_the_head() {
        let mut t = GetUpTrack::default();
        sample(&mut t, 0.0, 0.1, 0.0, -1.0); // face down
        sample(&mut t, 0.04, 0.2, 0.6, -0.8); // rising, face still down
                                              // up, tilted back 20 deg (not yet standing), then upright
        sample(&mut t, 0.08, 0.34, 0.94, 0.34);
        let mut time = 0.12;
        while t.time.is_none() && time < 2.0 {
            sample(&mut t, time, 0.36, 1.0, 0.05);
            time += 0.04;
        }
        assert!(t.time.is_some());
        assert_eq!((t.min_forward_z, t.max_forward_z), (-1.0, -0.8));
    }

    #[test]
    fn outcome_counts_failures_and_takes_the_median_of_successes() {
        let rows = vec![
            vec![1.0, 1.0],
            vec![0.0, f64::NAN],
            vec![1.0, 3.0],
            vec![1.0, 2.0],
        ];
        let (rate, median, worst) = outcome(&rows);
        assert!((rate - 0.75).abs() < 1e-12);
        assert_eq!(median, Some(2.0));
        assert_eq!(worst, Some(3.0));
        assert_eq!(outcome(&[vec![0.0, f64::NAN]]), (0.0, None, None));
    }
}
