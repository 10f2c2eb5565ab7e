//! Every tunable of the kicks, one typed struct per robot type, read from
//! `params/kick.toml` (a `[default]` block, sparse `[type.N]` overrides) so
//! that an optimizer can rewrite it. Unknown fields are errors.
//!
//! The first eight fields are the omnidirectional kick's eight parameters
//! (thesis §2.3.1.1: "this model has 8 parameters"); [`MotionParameters`]
//! gives them as the 8-value `KickParameters` of a definition file. The
//! approach tolerances are the eight of thesis §4.4, in the order the
//! setplay's `Approach` deltas use (docs/setplays.md).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::data_file::{parse_per_type, ConfigError};
use crate::protocol::RobotType;
use crate::skills::leg_geometry::Side;

/// The kick parameters of one robot type. Degrees where a name says
/// `_deg`, metres and seconds elsewhere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KickParameters {
    pub shift_duration: f64,
    pub windup_duration: f64,
    pub strike_duration: f64,
    pub wind_back: f64,
    pub follow_through: f64,
    pub strike_height: f64,
    pub com_shift: f64,
    pub torso_lean_deg: f64,
    pub lift_duration: f64,
    pub retract_duration: f64,
    pub put_down_duration: f64,
    pub shift_back_duration: f64,
    pub lift_height: f64,
    pub torso_dip: f64,
    pub torso_forward: f64,
    pub feed_forward: f64,
    pub gyro_ankle_pitch_gain: f64,
    pub gyro_hip_roll_gain: f64,
    pub max_kick_angle_deg: f64,
    pub head_pitch_deg: f64,
    pub dist_to_ball: f64,
    pub dist_to_ball_min_x: f64,
    pub dist_to_ball_max_x: f64,
    pub dist_to_ball_min_y: f64,
    pub dist_to_ball_max_y: f64,
    pub rel_desired_pos_y: f64,
    pub kick_ang_error_deg: f64,
    pub kick_ang_region_error_deg: f64,
    pub long_power: f64,
    pub pass_table: Vec<[f64; 2]>,
    /// The long kick is the keyframe motion (`motions/kick_long.toml`);
    /// false: the IK kick at `long_power`.
    pub long_keyframe: bool,
    /// The keyframe kick's wanted ball place: distance from the kicking
    /// sole's front edge to the ball centre, and its lateral offset, m.
    pub long_dist_to_ball: f64,
    pub long_rel_desired_pos_y: f64,
    /// The keyframe kick's ball direction off the robot's heading, toward
    /// the kicking foot's side (+ = outward), deg: the approach faces this
    /// much the other way. The peers' strong kicks swing the leg across
    /// with the hip yaw-pitch and send the ball 20-30 deg off the robot's
    /// heading (magmaOffenburg's Kick11m KICK_ANGLE, FCP's kick bias).
    pub long_kick_angle_deg: f64,
    /// The keyframe kick's lateral tolerance: the ball may lie this far
    /// either side of its wanted lateral place when the kick starts, m
    /// (the IK kick has `dist_to_ball_min_y`/`max_y`).
    pub long_max_y_error: f64,
    /// The keyframe kicks' heading tolerance, deg (the IK kick has
    /// `kick_ang_error_deg`): the motion kicks along its own fixed angle,
    /// so a heading error is the ball's direction error and moves the
    /// ball across the kicking foot.
    pub long_kick_ang_error_deg: f64,
    /// Passes by the keyframe kick: (distance m, strike stretch) points
    /// measured live, the nearest one played; the stretch (>= 1)
    /// lengthens its strike frames.
    /// Non-empty: every pass is a keyframe kick; empty: passes are IK
    /// kicks by `pass_table`.
    pub keyframe_pass_table: Vec<[f64; 2]>,
    /// The keyframe passes' ball place when it is not the long kick's:
    /// `[distance to ball m, lateral place m, kick angle deg]` in the
    /// order of `long_dist_to_ball`, `long_rel_desired_pos_y`,
    /// `long_kick_angle_deg`. For a type whose long kick has its own motion
    /// file (`motions/kick_long.typeN.toml`): its passes play the shared
    /// motion, from that motion's place. Empty (or absent): the long
    /// kick's place.
    #[serde(default)]
    pub keyframe_pass_place: Vec<f64>,
    pub long_distance: f64,
    pub long_spread: f64,
    pub pass_spread: f64,
    pub approach_speed: f64,
    pub approach_turn_deg: f64,
    pub approach_gain: f64,
    /// Taken off the approach's forward command near a standstill (faded
    /// out toward `approach_speed`), m/s: the walk creeps forward there.
    pub approach_forward_bias: f64,
    /// Turns wider than `orbit_above_deg` near the ball walk around it,
    /// facing it, on a circle (torso centre to ball) `orbit_behind` m wider
    /// than the kick pose's own distance, and at least `orbit_radius` m:
    /// the orbit ends behind the pose, and the funnel brings the robot in
    /// forward, the way a straight kick comes in. A negative
    /// `orbit_behind` lets the fixed circle win.
    pub orbit_above_deg: f64,
    pub orbit_radius: f64,
    pub orbit_behind: f64,
    /// The final placement's funnel (thesis §4.4's tolerances reached
    /// without touching the ball): the torso may be off the kick pose's
    /// line sideways by `place_y_error` plus `place_slope` per metre it is
    /// still behind the pose; further off, it backs off along the line
    /// first (also by `place_turn_back` m per rad of turn still needed
    /// beyond `kick_ang_error_deg`), at most `place_max_back` m, and comes
    /// in straight. The pose is entered only with the ball within
    /// `place_y_error` of its lateral place moved `place_dy` outward; the
    /// keyframe kick's settled ball must lie within `place_x_error` of its
    /// place moved `place_dx` farther, else the approach places again,
    /// aiming there (m; the hold box widens them by `hold_margin`).
    pub place_slope: f64,
    pub place_x_error: f64,
    pub place_y_error: f64,
    pub place_dx: f64,
    pub place_dy: f64,
    /// The kick starts only once the settled pose has the ball within
    /// `place_x_error` of its place (entering, the box suffices: the walk
    /// coasts into it); after this many settled poses off it, the hold box
    /// suffices.
    pub place_retries: u32,
    /// The keyframe passes' own place window when it is not the long
    /// kick's: `[place_dx m, place_x_error m, place_y_error m,
    /// place_retries]`. A long kick whose travel turns on a few mm of the
    /// ball's place (the rising step: docs/BENCHMARKS.md, issue 7, session
    /// 18) wants a narrow window and retries; a pass played by another
    /// motion may not (type 3's pass with its rising step's window reached
    /// the ball in 10.5 s against 4.5 s, session 20). Empty (or absent):
    /// the long kick's window.
    #[serde(default)]
    pub pass_place_window: Vec<f64>,
    /// The long kick's step fitted to the ball's settled place
    /// ([`super::step_fit`]): `[along_m, gain, max_m]`, the support foot's
    /// plant lengthened by `gain` x (the ball's place along the kick beyond
    /// `along_m`, the window's offset at which the motion plays as
    /// written), at most `max_m` either way. Empty (or absent): as written.
    #[serde(default)]
    pub long_step_fit: Vec<f64>,
    pub place_turn_back: f64,
    pub place_max_back: f64,
    /// A straight kick keeps the foot it approached with until the ball
    /// lies this far on the other side of the torso's centre line, m.
    pub side_hysteresis: f64,
    /// The foot a straight kick takes while the ball lies on its side or at
    /// most `preferred_foot_band` (m) over on the other ([`PreferredFoot`]):
    /// a type whose mirrored kick is the weaker one (type 4's long kick
    /// mis-hit 4 of 7 times with the right foot, 0 of 29 with the left:
    /// docs/BENCHMARKS.md, issue 7, session 22).
    pub preferred_foot: PreferredFoot,
    pub preferred_foot_band: f64,
    /// Once in the kick pose, the ball may leave the box by this much (m)
    /// and the heading the angle errors by this much (deg) before the
    /// approach walks again.
    pub hold_margin: f64,
    pub hold_angle_deg: f64,
    /// The walk stands this long in the kick pose before the kick starts,
    /// s (the body settles).
    pub settle_time: f64,
    /// The passes' stand in the kick pose when it is not `settle_time`:
    /// `[s]`. A type whose own long-kick motion needs a longer stand keeps
    /// a shorter one for its passes: type 3's 5 m pass fell 13 times in 140
    /// kicks with its step-in's 1.4 s, 5 in 140 with 0.8 s
    /// (docs/BENCHMARKS.md, issue 7, session 8). Empty (or absent):
    /// `settle_time`.
    #[serde(default)]
    pub pass_settle_time: Vec<f64>,
    /// A kick started over (its first commands applied late: the kick
    /// stopped in the stand) stands this much longer before it starts
    /// again, s. Live (type 0's 5 m pass, session 22): 11 of 25 restarts
    /// fell after the plain stand, 0 of 12 after 1 s more.
    pub restart_settle_time: f64,
    /// After a kick, this long before the behaviour may kick again, s (the
    /// ball must have come to rest or been placed anew).
    pub rearm_after: f64,
    /// A ball seen longer ago than this is not used for the approach, s.
    pub ball_max_age: f64,
    /// The long kick's run-up ([`super::run_up`]): once settled in the kick
    /// pose the robot walks straight on this long before the keyframe kick
    /// starts, s; 0 = no run-up (the kick starts from the stand).
    pub run_up_time: f64,
    /// The run-up's forward walk command, m/s.
    pub run_up_speed: f64,
    /// Whose swing start (after `run_up_time`) starts the kick.
    pub run_up_swing: RunUpSwing,
}

