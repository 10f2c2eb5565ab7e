//! Ball behaviours: in normal play the player nearest the ball shoots at
//! the opponent goal (the kick skill's long kick, which walks its own
//! approach); and the walk-only ones, walking to the approach pose behind
//! the ball for a wanted direction and dribbling by walking through the
//! ball, for when a kick is not wanted (`nearest_kicks = false`).
//!
//! Why the approach pose: a kick is taken from behind the ball on the line
//! to its target, facing the target (thesis §4.4: the kick skill's own
//! approach tolerances, which a setplay's `Approach` deltas widen).

use std::path::Path;

use nalgebra::{Point2, Vector2};
use serde::Deserialize;

use super::Order;
use crate::data_file::{load_checked, parse_checked, ConfigError, Validate};
use crate::setplay::roles::GOALIE;
use crate::skills::kick::{KickKind, KickOrder};
use crate::skills::walk::Pose2;
use crate::world::angle::wrap_angle;
use crate::world::World;

/// The tunables of `params/behaviour.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BehaviourParams {
    /// Behind the ball's centre on the line to the target, m.
    pub approach_distance: f64,
    /// Dribble: walk this far beyond the ball, m.
    pub dribble_push: f64,
    /// Dribble: "behind the ball" within this of the line, m.
    pub dribble_lane: f64,
    /// Normal play: the nearest player goes to the ball.
    pub nearest_walks_to_ball: bool,
    /// ... and shoots at the opponent goal (else it only walks to the
    /// approach pose).
    pub nearest_kicks: bool,
    /// A shot: walk (around the ball) to this far behind it on the line to
    /// the target, then the kick skill takes over, m (its bench starts
    /// 0.5 m behind the ball).
    pub shot_from: f64,
    /// ... taking over within this of that line, m, and this of the
    /// heading to the target, deg.
    pub shot_lane: f64,
    pub shot_heading_deg: f64,
}

/// The built-in copy of `params/behaviour.toml`.
pub const DEFAULT_BEHAVIOUR_TOML: &str = include_str!("../../params/behaviour.toml");

impl BehaviourParams {
    pub fn load(path: &Path) -> Result<BehaviourParams, ConfigError> {
        load_checked(path)
    }

    /// Parses and checks the file's text; `path` names it in errors.
    pub fn parse(path: &Path, text: &str) -> Result<BehaviourParams, ConfigError> {
        parse_checked(path, text)
    }

    /// The crate's copy of `params/behaviour.toml` (a test keeps it valid).
    pub fn builtin() -> BehaviourParams {
        BehaviourParams::parse(Path::new("params/behaviour.toml"), DEFAULT_BEHAVIOUR_TOML)
            .unwrap_or_else(|e| panic!("built-in params/behaviour.toml: {e}"))
    }
}

impl Validate for BehaviourParams {
    fn validate(&self) -> Result<(), String> {
        for (name, v) in [
            ("approach_distance", self.approach_distance),
            ("dribble_push", self.dribble_push),
            ("dribble_lane", self.dribble_lane),
            ("shot_from", self.shot_from),
            ("shot_lane", self.shot_lane),
        ] {
            if !(v.is_finite() && v > 0.0 && v < 2.0) {
                return Err(format!("{name} = {v}: expected 0 < {name} < 2 m"));
            }
        }
        if !(self.shot_heading_deg > 0.0 && self.shot_heading_deg <= 90.0) {
            return Err(format!(
                "shot_heading_deg = {}: expected 0 < shot_heading_deg <= 90",
                self.shot_heading_deg
            ));
        }
        Ok(())
    }
}

/// The unit direction from the ball to `target`; towards the opponent goal
/// when the target is (nearly) the ball itself.
fn kick_direction(ball: Point2<f64>, target: Point2<f64>) -> Vector2<f64> {
    let d = target - ball;
    let n = d.norm();
    if n > 1e-6 && n.is_finite() {
        d / n
    } else {
        Vector2::x()
    }
}

