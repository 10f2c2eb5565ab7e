//! Walk to a pose: from the torso's pose and a target pose (team frame), the
//! [`WalkCommand`] for this cycle. Far from the target the robot faces
//! its path and walks forward (turning on the spot first when it faces
//! away), near it walks omnidirectionally while turning to the target
//! heading, slowing in proportion to the distance left, and it stops inside
//! the tolerances (with a wider band to start again, so it does not dither
//! on the spot). Players (and, when asked, the ball) near the straight line
//! bend the path around them.
//!
//! Why this shape: the walk is fastest and steadiest forward
//! (`params/walk.toml`: 0.5 m/s forward against 0.3 sideways and 0.3
//! backward), so long ways go forward; the last metre needs the heading the
//! setplay or kick approach asked for, which only omnidirectional steps give
//! without circling. It is the usual "go to pose" of RoboCup walks (e.g.
//! B-Human's path-to-target with a far and a near regime).
//!
//! Pure: no state but the arrived flag, no allocation. Tunables in
//! `params/walk_to.toml`.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::path::Path;

use nalgebra::{Point2, Vector2};
use serde::Deserialize;

use super::footsteps::WalkCommand;
use crate::data_file::{load_checked, parse_checked, ConfigError, Validate};
pub use crate::world::angle::wrap_angle;

/// A pose on the field: position (m) and heading (rad, 0 = towards the
/// opponent goal, counter-clockwise positive), team frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose2 {
    pub x: f64,
    pub y: f64,
    pub heading: f64,
}

impl Pose2 {
    pub fn new(x: f64, y: f64, heading: f64) -> Pose2 {
        Pose2 { x, y, heading }
    }

    pub fn position(&self) -> Point2<f64> {
        Point2::new(self.x, self.y)
    }

    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }
}

/// Something to walk around: its centre, how far the path keeps from it,
/// and how near the target may be to it before it is no longer avoided (a
/// marker's target is next to its opponent on purpose; the ball's approach
/// pose must still be walked to around the ball: 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    pub pos: Point2<f64>,
    pub clearance: f64,
    pub ignore_within: f64,
}

/// The controller's tunables (`params/walk_to.toml`); degrees in the file.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkToParams {
    /// Beyond this the robot faces its path and walks forward, m.
    pub far_distance: f64,
    /// Within this it walks omnidirectionally facing the target heading, m.
    pub near_distance: f64,
    pub position_tolerance: f64,
    pub heading_tolerance_deg: f64,
    /// Once arrived, it walks again only beyond these.
    pub leave_position_tolerance: f64,
    pub leave_heading_tolerance_deg: f64,
    /// Speed = gain x distance left (1/s), capped by the maxima.
    pub position_gain: f64,
    /// Turn rate = gain x heading error (1/s).
    pub turn_gain: f64,
    pub max_forward: f64,
    pub max_backward: f64,
    pub max_sideways: f64,
    pub max_turn_deg: f64,
    /// Far away, facing more than this off the path turns on the spot.
    pub turn_in_place_deg: f64,
    /// Path clearance around players, m (centre to path).
    pub player_clearance: f64,
    /// Path clearance around the ball, m.
    pub ball_clearance: f64,
    /// Players this near the target are not walked around, m.
    pub ignore_near_target: f64,
    /// Floors while not arrived, m/s and deg/s.
    pub min_speed: f64,
    pub min_turn_deg: f64,
    /// How far the torso moves forward (along its heading) between walking
    /// and standing still, m: the walk's CoM runs behind the sole centres
    /// by the ZMP offset (`params/walk.toml` `zmp_offset_x`, -0.043 m) and
    /// the stop shifts it to the middle of the feet. While walking the
    /// controller aims this far behind the target (along the target's
    /// heading), so the stop ends on it. Absent: 0.
    #[serde(default)]
    pub stop_shift: f64,
}

/// The built-in copy of `params/walk_to.toml`.
pub const DEFAULT_WALK_TO_TOML: &str = include_str!("../../../params/walk_to.toml");

impl WalkToParams {
    pub fn load(path: &Path) -> Result<WalkToParams, ConfigError> {
        load_checked(path)
    }