/// Which foot a straight kick takes when the ball allows either
/// ([`KickParameters::preferred_foot`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PreferredFoot {
    /// The ball's side (with the approach's hysteresis).
    Either,
    Left,
    Right,
}

impl PreferredFoot {
    /// The preferred side, if any.
    pub fn side(self) -> Option<Side> {
        match self {
            PreferredFoot::Either => None,
            PreferredFoot::Left => Some(Side::Left),
            PreferredFoot::Right => Some(Side::Right),
        }
    }
}

/// The foot whose swing start, after the run-up's time, starts the kick
/// ([`super::run_up`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunUpSwing {
    /// The support foot: the kicking foot is planted (a motion that begins
    /// with a step of the support foot, the step-in's).
    Support,
    /// The kicking foot: the walk has just planted the support foot (a
    /// motion that begins with the kicking leg's windup).
    Kicking,
}

/// Where a keyframe kick's settled ball must lie before it starts
/// (`KickParameters::place_x_error` and its neighbours): the place moved
/// `dx` farther, within `x_error` along and `y_error` sideways; after
/// `retries` settled poses off it, the hold box suffices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceWindow {
    pub dx: f64,
    pub x_error: f64,
    pub y_error: f64,
    pub retries: u32,
}

/// The eight motion parameters of thesis §2.3.1.1, in the order of a
/// definition file's `KickParameters` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionParameters(pub [f64; 8]);