/// Shoot at `target` (team frame): walk around the ball to the place
/// [`BehaviourParams::shot_from`] behind it on the line to the target, then
/// the long kick, whose own approach and tolerances (thesis §4.4) place the
/// foot. Why the hand-over: the kick skill's approach walks straight at the
/// ball from where it starts, made for a start behind it (live, a player
/// beside the ball pushed it along and fell over it). `shooting` (last
/// cycle's shot was the kick) keeps the kick while the ball stays within
/// `shot_from + 0.5` m: the kick's own approach moves the robot out of the
/// hand-over window, and flipping between the two walks tipped robots over.
pub fn shoot(
    ball: Point2<f64>,
    target: Point2<f64>,
    own: Option<Pose2>,
    shooting: bool,
    params: &BehaviourParams,
) -> Order {
    let u = kick_direction(ball, target);
    let direction = u.y.atan2(u.x);
    let ready = own.is_some_and(|p| {
        let r = p.position() - ball;
        let along = r.dot(&u);
        let lateral = (u.x * r.y - u.y * r.x).abs();
        let heading_error = wrap_angle(p.heading - direction);
        // about shot_from behind it: nearer, the kick's approach walks
        // into the ball (live: a passer 0.23 m behind pushed it and fell)
        along < -(params.shot_from - 0.15)
            && along > -(params.shot_from + 0.3)
            && lateral < params.shot_lane
            && heading_error.abs() < params.shot_heading_deg.to_radians()
    });
    let keep =
        shooting && own.is_some_and(|p| (p.position() - ball).norm() < params.shot_from + 0.5);
    if !(ready || keep) {
        let at = ball - u * params.shot_from;
        return Order::WalkTo {
            target: Pose2::new(at.x, at.y, direction),
            avoid_ball: Some(ball),
        };
    }
    Order::Kick(KickOrder {
        kind: KickKind::Long,
        direction,
        approach: [0.0; 8],
    })
}

/// Approach only, no kick: walk to the pose behind `ball`
/// for kicking it towards `target`, walking around the ball on the way.
pub fn approach_ball_for_kick(
    ball: Point2<f64>,
    target: Point2<f64>,
    params: &BehaviourParams,
) -> Order {
    let u = kick_direction(ball, target);
    let at = ball - u * params.approach_distance;
    Order::WalkTo {
        target: Pose2::new(at.x, at.y, u.y.atan2(u.x)),
        avoid_ball: Some(ball),
    }
}

/// Dribble by walking: approach the ball from behind (as for a kick), and
/// once behind it, walk through it towards `target` so that the ball is
/// pushed along.
pub fn dribble_by_walking_through(
    ball: Point2<f64>,
    target: Point2<f64>,
    own: Option<Pose2>,
    params: &BehaviourParams,
) -> Order {
    let u = kick_direction(ball, target);
    let behind = own.is_some_and(|p| {
        let r = p.position() - ball;
        let along = r.dot(&u);
        let lateral = (u.x * r.y - u.y * r.x).abs();
        along < 0.0 && along > -(params.approach_distance + 0.15) && lateral < params.dribble_lane
    });
    if !behind {
        return approach_ball_for_kick(ball, target, params);
    }
    let through = ball + u * params.dribble_push;
    Order::WalkTo {
        target: Pose2::new(through.x, through.y, u.y.atan2(u.x)),
        avoid_ball: None,
    }
}

/// Whether this player is the one nearest `ball` among itself and the
/// teammates it sees (the goalie never is; ties go to the lower unum). Each
/// agent judges on its own view, so two may both think so for a while.
/// `holding`: this player was the nearest last cycle, and stays so until a
/// teammate is [`NEAREST_HYSTERESIS_M`] nearer. Fallen teammates count: one
/// that fell at the ball is up again in a second or two, and a player that
/// darted in meanwhile only started and stopped its walk (live, such a
/// player walked a second at a time and fell over).
pub fn nearest_to_ball(world: &World, ball: Point2<f64>, holding: bool) -> bool {
    let (Some(me), Some(pos)) = (world.game.unum, world.torso_position()) else {
        return false;
    };
    if me == GOALIE {
        return false;
    }
    let mine = (Point2::new(pos.x, pos.y) - ball).norm();
    let margin = if holding { NEAREST_HYSTERESIS_M } else { 0.0 };
    !world
        .players
        .teammates()
        .filter(|t| t.unum != GOALIE && t.unum != me)
        .any(|t| {
            let d = (Point2::new(t.pos.x, t.pos.y) - ball).norm() + margin;
            d < mine || (d == mine && t.unum < me)
        })
}