    /// Parses and checks the file's text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<WalkToParams, ConfigError> {
        parse_checked(path, text)
    }

    /// The crate's copy of `params/walk_to.toml` (a test keeps it valid).
    pub fn builtin() -> WalkToParams {
        WalkToParams::parse(Path::new("params/walk_to.toml"), DEFAULT_WALK_TO_TOML)
            .unwrap_or_else(|e| panic!("built-in params/walk_to.toml: {e}"))
    }
}

impl Validate for WalkToParams {
    fn validate(&self) -> Result<(), String> {
        let fields = [
            ("far_distance", self.far_distance),
            ("near_distance", self.near_distance),
            ("position_tolerance", self.position_tolerance),
            ("heading_tolerance_deg", self.heading_tolerance_deg),
            ("leave_position_tolerance", self.leave_position_tolerance),
            (
                "leave_heading_tolerance_deg",
                self.leave_heading_tolerance_deg,
            ),
            ("position_gain", self.position_gain),
            ("turn_gain", self.turn_gain),
            ("max_forward", self.max_forward),
            ("max_backward", self.max_backward),
            ("max_sideways", self.max_sideways),
            ("max_turn_deg", self.max_turn_deg),
            ("turn_in_place_deg", self.turn_in_place_deg),
        ];
        for (name, v) in fields {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be positive"));
            }
        }
        for (name, v) in [
            ("player_clearance", self.player_clearance),
            ("ball_clearance", self.ball_clearance),
            ("ignore_near_target", self.ignore_near_target),
            ("min_speed", self.min_speed),
            ("min_turn_deg", self.min_turn_deg),
            ("stop_shift", self.stop_shift.abs()),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: must be zero or positive"));
            }
        }
        if self.near_distance >= self.far_distance {
            return Err("near_distance must be below far_distance".to_owned());
        }
        if self.leave_position_tolerance < self.position_tolerance
            || self.leave_heading_tolerance_deg < self.heading_tolerance_deg
        {
            return Err("the leave tolerances must not be below the arrive ones".to_owned());
        }
        if self.min_speed > self.max_forward.min(self.max_sideways)
            || self.min_turn_deg > self.max_turn_deg
        {
            return Err("the minimum speeds must not exceed the maxima".to_owned());
        }
        Ok(())
    }
}

/// The walk-to controller: parameters and whether it has arrived.
#[derive(Debug, Clone)]
pub struct WalkTo {
    params: WalkToParams,
    arrived: bool,
    /// The side (+1 left, -1 right) the last obstacle was passed on, kept
    /// while the obstacle sits on the line (no left-right dithering).
    side: f64,
}

impl WalkTo {
    pub fn new(params: WalkToParams) -> WalkTo {
        WalkTo {
            params,
            arrived: false,
            side: 1.0,
        }
    }

    pub fn params(&self) -> &WalkToParams {
        &self.params
    }

    /// Whether the last command was "arrived, stand".
    pub fn arrived(&self) -> bool {
        self.arrived
    }