/// Names of [`MotionParameters`]' values, in order.
pub const MOTION_PARAMETER_NAMES: [&str; 8] = [
    "shift_duration",
    "windup_duration",
    "strike_duration",
    "wind_back",
    "follow_through",
    "strike_height",
    "com_shift",
    "torso_lean_deg",
];

impl KickParameters {
    /// How long the walk stands in the kick pose before a pass, s:
    /// `pass_settle_time`, or `settle_time` when that is empty.
    pub fn pass_settle(&self) -> f64 {
        self.pass_settle_time
            .first()
            .copied()
            .unwrap_or(self.settle_time)
    }

    /// The long kick's place window (and the IK kick's).
    pub fn place_window(&self) -> PlaceWindow {
        PlaceWindow {
            dx: self.place_dx,
            x_error: self.place_x_error,
            y_error: self.place_y_error,
            retries: self.place_retries,
        }
    }

    /// The keyframe passes' place window: `pass_place_window`, or the long
    /// kick's when that is empty.
    pub fn pass_place(&self) -> PlaceWindow {
        match self.pass_place_window[..] {
            // validate() keeps retries a whole number in [0, 20]
            [dx, x_error, y_error, retries] => PlaceWindow {
                dx,
                x_error,
                y_error,
                retries: retries as u32,
            },
            _ => self.place_window(),
        }
    }

    /// The long kick's step fit, when the type has one.
    pub fn step_fit(&self) -> Option<super::step_fit::StepFit> {
        match self.long_step_fit[..] {
            [along, gain, max] => Some(super::step_fit::StepFit { along, gain, max }),
            _ => None,
        }
    }

    /// The eight motion parameters as a definition file lists them.
    pub fn motion(&self) -> MotionParameters {
        MotionParameters([
            self.shift_duration,
            self.windup_duration,
            self.strike_duration,
            self.wind_back,
            self.follow_through,
            self.strike_height,
            self.com_shift,
            self.torso_lean_deg,
        ])
    }