/// How much nearer the ball a teammate must be to take it over from the
/// player that has it, m.
pub const NEAREST_HYSTERESIS_M: f64 = 0.3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_file_is_valid() {
        let p = BehaviourParams::builtin();
        assert!(p.approach_distance > 0.1);
        let bad = DEFAULT_BEHAVIOUR_TOML.replace("dribble_push = 0.4", "dribble_push = -1");
        assert!(BehaviourParams::parse(Path::new("b.toml"), &bad).is_err());
        let unknown = format!("{DEFAULT_BEHAVIOUR_TOML}\nkick = true\n");
        let e = BehaviourParams::parse(Path::new("b.toml"), &unknown).unwrap_err();
        assert!(e.to_string().contains("unknown field"), "{e}");
    }

    #[test]
    fn a_shot_walks_behind_the_ball_then_kicks_long_toward_the_target() {
        let p = BehaviourParams::builtin();
        let ball = Point2::new(5.0, 3.0);
        let goal = Point2::new(15.0, 0.0);
        let direction = (-3.0f64).atan2(10.0);
        let u = Vector2::new(direction.cos(), direction.sin());
        // beside the ball: walk around it to the place behind it
        let beside = Pose2::new(5.0, 3.4, 0.0);
        let Order::WalkTo { target, avoid_ball } = shoot(ball, goal, Some(beside), false, &p)
        else {
            panic!("not a walk")
        };
        assert_eq!(avoid_ball, Some(ball));
        assert!((target.position() - (ball - u * p.shot_from)).norm() < 1e-9);
        assert!((target.heading - direction).abs() < 1e-12);
        // unknown pose: walk as well
        assert!(matches!(
            shoot(ball, goal, None, false, &p),
            Order::WalkTo { .. }
        ));
        // behind it, facing the goal: the long kick toward the goal
        let at = ball - u * p.shot_from;
        let behind = Pose2::new(at.x, at.y, direction + 0.1);
        let Order::Kick(k) = shoot(ball, goal, Some(behind), false, &p) else {
            panic!("not a kick")
        };
        assert_eq!(k.kind, KickKind::Long);
        assert!((k.direction - direction).abs() < 1e-12, "{k:?}");
        assert_eq!(k.approach, [0.0; 8]);
        // right behind it (the kick-off's passer): step back first
        let close = ball - u * 0.23;
        let close = Pose2::new(close.x, close.y, direction);
        assert!(matches!(
            shoot(ball, goal, Some(close), false, &p),
            Order::WalkTo { .. }
        ));
        // behind it but facing away: walk (turn) first
        let turned = Pose2::new(at.x, at.y, direction + 2.0);
        assert!(matches!(
            shoot(ball, goal, Some(turned), false, &p),
            Order::WalkTo { .. }
        ));
        // in front of the ball: walk around it
        let front = ball + u * p.shot_from;
        let front = Pose2::new(front.x, front.y, direction);
        assert!(matches!(
            shoot(ball, goal, Some(front), false, &p),
            Order::WalkTo { .. }
        ));
        // once kicking, the kick's own approach goes on near the ball (even
        // right behind it or beside it), not once the ball is far
        assert!(matches!(
            shoot(ball, goal, Some(close), true, &p),
            Order::Kick(_)
        ));
        assert!(matches!(
            shoot(ball, goal, Some(beside), true, &p),
            Order::Kick(_)
        ));
        let far = Pose2::new(ball.x - 2.0, ball.y, 0.0);
        assert!(matches!(
            shoot(ball, goal, Some(far), true, &p),
            Order::WalkTo { .. }
        ));
    }

    #[test]
    fn the_approach_pose_is_behind_the_ball_facing_the_target() {
        let p = BehaviourParams::builtin();
        // the kick-off pass: from the centre back to (-2.3, -1.45)
        let Order::WalkTo { target, avoid_ball } =
            approach_ball_for_kick(Point2::origin(), Point2::new(-2.3, -1.45), &p)
        else {
            panic!("not a walk");
        };
        assert_eq!(avoid_ball, Some(Point2::origin()));
        assert!((target.position().coords.norm() - p.approach_distance).abs() < 1e-9);
        assert!(target.x > 0.0 && target.y > 0.0, "{target:?}");
        let want = (-1.45f64).atan2(-2.3);
        assert!((target.heading - want).abs() < 1e-9);
    }

    #[test]
    fn dribble_walks_through_the_ball_only_from_behind() {
        let p = BehaviourParams::builtin();
        let ball = Point2::new(1.0, 0.0);
        let goal = Point2::new(15.0, 0.0);
        // in front of the ball: first the approach
        let front = Some(Pose2::new(1.5, 0.0, 0.0));
        let Order::WalkTo { target, avoid_ball } =
            dribble_by_walking_through(ball, goal, front, &p)
        else {
            panic!()
        };
        assert!(target.x < 1.0 && avoid_ball.is_some(), "{target:?}");
        // behind it: through the ball, not around it
        let behind = Some(Pose2::new(0.8, 0.02, 0.0));
        let Order::WalkTo { target, avoid_ball } =
            dribble_by_walking_through(ball, goal, behind, &p)
        else {
            panic!()
        };
        assert!((target.x - 1.4).abs() < 1e-9 && avoid_ball.is_none());
    }
}