    /// This cycle's command from `current` to `target` (both team frame),
    /// walking around `obstacles`. A zero command means "arrived".
    pub fn command(
        &mut self,
        current: Pose2,
        target: Pose2,
        obstacles: &[Obstacle],
    ) -> WalkCommand {
        let p = &self.params;
        if !current.is_finite() || !target.is_finite() {
            return WalkCommand::default();
        }
        let final_error = wrap_angle(target.heading - current.heading);
        // walking, aim where the torso must be for the stop to end on the
        // target
        let (hs, hc) = target.heading.sin_cos();
        let aim = Pose2::new(
            target.x - p.stop_shift * hc,
            target.y - p.stop_shift * hs,
            target.heading,
        );
        if self.arrived {
            // stopping the torso is still near the aim, stopped on the target
            let dist = (target.position() - current.position())
                .norm()
                .min((aim.position() - current.position()).norm());
            if dist <= p.leave_position_tolerance
                && final_error.abs() <= p.leave_heading_tolerance_deg.to_radians()
            {
                return WalkCommand::default();
            }
            self.arrived = false;
        }
        let target = aim;
        let d = target.position() - current.position();
        let dist = d.norm();
        let in_place = dist <= p.position_tolerance;
        if in_place && final_error.abs() <= p.heading_tolerance_deg.to_radians() {
            self.arrived = true;
            return WalkCommand::default();
        }
        let dir = if in_place {
            Vector2::zeros()
        } else {
            path_direction(
                current.position(),
                target.position(),
                obstacles,
                &mut self.side,
            )
        };
        // The wanted heading: the path's far away, the target's near it.
        let path_heading = dir.y.atan2(dir.x);
        let w = if in_place {
            0.0
        } else {
            ((dist - p.near_distance) / (p.far_distance - p.near_distance)).clamp(0.0, 1.0)
        };
        let wanted = target.heading + w * wrap_angle(path_heading - target.heading);
        let error = wrap_angle(wanted - current.heading);
        let max_turn = p.max_turn_deg.to_radians();
        let min_turn = p.min_turn_deg.to_radians();
        let mut turn = (p.turn_gain * error).clamp(-max_turn, max_turn);
        if turn.abs() < min_turn && error.abs() > p.heading_tolerance_deg.to_radians() / 2.0 {
            turn = min_turn.copysign(error);
        }
        // Speed along the path: slows on approach; far away and facing off
        // the path, translation gives way to turning.
        let mut speed = if in_place {
            0.0
        } else {
            (p.position_gain * dist).clamp(p.min_speed, p.max_forward)
        };
        let facing_off = wrap_angle(path_heading - current.heading).abs();
        let forward_share = (1.0 - facing_off / p.turn_in_place_deg.to_radians()).clamp(0.0, 1.0);
        speed *= 1.0 - w * (1.0 - forward_share);
        let v = dir * speed;
        let (s, c) = current.heading.sin_cos();
        let forward = v.x * c + v.y * s;
        let left = -v.x * s + v.y * c;
        let (forward, left) = limit_translation(forward, left, p);
        WalkCommand {
            forward,
            left,
            turn,
        }
    }
}

/// The unit direction to walk in from `from` to `to`: straight, or along
/// the tangent of the clearance circle of the nearest obstacle whose
/// circle the straight line cuts before the target, on the side the line
/// passes it (away from it when already inside the circle). `side` keeps
/// the last side while the obstacle is nearly on the line.
fn path_direction(
    from: Point2<f64>,
    to: Point2<f64>,
    obstacles: &[Obstacle],
    side: &mut f64,
) -> Vector2<f64> {
    let d = to - from;
    let dist = d.norm();
    if dist < 1e-9 {
        return Vector2::zeros();
    }
    let u = d / dist;
    // (distance to it, obstacle, lateral offset of its centre from the line)
    let mut nearest: Option<(f64, &Obstacle, f64)> = None;
    for o in obstacles {
        if !(o.pos.x.is_finite() && o.pos.y.is_finite() && o.clearance > 0.0) {
            continue;
        }
        let r = o.pos - from;
        let along = r.dot(&u);
        if along <= 0.0 || along >= dist || (o.pos - to).norm() < o.ignore_within {
            continue;
        }
        // positive: the obstacle is left of the line
        let lateral = u.x * r.y - u.y * r.x;
        let rn = r.norm();
        if lateral.abs() >= o.clearance || nearest.is_some_and(|(n, _, _)| n <= rn) {
            continue;
        }
        nearest = Some((rn, o, lateral));
    }
    let Some((rn, o, lateral)) = nearest else {
        return u;
    };
    // a side is kept until the line clearly passes the other way (live,
    // the pose estimate's centimetres of noise flipped it near the ball)
    if lateral.abs() > 0.3 * o.clearance {
        // pass on the side away from the obstacle
        *side = if lateral > 0.0 { -1.0 } else { 1.0 };
    }
    let r = o.pos - from;
    let c = o.clearance;
    let offset = if rn > c {
        (c / rn).asin()
    } else {
        FRAC_PI_2 + (c - rn) / c * FRAC_PI_4
    };
    let a = r.y.atan2(r.x) + *side * offset;
    Vector2::new(a.cos(), a.sin())
}