    /// These parameters with the eight motion values replaced (an
    /// optimizer's sample); checked like a file.
    pub fn with_motion(&self, m: MotionParameters) -> Result<KickParameters, String> {
        let [a, b, c, d, e, f, g, h] = m.0;
        let p = KickParameters {
            shift_duration: a,
            windup_duration: b,
            strike_duration: c,
            wind_back: d,
            follow_through: e,
            strike_height: f,
            com_shift: g,
            torso_lean_deg: h,
            ..self.clone()
        };
        p.validate()?;
        Ok(p)
    }

    /// The pass power for a wanted ball travel: piecewise linear through
    /// `pass_table`, held at its ends, never above 1.
    pub fn pass_power(&self, distance: f64) -> f64 {
        let t = &self.pass_table;
        let Some(first) = t.first() else {
            return self.long_power;
        };
        if distance <= first[0] {
            return first[1].min(1.0);
        }
        for w in t.windows(2) {
            let ([d0, p0], [d1, p1]) = (w[0], w[1]);
            if distance <= d1 {
                let f = (distance - d0) / (d1 - d0);
                return (p0 + f * (p1 - p0)).min(1.0);
            }
        }
        t.last().map_or(self.long_power, |l| l[1]).min(1.0)
    }

    /// The farthest pass the IK kick's table serves, m.
    pub fn ik_pass_reach(&self) -> f64 {
        self.pass_table.last().map_or(0.0, |l| l[0])
    }

    /// The keyframe kick's strike stretch for a pass of `distance` m, or
    /// `None` when the IK kick serves passes (no keyframe table): the
    /// stretch of the table's point nearest in distance. Nearest, not
    /// interpolated: live, the travel is not smooth in the stretch (type 0:
    /// 5 -> 3.35 m, 6.4 -> 0.93 m, 7 -> 2.84 m; docs/BENCHMARKS.md), so
    /// only measured stretches are played.
    pub fn keyframe_pass_stretch(&self, distance: f64) -> Option<f64> {
        self.keyframe_pass_table
            .iter()
            .min_by(|a, b| (a[0] - distance).abs().total_cmp(&(b[0] - distance).abs()))
            .map(|p| p[1])
    }

