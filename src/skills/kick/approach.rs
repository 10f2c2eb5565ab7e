//! The approach: walk to the kick pose for the wanted direction, until the
//! ball sits within the tolerances thesis §4.4 names (distance to the ball,
//! min/max x and y to the ball, kick angle error and angle region error).
//!
//! The kick's own foot path serves directions within `max_kick_angle_deg`
//! of the robot's heading (plus the angle region error); the approach turns
//! the robot for the rest, circling the ball.
//!
//! How it comes in (session 5, docs/BENCHMARKS.md "Angled kicks"): the
//! last metres follow a funnel along the kick pose's line
//! ([`placement_back`]), so sideways corrections happen at a distance and
//! the last steps come straight in; the pose is entered only with the ball
//! within `place_y_error` of its lateral place; the walk's forward creep at
//! small commands is taken off ([`unbiased_forward`]); and the behaviour
//! checks the settled ball against the precise place before the keyframe
//! kick starts (`place_x_error`, `place_retries`).

use nalgebra::{Rotation2, Vector2};

use super::parameters::KickParameters;
use super::path::{contact_offset, wanted_ball, Stance};
use crate::skills::leg_geometry::Side;
use crate::skills::walk::WalkCommand;

/// The eight tolerances, metres and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    pub dist_to_ball: f64,
    pub min_x: f64,
    pub max_x: f64,
    pub min_y: f64,
    pub max_y: f64,
    pub rel_desired_pos_y: f64,
    pub kick_ang_error: f64,
    pub kick_ang_region_error: f64,
    /// The ball's direction off the robot's heading toward the kicking
    /// foot's side, rad (the keyframe kick's `long_kick_angle_deg`; 0 for
    /// the IK kick, whose foot path aims): the approach faces the wanted
    /// direction less this, with the ball's place in the robot's frame.
    pub kick_angle: f64,
    /// The precise placement: the approach aims the ball at the wanted
    /// place moved `place_dx` farther and `place_dy` outward (m), and
    /// enters the kick pose only within `place_x` / `place_y` of that
    /// place (the box still applies; the hold box widens these too, see
    /// [`Tolerances::widened`]; the behaviour enters by the box in x on
    /// its first approach and checks `place_x` once settled). Live, entering at the box's edge left type
    /// 4's 45 deg kicks 1-2.3 cm inward and 3-29 deg off, while its
    /// straight kicks (coming in from behind and coasting) start with the
    /// ball about 1 cm nearer and 0.6 cm outward of the wanted place.
    pub place_x: f64,
    pub place_y: f64,
    pub place_dx: f64,
    pub place_dy: f64,
}

impl Tolerances {
    pub fn from_parameters(p: &KickParameters) -> Tolerances {
        Tolerances {
            dist_to_ball: p.dist_to_ball,
            min_x: p.dist_to_ball_min_x,
            max_x: p.dist_to_ball_max_x,
            min_y: p.dist_to_ball_min_y,
            max_y: p.dist_to_ball_max_y,
            rel_desired_pos_y: p.rel_desired_pos_y,
            kick_ang_error: p.kick_ang_error_deg.to_radians(),
            kick_ang_region_error: p.kick_ang_region_error_deg.to_radians(),
            kick_angle: 0.0,
            place_x: p.place_x_error,
            place_y: p.place_y_error,
            place_dx: 0.0,
            place_dy: 0.0,
        }
    }

    /// The tolerances with a setplay's deltas added: the `Approach`
    /// parameter's eight values in thesis §4.4 order (docs/setplays.md,
    /// `setplay::view::ApproachDeltas`), metres and degrees.
    pub fn with_deltas(self, d: [f64; 8]) -> Tolerances {
        Tolerances {
            dist_to_ball: self.dist_to_ball + d[0],
            min_x: self.min_x + d[1],
            max_x: self.max_x + d[2],
            min_y: self.min_y + d[3],
            max_y: self.max_y + d[4],
            rel_desired_pos_y: self.rel_desired_pos_y + d[5],
            kick_ang_error: (self.kick_ang_error + d[6].to_radians()).max(0.0),
            kick_ang_region_error: (self.kick_ang_region_error + d[7].to_radians()).max(0.0),
            kick_angle: self.kick_angle,
            place_x: self.place_x,
            place_y: self.place_y,
            place_dx: self.place_dx,
            place_dy: self.place_dy,
        }
    }
}