/// Forward and sideways speeds within the controller's elliptic limit.
fn limit_translation(forward: f64, left: f64, p: &WalkToParams) -> (f64, f64) {
    let max_x = if forward >= 0.0 {
        p.max_forward
    } else {
        p.max_backward
    };
    let n = (forward / max_x).hypot(left / p.max_sideways);
    if n > 1.0 {
        (forward / n, left / n)
    } else {
        (forward, left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const DT: f64 = 0.02;

    /// A kinematic robot: the commanded robot-frame velocities, reached
    /// with bounded accelerations (the walk changes its steps gradually),
    /// integrated in the team frame; a stop moves it `shift` forward over
    /// 20 cycles (the live walk's CoM centring between the feet).
    struct Robot {
        pose: Pose2,
        vel: (f64, f64, f64),
        shift: f64,
        shifting: usize,
    }

    impl Robot {
        fn new(pose: Pose2, shift: f64) -> Robot {
            Robot {
                pose,
                vel: (0.0, 0.0, 0.0),
                shift,
                shifting: 0,
            }
        }

        fn moving(&self) -> bool {
            self.vel.0.abs() + self.vel.1.abs() + self.vel.2.abs() > 0.0 || self.shifting > 0
        }

        fn step(&mut self, c: WalkCommand) {
            if c.is_zero() && self.moving() && self.shifting == 0 {
                self.shifting = 20;
            } else if !c.is_zero() {
                self.shifting = 0;
            }
            if self.shifting > 0 {
                let step = self.shift / 20.0;
                self.pose.x += step * self.pose.heading.cos();
                self.pose.y += step * self.pose.heading.sin();
                self.shifting -= 1;
            }
            let towards = |v: f64, want: f64, max: f64| v + (want - v).clamp(-max, max);
            self.vel = (
                towards(self.vel.0, c.forward, 1.0 * DT),
                towards(self.vel.1, c.left, 1.0 * DT),
                towards(self.vel.2, c.turn, 4.0 * DT),
            );
            let (s, co) = self.pose.heading.sin_cos();
            self.pose.x += (self.vel.0 * co - self.vel.1 * s) * DT;
            self.pose.y += (self.vel.0 * s + self.vel.1 * co) * DT;
            self.pose.heading = wrap_angle(self.pose.heading + self.vel.2 * DT);
        }
    }

    /// Runs until arrived (and stopped) or `seconds`; returns the time taken
    /// and the least distance to each obstacle on the way.
    fn run(
        start: Pose2,
        target: Pose2,
        obstacles: &[Obstacle],
        seconds: f64,
    ) -> (Option<f64>, Robot, f64) {
        let p = WalkToParams::builtin();
        let mut c = WalkTo::new(p);
        let mut r = Robot::new(start, p.stop_shift);
        let mut closest = f64::INFINITY;
        let mut t = 0.0;
        while t < seconds {
            let cmd = c.command(r.pose, target, obstacles);
            if cmd.is_zero() && c.arrived() && !r.moving() {
                return (Some(t), r, closest);
            }
            r.step(cmd);
            for o in obstacles {
                closest = closest.min((r.pose.position() - o.pos).norm());
            }
            t += DT;
        }
        (None, r, closest)
    }

    /// A small deterministic generator (no dependency): uniform in [0, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The built-in parameters without the stop shift (tests of the bands).
    fn unshifted() -> WalkToParams {
        WalkToParams {
            stop_shift: 0.0,
            ..WalkToParams::builtin()
        }
    }

    #[test]
    fn builtin_file_is_valid_and_unknown_fields_are_refused() {
        let p = WalkToParams::builtin();
        assert!(p.position_tolerance < 0.05);
        let text = format!("{DEFAULT_WALK_TO_TOML}\nbogus = 1\n");
        let e = WalkToParams::parse(Path::new("w.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("unknown field"), "{e}");
        let text = DEFAULT_WALK_TO_TOML.replace("near_distance = 0.4", "near_distance = 2.0");
        let e = WalkToParams::parse(Path::new("w.toml"), &text).unwrap_err();
        assert!(e.to_string().contains("near_distance"), "{e}");
    }

    #[test]
    fn reaches_targets_3_m_away_at_random_headings() {
        let mut rng = Lcg(7);
        for case in 0..60 {
            let start = Pose2::new(
                -5.0 + rng.next(),
                rng.next() - 0.5,
                (rng.next() * 2.0 - 1.0) * PI,
            );
            let bearing = (rng.next() * 2.0 - 1.0) * PI;
            let target = Pose2::new(
                start.x + 3.0 * bearing.cos(),
                start.y + 3.0 * bearing.sin(),
                (rng.next() * 2.0 - 1.0) * PI,
            );
            let (t, r, _) = run(start, target, &[], 40.0);
            let pos_err = (r.pose.position() - target.position()).norm();
            let head_err = wrap_angle(r.pose.heading - target.heading).abs();
            assert!(
                t.is_some() && pos_err < 0.05 && head_err < 5f64.to_radians(),
                "case {case}: {start:?} -> {target:?}: at {:?} after {t:?} s ({pos_err:.3} m, {:.1} deg)",
                r.pose,
                head_err.to_degrees()
            );
            // 3 m at up to 0.3 m/s plus turning: well within 25 s
            assert!(t.is_some_and(|t| t < 25.0), "case {case}: {t:?} s");
        }
    }

    #[test]
    fn far_targets_are_walked_to_forward() {
        let mut c = WalkTo::new(unshifted());
        // facing the target, 3 m away: forward at full speed, no sideways
        let cmd = c.command(Pose2::new(0.0, 0.0, 0.0), Pose2::new(3.0, 0.0, 1.0), &[]);
        assert!(
            (cmd.forward - 0.3).abs() < 1e-9 && cmd.left.abs() < 1e-9,
            "{cmd:?}"
        );
        // facing away: turn on the spot first
        let cmd = c.command(Pose2::new(0.0, 0.0, PI), Pose2::new(3.0, 0.0, 0.0), &[]);
        assert!(cmd.forward.abs() < 1e-9 && cmd.left.abs() < 1e-9, "{cmd:?}");
        assert!(cmd.turn.abs() > 0.5, "{cmd:?}");
        // near: sideways is fine, and it slows down
        let cmd = c.command(Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, 0.1, 0.0), &[]);
        assert!(
            cmd.left > 0.0 && cmd.left < 0.15 && cmd.forward.abs() < 1e-9,
            "{cmd:?}"
        );
    }

    #[test]
    fn stops_inside_the_tolerances_and_does_not_dither() {
        let mut c = WalkTo::new(unshifted());
        let target = Pose2::new(1.0, 1.0, 0.5);
        let near = Pose2::new(1.02, 1.0, 0.5 + 2f64.to_radians());
        assert!(c.command(near, target, &[]).is_zero());
        assert!(c.arrived());
        // pushed 5 cm: still within the leave band
        assert!(c.command(Pose2::new(1.05, 1.0, 0.5), target, &[]).is_zero());
        // 12 cm: walks back
        let cmd = c.command(Pose2::new(1.12, 1.0, 0.5), target, &[]);
        assert!(cmd.forward < 0.0 && !c.arrived(), "{cmd:?}");
        // right place, wrong heading: turns on the spot
        let mut c = WalkTo::new(unshifted());
        let cmd = c.command(Pose2::new(1.0, 1.0, 0.0), target, &[]);
        assert!(
            cmd.forward == 0.0 && cmd.left == 0.0 && cmd.turn > 0.0,
            "{cmd:?}"
        );
    }

    /// A robot whose stop moves it `shift` forward along its heading (as
    /// the live walk's does: the CoM centres between the feet) ends on the
    /// target only when the controller knows the shift.
    #[test]
    fn the_stop_shift_puts_the_stopped_robot_on_the_target() {
        let shift = 0.045;
        let final_error = |stop_shift: f64| {
            let p = WalkToParams {
                stop_shift,
                ..WalkToParams::builtin()
            };
            let mut c = WalkTo::new(p);
            let mut r = Robot::new(Pose2::new(0.0, 0.0, 0.0), shift);
            let target = Pose2::new(1.5, -1.0, 2.0);
            for _ in 0..(30.0 / DT) as usize {
                r.step(c.command(r.pose, target, &[]));
            }
            (r.pose.position() - target.position()).norm()
        };
        let with = final_error(shift);
        let without = final_error(0.0);
        let tolerance = WalkToParams::builtin().position_tolerance;
        assert!(
            with <= tolerance + 0.001 && without > tolerance + 0.01,
            "{with} m off with the shift, {without} m without"
        );
    }

    #[test]
    fn goes_around_an_obstacle_on_the_line() {
        let p = WalkToParams::builtin();
        let start = Pose2::new(-4.0, 0.0, 0.0);
        let target = Pose2::new(-1.0, 0.0, 0.0);
        for (ox, oy) in [(-2.5, 0.0), (-2.5, 0.1), (-2.0, -0.2), (-3.2, 0.05)] {
            let o = [Obstacle {
                pos: Point2::new(ox, oy),
                clearance: p.player_clearance,
                ignore_within: p.ignore_near_target,
            }];
            let (t, r, closest) = run(start, target, &o, 40.0);
            assert!(t.is_some(), "obstacle ({ox}, {oy}): stuck at {:?}", r.pose);
            assert!(
                closest > 0.4,
                "obstacle ({ox}, {oy}): passed {closest:.2} m from it"
            );
            assert!((r.pose.position() - target.position()).norm() < 0.05);
        }
        // without the obstacle the straight line passes through it
        let (_, _, closest) = run(
            start,
            target,
            &[Obstacle {
                pos: Point2::new(-2.5, 0.0),
                clearance: 0.0,
                ignore_within: 0.0,
            }],
            40.0,
        );
        assert!(closest < 0.05, "{closest}");
    }

    /// The kick approach: from in front of the ball to 0.22 m behind it,
    /// around the ball (as the passer at the kick-off must: its pass goes
    /// backwards), never nearer to it than the target is.
    #[test]
    fn walks_around_the_ball_to_a_pose_behind_it() {
        let p = WalkToParams::builtin();
        let ball = Point2::new(0.0, 0.0);
        let o = [Obstacle {
            pos: ball,
            clearance: p.ball_clearance,
            ignore_within: 0.0,
        }];
        let target = Pose2::new(0.19, 0.12, (-1.45f64).atan2(-2.3));
        for start in [
            Pose2::new(-0.3, 0.0, 0.0),
            Pose2::new(-0.3, 0.05, 0.2),
            Pose2::new(-0.25, -0.02, -0.1),
            Pose2::new(-1.0, 0.5, 1.0),
        ] {
            let (t, r, closest) = run(start, target, &o, 40.0);
            assert!(t.is_some(), "from {start:?}: stuck at {:?}", r.pose);
            // the target itself is 0.22 m from the ball: no nearer than that
            let at_target = (target.position() - ball).norm();
            assert!(
                closest > at_target - 0.02,
                "from {start:?}: passed {closest:.2} m from the ball"
            );
        }
        // the control: straight through, the ball would be hit
        let none = [Obstacle {
            clearance: 0.0,
            ..o[0]
        }];
        let (_, _, closest) = run(Pose2::new(-0.3, 0.0, 0.0), target, &none, 40.0);
        assert!(closest < 0.1, "{closest}");
    }

    #[test]
    fn obstacles_off_the_line_or_at_the_target_are_ignored() {
        let p = WalkToParams::builtin();
        let mut c = WalkTo::new(p);
        let from = Pose2::new(0.0, 0.0, 0.0);
        let to = Pose2::new(3.0, 0.0, 0.0);
        let straight = c.command(from, to, &[]);
        let beside = [Obstacle {
            pos: Point2::new(1.5, 0.8),
            clearance: p.player_clearance,
            ignore_within: p.ignore_near_target,
        }];
        assert_eq!(c.command(from, to, &beside), straight);
        let at_target = [Obstacle {
            pos: Point2::new(3.1, 0.0),
            clearance: p.player_clearance,
            ignore_within: p.ignore_near_target,
        }];
        assert_eq!(c.command(from, to, &at_target), straight);
        let behind = [Obstacle {
            pos: Point2::new(-0.3, 0.0),
            clearance: p.player_clearance,
            ignore_within: p.ignore_near_target,
        }];
        assert_eq!(c.command(from, to, &behind), straight);
    }

    #[test]
    fn bad_poses_give_a_stop() {
        let mut c = WalkTo::new(WalkToParams::builtin());
        let cmd = c.command(
            Pose2::new(f64::NAN, 0.0, 0.0),
            Pose2::new(1.0, 0.0, 0.0),
            &[],
        );
        assert!(cmd.is_zero());
    }
}