    /// Checks what the motion relies on.
    pub fn validate(&self) -> Result<(), String> {
        let durations = [
            ("shift_duration", self.shift_duration),
            ("windup_duration", self.windup_duration),
            ("strike_duration", self.strike_duration),
            ("lift_duration", self.lift_duration),
            ("retract_duration", self.retract_duration),
            ("put_down_duration", self.put_down_duration),
            ("shift_back_duration", self.shift_back_duration),
        ];
        for (name, v) in durations {
            if !(v.is_finite() && (0.02..=3.0).contains(&v)) {
                return Err(format!("{name} = {v}: must be in [0.02, 3] s"));
            }
        }
        let lengths = [
            ("wind_back", self.wind_back),
            ("follow_through", self.follow_through),
            ("strike_height", self.strike_height),
            ("lift_height", self.lift_height),
            ("torso_dip", self.torso_dip),
        ];
        for (name, v) in lengths {
            if !(v.is_finite() && (0.0..=0.3).contains(&v)) {
                return Err(format!("{name} = {v}: must be in [0, 0.3] m"));
            }
        }
        if !(0.0..=1.3).contains(&self.com_shift) {
            return Err(format!(
                "com_shift = {}: must be in [0, 1.3]",
                self.com_shift
            ));
        }
        if !(0.0..=90.0).contains(&self.max_kick_angle_deg) {
            return Err("max_kick_angle_deg: must be in [0, 90]".to_owned());
        }
        if !(self.long_power > 0.0 && self.long_power <= 1.5) {
            return Err("long_power: must be in (0, 1.5]".to_owned());
        }
        if self.dist_to_ball_min_x > self.dist_to_ball_max_x
            || self.dist_to_ball_min_y > self.dist_to_ball_max_y
        {
            return Err("dist_to_ball_min_*: must not exceed dist_to_ball_max_*".to_owned());
        }
        if self
            .pass_table
            .windows(2)
            .any(|w| !(w[0][0] < w[1][0] && w[0][1] <= w[1][1]))
        {
            return Err(
                "pass_table: distances must rise strictly and powers must not fall".to_owned(),
            );
        }
        if self
            .pass_table
            .iter()
            .any(|[d, p]| !(d.is_finite() && p.is_finite() && *p > 0.0))
        {
            return Err("pass_table: finite distances and positive powers".to_owned());
        }
        if self
            .keyframe_pass_table
            .windows(2)
            .any(|w| !(w[0][0] < w[1][0] && w[0][1] >= w[1][1]))
        {
            return Err(
                "keyframe_pass_table: distances must rise strictly and stretches \
                 must not rise"
                    .to_owned(),
            );
        }
        if self
            .keyframe_pass_table
            .iter()
            .any(|[d, s]| !(d.is_finite() && s.is_finite() && (1.0..=40.0).contains(s)))
        {
            return Err("keyframe_pass_table: finite distances, stretches in [1, 40]".to_owned());
        }
        let place_ok = match self.keyframe_pass_place[..] {
            [] => true,
            [d, y, a] => {
                d.is_finite() && (0.0..=0.5).contains(&d) && y.is_finite() && a.is_finite()
            }
            _ => false,
        };
        if !place_ok {
            return Err(
                "keyframe_pass_place: [] or [distance to ball in [0, 0.5] m, lateral place m, \
                 kick angle deg], finite"
                    .to_owned(),
            );
        }
        if !(self.pass_settle_time.is_empty()
            || matches!(self.pass_settle_time[..], [t] if t.is_finite() && (0.0..=3.0).contains(&t)))
        {
            return Err("pass_settle_time: [] or [s], s in [0, 3]".to_owned());
        }
        let window_ok = match self.pass_place_window[..] {
            [] => true,
            [dx, x, y, r] => {
                dx.is_finite()
                    && (-0.1..=0.1).contains(&dx)
                    && (0.0..=0.1).contains(&x)
                    && (0.0..=0.1).contains(&y)
                    && (0.0..=20.0).contains(&r)
                    && r.fract() == 0.0
            }
            _ => false,
        };
        if !window_ok {
            return Err(
                "pass_place_window: [] or [place_dx in [-0.1, 0.1] m, place_x_error and \
                 place_y_error in [0, 0.1] m, place_retries a whole number in [0, 20]]"
                    .to_owned(),
            );
        }
        let fit_ok = match self.long_step_fit[..] {
            [] => true,
            [along, gain, max] => {
                along.is_finite()
                    && (-0.05..=0.05).contains(&along)
                    && (-2.0..=2.0).contains(&gain)
                    && (0.0..=0.03).contains(&max)
            }
            _ => false,
        };
        if !fit_ok {
            return Err(
                "long_step_fit: [] or [along_m in [-0.05, 0.05], gain in [-2, 2], max_m in [0, 0.03]]"
                    .to_owned(),
            );
        }
        let rest = [
            self.long_dist_to_ball,
            self.long_rel_desired_pos_y,
            self.long_kick_angle_deg,
            self.torso_lean_deg,
            self.torso_forward,
            self.feed_forward,
            self.gyro_ankle_pitch_gain,
            self.gyro_hip_roll_gain,
            self.head_pitch_deg,
            self.dist_to_ball,
            self.rel_desired_pos_y,
            self.kick_ang_error_deg,
            self.kick_ang_region_error_deg,
            self.long_distance,
            self.long_spread,
            self.pass_spread,
            self.approach_speed,
            self.approach_turn_deg,
            self.approach_gain,
            self.orbit_above_deg,
            self.place_dx,
            self.place_dy,
        ];
        if !(self.orbit_radius.is_finite() && (0.1..=1.0).contains(&self.orbit_radius)) {
            return Err("orbit_radius: must be in [0.1, 1] m".to_owned());
        }
        if !(self.orbit_behind.is_finite() && (-0.5..=0.5).contains(&self.orbit_behind)) {
            return Err("orbit_behind: must be in [-0.5, 0.5] m".to_owned());
        }
        if !(self.place_slope.is_finite() && (0.05..=10.0).contains(&self.place_slope)) {
            return Err("place_slope: must be in [0.05, 10] (m sideways per m behind)".to_owned());
        }
        for (name, v, hi) in [
            ("side_hysteresis", self.side_hysteresis, 0.2),
            ("preferred_foot_band", self.preferred_foot_band, 0.2),
            ("place_x_error", self.place_x_error, 0.1),
            ("approach_forward_bias", self.approach_forward_bias, 0.2),
            ("place_y_error", self.place_y_error, 0.1),
            ("place_turn_back", self.place_turn_back, 1.0),
            ("place_max_back", self.place_max_back, 1.0),
            ("long_max_y_error", self.long_max_y_error, 0.1),
            (
                "long_kick_ang_error_deg",
                self.long_kick_ang_error_deg,
                20.0,
            ),
            ("hold_margin", self.hold_margin, 0.1),
            ("hold_angle_deg", self.hold_angle_deg, 20.0),
            ("settle_time", self.settle_time, 3.0),
            ("restart_settle_time", self.restart_settle_time, 3.0),
            ("rearm_after", self.rearm_after, 30.0),
            ("ball_max_age", self.ball_max_age, 5.0),
            ("run_up_time", self.run_up_time, 3.0),
            ("run_up_speed", self.run_up_speed, 1.0),
        ] {
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return Err(format!("{name}: must be in [0, {hi}]"));
            }
        }
        if rest.iter().any(|v| !v.is_finite()) {
            return Err("every parameter must be a finite number".to_owned());
        }
        Ok(())
    }
}