impl Tolerances {
    /// The box grown by `margin` m on each side and the angle errors by
    /// `angle` rad: the hold box once the robot is in the kick pose. Live,
    /// the ball's place in the torso frame swings by 2-3 cm while the walk
    /// stops; with the bare box the approach walked again at every swing
    /// out of it and the robot never stood the settle time to kick.
    pub fn widened(self, margin: f64, angle: f64) -> Tolerances {
        Tolerances {
            min_x: self.min_x - margin,
            max_x: self.max_x + margin,
            min_y: self.min_y - margin,
            max_y: self.max_y + margin,
            kick_ang_error: self.kick_ang_error + angle,
            kick_ang_region_error: self.kick_ang_region_error + angle,
            place_x: self.place_x + margin,
            place_y: self.place_y + margin,
            ..self
        }
    }
}

/// What the approach wants this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ApproachStep {
    /// Walk with this command.
    Walk(WalkCommand),
    /// In the kick pose: kick with `side` along `direction` (rad, robot
    /// frame).
    Kick { side: Side, direction: f64 },
}

/// The direction the kick's own foot path serves for a wanted `direction`
/// (rad, robot frame): up to `max_kick_angle_deg` either way; the robot
/// turns for the rest.
fn foot_path_direction(p: &KickParameters, direction: f64) -> f64 {
    let region = p.max_kick_angle_deg.to_radians();
    direction.clamp(-region, region)
}

/// The foot that kicks toward `direction` (robot frame) with the ball at
/// `ball` (torso frame): the outside foot for angled kicks (no crossing of
/// the legs), the ball's side for straight ones.
pub fn kicking_side(direction: f64, ball: Vector2<f64>) -> Side {
    if direction > 0.15 {
        Side::Left
    } else if direction < -0.15 {
        Side::Right
    } else if ball.y >= 0.0 {
        Side::Left
    } else {
        Side::Right
    }
}

/// The foot the approach works for: [`kicking_side`], but a straight kick
/// keeps `hint` (the foot of the previous cycles) unless the ball lies
/// more than `side_hysteresis` on the other side. Live, a ball near the
/// centre line (the keyframe kick's wanted place was about there) flipped
/// the foot cycle by cycle: the robot walked from one foot's pose to the
/// other's and never stood to kick. A type with a `preferred_foot` kicks
/// straight with it while the ball lies at most `preferred_foot_band`
/// over on the other side (that plus `side_hysteresis` once it has it).
pub fn approach_side(
    p: &KickParameters,
    ball: Vector2<f64>,
    direction: f64,
    hint: Option<Side>,
) -> Side {
    let kick_dir = foot_path_direction(p, direction);
    let straight = kick_dir.abs() <= 0.15;
    if let Some(preferred) = p.preferred_foot.side().filter(|_| straight) {
        let reach = if hint == Some(preferred) {
            p.preferred_foot_band + p.side_hysteresis
        } else {
            p.preferred_foot_band
        };
        if ball.y * preferred.sign() > -reach {
            return preferred;
        }
    }
    match hint {
        Some(h) if straight && ball.y * h.sign() > -p.side_hysteresis => h,
        _ => kicking_side(kick_dir, ball),
    }
}

/// One approach decision. `ball`: the ball centre's ground point in the
/// torso frame; `direction`: the wanted kick direction relative to the
/// robot's heading, rad.
pub fn approach(
    p: &KickParameters,
    tol: &Tolerances,
    stance: &Stance,
    ball: Vector2<f64>,
    direction: f64,
) -> ApproachStep {
    approach_with_side(p, tol, stance, ball, direction, None)
}