/// The kick parameters of all five types.
#[derive(Debug, Clone, PartialEq)]
pub struct KickParameterSet {
    per_type: Vec<KickParameters>,
}

/// The built-in copy of `params/kick.toml`.
pub const DEFAULT_KICK_TOML: &str = include_str!("../../../params/kick.toml");

impl KickParameterSet {
    pub fn load(path: &Path) -> Result<KickParameterSet, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_owned(),
            source,
        })?;
        KickParameterSet::parse(path, &text)
    }

    /// Parses the file's text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<KickParameterSet, ConfigError> {
        let per_type = parse_per_type(path, text, KickParameters::validate)?;
        Ok(KickParameterSet {
            per_type: per_type.into(),
        })
    }

    pub fn builtin() -> KickParameterSet {
        // covered by a test; an unreadable built-in copy is a build error
        KickParameterSet::parse(Path::new("params/kick.toml"), DEFAULT_KICK_TOML)
            .unwrap_or_else(|e| panic!("built-in params/kick.toml: {e}"))
    }

    pub fn for_type(&self, robot_type: RobotType) -> &KickParameters {
        &self.per_type[usize::from(robot_type.id())]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_file_loads_for_every_type() {
        let set = KickParameterSet::builtin();
        for t in RobotType::ALL {
            set.for_type(t).validate().unwrap();
        }
    }

    /// The built-in file with `line` in its `[type.0]` block.
    fn with_type0(line: &str) -> String {
        crate::data_file::with_type_line(DEFAULT_KICK_TOML, 0, line)
    }

    /// The passes' place window is optional, read as four values and
    /// checked; without it a pass takes the long kick's window.
    #[test]
    fn pass_place_window_is_optional_and_checked() {
        let builtin = KickParameterSet::builtin();
        // type 2 has no pass window of its own (type 0 has one)
        let t2 = builtin.for_type(RobotType::ALL[2]);
        assert_eq!(t2.pass_place(), t2.place_window());
        let t0 = builtin.for_type(RobotType::ALL[0]);
        let text = with_type0("pass_place_window = [-0.02, 0.03, 0.02, 1.0]");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        let p = set.for_type(RobotType::ALL[0]);
        assert_eq!(
            p.pass_place(),
            PlaceWindow {
                dx: -0.02,
                x_error: 0.03,
                y_error: 0.02,
                retries: 1
            }
        );
        assert_eq!(p.place_window(), t0.place_window());
        for bad in [
            "pass_place_window = [0.0, 0.03, 0.02]",
            "pass_place_window = [0.0, 0.03, 0.02, 1.5]",
            "pass_place_window = [0.0, -0.03, 0.02, 1.0]",
            "pass_place_window = [0.5, 0.03, 0.02, 1.0]",
            "pass_place_window = [0.0, 0.03, 0.02, 21.0]",
        ] {
            assert_rejected(bad, "pass_place_window");
        }
    }

    /// `line` in the `[type.0]` block stops the load with an error that
    /// names `field`.
    fn assert_rejected(line: &str, field: &str) {
        let e = KickParameterSet::parse(Path::new("k.toml"), &with_type0(line)).unwrap_err();
        assert!(e.to_string().contains(field), "{line}: {e}");
    }

    /// The preferred foot reads as a name, its band is checked, and the
    /// built-in file gives it to type 4 only (its right-foot long kick
    /// mis-hits).
    #[test]
    fn preferred_foot_is_a_name_and_its_band_is_checked() {
        let text = with_type0("preferred_foot = \"right\"");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        let p = set.for_type(RobotType::ALL[0]);
        assert_eq!(p.preferred_foot.side(), Some(Side::Right));
        // serde names the bad value, the file's line names the field
        assert_rejected("preferred_foot = \"both\"", "unknown variant `both`");
        assert_rejected("preferred_foot = 1", "k.toml:");
        assert_rejected("preferred_foot_band = 0.3", "preferred_foot_band");
        assert_rejected("preferred_foot_band = -0.01", "preferred_foot_band");
        let builtin = KickParameterSet::builtin();
        let preferred: Vec<_> = RobotType::ALL
            .iter()
            .map(|t| builtin.for_type(*t).preferred_foot.side())
            .collect();
        assert_eq!(preferred, [None, None, None, None, Some(Side::Left)]);
    }

    /// The stand after a kick started over is checked.
    #[test]
    fn restart_settle_time_is_checked() {
        assert_rejected("restart_settle_time = 3.5", "restart_settle_time");
        assert_rejected("restart_settle_time = -0.1", "restart_settle_time");
        let set = KickParameterSet::parse(
            Path::new("k.toml"),
            &with_type0("restart_settle_time = 0.5"),
        );
        assert_eq!(
            set.unwrap().for_type(RobotType::ALL[0]).restart_settle_time,
            0.5
        );
    }

    /// The long kick's step fit is optional, read as a triple and checked.
    #[test]
    fn long_step_fit_is_optional_and_checked() {
        let builtin = KickParameterSet::builtin();
        assert_eq!(builtin.for_type(RobotType::ALL[0]).step_fit(), None);
        let text = with_type0("long_step_fit = [-0.005, 1.0, 0.01]");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        assert_eq!(
            set.for_type(RobotType::ALL[0]).step_fit(),
            Some(super::super::step_fit::StepFit {
                along: -0.005,
                gain: 1.0,
                max: 0.01
            })
        );
        for bad in [
            "long_step_fit = [0.0, 1.0]",
            "long_step_fit = [0.1, 1.0, 0.01]",
            "long_step_fit = [0.0, -2.5, 0.01]",
            "long_step_fit = [0.0, 1.0, 0.05]",
        ] {
            assert_rejected(bad, "long_step_fit");
        }
    }

    /// A type's keyframe pass place is optional, read as a triple and
    /// checked; the other types keep their own (the built-in file's: a
    /// type with its own long-kick file sets one, the default has none).
    #[test]
    fn keyframe_pass_place_is_optional_and_checked() {
        let text = with_type0("keyframe_pass_place = [0.11, -0.02, 8.0]");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        let builtin = KickParameterSet::parse(Path::new("k.toml"), DEFAULT_KICK_TOML).unwrap();
        assert_eq!(
            set.for_type(RobotType::ALL[0]).keyframe_pass_place,
            [0.11, -0.02, 8.0]
        );
        for t in &RobotType::ALL[1..] {
            assert_eq!(
                set.for_type(*t).keyframe_pass_place,
                builtin.for_type(*t).keyframe_pass_place
            );
        }
        // the built-in file's [default] block alone
        let none = DEFAULT_KICK_TOML
            .split("\n[type.")
            .next()
            .unwrap_or_default();
        let default_only = KickParameterSet::parse(Path::new("k.toml"), none).unwrap();
        assert!(default_only
            .for_type(RobotType::ALL[1])
            .keyframe_pass_place
            .is_empty());
        for bad in ["[0.9, 0.0, 8.0]", "[0.1, nan, 8.0]", "[0.1, 0.0]"] {
            let text = with_type0(&format!("keyframe_pass_place = {bad}"));
            let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
            assert!(e.to_string().contains("keyframe_pass_place"), "{bad}: {e}");
        }
    }

    #[test]
    fn overrides_unknown_fields_and_bad_values() {
        let text = with_type0("wind_back = 0.123");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        assert_eq!(set.for_type(RobotType::ALL[0]).wind_back, 0.123);
        assert_ne!(set.for_type(RobotType::ALL[1]).wind_back, 0.123);
        let text = with_type0("wobble = 1.0");
        let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("unknown field `wobble`"), "{e}");
        let text = format!("{DEFAULT_KICK_TOML}\n[type.9]\nwind_back = 0.1\n");
        assert!(KickParameterSet::parse(Path::new("k.toml"), &text).is_err());
        let text = with_type0("strike_duration = 0.0");
        let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("strike_duration"), "{e}");
        let text = DEFAULT_KICK_TOML.replace("wind_back = ", "wind_backs = ");
        let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
        assert!(e.to_string().starts_with("k.toml:"), "{e}");
        // the behaviour's timings are data too, and checked
        let p = KickParameterSet::builtin();
        assert_eq!(p.for_type(RobotType::ALL[0]).settle_time, 1.4);
        // type 4's step-in stands 1.4 s (session 9), its passes the default 0.4 s
        assert_eq!(p.for_type(RobotType::ALL[4]).settle_time, 1.4);
        // a type's passes may stand shorter than its long kick
        assert_eq!(p.for_type(RobotType::ALL[4]).pass_settle(), 0.4);
        let text = with_type0("pass_settle_time = [0.8]");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        assert_eq!(set.for_type(RobotType::ALL[0]).pass_settle(), 0.8);
        assert_eq!(set.for_type(RobotType::ALL[0]).settle_time, 1.4);
        for bad in [
            "pass_settle_time = [4.0]",
            "pass_settle_time = [0.5, 0.6]",
            "settle_time = -0.1",
            "rearm_after = 1e9",
            "ball_max_age = nan",
            "run_up_time = -0.5",
            "run_up_speed = 2.0",
        ] {
            let text = with_type0(bad);
            let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
            let field = bad.split(' ').next().unwrap_or("");
            assert!(e.to_string().contains(field), "{bad}: {e}");
        }
        // the run-up's trigger foot is one of two words, its line named
        let text = with_type0("run_up_swing = \"left\"");
        let e = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap_err();
        assert!(e.to_string().starts_with("k.toml:"), "{e}");
        assert!(e.to_string().contains("unknown variant `left`"), "{e}");
        let text = with_type0("run_up_swing = \"kicking\"");
        let set = KickParameterSet::parse(Path::new("k.toml"), &text).unwrap();
        assert_eq!(
            set.for_type(RobotType::ALL[0]).run_up_swing,
            RunUpSwing::Kicking
        );
        assert_eq!(
            set.for_type(RobotType::ALL[1]).run_up_swing,
            RunUpSwing::Support
        );
    }

    #[test]
    fn motion_round_trips_and_is_checked() {
        let p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        let m = p.motion();
        assert_eq!(p.with_motion(m).unwrap(), p);
        let mut bad = m;
        bad.0[2] = -1.0;
        assert!(p.with_motion(bad).is_err());
    }

    #[test]
    fn pass_power_interpolates_and_clamps() {
        let mut p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        p.pass_table = vec![[2.0, 0.2], [6.0, 0.6], [12.0, 1.0]];
        assert!((p.pass_power(4.0) - 0.4).abs() < 1e-12);
        assert!((p.pass_power(1.0) - 0.2).abs() < 1e-12);
        assert!((p.pass_power(20.0) - 1.0).abs() < 1e-12);
        assert!(p.pass_power(5.0) < p.pass_power(7.0));
    }

    #[test]
    fn keyframe_passes_play_the_nearest_measured_stretch() {
        let mut p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        p.pass_table = vec![[0.5, 0.4], [2.0, 1.0]];
        p.keyframe_pass_table = vec![[3.0, 2.0], [9.0, 1.0]];
        assert_eq!(p.keyframe_pass_stretch(1.5), Some(2.0));
        assert_eq!(p.keyframe_pass_stretch(5.9), Some(2.0));
        assert_eq!(p.keyframe_pass_stretch(6.1), Some(1.0));
        assert_eq!(p.keyframe_pass_stretch(30.0), Some(1.0));
        p.validate().unwrap();
        p.keyframe_pass_table = vec![[3.0, 1.0], [9.0, 2.0]];
        assert!(p.validate().is_err(), "a stretch rising with distance");
        p.keyframe_pass_table = vec![[3.0, 0.5]];
        assert!(p.validate().is_err(), "a stretch under 1");
        p.keyframe_pass_table.clear();
        assert_eq!(p.keyframe_pass_stretch(6.0), None);
    }
}