/// [`approach`] with the foot of the previous cycles (see [`approach_side`]).
pub fn approach_with_side(
    p: &KickParameters,
    tol: &Tolerances,
    stance: &Stance,
    ball: Vector2<f64>,
    direction: f64,
    hint: Option<Side>,
) -> ApproachStep {
    let region = p.max_kick_angle_deg.to_radians();
    let frame = kick_frame(p, tol, stance, ball, direction, hint);
    let KickFrame {
        side,
        sign,
        turn_needed,
        rel,
        lateral,
        d,
    } = frame;
    let wanted = precise_ball(p, tol, stance, sign, d);
    let off = frame.offsets(tol);
    let in_box = rel.x >= tol.min_x
        && rel.x <= tol.max_x
        && lateral >= tol.min_y
        && lateral <= tol.max_y
        && off.along.abs() <= tol.place_x
        && off.outward.abs() <= tol.place_y;
    let angle_ok = turn_needed.abs() <= tol.kick_ang_error
        || (direction.abs() - region).abs() <= tol.kick_ang_region_error
            && turn_needed.abs() <= tol.kick_ang_region_error;
    if in_box && angle_ok {
        return ApproachStep::Kick {
            side,
            direction: direction.clamp(
                -region - tol.kick_ang_region_error,
                region + tol.kick_ang_region_error,
            ),
        };
    }
    // the kick pose: rotating about the ball by the turn still needed puts
    // the ball at `wanted` once the turn is done; the torso aims at it, or
    // at a point behind it on its line while outside the funnel
    let turned = Rotation2::new(turn_needed);
    let pose = ball - turned * wanted;
    let back = placement_back(p, tol, pose, turn_needed);
    let target = pose - turned * Vector2::new(back, 0.0);
    let err = target;
    let far = err.norm() > 0.25;
    let gain = p.approach_gain;
    let speed = p.approach_speed;
    let orbit_radius = (wanted.norm() + p.orbit_behind).max(p.orbit_radius);
    if turn_needed.abs() > p.orbit_above_deg.to_radians() && ball.norm() < orbit_radius + 0.25 {
        return orbit(p, ball, turn_needed, orbit_radius);
    }
    let (mut fwd, mut left) = (gain * err.x, gain * err.y);
    let n = (fwd * fwd + left * left).sqrt();
    if n > speed {
        fwd *= speed / n;
        left *= speed / n;
    }
    // far away: face the ball while walking; near: face the kick direction
    let heading = if far {
        err.y.atan2(err.x.max(0.05)) * 0.5 + turn_needed * 0.5
    } else {
        turn_needed
    };
    let max_turn = p.approach_turn_deg.to_radians();
    let turn = (gain * 1.5 * heading).clamp(-max_turn, max_turn);
    ApproachStep::Walk(WalkCommand {
        forward: unbiased_forward(p, fwd),
        left: left * 0.7,
        turn,
    })
}

/// The ball's place in the torso frame when the torso stands in the kick
/// pose for the foot on side `sign` (+1 left) and the foot path's
/// direction `d` (unit): the precise place of `tol` (its `place_dx` and
/// `place_dy` moved), the place the approach aims at.
pub fn precise_ball(
    p: &KickParameters,
    tol: &Tolerances,
    stance: &Stance,
    sign: f64,
    d: Vector2<f64>,
) -> Vector2<f64> {
    let mut q = p.clone();
    q.dist_to_ball = tol.dist_to_ball + tol.place_dx;
    q.rel_desired_pos_y = tol.rel_desired_pos_y + tol.place_dy;
    wanted_ball(&q, stance, sign, d)
        - Vector2::new(stance.torso_x, sign * stance.foot_separation * 0.5)
}

/// Where the ball lies for one approach decision: the kicking foot, its
/// sign (+1 left), the turn still needed (rad), the ball relative to the
/// kicking foot's contact point in the kick frame (m) and its lateral
/// offset from the wanted line (m), and the foot path's direction.
#[derive(Clone, Copy)]
struct KickFrame {
    side: Side,
    sign: f64,
    turn_needed: f64,
    rel: Vector2<f64>,
    lateral: f64,
    d: Vector2<f64>,
}

impl KickFrame {
    /// The ball off the precise place of `tol`: the one definition the
    /// approach's check and the behaviour's log share.
    fn offsets(&self, tol: &Tolerances) -> PlaceOffsets {
        PlaceOffsets {
            along: self.rel.x - tol.dist_to_ball - tol.place_dx,
            outward: (self.lateral - tol.place_dy * self.sign) * self.sign,
            turn: self.turn_needed,
        }
    }
}

fn kick_frame(
    p: &KickParameters,
    tol: &Tolerances,
    stance: &Stance,
    ball: Vector2<f64>,
    direction: f64,
    hint: Option<Side>,
) -> KickFrame {
    let kick_dir = foot_path_direction(p, direction);
    let side = approach_side(p, ball, direction, hint);
    let sign = side.sign();
    // a kick that sends the ball off the heading: face that much the other way
    let turn_needed = direction - kick_dir - sign * tol.kick_angle;
    let d = Vector2::new(kick_dir.cos(), kick_dir.sin());
    let to_torso = Vector2::new(stance.torso_x, sign * stance.foot_separation * 0.5);
    // the ball relative to the kicking foot's contact point, kick frame
    let contact = Vector2::new(0.0, sign * stance.foot_separation) + contact_offset(d) - to_torso;
    let rel = Rotation2::new(-kick_dir) * (ball - contact);
    let lateral = rel.y - tol.rel_desired_pos_y * sign;
    KickFrame {
        side,
        sign,
        turn_needed,
        rel,
        lateral,
        d,
    }
}

/// How far the ball lies off the precise place of `tol` (m along the kick
/// line, + farther; m sideways, + outward) and how far the robot is turned
/// off the kick pose (rad, + to the left): what the behaviour logs when a
/// settled kick pose fails the precise check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaceOffsets {
    pub along: f64,
    pub outward: f64,
    pub turn: f64,
}

/// The [`PlaceOffsets`] of one approach decision (arguments as
/// [`approach_with_side`]).
pub fn place_offsets(
    p: &KickParameters,
    tol: &Tolerances,
    stance: &Stance,
    ball: Vector2<f64>,
    direction: f64,
    hint: Option<Side>,
) -> PlaceOffsets {
    kick_frame(p, tol, stance, ball, direction, hint).offsets(tol)
}

/// The forward command that makes the walk go `forward` m/s near the ball:
/// less `approach_forward_bias`, faded out toward `approach_speed`. Live
/// (2026-12-13, the session-4 walk), small forward commands near the ball
/// crept forward at about 0.06 m/s (the walk's `forward_trim` cancels a
/// backward drift of straight walking that stepping in place and turning
/// lack): a command of -0.02 m/s took the robot 5 cm forward into the ball
/// in 0.9 s, and the proportional approach settled about bias / gain = 4
/// cm past its pose, pushing the ball in most 90 deg kicks.
pub fn unbiased_forward(p: &KickParameters, forward: f64) -> f64 {
    let fade = if p.approach_speed > 0.0 {
        (1.0 - forward.abs() / p.approach_speed).clamp(0.0, 1.0)
    } else {
        0.0
    };
    forward - p.approach_forward_bias * fade
}

/// How far behind the kick pose `pose` (the torso's place in the current
/// torso frame, facing `turn_needed` rad off the current heading) the
/// approach aims, m, along the pose's line: 0 while the torso is inside
/// the funnel (sideways off the line by at most `place_y_error` +
/// `place_slope` x its distance behind the pose), else the distance
/// behind the pose at which the funnel admits its sideways offset (and
/// its turn still needed beyond `kick_ang_error`), at most
/// `place_max_back`. A straight line to the pose from inside the funnel
/// stays inside it, so the last steps come in along the kick's line and
/// the sideways corrections happen at a distance. Live (session 4), the
/// approach aimed at the pose from anywhere: type 3 at 45 deg walked
/// sideways with the ball between its feet and pushed it (0.66 m median
/// travel); the thesis's §4.4 tolerances say where to end, not how to come
/// in.
pub fn placement_back(
    p: &KickParameters,
    tol: &Tolerances,
    pose: Vector2<f64>,
    turn_needed: f64,
) -> f64 {
    // the robot (this frame's origin) seen from the kick pose
    let at = Rotation2::new(-turn_needed) * -pose;
    let behind = -at.x;
    let sideways = (at.y.abs() - p.place_y_error) / p.place_slope;
    let turn = (turn_needed.abs() - tol.kick_ang_error) * p.place_turn_back;
    let need = sideways.max(turn).clamp(0.0, p.place_max_back);
    if behind >= need {
        0.0
    } else {
        need
    }
}

/// A wide turn near the ball: walk around it on a circle of `radius` m
/// (torso centre to ball), facing it, the way that shrinks the turn still
/// needed. Live, going straight for the turned pose pushed the ball (the
/// line to it passes the ball) and circling at the pose's own distance fell
/// (docs/BENCHMARKS.md, issue 7); circling inside the pose (a fixed 0.25 m
/// against the long kick's 0.37 m, sessions 11-18) made the robot back into
/// the pose from its near, outward edge (session 18's offsets log).
fn orbit(p: &KickParameters, ball: Vector2<f64>, turn_needed: f64, radius: f64) -> ApproachStep {
    let r = -ball;
    let dist = r.norm().max(1e-6);
    let u = r / dist;
    let tangent = Vector2::new(-u.y, u.x) * turn_needed.signum();
    let mut v = tangent * p.approach_speed + u * (radius - dist) * p.approach_gain;
    if v.norm() > p.approach_speed {
        v *= p.approach_speed / v.norm();
    }
    let max_turn = p.approach_turn_deg.to_radians();
    let turn = (p.approach_gain * 1.5 * ball.y.atan2(ball.x)).clamp(-max_turn, max_turn);
    ApproachStep::Walk(WalkCommand {
        forward: unbiased_forward(p, v.x),
        left: v.y,
        turn,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::RobotType;
    use crate::skills::kick::parameters::KickParameterSet;

    /// Type 0's parameters without the walk's forward bias (the geometry
    /// tests; the bias has its own test).
    fn setup() -> (KickParameters, Tolerances, Stance) {
        let mut p = KickParameterSet::builtin()
            .for_type(RobotType::ALL[0])
            .clone();
        p.approach_forward_bias = 0.0;
        let t = Tolerances::from_parameters(&p);
        let s = Stance {
            foot_separation: 0.1,
            torso_height: 0.36,
            torso_x: -0.03,
            lean: 0.0,
        };
        (p, t, s)
    }

    #[test]
    fn kicks_when_the_ball_is_at_the_wanted_place() {
        let (p, t, s) = setup();
        for side in [Side::Left, Side::Right] {
            let sign = side.sign();
            let wanted = wanted_ball(&p, &s, sign, Vector2::new(1.0, 0.0))
                - Vector2::new(s.torso_x, sign * s.foot_separation * 0.5);
            assert_eq!(
                approach(&p, &t, &s, wanted, 0.0),
                ApproachStep::Kick {
                    side,
                    direction: 0.0
                }
            );
        }
    }

    #[test]
    fn walks_toward_a_ball_ahead_and_turns_for_a_wide_kick() {
        let (p, t, s) = setup();
        let ApproachStep::Walk(c) = approach(&p, &t, &s, Vector2::new(0.5, 0.0), 0.0) else {
            panic!("a ball 0.5 m ahead is not in the kick pose")
        };
        assert!(c.forward > 0.1, "{c:?}");
        // 90 deg to the left: the path serves 45, the robot turns left
        let ApproachStep::Walk(c) = approach(
            &p,
            &t,
            &s,
            Vector2::new(0.2, 0.05),
            std::f64::consts::FRAC_PI_2,
        ) else {
            panic!("a 90 deg kick needs a turn")
        };
        assert!(c.turn > 0.0, "{c:?}");
    }

    /// A 90 deg kick with the ball just ahead: the robot walks around the
    /// ball (sideways, the side that shrinks the turn, keeping its
    /// distance) and turns to keep facing it.
    #[test]
    fn a_wide_turn_near_the_ball_orbits_it() {
        let (p, t, s) = setup();
        let ball = Vector2::new(orbit_radius(&p, &t, &s), 0.0);
        for sign in [1.0, -1.0] {
            let ApproachStep::Walk(c) =
                approach(&p, &t, &s, ball, sign * std::f64::consts::FRAC_PI_2)
            else {
                panic!("no kick before the turn")
            };
            assert!(c.left * sign < -0.05, "{c:?}");
            assert!(c.forward.abs() < 0.05 && c.turn.abs() < 1e-9, "{c:?}");
            // off to the left of the ball: turn left to face it
            let ApproachStep::Walk(c) = approach(&p, &t, &s, Vector2::new(0.2, 0.1), sign * 1.5)
            else {
                panic!("no kick before the turn")
            };
            assert!(c.turn > 0.0, "{c:?}");
        }
        // a small turn goes for the pose directly
        let ApproachStep::Walk(c) = approach(&p, &t, &s, Vector2::new(0.6, 0.0), 0.3) else {
            panic!()
        };
        assert!(c.forward > 0.1, "{c:?}");
    }

    /// The orbit's circle for a straight-ahead kick pose of `tol`: its torso
    /// to ball distance plus `orbit_behind`.
    fn orbit_radius(p: &KickParameters, tol: &Tolerances, s: &Stance) -> f64 {
        let pose = precise_ball(p, tol, s, 1.0, Vector2::new(1.0, 0.0));
        (pose.norm() + p.orbit_behind).max(p.orbit_radius)
    }

    /// The orbit circles behind the kick pose, whatever its distance: for
    /// a pose 12 cm farther from the ball (the long kick's against the
    /// pass's), a 90 deg kick with the ball at the near pose's circle backs
    /// off to the farther circle, and holds its distance there.
    #[test]
    fn the_orbit_circles_behind_the_kick_pose() {
        let (p, near, s) = setup();
        let far = Tolerances {
            dist_to_ball: near.dist_to_ball + 0.12,
            ..near
        };
        let (r_near, r_far) = (orbit_radius(&p, &near, &s), orbit_radius(&p, &far, &s));
        assert!(r_far > r_near + 0.1, "{r_near} {r_far}");
        let forward = |tol: &Tolerances, d: f64| {
            let ApproachStep::Walk(c) = approach(
                &p,
                tol,
                &s,
                Vector2::new(d, 0.0),
                std::f64::consts::FRAC_PI_2,
            ) else {
                panic!("no kick before the turn")
            };
            c.forward
        };
        assert!(forward(&far, r_near) < -0.05, "{}", forward(&far, r_near));
        assert!(forward(&far, r_far).abs() < 1e-9);
        assert!(forward(&near, r_near).abs() < 1e-9);
    }

    /// With a negative `orbit_behind` the fixed `orbit_radius` is the
    /// circle, for any pose.
    #[test]
    fn a_negative_orbit_behind_keeps_the_fixed_circle() {
        let (mut p, near, s) = setup();
        p.orbit_behind = -0.5;
        let far = Tolerances {
            dist_to_ball: near.dist_to_ball + 0.12,
            ..near
        };
        for tol in [near, far] {
            assert_eq!(orbit_radius(&p, &tol, &s), p.orbit_radius);
            let ApproachStep::Walk(c) = approach(
                &p,
                &tol,
                &s,
                Vector2::new(p.orbit_radius, 0.0),
                -std::f64::consts::FRAC_PI_2,
            ) else {
                panic!("no kick before the turn")
            };
            assert!(c.forward.abs() < 1e-9, "{c:?}");
        }
    }

    /// A kick that sends the ball off the heading (outward, toward the
    /// kicking foot's side): with the ball at the wanted place in front of
    /// the left foot, the robot kicks once it faces the wanted direction
    /// less the angle, and turns right (left for the right foot) toward
    /// that heading while it still faces the wanted direction.
    #[test]
    fn an_angled_keyframe_kick_faces_away_by_its_angle() {
        let (p, t, s) = setup();
        // below orbit_above_deg: a wider turn at the pose orbits instead
        let a = 0.3;
        assert!(a < p.orbit_above_deg.to_radians());
        let t = Tolerances { kick_angle: a, ..t };
        for side in [Side::Left, Side::Right] {
            let sign = side.sign();
            let wanted = wanted_ball(&p, &s, sign, Vector2::new(1.0, 0.0))
                - Vector2::new(s.torso_x, sign * s.foot_separation * 0.5);
            // the wanted direction is `a` toward the foot's side of the heading
            assert!(matches!(
                approach(&p, &t, &s, wanted, sign * a),
                ApproachStep::Kick { side: k, .. } if k == side
            ));
            let ApproachStep::Walk(c) = approach(&p, &t, &s, wanted, 0.0) else {
                panic!("kicked {side:?} while facing the wanted direction")
            };
            assert!(c.turn * sign < -0.05, "{side:?}: {c:?}");
        }
    }

    /// The offsets off the precise place: zero at the wanted place, the
    /// ball's move along the kick line and outward (either foot, mirrored),
    /// and the turn still needed for an angled keyframe kick.
    #[test]
    fn place_offsets_say_where_the_ball_lies_off_the_precise_place() {
        let (p, t, s) = setup();
        let t = Tolerances {
            place_dx: 0.0,
            place_dy: 0.0,
            ..t
        };
        for side in [Side::Left, Side::Right] {
            let sign = side.sign();
            let wanted = wanted_ball(&p, &s, sign, Vector2::new(1.0, 0.0))
                - Vector2::new(s.torso_x, sign * s.foot_separation * 0.5);
            let at = place_offsets(&p, &t, &s, wanted, 0.0, Some(side));
            assert!(
                at.along.abs() < 1e-9 && at.outward.abs() < 1e-9,
                "{side:?} {at:?}"
            );
            assert!(at.turn.abs() < 1e-9, "{side:?} {at:?}");
            let moved = wanted + Vector2::new(0.01, sign * 0.004);
            let off = place_offsets(&p, &t, &s, moved, 0.0, Some(side));
            assert!((off.along - 0.01).abs() < 1e-9, "{side:?} {off:?}");
            assert!((off.outward - 0.004).abs() < 1e-9, "{side:?} {off:?}");
            // an angled keyframe kick facing the wanted direction still
            // has its angle to turn, away from the kicking foot's side
            let angled = Tolerances {
                kick_angle: 0.2,
                ..t
            };
            let off = place_offsets(&p, &angled, &s, wanted, 0.0, Some(side));
            assert!((off.turn + sign * 0.2).abs() < 1e-9, "{side:?} {off:?}");
        }
    }

    /// A ball near the centre line keeps the foot the approach had; only a
    /// ball well over on the other side changes it.
    #[test]
    fn a_straight_kick_keeps_its_foot_near_the_centre_line() {
        let (p, _, _) = setup();
        let near = |y| Vector2::new(0.2, y);
        let (l, r) = (Some(Side::Left), Some(Side::Right));
        for (y, hint, side) in [
            (-0.01, None, Side::Right),
            (-0.01, l, Side::Left),
            (0.03, r, Side::Right),
            (-0.08, l, Side::Right),
            (0.08, r, Side::Left),
        ] {
            assert_eq!(approach_side(&p, near(y), 0.0, hint), side, "{y} {hint:?}");
        }
    }

    /// A type with a preferred foot kicks straight with it while the ball
    /// lies within the band on the other side (plus the hysteresis once it
    /// has that foot), with the other foot beyond; angled kicks keep the
    /// outside foot.
    #[test]
    fn a_preferred_foot_kicks_straight_within_its_band() {
        let (mut p, _, _) = setup();
        use super::super::parameters::PreferredFoot;
        p.preferred_foot = PreferredFoot::Left;
        p.preferred_foot_band = 0.06;
        p.side_hysteresis = 0.05;
        let near = |y| Vector2::new(0.2, y);
        let (l, r) = (Some(Side::Left), Some(Side::Right));
        for (y, hint, side) in [
            (-0.03, None, Side::Left),
            (-0.03, r, Side::Left),
            (-0.07, None, Side::Right),
            (-0.07, r, Side::Right),
            (-0.10, l, Side::Left),
            (-0.12, l, Side::Right),
            (0.08, r, Side::Left),
        ] {
            assert_eq!(approach_side(&p, near(y), 0.0, hint), side, "{y} {hint:?}");
        }
        // a foot path that serves 45 deg to the right: the right (outside)
        // foot, whatever the ball
        p.max_kick_angle_deg = 60.0;
        assert_eq!(approach_side(&p, near(0.0), -0.8, l), Side::Right);
        p.max_kick_angle_deg = 0.0;
        p.preferred_foot = PreferredFoot::Either;
        assert_eq!(approach_side(&p, near(-0.03), 0.0, None), Side::Right);
    }

    /// A ball just outside the box is a walk, inside the widened (hold)
    /// box a kick.
    #[test]
    fn the_hold_box_keeps_a_swaying_ball_in_the_pose() {
        let (p, t, s) = setup();
        // the box alone (the behaviour's first approach)
        let t = Tolerances {
            place_x: f64::INFINITY,
            ..t
        };
        let wanted = wanted_ball(&p, &s, 1.0, Vector2::new(1.0, 0.0))
            - Vector2::new(s.torso_x, s.foot_separation * 0.5);
        let out = wanted + Vector2::new(t.max_x - t.dist_to_ball + 0.01, 0.0);
        assert!(matches!(
            approach(&p, &t, &s, out, 0.0),
            ApproachStep::Walk(_)
        ));
        let hold = t.widened(0.02, 0.05);
        assert!(matches!(
            approach(&p, &hold, &s, out, 0.0),
            ApproachStep::Kick {
                side: Side::Left,
                ..
            }
        ));
    }

    /// The ball at the kick's distance but between the feet (the type-3
    /// trace at 45 deg: ~6 cm inward of the kicking foot's line, the turn
    /// done): the robot backs off while it steps sideways instead of
    /// walking across the ball; from further back, inside the funnel, it
    /// walks in.
    #[test]
    fn a_ball_between_the_feet_is_placed_from_behind() {
        let (p, t, s) = setup();
        let a = 0.6;
        let t = Tolerances { kick_angle: a, ..t };
        let wanted = wanted_ball(&p, &s, 1.0, Vector2::new(1.0, 0.0))
            - Vector2::new(s.torso_x, s.foot_separation * 0.5);
        let ApproachStep::Walk(c) = approach(&p, &t, &s, wanted + Vector2::new(0.0, -0.06), a)
        else {
            panic!("kicked a ball 6 cm off the foot's line")
        };
        assert!(c.forward < -0.02 && c.left < -0.02, "{c:?}");
        let ApproachStep::Walk(c) = approach(&p, &t, &s, wanted + Vector2::new(0.3, -0.06), a)
        else {
            panic!("kicked a ball 30 cm away")
        };
        assert!(c.forward > 0.1 && c.left < 0.0, "{c:?}");
    }

    /// The funnel: no back-off inside it, back-off growing with the
    /// sideways offset and the turn still needed outside it, capped.
    #[test]
    fn the_funnel_backs_off_only_outside_it() {
        let (p, t, _) = setup();
        // the robot `behind` m behind the pose and `side` m to its left
        let back = |behind: f64, side: f64, turn: f64| {
            let pose = Rotation2::new(turn) * Vector2::new(behind, -side);
            placement_back(&p, &t, pose, turn)
        };
        let edge = p.place_y_error + p.place_slope * 0.1;
        assert_eq!(back(0.1, edge - 0.005, 0.0), 0.0);
        assert_eq!(back(0.1, -(edge - 0.005), 0.0), 0.0);
        let b = back(0.1, edge + 0.01, 0.0);
        assert!((b - (0.1 + 0.01 / p.place_slope)).abs() < 1e-9, "{b}");
        assert_eq!(back(0.0, 1.0, 0.0), p.place_max_back);
        // on the line, a turn within the angle error needs no back-off, a
        // wider one does
        assert_eq!(back(0.0, 0.0, 0.5 * t.kick_ang_error), 0.0);
        assert!(back(0.0, 0.0, t.kick_ang_error + 0.3) > 0.0);
    }

    /// Inside the box but off the wanted lateral place by more than
    /// `place_y`: no kick yet; once in the pose (the hold box) it kicks.
    #[test]
    fn entering_the_pose_wants_the_precise_lateral_place() {
        let (p, t, s) = setup();
        let t = Tolerances {
            place_x: 0.008,
            ..t
        };
        let wanted = wanted_ball(&p, &s, 1.0, Vector2::new(1.0, 0.0))
            - Vector2::new(s.torso_x, s.foot_separation * 0.5);
        let off = wanted + Vector2::new(0.0, t.place_y + 0.005);
        assert!(t.place_y + 0.005 < t.max_y);
        assert!(matches!(
            approach(&p, &t, &s, off, 0.0),
            ApproachStep::Walk(_)
        ));
        let near = wanted - Vector2::new(t.place_x + 0.003, 0.0);
        assert!(t.place_x + 0.003 < t.dist_to_ball - t.min_x);
        assert!(matches!(
            approach(&p, &t, &s, near, 0.0),
            ApproachStep::Walk(_)
        ));
        // the place moved by the offsets is the pose
        let moved = Tolerances {
            place_dx: -0.01,
            place_dy: 0.006,
            ..t
        };
        assert!(matches!(
            approach(&p, &moved, &s, wanted + Vector2::new(-0.01, 0.006), 0.0),
            ApproachStep::Kick { .. }
        ));
        assert!(matches!(
            approach(&p, &moved, &s, off, 0.0),
            ApproachStep::Walk(_)
        ));
        let hold = t.widened(0.02, 0.05);
        assert!(matches!(
            approach(&p, &hold, &s, off, 0.0),
            ApproachStep::Kick { .. }
        ));
    }

    /// The forward bias: full at a standstill, none at the approach's top
    /// speed, so a small backward wish stays backward.
    #[test]
    fn small_forward_commands_are_unbiased() {
        let (mut p, _, _) = setup();
        p.approach_forward_bias = 0.06;
        assert!((unbiased_forward(&p, 0.0) + 0.06).abs() < 1e-12);
        assert!((unbiased_forward(&p, p.approach_speed) - p.approach_speed).abs() < 1e-12);
        assert!(unbiased_forward(&p, -0.02) < -0.07);
        let mid = unbiased_forward(&p, 0.5 * p.approach_speed);
        assert!(
            (mid - (0.5 * p.approach_speed - 0.03)).abs() < 1e-12,
            "{mid}"
        );
    }

    #[test]
    fn deltas_widen_the_tolerances() {
        let (p, t, _) = setup();
        let w = t.with_deltas([0.0, -0.01, 0.01, -0.01, 0.01, 0.0, 2.0, 0.0]);
        assert!(w.min_x < t.min_x && w.max_x > t.max_x);
        assert!(w.kick_ang_error > t.kick_ang_error);
        let _ = p;
    }
}
